"""When a sensor running at `rate_hz` is due, on the fixed physics clock.

Due times are k / rate_hz for k = 0, 1, 2, ...; a sensor fires on the first physics step at or after each due time.
Integer step arithmetic keeps this exact over long runs (no accumulated float error).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Rate:
    rate_hz: float
    timestep_s: float

    def due(self, step: int) -> bool:
        """True when a due time falls in (t_{step-1}, t_step], or at step 0."""
        if step == 0:
            return True
        return self._count(step) != self._count(step - 1)

    def _count(self, step: int) -> int:
        # Number of due times <= t_step, with a tolerance for binary fractions of the timestep.
        return math.floor(step * self.timestep_s * self.rate_hz + 1e-9)

    def expected(self, steps: int) -> int:
        """Captures due over physics steps 0 .. steps-1."""
        return self._count(steps - 1) + 1 if steps > 0 else 0

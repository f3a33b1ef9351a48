"""Sudden lighting changes: a light's intensity stepped mid-run (paper 002, section 3.3.1.1, sequence 1: "a very
sudden change in the outdoor lighting conditions", the failure case of its background subtraction).

`LightStep`s are frozen data; `LightSchedule` resolves them against a compiled model once (names checked, the
lights' intensities as built recorded), and `apply_lighting(model, schedule, t_s)` sets every stepped light's
`model.light_diffuse` and `model.light_ambient` for the simulation time: the intensity as built times the scale of
the light's latest step at or before `t_s` (1 before its first). The runner calls it each tick before rendering;
rendering reads the model's lights on every frame, so nothing else needs to know.

Decisions:
- Each step's scale is relative to the light as built, not to the previous step: a schedule reads as "the sun at 40 %
  from 12 s, back to 100 % from 20 s", and applying it at any time (or twice) gives the same light.
- Diffuse and ambient scale together (a cloud dims both the direct and the scattered part of the sun); specular is
  left alone, so that glints stay (the courtyards' grounds have no specular term: their brightness follows the scale
  exactly: tests/sim/test_lighting.py checks it).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt


class LightingError(ValueError):
    """A lighting step that cannot be applied: an unknown light, a negative scale or time."""


@dataclass(frozen=True, slots=True)
class LightStep:
    """From `at_s` on, the light named `light` shines at `scale` times its intensity as built."""

    light: str
    at_s: float
    scale: float

    def __post_init__(self) -> None:
        if not isinstance(self.light, str) or not self.light:
            raise LightingError(f"LightStep.light must be a light's name, got {self.light!r}")
        if not math.isfinite(self.at_s) or self.at_s < 0:
            raise LightingError(f"LightStep.at_s must be a finite time >= 0 s, got {self.at_s!r}")
        # 20x as built is far beyond a cloud or the sun coming out, and keeps an image from saturating to white by typo.
        if not math.isfinite(self.scale) or not 0.0 <= self.scale <= 20.0:
            raise LightingError(f"LightStep.scale must be in [0, 20] (times the light as built), got {self.scale!r}")


@dataclass(frozen=True, slots=True, eq=False)
class _Stepped:
    light_id: int
    diffuse: npt.NDArray[np.float32]  # (3,) as built
    ambient: npt.NDArray[np.float32]
    times_s: tuple[float, ...]  # sorted
    scales: tuple[float, ...]


@dataclass(frozen=True, slots=True, eq=False)
class LightSchedule:
    """Steps resolved against one model (its light ids and intensities as built)."""

    lights: tuple[_Stepped, ...]

    @classmethod
    def for_model(cls, model: mujoco.MjModel, steps: Sequence[LightStep]) -> LightSchedule:
        """Raises LightingError naming the step and the model's lights when a step names a light the model lacks, or
        when two steps of one light share a time (which one would win is not said)."""
        by_light: dict[str, list[LightStep]] = {}
        for i, step in enumerate(steps):
            if not isinstance(step, LightStep):
                raise LightingError(f"lighting step {i}: expected a LightStep, got {step!r}")
            if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_LIGHT, step.light) < 0:
                known = [model.light(k).name for k in range(model.nlight)]
                raise LightingError(f"lighting step {i}: no light {step.light!r} in the model; lights: {known}")
            by_light.setdefault(step.light, []).append(step)
        lights = []
        for name, mine in by_light.items():
            mine.sort(key=lambda s: s.at_s)
            times = tuple(s.at_s for s in mine)
            if len(set(times)) != len(times):
                raise LightingError(f"light {name!r} has two steps at the same time: {list(times)}")
            lid = model.light(name).id
            lights.append(_Stepped(lid, model.light_diffuse[lid].copy(), model.light_ambient[lid].copy(), times,
                                   tuple(s.scale for s in mine)))
        return cls(tuple(lights))


def light_scale(times_s: Sequence[float], scales: Sequence[float], t_s: float) -> float:
    """The scale in force at `t_s`: that of the latest step at or before it, 1 before the first."""
    k = bisect.bisect_right(times_s, t_s)
    return 1.0 if k == 0 else float(scales[k - 1])


def apply_lighting(model: mujoco.MjModel, schedule: LightSchedule, t_s: float) -> None:
    """Sets every stepped light of `model` (the one the schedule was made for) for simulation time `t_s`."""
    for light in schedule.lights:
        scale = light_scale(light.times_s, light.scales, t_s)
        model.light_diffuse[light.light_id] = light.diffuse * scale
        model.light_ambient[light.light_id] = light.ambient * scale

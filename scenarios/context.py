"""RunContext: what one run is, resolved once, handed to the family's host, scorer and Rerun views.

Nothing downstream re-derives camera lists, rates or calibration from the spec: they come from here, so a host
and a scorer of the same run cannot disagree about which cameras exist, how fast they run, or how many frames a
time window holds.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from rigbench.algorithms.timing import frames_per_window
from rigbench.algorithms.types import CameraCalibration
from rigbench.scenarios.cameras import resolve_in
from rigbench.scenarios.spec import ScenarioSpec

if TYPE_CHECKING:
    from rigbench.scenarios.families.base import Family
    from rigbench.sim.sensors import SensorSuite
    from rigbench.sim.world import World


@dataclass(frozen=True, slots=True, eq=False)
class RunContext:
    """One run: the validated spec with its family sections, the seed, and the world as built for it.

    Attributes:
      spec: the scenario, its family sections validated (`spec.selection`, ...).
      seed: this run's seed (every random stream derives from (spec.name, seed, stream name)).
      family: the family that owns `spec.scorer`.
      world: the compiled world (for scorers: truth-side lookups such as geom ids; hosts never read it).
      sensors: the sensor suite (calibration, names); scorers may read it, hosts get calibration only.
      calibration: nominal calibration of every camera (what a robot's calibration file holds).
      camera_rates_hz: every camera sensor and its frame rate, rig cameras first in rig order.
      ptz_cameras: the PTZ cameras a host may command (Commands.ptz keys).
      persons: the scenario's people, as configured for this seed (timing jitter applied).
    """

    spec: ScenarioSpec
    seed: int
    family: Family
    world: World
    sensors: SensorSuite
    calibration: Mapping[str, CameraCalibration]
    camera_rates_hz: Mapping[str, float]
    ptz_cameras: tuple[str, ...]
    persons: tuple[Any, ...]

    def resolve_camera(self, name: str) -> str | None:
        """The sensor a scenario means by `name`: `front` is the front unit's left camera."""
        return resolve_in(self.camera_rates_hz, name)

    def section(self, name: str) -> Any:
        """A family section of the spec (validated model, or None when absent and without defaults)."""
        return self.spec.sections.get(name)

    @staticmethod
    def frames_per_window(rate_hz: float, window_s: float) -> int:
        """Frames in a time window: the one definition the methods use too (rigbench.algorithms.timing)."""
        return frames_per_window(rate_hz, window_s)

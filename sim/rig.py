"""The DJI-Guidance-like stereo rig: configuration, validation and its MJCF.

Five stereo + ultrasonic units (front, back, left, right, down), any subset enabled. Each unit is a copy of
robots/guidance_unit.xml attached under its own name, so its cameras are named `<robot>/rig/<unit>/left|right`
in the compiled model and `<unit>/left|right` as sensors.

Importing this module loads neither mujoco nor dm_control (scenario files name UNIT_NAMES and RigConfig; loading
one should not pay for the simulator): only `build_rig_mjcf` imports dm_control, when it is called.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

from rigbench.sim.assets import robot_path
from rigbench.sim.cameras import look_xyaxes
from rigbench.sim.conventions import fovy_deg_from_focal

if TYPE_CHECKING:
    from dm_control import mjcf

DepthModel = Literal["ideal", "noisy", "stereo"]
UNIT_NAMES = ("front", "back", "left", "right", "down")

# Unit poses on the rig mount (metres; yaw and pitch of the look direction in degrees). The four horizontal units sit
# on the edges of the core, the down unit on a short boom ahead of the robot's front so it sees the floor, not the body.
UNIT_POSES: dict[str, tuple[tuple[float, float, float], float, float]] = {
    "front": ((0.10, 0.0, 0.03), 0.0, 0.0),
    "back": ((-0.10, 0.0, 0.03), 180.0, 0.0),
    "left": ((0.0, 0.10, 0.03), 90.0, 0.0),
    "right": ((0.0, -0.10, 0.03), -90.0, 0.0),
    "down": ((0.30, 0.0, 0.0), 0.0, -90.0),
}


class RigConfigError(ValueError):
    """A rig configuration the device cannot deliver."""


@dataclass(frozen=True, slots=True)
class RigConfig:
    """What the scenario asks of the rig. Defaults are the device's: DJI Guidance SDK and its ROS driver's
    calibration (320 x 240 grey, f about 247 px, baseline 0.150 m, 20 Hz)."""

    units: tuple[str, ...] = ("front", "back", "left", "right")
    width_px: int = 320
    height_px: int = 240
    focal_px: float = 247.0
    baseline_m: float = 0.150
    rate_hz: float = 20.0
    depth_model: DepthModel = "ideal"
    depth_units: tuple[str, ...] = ("front",)
    # The real SDK streams at most 2 depth images at once (USB bandwidth). A scenario lifts this explicitly.
    max_depth_streams: int = 2
    # Render the right camera of every enabled unit. The stereo depth model renders it for its depth units anyway.
    right_images: bool = False
    ultrasonic: bool = True
    ultrasonic_max_range_m: float = 8.0

    def __post_init__(self) -> None:
        unknown = [u for u in self.units if u not in UNIT_NAMES]
        if unknown or len(set(self.units)) != len(self.units):
            raise RigConfigError(f"rig.units {list(self.units)}: each must be one of {list(UNIT_NAMES)}, no repeats")
        missing = [u for u in self.depth_units if u not in self.units]
        if missing:
            raise RigConfigError(f"rig.depth_units {missing} are not among rig.units {list(self.units)}")
        if len(self.depth_units) > self.max_depth_streams:
            raise RigConfigError(
                f"rig.depth_units asks for {len(self.depth_units)} depth streams but the device delivers at most "
                f"{self.max_depth_streams} at once; set rig.max_depth_streams to lift the limit explicitly")
        if self.rate_hz <= 0 or self.focal_px <= 0 or self.baseline_m <= 0:
            raise RigConfigError("rig.rate_hz, rig.focal_px and rig.baseline_m must be positive")

    @property
    def fovy_deg(self) -> float:
        return fovy_deg_from_focal(self.focal_px, self.height_px)

    def renders_right(self, unit: str) -> bool:
        return self.right_images or (self.depth_model == "stereo" and unit in self.depth_units)


def build_rig_mjcf(config: RigConfig) -> mjcf.RootElement:
    """The rig as an MJCF model to attach at a robot's `rig_mount` site."""
    from dm_control import mjcf  # here, not at module level: see the module docstring

    rig = mjcf.RootElement(model="rig")
    core = rig.worldbody.add("body", name="core")
    # The Guidance core: 78.5 x 53.5 x 14 mm, 64 g.
    core.add("geom", name="core", type="box", size=[0.03925, 0.02675, 0.007], mass=0.064,
             rgba=[0.2, 0.2, 0.22, 1], contype=0, conaffinity=0, group=2)
    for unit in config.units:
        pos, yaw_deg, pitch_deg = UNIT_POSES[unit]
        site = core.add("site", name=f"{unit}_mount", pos=list(pos), xyaxes=list(look_xyaxes(yaw_deg, pitch_deg)),
                        size=[0.002], group=5, rgba=[0, 0, 0, 0])
        model = mjcf.from_path(str(robot_path("guidance_unit")))
        model.model = unit
        half_baseline = config.baseline_m / 2.0
        for side, x in (("left", -half_baseline), ("right", half_baseline)):
            cam = model.find("camera", side)
            cam.fovy = config.fovy_deg
            cam.pos = [x, 0.0, -0.0101]
        site.attach(model)
    return rig

"""The scenario file format: YAML validated with pydantic. A scenario is data.

Every model forbids unknown keys, so a typo is an error naming the field, never a silent default.
"""

from __future__ import annotations

import re
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from sim.rig import UNIT_NAMES

_COMPARISON = re.compile(r"^\s*(<=|>=|<|>|==)\s*(-?\d+(\.\d*)?([eE][-+]?\d+)?)\s*$")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class WorldSpec(_Strict):
    scene: str = "office"
    robot: Literal["patrolbot", "pioneer3dx"] | None = "patrolbot"
    spawn: tuple[float, float, float] | None = Field(None, description="x_m, y_m, yaw_deg; default: the scene's spawn site")
    timestep_s: float = Field(0.002, gt=0, le=0.01)


class RigSpec(_Strict):
    units: tuple[Literal[UNIT_NAMES], ...] = ("front", "back", "left", "right")  # type: ignore[valid-type]
    width_px: int = Field(320, ge=16, le=1280)
    height_px: int = Field(240, ge=16, le=960)
    focal_px: float = Field(247.0, gt=0)
    baseline_m: float = Field(0.150, gt=0)
    rate_hz: float = Field(20.0, gt=0, le=60)
    depth_model: Literal["ideal", "noisy", "stereo"] = "ideal"
    depth_units: tuple[Literal[UNIT_NAMES], ...] = ("front",)  # type: ignore[valid-type]
    max_depth_streams: int = Field(2, ge=0, le=5)
    right_images: bool = False
    ultrasonic: bool = True


class CameraEntry(_Strict):
    """A camera besides the rig: a device preset, or given in full."""

    name: str
    preset: Literal["xtion", "floor_camera", "ptz_vcc50i"] | None = None
    floor_preset: Literal["near", "far"] = "near"
    mount: str = "world"
    width_px: int = Field(320, ge=16, le=1920)
    height_px: int = Field(240, ge=16, le=1080)
    hfov_deg: float = Field(60.0, gt=0, lt=180)
    rate_hz: float = Field(30.0, gt=0, le=120)
    kind: Literal["grey", "rgb"] = "rgb"
    depth: bool = False
    pos_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    yaw_deg: float = 0.0
    pitch_deg: float = 0.0


class MotionSpec(_Strict):
    """How the robot moves. `waypoints` is a list of (x, y) or a site-name prefix of the scene ("loop_")."""

    kind: Literal["stand", "waypoints", "velocity"] = "stand"
    waypoints: list[tuple[float, float]] | str | None = None
    loop: bool = False
    speed_m_s: float = Field(0.4, gt=0, le=2.2)
    v_m_s: float = 0.0
    omega_rad_s: float = 0.0
    tolerance_m: float = Field(0.15, gt=0)

    @model_validator(mode="after")
    def _needs_waypoints(self) -> "MotionSpec":
        if self.kind == "waypoints" and not self.waypoints:
            raise ValueError("motion.kind 'waypoints' needs motion.waypoints (a list of [x, y] or a site prefix)")
        return self


class OdometrySpec(_Strict):
    ticks_per_rev: int | None = Field(None, gt=0, description="default: the robot's")
    scale_error_left: float = 0.0
    scale_error_right: float = 0.0
    slip_sigma: float = Field(0.0, ge=0)
    rate_hz: float = Field(50.0, gt=0, le=1000)


class SensorsSpec(_Strict):
    laser: bool = False
    laser_rate_hz: float = Field(10.0, gt=0)
    sonar: bool = False
    sonar_rate_hz: float = Field(10.0, gt=0)
    grey_noise_sigma: float = Field(1.0, ge=0)
    segmentation: bool = False


class CriterionSpec(_Strict):
    """A bound on a metric. `success` is the target; `acceptable` (looser) is what a run must meet to pass."""

    metric: str
    success: str
    acceptable: str | None = None

    @field_validator("success", "acceptable")
    @classmethod
    def _comparison(cls, value: str | None) -> str | None:
        if value is not None and not _COMPARISON.match(value):
            raise ValueError(f"expected a comparison like '<= 0.5', got {value!r}")
        return value


class RecordSpec(_Strict):
    """What a Rerun recording holds (only when one is asked for)."""

    # Sensor depth is noisy and compresses poorly: it and the segmentation are logged at a fraction of the image rate
    # so that a 60 s run stays in the tens of megabytes.
    image_every: int = Field(4, ge=1, description="log every n-th camera frame")
    depth_every: int = Field(4, ge=1, description="of the logged frames, every n-th gets its depth")
    segmentation: bool = True
    segmentation_every: int = Field(4, ge=1, description="of the logged frames, every n-th gets its segmentation")


class ScenarioSpec(_Strict):
    name: str
    description: str = ""
    tags: tuple[str, ...] = ()
    duration_s: float = Field(gt=0, le=3600)
    seed: int = 0
    world: WorldSpec = WorldSpec()
    rig: RigSpec | None = RigSpec()
    cameras: tuple[CameraEntry, ...] = ()
    motion: MotionSpec = MotionSpec()
    odometry: OdometrySpec = OdometrySpec()
    sensors: SensorsSpec = SensorsSpec()
    scorer: Literal["drive"] = "drive"
    criteria: tuple[CriterionSpec, ...] = ()
    record: RecordSpec = RecordSpec()


def compare(actual: float, comparison: str) -> bool:
    op, number = _COMPARISON.match(comparison).group(1, 2)
    bound = float(number)
    return {"<=": actual <= bound, ">=": actual >= bound, "<": actual < bound, ">": actual > bound,
            "==": actual == bound}[op]

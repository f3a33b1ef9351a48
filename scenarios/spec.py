"""The scenario file format: YAML validated with pydantic. A scenario is data.

This module holds the sections every scenario has (world, rig, cameras, motion, odometry, sensors, people, criteria,
record). A family adds its own top-level sections (camera selection: `selection`, `oracle`): `ScenarioSpec` keeps
them unvalidated until the loader checks them with the family's models and puts the validated sections back
(`with_sections`), so `spec.selection` is typed after loading. Every model forbids unknown keys, and the loader
refuses a top-level key that no section of the scenario's family claims, so a typo is an error naming the field,
never a silent default.
"""

from __future__ import annotations

import hashlib
import json
import re
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from rigbench.sim.rig import UNIT_NAMES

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
    # (start_s, duration_s): the robot stands still for a while, e.g. paper 000's 2 s stop at an obstruction.
    pauses: tuple[tuple[float, float], ...] = ()

    @model_validator(mode="after")
    def _needs_waypoints(self) -> "MotionSpec":
        if self.kind == "waypoints" and not self.waypoints:
            raise ValueError("motion.kind 'waypoints' needs motion.waypoints (a list of [x, y] or a site prefix)")
        if self.pauses and self.kind != "velocity":
            raise ValueError("motion.pauses applies to motion.kind 'velocity' only")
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


# -- people: a script of actions, each a mapping with `do:` naming it ------------------------------------------------
XY = Union[tuple[float, float], str]  # a point on the floor, or the name of a site of the scene


class WalkSpec(_Strict):
    """Walk (or run, from about 2 m/s) in a straight line to a point, or up to a camera of the rig."""

    do: Literal["walk"]
    to: XY | None = None
    to_camera: str | None = Field(None, description="a camera sensor name (front/left) or a rig unit (front)")
    distance_m: float = Field(0.6, gt=0, description="with to_camera: stop this far in front of the lens")
    speed_m_s: float = Field(1.2, gt=0, le=6.0)

    @model_validator(mode="after")
    def _one_target(self) -> "WalkSpec":
        if (self.to is None) == (self.to_camera is None):
            raise ValueError("walk needs exactly one of `to` (a point or site) and `to_camera`")
        return self


class StandSpec(_Strict):
    do: Literal["stand"]
    duration_s: float = Field(gt=0)


class TurnSpec(_Strict):
    do: Literal["turn"]
    yaw_deg: float | None = None
    face_camera: str | None = None
    rate_deg_s: float = Field(90.0, gt=0)


class RaiseHandSpec(_Strict):
    do: Literal["raise_hand"]
    duration_s: float = Field(gt=0)
    side: Literal["left", "right"] = "right"


class CoverLensSpec(_Strict):
    """Hold a hand-sized occluder just in front of a camera's lens."""

    do: Literal["cover_lens"]
    camera: str
    duration_s: float = Field(gt=0)
    distance_m: float = Field(0.03, gt=0, le=0.5)


class WaitUntilSpec(_Strict):
    do: Literal["wait_until"]
    t_s: float = Field(ge=0)


class LoiterSpec(_Strict):
    do: Literal["loiter"]
    duration_s: float = Field(gt=0)
    radius_m: float = Field(1.0, gt=0)
    speed_m_s: float = Field(0.5, gt=0)


class FallSpec(_Strict):
    do: Literal["fall"]
    duration_s: float = Field(1.0, gt=0)


class PickSpec(_Strict):
    do: Literal["pick"]
    body: str


class PlaceSpec(_Strict):
    do: Literal["place"]
    to: XY
    height_m: float = Field(0.8, ge=0)


ActionSpec = Annotated[Union[WalkSpec, StandSpec, TurnSpec, RaiseHandSpec, CoverLensSpec, WaitUntilSpec, LoiterSpec,
                             FallSpec, PickSpec, PlaceSpec], Field(discriminator="do")]


class PersonSpec(_Strict):
    name: str = Field(pattern=r"^[A-Za-z0-9_]+$")
    start: XY
    start_yaw_deg: float = 0.0
    start_s: float = Field(0.0, ge=0, description="the script starts then (standing still before)")
    height_m: float = Field(1.75, gt=1.0, lt=2.2)
    actions: tuple[ActionSpec, ...] = ()


class PeopleSpec(_Strict):
    persons: tuple[PersonSpec, ...] = ()
    # The seed moves every person's start and stretches their speeds a little, so that no method passes by the luck
    # of one timing: start_s += U(-timing_jitter_s, +timing_jitter_s); speeds *= 1 + U(-speed_jitter, +speed_jitter).
    timing_jitter_s: float = Field(0.0, ge=0)
    speed_jitter: float = Field(0.0, ge=0, lt=0.5)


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


class ScenarioSpec(BaseModel):
    # Family sections arrive as extra keys (see the module docstring); everything else is strict.
    model_config = ConfigDict(extra="allow", frozen=True)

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
    people: PeopleSpec = PeopleSpec()
    scorer: str = Field("drive", description="the scorer, which names the family (rigbench list --scorers)")
    criteria: tuple[CriterionSpec, ...] = ()
    record: RecordSpec = RecordSpec()

    @property
    def sections(self) -> dict[str, Any]:
        """The family sections: validated models after loading, raw values before."""
        return dict(self.model_extra or {})

    def content_hash(self) -> str:
        """SHA-256 (hex) of the resolved scenario, family sections included: what a run was made from. Equal for
        the same file and overrides, different for any change of a field (results from another version of a
        scenario are never taken for this one's)."""
        resolved = json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(resolved.encode()).hexdigest()

    def with_sections(self, sections: dict[str, Any]) -> "ScenarioSpec":
        """The same spec with its family sections replaced (validated models, or None for an absent section)."""
        values = {name: getattr(self, name) for name in type(self).model_fields}
        return type(self).model_construct(_fields_set=set(self.model_fields_set), **values, **sections)


def compare(actual: float, comparison: str) -> bool:
    op, number = _COMPARISON.match(comparison).group(1, 2)
    bound = float(number)
    return {"<=": actual <= bound, ">=": actual >= bound, "<": actual < bound, ">": actual > bound,
            "==": actual == bound}[op]

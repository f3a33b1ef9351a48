"""The scenario file format: YAML validated with pydantic. A scenario is data.

This module holds the sections every scenario has (world, rig, cameras, motion, odometry, sensors, people, objects,
criteria, record). A family adds its own top-level sections (camera selection: `selection`, `oracle`): `ScenarioSpec` keeps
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

from pydantic import BaseModel, ConfigDict, Field, Strict, field_validator, model_validator

from rigbench.sim.rig import UNIT_NAMES

# Strict scalar types: a number must be written as a number (`"2"` and `true` are refused; an int is a valid Float).
Float = Annotated[float, Strict()]
Int = Annotated[int, Strict()]
Bool = Annotated[bool, Strict()]
# Bounds from physics, so that no field can ask for an absurd world: positions within a 1 km square, angles within a
# turn either way, durations and times within the longest scenario (one hour).
Coord = Annotated[float, Strict(), Field(ge=-1000.0, le=1000.0)]
Angle = Annotated[float, Strict(), Field(ge=-360.0, le=360.0)]
Seconds = Annotated[float, Strict(), Field(ge=0.0, le=3600.0)]
MAX_STEPS = 2_000_000  # physics steps per run: 3600 s at the default 2 ms is 1.8 million
# Names become folder names (out/runs/<name>/...): path segments of letters, digits, `_ . -`, none starting with a
# dot (so no `..`), never absolute, at most 128 characters.
NAME_PATTERN = r"^[A-Za-z0-9_][A-Za-z0-9_.-]*(/[A-Za-z0-9_][A-Za-z0-9_.-]*)*$"
SCENE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_-]*$")

_COMPARISON = re.compile(r"^\s*(<=|>=|<|>|==)\s*(-?\d+(\.\d*)?([eE][-+]?\d+)?)\s*$")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class LightStepSpec(_Strict):
    """A sudden change of one of the scene's lights: from `at_s` its diffuse and ambient intensity are `scale` times
    the scene's (sim/lighting.py). Paper 002's failure case for background subtraction (a cloud passing)."""

    light: str = Field(pattern=r"^[A-Za-z0-9_][A-Za-z0-9_/-]*$", max_length=128)
    at_s: Seconds
    scale: Float = Field(ge=0, le=20)


class MountSpec(_Strict):
    """A camera cart (a small robot a host drives, paper 002's eROSI) or a tripod (moved by hand at a host's
    command), carrying the cameras mounted on `<name>_mast` or `<name>_head` (sim/carts.py)."""

    name: str = Field(pattern=r"^[A-Za-z0-9_]+$", max_length=64)
    kind: Literal["cart", "tripod"]
    start: tuple[Coord, Coord]
    start_yaw_deg: Angle = 0.0
    height_m: Float = Field(1.0, ge=0.1, le=5.0, description="the camera's height: a cart's mast, a tripod's head")
    start_tilt_deg: Float = Field(0.0, ge=-90, le=90, description="a tripod head's pitch at the start, positive up")
    slip_std: Float = Field(0.05, ge=0, le=0.5, description="a cart's wheel slip, of its commanded velocities")


class WorldSpec(_Strict):
    scene: str = Field("office", description="a scene of scenes/ by name, or an absolute path to an MJCF file")
    robot: Literal["patrolbot", "pioneer3dx"] | None = "patrolbot"
    spawn: tuple[Coord, Coord, Angle] | None = Field(None, description="x_m, y_m, yaw_deg; default: the scene's spawn site")
    timestep_s: Float = Field(0.002, ge=1e-4, le=0.01)
    lighting: tuple[LightStepSpec, ...] = Field((), max_length=100, description="sudden light changes during the run")
    mounts: tuple[MountSpec, ...] = Field((), max_length=16, description="camera carts and tripods")

    @field_validator("mounts")
    @classmethod
    def _unique_mounts(cls, value: tuple[MountSpec, ...]) -> tuple[MountSpec, ...]:
        names = [m.name for m in value]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"mount names must be unique; used more than once: {twice}")
        return value

    @field_validator("scene")
    @classmethod
    def _scene_inside_scenes(cls, value: str) -> str:
        # A name stays inside the project's scenes/; anything else must be said explicitly, as an absolute path.
        if SCENE_NAME.match(value) or (value.startswith("/") and value.endswith(".xml") and "/../" not in value):
            return value
        raise ValueError("expected a scene name of scenes/ (letters, digits, _ and -) or an absolute path to an "
                         ".xml file")


class RigSpec(_Strict):
    units: tuple[Literal[UNIT_NAMES], ...] = ("front", "back", "left", "right")  # type: ignore[valid-type]
    width_px: Int = Field(320, ge=16, le=1280)
    height_px: Int = Field(240, ge=16, le=960)
    focal_px: Float = Field(247.0, gt=0, le=10000)
    baseline_m: Float = Field(0.150, gt=0, le=2.0)
    rate_hz: Float = Field(20.0, gt=0, le=60)
    depth_model: Literal["ideal", "noisy", "stereo"] = "ideal"
    depth_units: tuple[Literal[UNIT_NAMES], ...] = ("front",)  # type: ignore[valid-type]
    max_depth_streams: Int = Field(2, ge=0, le=5)
    right_images: Bool = False
    ultrasonic: Bool = True


class CameraEntry(_Strict):
    """A camera besides the rig: a device preset, or given in full."""

    name: str = Field(pattern=r"^[A-Za-z0-9_][A-Za-z0-9_-]*$", max_length=64)
    preset: Literal["xtion", "floor_camera", "ptz_vcc50i"] | None = None
    floor_preset: Literal["near", "far"] = "near"
    mount: str = Field("world", pattern=r"^[A-Za-z0-9_][A-Za-z0-9_/-]*$", max_length=128)
    width_px: Int = Field(320, ge=16, le=1920)
    height_px: Int = Field(240, ge=16, le=1080)
    hfov_deg: Float = Field(60.0, gt=0, lt=180)
    rate_hz: Float = Field(30.0, gt=0, le=120)
    kind: Literal["grey", "rgb"] = "rgb"
    depth: Bool = False
    pos_m: tuple[Coord, Coord, Coord] = (0.0, 0.0, 0.0)
    yaw_deg: Angle = 0.0
    pitch_deg: Float = Field(0.0, ge=-90, le=90)

    @model_validator(mode="after")
    def _xtion_modes(self) -> "CameraEntry":
        if self.preset == "xtion" and {"width_px", "height_px"} & self.model_fields_set:
            from rigbench.sim.presets import XTION_MODES_PX

            size = (self.width_px if "width_px" in self.model_fields_set else 640,
                    self.height_px if "height_px" in self.model_fields_set else 480)
            if size not in XTION_MODES_PX:
                raise ValueError(f"the xtion preset renders 640 x 480 or 320 x 240, not {size[0]} x {size[1]}")
        return self


class MotionSpec(_Strict):
    """How the robot moves. `waypoints` is a list of (x, y) or a site-name prefix of the scene ("loop_")."""

    kind: Literal["stand", "waypoints", "velocity"] = "stand"
    waypoints: list[tuple[Coord, Coord]] | str | None = Field(None, max_length=10_000)
    loop: Bool = False
    speed_m_s: Float = Field(0.4, gt=0, le=2.2)
    v_m_s: Float = Field(0.0, ge=-2.2, le=2.2)  # ARIA's absolute limits: 2.2 m/s, 500 deg/s
    omega_rad_s: Float = Field(0.0, ge=-8.73, le=8.73)
    tolerance_m: Float = Field(0.15, gt=0, le=5.0)
    # (start_s, duration_s): the robot stands still for a while, e.g. paper 000's 2 s stop at an obstruction.
    pauses: tuple[tuple[Seconds, Seconds], ...] = Field((), max_length=1000)

    @model_validator(mode="after")
    def _needs_waypoints(self) -> "MotionSpec":
        if self.kind == "waypoints" and not self.waypoints:
            raise ValueError("motion.kind 'waypoints' needs motion.waypoints (a list of [x, y] or a site prefix)")
        if self.pauses and self.kind != "velocity":
            raise ValueError("motion.pauses applies to motion.kind 'velocity' only")
        return self


class OdometrySpec(_Strict):
    ticks_per_rev: Int | None = Field(None, gt=0, le=10_000_000, description="default: the robot's")
    scale_error_left: Float = Field(0.0, gt=-0.5, lt=0.5)
    scale_error_right: Float = Field(0.0, gt=-0.5, lt=0.5)
    slip_sigma: Float = Field(0.0, ge=0, le=0.5)
    rate_hz: Float = Field(50.0, gt=0, le=1000)


class SensorsSpec(_Strict):
    laser: Bool = False
    laser_rate_hz: Float = Field(10.0, gt=0, le=100)
    sonar: Bool = False
    sonar_rate_hz: Float = Field(10.0, gt=0, le=100)
    grey_noise_sigma: Float = Field(1.0, ge=0, le=64)
    segmentation: Bool = False


# -- people: a script of actions, each a mapping with `do:` naming it ------------------------------------------------
XY = Union[tuple[Coord, Coord], str]  # a point on the floor, or the name of a site of the scene


class WalkSpec(_Strict):
    """Walk (or run, from about 2 m/s) in a straight line to a point, or up to a camera of the rig."""

    do: Literal["walk"]
    to: XY | None = None
    to_camera: str | None = Field(None, description="a camera sensor name (front/left) or a rig unit (front)")
    distance_m: Float = Field(0.6, gt=0, le=10, description="with to_camera: stop this far in front of the lens")
    speed_m_s: Float = Field(1.2, gt=0, le=6.0)

    @model_validator(mode="after")
    def _one_target(self) -> "WalkSpec":
        if (self.to is None) == (self.to_camera is None):
            raise ValueError("walk needs exactly one of `to` (a point or site) and `to_camera`")
        return self


class StandSpec(_Strict):
    do: Literal["stand"]
    duration_s: Float = Field(gt=0, le=3600)


class TurnSpec(_Strict):
    do: Literal["turn"]
    yaw_deg: Angle | None = None
    face_camera: str | None = None
    rate_deg_s: Float = Field(90.0, gt=0, le=1000)


class RaiseHandSpec(_Strict):
    do: Literal["raise_hand"]
    duration_s: Float = Field(gt=0, le=3600)
    side: Literal["left", "right"] = "right"


class CoverLensSpec(_Strict):
    """Hold a hand-sized occluder just in front of a camera's lens."""

    do: Literal["cover_lens"]
    camera: str
    duration_s: Float = Field(gt=0, le=3600)
    distance_m: Float = Field(0.03, gt=0, le=0.5)
    # A held hand trembles (physiological tremor: a few mm at about 8-12 Hz); 0 keeps the palm perfectly still.
    tremble_mm: Float = Field(0.0, ge=0, le=50, description="peak offset of the palm along each image axis, in the "
                              "lens plane; 0 = a still palm")
    tremble_hz: Float = Field(8.0, gt=0, le=30, description="frequency of the tremble")


class WaitUntilSpec(_Strict):
    do: Literal["wait_until"]
    t_s: Seconds


class LoiterSpec(_Strict):
    do: Literal["loiter"]
    duration_s: Float = Field(gt=0, le=3600)
    radius_m: Float = Field(1.0, gt=0, le=50)
    speed_m_s: Float = Field(0.5, gt=0, le=6.0)


class FallSpec(_Strict):
    do: Literal["fall"]
    duration_s: Float = Field(1.0, gt=0, le=60)


class LieDownSpec(_Strict):
    """Walk to a bench of the scene (a geom named bench_<k>), sit on it, lie along it for `duration_s`."""

    do: Literal["lie_down"]
    bench: str = Field(pattern=r"^[A-Za-z0-9_]+$", description="a bench geom of the scene")
    duration_s: Float = Field(ge=0, le=3600, description="lying on the bench")
    speed_m_s: Float = Field(1.2, gt=0, le=6.0, description="walking to it")
    sit_s: Float = Field(1.0, gt=0, le=60)
    lie_s: Float = Field(1.5, gt=0, le=60, description="from sitting to lying")


class GetUpSpec(_Strict):
    """Back on one's feet after a fall or from lying on a bench."""

    do: Literal["get_up"]
    duration_s: Float = Field(2.0, gt=0, le=60)


class PickSpec(_Strict):
    do: Literal["pick"]
    body: str


class PlaceSpec(_Strict):
    do: Literal["place"]
    to: XY
    height_m: Float = Field(0.8, ge=0, le=3)


ActionSpec = Annotated[Union[WalkSpec, StandSpec, TurnSpec, RaiseHandSpec, CoverLensSpec, WaitUntilSpec, LoiterSpec,
                             FallSpec, LieDownSpec, GetUpSpec, PickSpec, PlaceSpec], Field(discriminator="do")]


Unit = Annotated[float, Strict(), Field(ge=0.0, le=1.0)]
RGB = tuple[Unit, Unit, Unit]
# The colours people have always worn: sim/people/script.py's SHIRT_RGBA, TROUSERS_RGBA and PATTERN_RGBA (repeated
# here so that loading a scenario does not import the simulator; tests/sim/test_people.py checks that they agree).
SHIRT_RGB = (0.22, 0.38, 0.72)
TROUSERS_RGB = (0.20, 0.21, 0.27)
PATTERN_RGB = (0.93, 0.91, 0.86)


class ClothingSpec(_Strict):
    """What a person wears: shirt (torso, arms) and trousers (pelvis, legs) in their colours, plain or patterned with
    `pattern_rgb` in cells of `scale_m` (textures generated at build time, each person's own; see sim/people/figure.py).
    A patterned person is full of corners, so a method must tell them from the background by motion, not texture."""

    pattern: Literal["plain", "checker", "stripes", "noise"] = Field(
        "plain", description="plain: no texture; checker: squares; stripes: bands across limbs and trunk; noise: "
        "blocks of random shade (seeded by the person's name)")
    scale_m: Float = Field(0.05, ge=0.005, le=1.0, description="size of a check, width of a band, side of a block")
    shirt_rgb: RGB = SHIRT_RGB
    trousers_rgb: RGB = TROUSERS_RGB
    pattern_rgb: RGB = Field(PATTERN_RGB, description="the pattern's second colour")


class PersonSpec(_Strict):
    name: str = Field(pattern=r"^[A-Za-z0-9_]+$")
    start: XY
    start_yaw_deg: Angle = 0.0
    start_s: Float = Field(0.0, ge=0, le=3600, description="the script starts then (standing still before)")
    height_m: Float = Field(1.75, gt=1.0, lt=2.2)
    clothing: ClothingSpec = ClothingSpec()
    eye_chart: Bool = Field(False, description="carries paper 002's eye chart at each side (sim/people/eye_chart.py)")
    actions: tuple[ActionSpec, ...] = ()


class PeopleSpec(_Strict):
    persons: tuple[PersonSpec, ...] = ()
    # The seed moves every person's start and stretches their speeds a little, so that no method passes by the luck
    # of one timing: start_s += U(-timing_jitter_s, +timing_jitter_s); speeds *= 1 + U(-speed_jitter, +speed_jitter).
    timing_jitter_s: Float = Field(0.0, ge=0, le=60)
    speed_jitter: Float = Field(0.0, ge=0, lt=0.5)
    # The truth's loitering (sim/people/activity.py): a person lying on a bench reads stopped, then loitering after
    # this long. The paper gives no number; the surveillance scenarios set the same one for their classifier.
    loiter_s: Float = Field(10.0, gt=0, le=3600)


class ObjectEntry(_Strict):
    """A static object of the catalogue (sim/objects.py) standing on the floor: the scene's furniture for recognition."""

    name: str = Field(pattern=r"^[A-Za-z0-9_]+$", max_length=64, description="this instance's name")
    kind: str = Field(pattern=r"^[a-z0-9_]+$", max_length=64, description="a kind of sim/objects.py (rigbench list)")
    xy: tuple[Coord, Coord]
    yaw_deg: Angle = 0.0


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
    image_every: Int = Field(4, ge=1, le=10_000, description="log every n-th camera frame")
    depth_every: Int = Field(4, ge=1, le=10_000, description="of the logged frames, every n-th gets its depth")
    segmentation: Bool = True
    segmentation_every: Int = Field(4, ge=1, le=10_000, description="of the logged frames, every n-th gets its segmentation")


class ScenarioSpec(BaseModel):
    # Family sections arrive as extra keys (see the module docstring); everything else is strict.
    model_config = ConfigDict(extra="allow", frozen=True)

    name: str = Field(pattern=NAME_PATTERN, max_length=128)
    description: str = Field("", max_length=10_000)
    tags: tuple[str, ...] = ()
    duration_s: Float = Field(gt=0, le=3600)
    seed: Int = Field(0, ge=0, lt=2**32)
    world: WorldSpec = WorldSpec()
    rig: RigSpec | None = RigSpec()
    cameras: tuple[CameraEntry, ...] = ()
    motion: MotionSpec = MotionSpec()
    odometry: OdometrySpec = OdometrySpec()
    sensors: SensorsSpec = SensorsSpec()
    people: PeopleSpec = PeopleSpec()
    objects: tuple[ObjectEntry, ...] = Field((), max_length=1000)
    scorer: str = Field("drive", description="the scorer, which names the family (rigbench list --scorers)")
    criteria: tuple[CriterionSpec, ...] = ()
    record: RecordSpec = RecordSpec()

    @model_validator(mode="after")
    def _bounded_run(self) -> "ScenarioSpec":
        steps = self.duration_s / self.world.timestep_s
        if steps > MAX_STEPS:
            raise ValueError(f"duration_s / world.timestep_s = {steps:.0f} physics steps; at most {MAX_STEPS}")
        return self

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

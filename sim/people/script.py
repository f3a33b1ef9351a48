"""What a person does: the script (a start pose and a sequence of actions), as frozen data.

Values are checked when an action is made (negative durations, zero speeds, a Walk with no target); names that
only the compiled model knows (cameras, free bodies) are checked when `People` is built on that model.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Literal, Union

Side = Literal["left", "right"]
RGBA = tuple[float, float, float, float]

NAME_PATTERN = re.compile(r"^[A-Za-z0-9_]+$")


class PeopleError(ValueError):
    """A person script that cannot be played: a bad value, an unknown camera or body, an impossible sequence."""


def _nonnegative(value: float, what: str) -> None:
    if not math.isfinite(value) or value < 0:
        raise PeopleError(f"{what} must be a finite number >= 0, got {value!r}")


def _positive(value: float, what: str) -> None:
    if not math.isfinite(value) or value <= 0:
        raise PeopleError(f"{what} must be a finite number > 0, got {value!r}")


def _xy(value: object, what: str) -> None:
    if not (isinstance(value, (tuple, list)) and len(value) == 2 and all(math.isfinite(float(v)) for v in value)):
        raise PeopleError(f"{what} must be (x_m, y_m), got {value!r}")


@dataclass(frozen=True, slots=True)
class Walk:
    """Walk in a straight line to `to_xy_m`, or up to a camera: to the floor point `distance_m` in front of the lens
    along its optical axis projected on the floor (evaluated when the action starts). From RUN_SPEED_M_S it is a run.
    Arriving ends the action; the person keeps the heading they walked with. A cyclist (paper 002, section 3.3.1.1,
    sequence 3) is a Walk at cycling speed, about 5 m/s: the figure keeps its running gait (there is no bicycle),
    which is all a low-resolution tracker measures anyway (position and speed)."""

    to_xy_m: tuple[float, float] | None = None
    speed_m_s: float = 1.2
    to_camera: str | None = None  # a MuJoCo camera name, e.g. "patrolbot/rig/front/left"
    distance_m: float = 0.6  # with to_camera: from the lens to the person's vertical axis

    def __post_init__(self) -> None:
        if (self.to_xy_m is None) == (self.to_camera is None):
            raise PeopleError(f"Walk needs exactly one of to_xy_m and to_camera, got {self.to_xy_m!r} and "
                              f"{self.to_camera!r}")
        if self.to_xy_m is not None:
            _xy(self.to_xy_m, "Walk.to_xy_m")
        _positive(self.speed_m_s, "Walk.speed_m_s")
        _positive(self.distance_m, "Walk.distance_m")


@dataclass(frozen=True, slots=True)
class Stand:
    duration_s: float

    def __post_init__(self) -> None:
        _nonnegative(self.duration_s, "Stand.duration_s")


@dataclass(frozen=True, slots=True)
class Turn:
    """Turn on the spot to a world heading (degrees, 0 = +x) or to face a camera (evaluated when the action starts)."""

    yaw_deg: float | None = None
    face_camera: str | None = None
    rate_deg_s: float = 90.0

    def __post_init__(self) -> None:
        if (self.yaw_deg is None) == (self.face_camera is None):
            raise PeopleError(f"Turn needs exactly one of yaw_deg and face_camera, got {self.yaw_deg!r} and "
                              f"{self.face_camera!r}")
        if self.yaw_deg is not None and not math.isfinite(self.yaw_deg):
            raise PeopleError(f"Turn.yaw_deg must be finite, got {self.yaw_deg!r}")
        _positive(self.rate_deg_s, "Turn.rate_deg_s")


@dataclass(frozen=True, slots=True)
class RaiseHand:
    """Raise one arm straight up (out to the side) for `duration_s`; it comes down during what follows."""

    duration_s: float
    side: Side = "right"

    def __post_init__(self) -> None:
        _nonnegative(self.duration_s, "RaiseHand.duration_s")
        if self.side not in ("left", "right"):
            raise PeopleError(f"RaiseHand.side must be 'left' or 'right', got {self.side!r}")


@dataclass(frozen=True, slots=True)
class CoverLens:
    """Hold the right hand's palm (about 0.10 x 0.08 m) `distance_m` in front of a camera's lens, centred on and facing
    its optical axis, following the camera while it moves. The person stays where they are (walk up first).

    The palm moves in over `reach_s`, covers the lens for `duration_s`, and moves back over `reach_s`."""

    camera: str
    duration_s: float
    distance_m: float = 0.03  # lens to the palm's near face
    reach_s: float = 0.5
    # A held hand is never quite still: physiological tremor is a few millimetres at about 8 to 12 Hz. With an
    # amplitude the palm centre moves in the lens plane as (A sin(2 pi f t + a), A sin(2 pi f t + b)), the phases a, b
    # drawn from the person's generator when the action starts (only then: a still palm draws nothing).
    tremble_mm: float = 0.0  # peak offset along each image axis; 0 = a still palm
    tremble_hz: float = 8.0

    def __post_init__(self) -> None:
        _nonnegative(self.duration_s, "CoverLens.duration_s")
        _positive(self.distance_m, "CoverLens.distance_m")
        _nonnegative(self.reach_s, "CoverLens.reach_s")
        _nonnegative(self.tremble_mm, "CoverLens.tremble_mm")
        _positive(self.tremble_hz, "CoverLens.tremble_hz")


@dataclass(frozen=True, slots=True)
class WaitUntil:
    """Stand until the simulation clock reaches `t_s` (done at once if it already has)."""

    t_s: float

    def __post_init__(self) -> None:
        _nonnegative(self.t_s, "WaitUntil.t_s")


@dataclass(frozen=True, slots=True)
class Loiter:
    """Random walk around the point where the action starts: walk to a uniform random point of the disc of
    `radius_m`, pause, repeat, for `duration_s`. Drawn from the person's own generator (see People)."""

    duration_s: float
    radius_m: float
    speed_m_s: float = 0.5
    pause_s: tuple[float, float] = (0.5, 2.0)  # uniform range of the pause at each point

    def __post_init__(self) -> None:
        _nonnegative(self.duration_s, "Loiter.duration_s")
        _nonnegative(self.radius_m, "Loiter.radius_m")
        _positive(self.speed_m_s, "Loiter.speed_m_s")
        lo, hi = self.pause_s
        _nonnegative(lo, "Loiter.pause_s[0]")
        if hi < lo:
            raise PeopleError(f"Loiter.pause_s must be (low, high) with low <= high, got {self.pause_s!r}")


@dataclass(frozen=True, slots=True)
class Fall:
    """Fall over backwards (pivoting on the feet) within `duration_s` and stay lying on the floor until GetUp (a
    Stand in between is time spent lying there)."""

    duration_s: float = 1.0

    def __post_init__(self) -> None:
        _positive(self.duration_s, "Fall.duration_s")


@dataclass(frozen=True, slots=True)
class LieDown:
    """Walk to a bench, sit down on it and lie down along it, then stay lying for `duration_s`; the person stays on
    the bench after the action (a Stand is more time there) until GetUp.

    `bench` is the scene's seat: a box geom (its long side is the bench's length, its top the seat). The person walks
    at `speed_m_s` to a point in front of the bench's middle on the side nearer to them, turns their back to it, sits
    down over `sit_s` (the straight legs swing forward until the pelvis rests on the seat) and lies down on their back
    over `lie_s` (turning along the bench, the body centred on it, the feet towards the end the seat's local +x
    points to, or its local +y if that is its long side)."""

    bench: str
    duration_s: float
    speed_m_s: float = 1.2  # Walk's default: an ordinary walking pace
    # Chosen (paper 002 is silent): a deliberate sitting down takes about a second; lying down, which turns the body
    # and lifts the legs, a little longer.
    sit_s: float = 1.0
    lie_s: float = 1.5

    def __post_init__(self) -> None:
        if not isinstance(self.bench, str) or not self.bench:
            raise PeopleError(f"LieDown.bench must be the name of the scene's bench seat geom, got {self.bench!r}")
        _nonnegative(self.duration_s, "LieDown.duration_s")
        _positive(self.speed_m_s, "LieDown.speed_m_s")
        _positive(self.sit_s, "LieDown.sit_s")
        _positive(self.lie_s, "LieDown.lie_s")


@dataclass(frozen=True, slots=True)
class GetUp:
    """Back to standing over `duration_s`, after a Fall or a LieDown. A fallen person rises about their feet (the fall
    played backwards); on a bench the lying down and the sitting down play backwards, half the time each, and the
    person ends standing in front of the bench with their back to it."""

    duration_s: float = 2.0  # chosen (paper 002 is silent): twice the default fall, getting up being the slower

    def __post_init__(self) -> None:
        _positive(self.duration_s, "GetUp.duration_s")


@dataclass(frozen=True, slots=True)
class Pick:
    """Take the named free body into the right hand: over `duration_s` the arm comes forward and the body moves
    from where it lies into the hand (in a straight line: walk up to it first); it follows the hand until Place."""

    body: str
    duration_s: float = 0.5

    def __post_init__(self) -> None:
        _nonnegative(self.duration_s, "Pick.duration_s")


@dataclass(frozen=True, slots=True)
class Place:
    """Put the carried body down: over `duration_s` it moves from the hand (in a straight line: walk up first) to
    `to_xy_m` with its origin at `height_m` (for the scene's balls and boxes, the centre: table top + half height),
    and is let go there with zero velocity; from then on physics moves it."""

    to_xy_m: tuple[float, float]
    height_m: float
    duration_s: float = 0.5

    def __post_init__(self) -> None:
        _xy(self.to_xy_m, "Place.to_xy_m")
        if not math.isfinite(self.height_m):
            raise PeopleError(f"Place.height_m must be finite, got {self.height_m!r}")
        _nonnegative(self.duration_s, "Place.duration_s")


Action = Union[Walk, Stand, Turn, RaiseHand, CoverLens, WaitUntil, Loiter, Fall, LieDown, GetUp, Pick, Place]
ACTION_TYPES = (Walk, Stand, Turn, RaiseHand, CoverLens, WaitUntil, Loiter, Fall, LieDown, GetUp, Pick, Place)
# What a person lying down (after Fall or LieDown) can do before GetUp: stay there.
WHILE_DOWN = (Stand, WaitUntil, GetUp)

SKIN_RGBA: RGBA = (0.85, 0.66, 0.53, 1.0)
SHIRT_RGBA: RGBA = (0.22, 0.38, 0.72, 1.0)
TROUSERS_RGBA: RGBA = (0.20, 0.21, 0.27, 1.0)


def _rgba(value: object, what: str) -> None:
    if not (isinstance(value, (tuple, list)) and len(value) == 4 and all(0.0 <= float(v) <= 1.0 for v in value)):
        raise PeopleError(f"{what} must be 4 numbers in [0, 1], got {value!r}")


PATTERNS = ("plain", "checker", "stripes", "noise")
Pattern = Literal["plain", "checker", "stripes", "noise"]
PATTERN_RGBA: RGBA = (0.93, 0.91, 0.86, 1.0)  # an off-white, so that the pattern contrasts with any dark cloth


@dataclass(frozen=True, slots=True)
class Clothing:
    """The pattern of a person's shirt (torso, arms) and trousers (pelvis, legs): the garment's own colour
    (PersonConfig.shirt_rgba / trousers_rgba) and `pattern_rgba`, in cells of `scale_m`.

    plain: the garment's colour alone (no texture: what every person wore before patterns existed). checker:
    squares of scale_m. stripes: bands scale_m wide across the limbs and the trunk (edges, and corners only where
    they meet a silhouette). noise: blocks of scale_m, each a random mix of the two colours, from a generator
    seeded by the person's name (two people in noise wear different noise).
    """

    pattern: Pattern = "plain"
    scale_m: float = 0.05
    pattern_rgba: RGBA = PATTERN_RGBA

    def __post_init__(self) -> None:
        if self.pattern not in PATTERNS:
            raise PeopleError(f"Clothing.pattern must be one of {list(PATTERNS)}, got {self.pattern!r}")
        if not math.isfinite(self.scale_m) or not 0.005 <= self.scale_m <= 1.0:
            raise PeopleError(f"Clothing.scale_m must be in [0.005, 1] m, got {self.scale_m!r}")
        _rgba(self.pattern_rgba, "Clothing.pattern_rgba")


@dataclass(frozen=True, slots=True)
class PersonConfig:
    """One person: where they start, what they look like, and their script (played from `start_s`; they stand still
    before it and after its last action)."""

    name: str
    start_xy_m: tuple[float, float]
    start_yaw_deg: float = 0.0
    height_m: float = 1.75
    shirt_rgba: RGBA = SHIRT_RGBA
    trousers_rgba: RGBA = TROUSERS_RGBA
    skin_rgba: RGBA = SKIN_RGBA
    start_s: float = 0.0
    actions: tuple[Action, ...] = ()
    clothing: Clothing = Clothing()
    eye_chart: bool = False  # carries paper 002's eye chart at each side (sim/people/eye_chart.py)

    def __post_init__(self) -> None:
        if not NAME_PATTERN.match(self.name):
            raise PeopleError(f"person name {self.name!r} must match {NAME_PATTERN.pattern} "
                              "(it becomes part of MuJoCo names)")
        _xy(self.start_xy_m, f"person {self.name!r}: start_xy_m")
        if not math.isfinite(self.start_yaw_deg):
            raise PeopleError(f"person {self.name!r}: start_yaw_deg must be finite")
        if not 0.5 <= self.height_m <= 2.5:
            raise PeopleError(f"person {self.name!r}: height_m must be in [0.5, 2.5], got {self.height_m!r}")
        for field_name in ("shirt_rgba", "trousers_rgba", "skin_rgba"):
            _rgba(getattr(self, field_name), f"person {self.name!r}: {field_name}")
        _nonnegative(self.start_s, f"person {self.name!r}: start_s")
        if not isinstance(self.clothing, Clothing):
            raise PeopleError(f"person {self.name!r}: clothing must be a Clothing, got {self.clothing!r}")
        check_sequence(self)


def check_sequence(config: PersonConfig) -> None:
    """Sequence rules that need no model: Place only while carrying, one body at a time, no lens covering with the
    carrying hand, no lying down on a bench while carrying, and after a Fall or a LieDown only Stand or WaitUntil
    (time spent lying) until a GetUp, which needs one of them before it."""
    carrying: str | None = None
    down: tuple[int, str] | None = None  # (index, action name) of the Fall or LieDown the person lies after
    for i, action in enumerate(config.actions):
        where = f"person {config.name!r}, action {i} ({type(action).__name__})"
        if not isinstance(action, ACTION_TYPES):
            raise PeopleError(f"{where}: not an action; expected one of {[t.__name__ for t in ACTION_TYPES]}")
        if down is not None and not isinstance(action, WHILE_DOWN):
            raise PeopleError(f"{where}: the person is lying down after action {down[0]} ({down[1]}); only "
                              f"{[t.__name__ for t in WHILE_DOWN]} can follow until a GetUp")
        if isinstance(action, Pick):
            if carrying is not None:
                raise PeopleError(f"{where}: already carrying {carrying!r}; Place it first")
            carrying = action.body
        elif isinstance(action, Place):
            if carrying is None:
                raise PeopleError(f"{where}: Place without a Pick before it")
            carrying = None
        elif isinstance(action, CoverLens) and carrying is not None:
            raise PeopleError(f"{where}: the right hand is carrying {carrying!r}; Place it before covering a lens")
        elif isinstance(action, LieDown) and carrying is not None:
            raise PeopleError(f"{where}: carrying {carrying!r}; Place it before lying down on a bench")
        elif isinstance(action, (Fall, LieDown)):
            down = (i, type(action).__name__)
        elif isinstance(action, GetUp):
            if down is None:
                raise PeopleError(f"{where}: GetUp needs a Fall or a LieDown before it (the person is standing)")
            down = None

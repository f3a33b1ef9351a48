"""Data types the algorithms consume and produce.

numpy only: these are the contract between a data source (the simulator, or a real robot's logs) and the
perception methods. Nothing here carries ground truth.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from collections.abc import Iterable

import numpy as np
import numpy.typing as npt


class FrameError(ValueError):
    """A frame whose arrays do not match its calibration."""


@dataclass(frozen=True, slots=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels, OpenCV convention (x right, y down, z forward), no distortion."""

    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float

    @property
    def K(self) -> npt.NDArray[np.float64]:
        return np.array([[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]])


@dataclass(frozen=True, slots=True, eq=False)
class CameraCalibration:
    """Nominal calibration of one camera: what a real robot's calibration file would hold."""

    name: str
    intrinsics: CameraIntrinsics
    T_base_camera: npt.NDArray[np.float64]  # (4, 4), OpenCV camera frame in the robot base frame
    rate_hz: float
    stereo_baseline_m: float | None = None  # set for the left camera of a stereo unit


@dataclass(frozen=True, slots=True, eq=False)
class Frame:
    """One capture from one camera. Contains no ground truth.

    `image` is (H, W) uint8 for grey cameras or (H, W, 3) uint8 RGB; row 0 is the top of the image.
    `depth_m` is (H, W) float32 z-depth along the optical axis, aligned with `image`; 0 means no return.
    """

    index: int
    stamp_s: float
    camera: str
    intrinsics: CameraIntrinsics
    image: npt.NDArray[np.uint8]
    depth_m: npt.NDArray[np.float32] | None = None

    def __post_init__(self) -> None:
        h, w = self.intrinsics.height_px, self.intrinsics.width_px
        if self.image.shape[:2] != (h, w) or self.image.ndim not in (2, 3):
            raise FrameError(f"image shape {self.image.shape} does not match {(h, w)} for camera {self.camera!r}")
        if self.depth_m is not None and self.depth_m.shape != (h, w):
            raise FrameError(f"depth shape {self.depth_m.shape} != {(h, w)} for camera {self.camera!r}")
        self.image.setflags(write=False)
        if self.depth_m is not None:
            self.depth_m.setflags(write=False)

    @property
    def is_grey(self) -> bool:
        return self.image.ndim == 2


@dataclass(frozen=True, slots=True)
class EncoderReading:
    """Cumulative wheel encoder counts, as a robot's firmware reports them."""

    stamp_s: float
    left_ticks: int
    right_ticks: int


@dataclass(frozen=True, slots=True)
class Pose2D:
    """Planar pose of the robot base in the odometry frame: metres and radians."""

    x_m: float
    y_m: float
    theta_rad: float

    def as_matrix(self) -> npt.NDArray[np.float64]:
        """(4, 4) SE(3) with z = 0."""
        c, s = np.cos(self.theta_rad), np.sin(self.theta_rad)
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[0, 3], T[1, 3] = self.x_m, self.y_m
        return T


@dataclass(frozen=True, slots=True)
class OdometryReading:
    """Odometry integrated from encoder ticks (the firmware's estimate), plus the raw counts."""

    stamp_s: float
    pose: Pose2D
    encoders: EncoderReading


@dataclass(frozen=True, slots=True, eq=False)
class RangeScan:
    """Ranges from one device (laser or sonar ring). NaN where the device reports no return."""

    stamp_s: float
    device: str
    angles_rad: npt.NDArray[np.float64]  # (N,) beam headings in the device frame
    ranges_m: npt.NDArray[np.float64]  # (N,)
    max_range_m: float

    def __post_init__(self) -> None:
        if self.angles_rad.shape != self.ranges_m.shape:
            raise FrameError(f"{self.device}: {self.angles_rad.shape} angles but {self.ranges_m.shape} ranges")
        self.angles_rad.setflags(write=False)
        self.ranges_m.setflags(write=False)


@dataclass(frozen=True, slots=True, eq=False)
class Observation:
    """Everything a real robot would have received at one tick: only the sensors that were due."""

    stamp_s: float
    tick: int
    frames: dict[str, Frame] = field(default_factory=dict)  # camera name -> frame
    odometry: OdometryReading | None = None
    ranges: dict[str, RangeScan] = field(default_factory=dict)  # device name -> scan


# -- commands: what a method asks of the robot for the next control tick (the closed loop) ---------------------------
@dataclass(frozen=True, slots=True)
class WheelCommand:
    """A base velocity set-point; the drive applies it within the robot's speed and acceleration limits."""

    v_m_s: float
    omega_rad_s: float


@dataclass(frozen=True, slots=True)
class PtzCommand:
    """A pan / tilt / zoom set-point for one PTZ camera; the head slews to it at its servo speed limits.

    Angles in the head's frame (pan about its up axis, positive left; tilt positive up), radians. `hfov_deg` is the
    horizontal field of view to zoom to (None keeps the current zoom).
    """

    pan_rad: float
    tilt_rad: float
    hfov_deg: float | None = None


@dataclass(frozen=True, slots=True)
class TripodCommand:
    """Where to put a tripod's head (by hand, at once): world metres, heading counter-clockwise from the world x
    axis, tilt positive up, radians; `hfov_deg` zooms its lens (None keeps the zoom)."""

    x_m: float
    y_m: float
    z_m: float
    yaw_rad: float
    tilt_rad: float
    hfov_deg: float | None = None


@dataclass(frozen=True, slots=True, eq=False)
class Commands:
    """Set-points for the next control tick. `Commands()` commands nothing: scripted motion drives the robot, the
    PTZ heads hold where they are, carts stop and tripods stay."""

    wheels: WheelCommand | None = None
    ptz: dict[str, PtzCommand] = field(default_factory=dict)  # PTZ camera name -> set-point
    carts: dict[str, WheelCommand] = field(default_factory=dict)  # camera cart name -> velocity set-point
    tripods: dict[str, TripodCommand] = field(default_factory=dict)  # tripod name -> where it is put


class Activity(StrEnum):
    """A pedestrian's activity class, paper 002's Table 1, in order of priority (a later member outranks an earlier
    one). One vocabulary for what the simulator's scripts make people do (their truth label), what a classifier
    reports, and what the scorer compares: a person to whom several apply (stopped inside the area of interest) is
    labelled with the highest-priority one, as the paper's prioritisation does.
    """

    WALKING = "walking"
    STOPPED = "stopped"
    RUNNING = "running"  # faster than the paper's top walking speed, 2.25 m/s (paper 002, section 3.2)
    LOITERING = "loitering"
    IN_AREA_OF_INTEREST = "in_area_of_interest"
    FALLEN = "fallen"

    @property
    def priority(self) -> int:
        """Table 1's priority level: walking 0 up to fallen 5."""
        return _ACTIVITY_ORDER.index(self)

    @classmethod
    def parse(cls, name: str) -> Activity:
        """The member called `name`; a ValueError that lists the vocabulary otherwise."""
        try:
            return cls(name)
        except ValueError:
            raise ValueError(f"unknown activity {name!r}; expected one of {[a.value for a in cls]}") from None


_ACTIVITY_ORDER: tuple[Activity, ...] = tuple(Activity)

WALKING_TOP_SPEED_M_S = 2.25  # paper 002, section 3.2: "experiments indicated a top walking speed of 2.25 m/s"


def most_urgent(activities: Iterable[Activity]) -> Activity:
    """The highest-priority activity of those that apply (Table 1); WALKING when none is given."""
    return max(activities, key=lambda a: a.priority, default=Activity.WALKING)

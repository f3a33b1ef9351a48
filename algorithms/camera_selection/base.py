"""The contract every camera-selection policy follows, and what it returns.

A policy sees, at each tick, the frames of all cameras of the rig that were captured at that tick, and says
which camera should be the main (localisation / monitoring) view now. It never sees ground truth.

    reset(cameras, main_camera, rate_hz)   once before a run: the camera names in rig order, the initial main
                                            camera, and the nominal frame rate (Hz) used for time windows
    step(frames) -> Selection               once per tick: camera name -> Frame; cameras absent from the mapping
                                            were not captured this tick

Camera names are sensor names: a rig unit's camera is `<unit>/left` (`front/left`), a scene or preset camera has
its own name. A scenario names a policy by an import path `package.module:callable` (or a registered name such as
`velocity_map`) plus a mapping of parameters; `load_policy(path, params)` builds it as `factory(**params)` and
checks that the result is a SelectionPolicy. The smallest useful policy, in a user's own module:

    # mypkg/policies.py
    from rigbench.algorithms.camera_selection import Selection

    class PreferFront:
        def __init__(self, preferred: str = "front/left") -> None:
            self.preferred = preferred
        def reset(self, cameras, main_camera, rate_hz):
            self._main = self.preferred if self.preferred in cameras else main_camera
        def step(self, frames):
            stamp_s = max(f.stamp_s for f in frames.values())
            return Selection(stamp_s, self._main, blocked=False, scores={self._main: 1.0}, debug={})

    # in the scenario file:
    selection: {method: "mypkg.policies:PreferFront", params: {preferred: "back/left"}, main_camera: front}

    # or by hand:
    from rigbench.algorithms.camera_selection import load_policy
    policy = load_policy("mypkg.policies:PreferFront", {"preferred": "back/left"})

Policies may keep state between steps, but build it from frozen parameters in `reset`, so two runs with the
same frames give the same selections.

Two optional hooks, for policies that use more than frames (a policy without them, such as the example above,
is still a SelectionPolicy and the host simply does not call them):

    set_calibration(calibrations)           camera name -> CameraCalibration (intrinsics, T_base_camera) of the
                                            cameras the policy was reset with; the host calls it once after
                                            reset, when the policy has the method (`UsesCalibration`)
    observe_odometry(reading)               every OdometryReading the robot delivers (wheel odometry, base frame
                                            z up), in stamp order, each before the step() of the same tick; the
                                            host calls it when the policy has the method (`UsesOdometry`)

Calibration is what a robot's calibration file holds and odometry is what its firmware reports: neither is ground
truth. A policy that needs a hook it was not given says so at its first step (the velocity map with
`ego_compensation` does); one that can do without ignores its absence.

Pixel parameters of the built-in policies are given at a reference sensor, paper 000's Guidance camera
(`GUIDANCE`: 320 x 240, fx = 247 px, 18 fps), and each policy scales what must scale to the camera it runs on
(`ReferenceSensor`; see each policy's docstring for what it scales and why).
"""

from __future__ import annotations

import importlib
import inspect
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import CameraCalibration, CameraIntrinsics, Frame, OdometryReading


class PolicyLoadError(ValueError):
    """An import path that does not name a callable building a selection policy."""


@dataclass(frozen=True, slots=True, eq=False)
class Selection:
    """What a policy decided at one tick."""

    stamp_s: float  # stamp of the frames this selection was made at
    main_camera: str  # the camera to use from now on
    blocked: bool  # the main view (before any switch at this tick) was judged blocked at this frame
    scores: Mapping[str, float]  # per camera, higher = better (for logging and plots, not a probability)
    debug: Mapping[str, Any]  # method-specific, for pictures only: histograms, queues, keypoints (read-only arrays)
    # The segment this tick closed, for methods that decide per segment (paper 001); None at every other tick.
    segment: SegmentSelection | None = None


@dataclass(frozen=True, slots=True, eq=False)
class SegmentSelection:
    """Paper 001's decision for one finished segment (a fixed time block; cameras change only at its end)."""

    index: int  # 0-based segment number
    start_stamp_s: float  # stamp of the first frame of the segment
    end_stamp_s: float  # stamp of the last frame of the segment
    tracking_ranking: tuple[str, ...]  # cameras, best first, by tracking score
    identification_ranking: tuple[str, ...]  # cameras, best first, by identification score; () without template
    tracking_scores: Mapping[str, float]  # mean stable tracked features per frame of the segment
    identification_scores: Mapping[str, float]  # mean template matches per frame; {} without template


@runtime_checkable
class SelectionPolicy(Protocol):
    """Chooses the main camera of a rig from the frames of all its cameras, tick by tick."""

    def reset(self, cameras: Sequence[str], main_camera: str, rate_hz: float) -> None: ...

    def step(self, frames: Mapping[str, Frame]) -> Selection: ...


@runtime_checkable
class UsesCalibration(Protocol):
    """Optional hook: a policy that wants the cameras' calibration (called once after reset)."""

    def set_calibration(self, calibrations: Mapping[str, CameraCalibration]) -> None: ...


@runtime_checkable
class UsesOdometry(Protocol):
    """Optional hook: a policy that wants every odometry reading (called before the step() of its tick)."""

    def observe_odometry(self, reading: OdometryReading) -> None: ...


PolicyFactory = Callable[..., SelectionPolicy]


@dataclass(frozen=True, slots=True)
class ReferenceSensor:
    """The camera a policy's pixel parameters were set at, and how to carry them to another camera."""

    width_px: int
    height_px: int
    fx_px: float
    rate_hz: float

    def area_ratio(self, intrinsics: CameraIntrinsics) -> float:
        """The camera's image area over the reference's (1.0 exactly at the reference size)."""
        return (intrinsics.width_px * intrinsics.height_px) / (self.width_px * self.height_px)

    def scale_count(self, count: int, intrinsics: CameraIntrinsics) -> int:
        """A count of image features (an ORB cap, a keypoint threshold) at the camera's image area, at least 1:
        a textured view offers features in proportion to its pixels."""
        return max(1, round(count * self.area_ratio(intrinsics)))

    def scale_pyramid_levels(self, levels: int, intrinsics: CameraIntrinsics, scale_factor: float = 1.2) -> int:
        """Pyramid levels at the camera's width, at least 1: the levels that cover the same range of feature
        sizes in the scene (and keep the coarsest level the same size in pixels), levels + round(log(width /
        width_ref) / log(scale_factor)); `levels` exactly at the reference width."""
        extra = round(math.log(intrinsics.width_px / self.width_px) / math.log(scale_factor))
        return max(1, levels + extra)

    def scale_image_speed(self, speed_px: float, intrinsics: CameraIntrinsics, rate_hz: float) -> float:
        """An image speed in px/frame at the camera: the same angular rate (rad/s) in its pixels and frames,
        speed * (fx / fx_ref) * (rate_ref / rate). Exactly `speed_px` at the reference."""
        return speed_px * (intrinsics.fx_px / self.fx_px) * (self.rate_hz / rate_hz)


# Paper 000's sensor: the DJI Guidance's grey cameras, 320 x 240 at 18 fps, f = 247 px (its ROS driver's
# calibration, the value velocity_map's V_min note derives its numbers from).
GUIDANCE = ReferenceSensor(width_px=320, height_px=240, fx_px=247.0, rate_hz=18.0)


_OLD_ROOTS = frozenset({"algorithms"})
_FACTORY_MARK = "__rigbench_policy_factory__"


def policy_factory(function: Callable[..., SelectionPolicy]) -> Callable[..., SelectionPolicy]:
    """Marks a function as one that builds a SelectionPolicy, so that a scenario may name it by import path (a
    class with reset() and step() needs no mark). Nothing else that is callable is ever called: a path such as
    `os:system` names no policy and is refused before anything runs."""
    setattr(function, _FACTORY_MARK, True)
    return function


def module_of(path: str) -> str:
    """The module an import path `package.module:attribute` names (old `algorithms.` paths are `rigbench.` ones)."""
    module_name = path.partition(":")[0]
    if module_name.split(".")[0] in _OLD_ROOTS:
        # Scenario files written before the package was one (`algorithms.camera_selection:KeepMain`) still load.
        module_name = f"rigbench.{module_name}"
    return module_name


def is_builtin(path: str) -> bool:
    """Whether the path names a method of this package (rigbench.algorithms), not a user's plugin module."""
    return module_of(path).split(".")[:2] == ["rigbench", "algorithms"]


def resolve_factory(path: str) -> PolicyFactory:
    """The policy class (or marked factory) named by `package.module:Class` (the attribute may be dotted).

    Importing the module runs its top-level code, as importing any Python module does; nothing the module defines is
    called here. The target must be a class with reset() and step() methods, or a function marked with
    @policy_factory: anything else (a builtin, a module, an arbitrary function) is refused.
    """
    module_name, sep, attr_path = path.partition(":")
    if not sep or not module_name or not attr_path:
        raise PolicyLoadError(f"policy path {path!r} must look like 'package.module:Class'")
    module_name = module_of(path)
    try:
        target: Any = importlib.import_module(module_name)
    except ImportError as err:
        raise PolicyLoadError(f"policy path {path!r}: cannot import {module_name!r}: {err}") from err
    for attr in attr_path.split("."):
        try:
            target = getattr(target, attr)
        except AttributeError:
            raise PolicyLoadError(f"policy path {path!r}: {module_name!r} has no attribute {attr_path!r}") from None
    if inspect.isclass(target):
        missing = [m for m in ("reset", "step") if not callable(getattr(target, m, None))]
        if missing:
            raise PolicyLoadError(f"policy path {path!r} names class {target.__name__}, which has no "
                                  f"{' and no '.join(m + '()' for m in missing)}: not a policy class (a "
                                  "SelectionPolicy has reset() and step())")
        return target
    if inspect.isfunction(target) and getattr(target, _FACTORY_MARK, False):
        return target
    raise PolicyLoadError(f"policy path {path!r} names a {type(target).__name__}, not a policy class (with reset() "
                          "and step()) or a function marked @policy_factory; nothing was called")


def check_params(path: str, params: Mapping[str, Any] | None = None) -> None:
    """Checks that `params` fit the named policy's constructor, without calling it (no user code runs)."""
    factory = resolve_factory(path)
    try:
        inspect.signature(factory).bind(**dict(params or {}))
    except TypeError as err:
        raise PolicyLoadError(f"policy {path!r} does not take params {sorted(params or {})}: {err}") from None


def load_policy(path: str, params: Mapping[str, Any] | None = None) -> SelectionPolicy:
    """Builds `factory(**params)` from an import path and checks that the result is a SelectionPolicy."""
    factory = resolve_factory(path)
    try:
        policy = factory(**dict(params or {}))
    except TypeError as err:  # unknown or missing keyword: name the path so the scenario file can be fixed
        raise PolicyLoadError(f"policy {path!r} rejected params {sorted(params or {})}: {err}") from err
    if not isinstance(policy, SelectionPolicy):
        raise PolicyLoadError(f"policy {path!r} built a {type(policy).__name__} without reset() and step()")
    return policy


def stamp_of(frames: Mapping[str, Frame], main_camera: str) -> float:
    """The stamp a selection is reported at: the main camera's frame, else the latest frame of the tick."""
    if not frames:
        raise ValueError("step() needs at least one frame")
    if main_camera in frames:
        return float(frames[main_camera].stamp_s)
    return float(max(frame.stamp_s for frame in frames.values()))


def check_cameras(frames: Mapping[str, Frame], cameras: Sequence[str]) -> None:
    """Raises on frames from cameras the policy was not reset with, or frames filed under another name."""
    unknown = sorted(set(frames) - set(cameras))
    if unknown:
        raise ValueError(f"frames from unknown cameras {unknown}; the policy was reset with {list(cameras)}")
    for name, frame in frames.items():
        if frame.camera != name:
            raise ValueError(f"frame of camera {frame.camera!r} passed under the name {name!r}")


def check_reset(cameras: Sequence[str], main_camera: str, rate_hz: float) -> tuple[str, ...]:
    """Validates reset() arguments shared by all policies; returns the camera names as a tuple."""
    names = tuple(cameras)
    if not names:
        raise ValueError("a policy needs at least one camera")
    if len(set(names)) != len(names):
        raise ValueError(f"camera names must be unique, got {list(names)}")
    if main_camera not in names:
        raise ValueError(f"main camera {main_camera!r} is not one of {list(names)}")
    if not rate_hz > 0:
        raise ValueError(f"rate_hz must be positive, got {rate_hz}")
    return names


def grey_of(frame: Frame) -> npt.NDArray[np.uint8]:
    """The frame's image as (H, W) uint8 grey (RGB frames are converted with OpenCV's luma weights)."""
    if frame.image.ndim == 2:
        return frame.image
    return cv2.cvtColor(frame.image, cv2.COLOR_RGB2GRAY)


def read_only(array: npt.NDArray[Any]) -> npt.NDArray[Any]:
    """Marks an array read-only and returns it, so selections and states cannot be edited in place."""
    array.setflags(write=False)
    return array

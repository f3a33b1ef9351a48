"""Three baselines to score the papers' policies against.

`KeepMain`: never switches (what a single-camera robot does). Its score is the floor any selection must beat.
`MostFeatures`: the naive rule, "if the main view has fewer than N ORB keypoints, take the camera with the most".
It looks at one frame only and cannot tell a static background from a moving occluder: a person in front of the
main camera is full of keypoints, so the rule keeps the blocked view, and a flat wall makes it switch away from a
view that was fine a frame earlier. The velocity-map method answers both with flow and a time window.
`MotionEnergy`: the simplest motion cue, no features and no flow: per camera the mean absolute grey difference
between consecutive frames. It sees a moving occluder, but also the robot's own motion (a turn or a drive moves
every view) and not an occluder that stands still, and it cannot say which texture is left to localise on.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.camera_selection.base import (
    GUIDANCE,
    Selection,
    check_cameras,
    check_reset,
    grey_of,
    stamp_of,
)
from rigbench.algorithms.timing import frames_per_window
from rigbench.algorithms.types import Frame


class KeepMain:
    """Always the initial main camera. `KeepMain()` takes no parameters."""

    def __init__(self) -> None:
        self._cameras: tuple[str, ...] = ()
        self._main: str | None = None

    def reset(self, cameras: Sequence[str], main_camera: str, rate_hz: float) -> None:
        self._cameras = check_reset(cameras, main_camera, rate_hz)
        self._main = main_camera

    def step(self, frames: Mapping[str, Frame]) -> Selection:
        if self._main is None:
            raise RuntimeError("call reset() before step()")
        check_cameras(frames, self._cameras)
        scores = {name: 1.0 if name == self._main else 0.0 for name in self._cameras}
        return Selection(stamp_of(frames, self._main), self._main, False, MappingProxyType(scores),
                         MappingProxyType({}))


ORB_LEVELS = 8  # OpenCV's default pyramid, at the reference 320 px width (scaled with the width like the cap)


@dataclass(frozen=True, slots=True)
class MostFeaturesParams:
    """Counts at the reference sensor, 320 x 240 (`base.GUIDANCE`), unless `scale_to_sensor` is False.

    Both are numbers of keypoints in one image, which a textured view offers in proportion to its pixels, so at
    each camera's first frame both scale with its image area, and ORB's 8 pyramid levels with its width, as in
    velocity_map (see its module docstring for why and for the measurements): at 160 x 120 the rule keeps 125
    keypoints over 4 levels and calls fewer than 25 blocked, the same shares of the view. The rule is the
    same at every frame rate and focal length. At 320 x 240 the values are used as given, to the bit.
    """

    min_features: int = 100  # the main view counts as blocked below this many ORB keypoints
    orb_features: int = 500
    scale_to_sensor: bool = True


class MostFeatures:
    """`MostFeatures(min_features=100, orb_features=500)`: switch on a low keypoint count, to the richest view.

    Ties go to camera order; a camera absent from a tick counts 0 keypoints. No hysteresis, no time window.
    Cameras are compared by their keypoints as a fraction of their own cap (the same order as the counts when
    all cameras have one size); `scores` are the counts.
    """

    def __init__(self, **params: Any) -> None:
        self.params = MostFeaturesParams(**params)
        self._cameras: tuple[str, ...] = ()
        self._main: str | None = None
        # per camera, fixed at its first frame: its ORB (with its cap) and its blocking threshold
        self._orbs: dict[str, cv2.ORB] = {}
        self._min_features: dict[str, int] = {}

    def reset(self, cameras: Sequence[str], main_camera: str, rate_hz: float) -> None:
        self._cameras = check_reset(cameras, main_camera, rate_hz)
        self._main = main_camera
        self._orbs, self._min_features = {}, {}

    def _count(self, frame: Frame) -> int:
        name = frame.camera
        if name not in self._orbs:
            cap, minimum, levels = self.params.orb_features, self.params.min_features, ORB_LEVELS
            if self.params.scale_to_sensor:
                cap = GUIDANCE.scale_count(cap, frame.intrinsics)
                minimum = GUIDANCE.scale_count(minimum, frame.intrinsics)
                levels = GUIDANCE.scale_pyramid_levels(levels, frame.intrinsics)
            self._orbs[name] = cv2.ORB_create(nfeatures=cap, nlevels=levels)
            self._min_features[name] = minimum
        return len(self._orbs[name].detect(grey_of(frame), None))

    def step(self, frames: Mapping[str, Frame]) -> Selection:
        if self._main is None:
            raise RuntimeError("call reset() before step()")
        check_cameras(frames, self._cameras)
        counts = {name: self._count(frames[name]) if name in frames else 0 for name in self._cameras}
        stamp_s = stamp_of(frames, self._main)
        # a main camera not seen yet (absent from every tick so far) has no threshold of its own: the parameter's
        blocked = counts[self._main] < self._min_features.get(self._main, self.params.min_features)

        def fraction(name: str) -> float:
            return counts[name] / self._orbs[name].getMaxFeatures() if name in self._orbs else 0.0

        if blocked:
            self._main = max(self._cameras, key=fraction)  # max keeps the first of equals
        return Selection(stamp_s, self._main, blocked, MappingProxyType({k: float(v) for k, v in counts.items()}),
                         MappingProxyType({"keypoints": counts,
                                           "orb_cap": {k: o.getMaxFeatures() for k, o in self._orbs.items()},
                                           "min_features": dict(self._min_features)}))


def noise_energy_grey(noise_sigma_grey: float) -> float:
    """Mean |I_j+1 - I_j| of a still view under independent Gaussian noise of sigma per frame: the difference
    has sigma * sqrt(2), and E|N(0, s)| = s * sqrt(2 / pi), so 2 * sigma / sqrt(pi) (2.26 grey levels at 2)."""
    return 2.0 * noise_sigma_grey / math.sqrt(math.pi)


@dataclass(frozen=True, slots=True)
class MotionEnergyParams:
    """The threshold comes from sensor noise, not from any scenario.

    A still view changes between frames by its sensor noise only: with sigma = 2 grey levels per frame (the
    benchmark streams' noise, scenarios/families/camera_selection/bench.py, and twice the simulator's default
    read noise, so a bound above both) the mean absolute difference is 2.26 grey levels, and over a 320 x 240
    image that mean varies by less than 0.01 from frame to frame. The view counts as blocked when its energy
    over the window is `noise_factor` = 3 times that floor (6.8 grey levels): the image changes by twice as much
    again as noise alone makes it, which noise never does and a textured occluder crossing the view does. The
    factor is this baseline's one choice; it was not fitted to any scenario. The energy is a per-pixel mean, so
    nothing scales with the image size; it does depend on how far things move per frame (a faster camera sees
    smaller steps), which this naive cue accepts.
    """

    window_s: float = 2.0  # the energy is averaged over the last round(rate_hz * window_s) frame pairs
    noise_sigma_grey: float = 2.0  # per-frame sensor noise the threshold is set against
    noise_factor: float = 3.0  # blocked above this many times the noise-only energy

    def __post_init__(self) -> None:
        if not self.window_s > 0:
            raise ValueError(f"window_s must be positive, got {self.window_s}")
        if not self.noise_sigma_grey >= 0 or not self.noise_factor > 0:
            raise ValueError("noise_sigma_grey must be >= 0 and noise_factor > 0")

    @property
    def threshold_grey(self) -> float:
        return self.noise_factor * noise_energy_grey(self.noise_sigma_grey)


def motion_energy(prev_grey: npt.NDArray[np.uint8], next_grey: npt.NDArray[np.uint8]) -> float:
    """Mean absolute grey difference between two frames of one camera (grey levels per pixel)."""
    return float(cv2.mean(cv2.absdiff(prev_grey, next_grey))[0])


class MotionEnergy:
    """`MotionEnergy(window_s=2.0, noise_sigma_grey=2.0, noise_factor=3.0)`: switch when the main view moves.

    Per camera and frame pair the motion energy (`motion_energy`) is queued; the main view is blocked when its
    queue is full (NF = round(rate_hz * window_s) pairs) and the queue's mean exceeds `threshold_grey`. It then
    switches to the camera with the least mean energy over its queue (ties by camera order; cameras with no
    frame pair yet are not candidates), which may be the main camera itself (then nothing changes), and keeps
    the new view until that one is blocked. Unlike the velocity map it switches even when the stillest view is
    above the threshold too (a turning robot moves every view): it has no notion of "every view is bad". A camera
    absent from a tick breaks its frame pair, as in the velocity map. `scores` are minus the mean energy (higher = stiller view), for cameras with at least one pair.
    """

    def __init__(self, **params: Any) -> None:
        self.params = MotionEnergyParams(**params)
        self._cameras: tuple[str, ...] = ()
        self._main: str | None = None
        self._queue_len = 1
        self._prev: dict[str, npt.NDArray[np.uint8] | None] = {}
        self._energies: dict[str, tuple[float, ...]] = {}

    def reset(self, cameras: Sequence[str], main_camera: str, rate_hz: float) -> None:
        self._cameras = check_reset(cameras, main_camera, rate_hz)
        self._main = main_camera
        self._queue_len = frames_per_window(rate_hz, self.params.window_s)
        self._prev = dict.fromkeys(self._cameras)
        self._energies = {name: () for name in self._cameras}

    def step(self, frames: Mapping[str, Frame]) -> Selection:
        if self._main is None:
            raise RuntimeError("call reset() before step()")
        check_cameras(frames, self._cameras)
        stamp_s = stamp_of(frames, self._main)
        latest: dict[str, float] = {}
        for name in self._cameras:
            if name not in frames:
                self._prev[name] = None  # the pair (j, j+1) is broken
                continue
            grey = grey_of(frames[name])
            prev = self._prev[name]
            if prev is not None and prev.shape == grey.shape:
                latest[name] = motion_energy(prev, grey)
                self._energies[name] = (*self._energies[name], latest[name])[-self._queue_len:]
            self._prev[name] = grey
        means = {name: sum(q) / len(q) for name, q in self._energies.items() if q}
        threshold = self.params.threshold_grey
        main_queue = self._energies[self._main]
        blocked = len(main_queue) >= self._queue_len and means[self._main] > threshold
        switched_from = None
        if blocked:
            # min() keeps the first of equals and the cameras are in rig order: camera order breaks ties
            stillest = min(means, key=lambda name: (means[name], self._cameras.index(name)))
            if stillest != self._main:
                switched_from, self._main = self._main, stillest
        debug = {"energy_grey": latest, "window_mean_grey": means, "threshold_grey": threshold,
                 "switched_from": switched_from}
        return Selection(stamp_s, self._main, blocked, MappingProxyType({k: -v for k, v in means.items()}),
                         MappingProxyType(debug))

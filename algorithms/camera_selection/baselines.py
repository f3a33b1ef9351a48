"""Two baselines to score the papers' policies against.

`KeepMain`: never switches (what a single-camera robot does). Its score is the floor any selection must beat.
`MostFeatures`: the naive rule, "if the main view has fewer than N ORB keypoints, take the camera with the most".
It looks at one frame only and cannot tell a static background from a moving occluder: a person in front of the
main camera is full of keypoints, so the rule keeps the blocked view, and a flat wall makes it switch away from a
view that was fine a frame earlier. The velocity-map method answers both with flow and a time window.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import cv2

from rigbench.algorithms.camera_selection.base import Selection, check_cameras, check_reset, grey_of, stamp_of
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


@dataclass(frozen=True, slots=True)
class MostFeaturesParams:
    min_features: int = 100  # the main view counts as blocked below this many ORB keypoints
    orb_features: int = 500


class MostFeatures:
    """`MostFeatures(min_features=100, orb_features=500)`: switch on a low keypoint count, to the richest view.

    Ties go to camera order; a camera absent from a tick counts 0 keypoints. No hysteresis, no time window.
    """

    def __init__(self, **params: Any) -> None:
        self.params = MostFeaturesParams(**params)
        self._orb = cv2.ORB_create(nfeatures=self.params.orb_features)
        self._cameras: tuple[str, ...] = ()
        self._main: str | None = None

    def reset(self, cameras: Sequence[str], main_camera: str, rate_hz: float) -> None:
        self._cameras = check_reset(cameras, main_camera, rate_hz)
        self._main = main_camera

    def step(self, frames: Mapping[str, Frame]) -> Selection:
        if self._main is None:
            raise RuntimeError("call reset() before step()")
        check_cameras(frames, self._cameras)
        counts = {name: len(self._orb.detect(grey_of(frames[name]), None)) if name in frames else 0
                  for name in self._cameras}
        stamp_s = stamp_of(frames, self._main)
        blocked = counts[self._main] < self.params.min_features
        if blocked:
            self._main = max(self._cameras, key=lambda name: counts[name])  # max keeps the first of equals
        return Selection(stamp_s, self._main, blocked, MappingProxyType({k: float(v) for k, v in counts.items()}),
                         MappingProxyType({"keypoints": counts}))

"""The manufacturing-cell oracle of camera selection (paper 001): which camera shows the moving objects of
interest, and which the template object, from simulator truth (segmentation, true object and camera poses).

Manufacturing-cell oracle (paper 001: segments of 2 s)
------------------------------------------------------
    tracking_score       = fraction of the image showing an object of interest whose true image speed exceeds
                           min_speed_px (the paper's "speed > 2 px/frame"); speeds per geom id come from
                           `object_image_speed_px` (true object and camera poses);
    identification_score = fraction of the image showing the template object.
`SegmentOracle` averages per-frame scores over segments of round(rate_hz * segment_s) ticks and ranks cameras
per segment (the camera changes only at segment ends, as in the method).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import CameraIntrinsics
from rigbench.scenarios.families.camera_selection.ranking import check_names, check_scores, rank_cameras
from rigbench.sim.conventions import project_point


def object_image_speed_px(
    T_world_object_now: npt.NDArray[np.float64],
    T_world_object_next: npt.NDArray[np.float64],
    point_object: npt.ArrayLike,
    T_world_camera_now: npt.NDArray[np.float64],
    T_world_camera_next: npt.NDArray[np.float64],
    intrinsics: CameraIntrinsics,
) -> float:
    """Image speed (px/frame) of a point fixed on an object, from true object and camera poses at frames j, j+1.

    Args:
      T_world_object_now, T_world_object_next: (4, 4) object (body) poses.
      point_object: (3,) the point in the object frame, metres (e.g. the geom's centre).
      T_world_camera_now, T_world_camera_next: (4, 4) camera poses, OpenCV camera frame.
      intrinsics: the camera's pinhole intrinsics.
    Returns:
      |uv_next - uv_now| in px; NaN when the point is behind the camera at either frame (NaN > x is False, so
      such an object never counts as moving).
    """
    p_obj = np.append(np.asarray(point_object, np.float64), 1.0)
    p_now = (np.asarray(T_world_object_now, np.float64) @ p_obj)[:3]
    p_next = (np.asarray(T_world_object_next, np.float64) @ p_obj)[:3]
    uv_now, z_now = project_point(intrinsics, T_world_camera_now, p_now)
    uv_next, z_next = project_point(intrinsics, T_world_camera_next, p_next)
    if z_now <= 0 or z_next <= 0:
        return float("nan")
    return float(np.linalg.norm(uv_next - uv_now))


def tracking_score(
    segmentation: npt.NDArray[np.integer],
    object_ids: Collection[int],
    motion_px_per_frame_of_ids: Mapping[int, float],
    min_speed_px: float,
) -> float:
    """Fraction of the image showing objects of interest that move faster than `min_speed_px` px/frame.

    Args:
      segmentation: (H, W) geom id per pixel, -1 = background.
      object_ids: geom ids of the objects of interest.
      motion_px_per_frame_of_ids: geom id -> true image speed, px/frame; an id without an entry is not moving.
      min_speed_px: the method's speed threshold (paper 001: 2 px/frame).
    """
    moving = [int(g) for g in object_ids if motion_px_per_frame_of_ids.get(int(g), float("nan")) > min_speed_px]
    if not moving or segmentation.size == 0:
        return 0.0
    return float(np.count_nonzero(np.isin(segmentation, moving))) / segmentation.size


def identification_score(segmentation: npt.NDArray[np.integer], template_geom_ids: Collection[int]) -> float:
    """Fraction of the image showing the template object (its geom ids), whatever it does."""
    ids = [int(g) for g in template_geom_ids]
    if not ids or segmentation.size == 0:
        return 0.0
    return float(np.count_nonzero(np.isin(segmentation, ids))) / segmentation.size


@dataclass(frozen=True, slots=True, eq=False)
class OracleSegment:
    """The oracle's verdict on one finished segment."""

    index: int  # 0-based segment number
    start_stamp_s: float  # stamp of its first frame
    end_stamp_s: float  # stamp of its last frame
    scores: Mapping[str, float]  # per camera, mean per-frame score over the frames it delivered
    ranking: tuple[str, ...]  # best first, ties by rig order


class SegmentOracle:
    """Per-segment mean scores and rankings over fixed blocks of `frames_per_segment` ticks (paper 001).

    Segments are cut like the method's (feature_lifetime): one push per tick, a segment closes at its
    `frames_per_segment`-th push, and an incomplete last segment is never reported. A camera absent from a push
    did not deliver that frame: its segment mean is over the frames it did deliver (0 if none), as the method's.
    """

    def __init__(self, cameras: Sequence[str], frames_per_segment: int) -> None:
        if frames_per_segment < 1:
            raise ValueError(f"frames_per_segment must be >= 1, got {frames_per_segment}")
        self.cameras = check_names(cameras)
        self.frames_per_segment = frames_per_segment
        self._segments: list[OracleSegment] = []
        self._reset_sums()

    def _reset_sums(self) -> None:
        self._ticks = 0
        self._start_s: float | None = None
        self._sums = {name: 0.0 for name in self.cameras}
        self._frames = {name: 0 for name in self.cameras}

    def push(self, stamp_s: float, scores: Mapping[str, float]) -> OracleSegment | None:
        """One tick's scores; returns the segment this tick closed, if any."""
        check_scores(scores, self.cameras)
        if self._start_s is None:
            self._start_s = float(stamp_s)
        for name, value in scores.items():
            self._sums[name] += float(value)
            self._frames[name] += 1
        self._ticks += 1
        if self._ticks < self.frames_per_segment:
            return None
        means = {name: self._sums[name] / self._frames[name] if self._frames[name] else 0.0 for name in self.cameras}
        segment = OracleSegment(len(self._segments), self._start_s, float(stamp_s), MappingProxyType(means),
                                rank_cameras(means, self.cameras))
        self._segments.append(segment)
        self._reset_sums()
        return segment

    @property
    def segments(self) -> tuple[OracleSegment, ...]:
        return tuple(self._segments)

    def rankings(self) -> list[tuple[str, ...]]:
        return [segment.ranking for segment in self._segments]

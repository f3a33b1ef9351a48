"""The simple baseline beside paper 002's tracker: the same blobs, no motion model, greedy nearest neighbours.

What a first tracker written in an afternoon does, so that a reader sees what the Kalman filter, the optimal
assignment, the crossing rule and the life cycle add (pipeline.py): each frame's blobs go to the ground through the
same homography; every track takes the nearest unclaimed blob within `gate_m` of its last position (closest pairs
first); a blob left over starts a track at once (no confirmation); a track unmatched for `death_s` ends. Speed is
the finite difference of the positions over `speed_window_s`. Activities come from the same classifier
(activity.py), so the comparison isolates the tracking.

numpy only beside the shared stages; nothing here reads ground truth.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.tracking.activity import ActivityClassifier, AreaOfInterest, TrackKinematics
from rigbench.algorithms.tracking.background import BackgroundSegmenter, Blob
from rigbench.algorithms.tracking.ground import GroundHomography
from rigbench.algorithms.tracking.pipeline import TrackerOutput, TrackerParams, TrackReport


@dataclass(frozen=True, slots=True)
class NearestParams:
    gate_m: float = 1.0  # a walker moves 5 cm a frame at 30 fps; a metre holds a runner through a few missed frames
    death_s: float = 1.0  # the main tracker's (assign.py)
    speed_window_s: float = 0.5  # long enough that 1 px of foot noise is a few cm/s, short enough to follow a stop
    foot_noise_px: float = 1.0  # the main tracker's (kalman.py), for the stopped test's noise


@dataclass(slots=True)
class _Track:
    track_id: int
    history: deque[tuple[float, npt.NDArray[np.float64]]]
    last_seen_s: float
    blob: Blob | None


class NearestNeighbourTracker:
    """reset(), then step(stamp_s, image) -> TrackerOutput, as PedestrianTracker."""

    def __init__(self, params: TrackerParams, ground: GroundHomography, area_of_interest: AreaOfInterest | None = None,
                 nearest: NearestParams = NearestParams()) -> None:
        self.params, self.ground, self.nearest = params, ground, nearest
        self._segmenter = BackgroundSegmenter(params.segmentation, rate_hz=params.rate_hz)
        self._activities = ActivityClassifier(params.activity, area_of_interest)
        self.reset()

    def reset(self) -> None:
        self._segmenter.reset()
        self._activities.reset()
        self._tracks: list[_Track] = []
        self._next_id = 1

    def step(self, stamp_s: float, image: npt.NDArray[np.uint8]) -> TrackerOutput:
        blobs, foreground_fraction = self._segmenter.step(image)
        feet = np.array([b.foot_px for b in blobs], np.float64).reshape(-1, 2)
        xy, valid = self.ground.image_to_ground(feet)
        blobs = tuple(b for b, ok in zip(blobs, valid) if ok)
        xy = xy[valid]
        claimed: set[int] = set()
        if self._tracks and len(blobs):
            last = np.array([t.history[-1][1] for t in self._tracks])
            d = np.linalg.norm(last[:, None, :] - xy[None, :, :], axis=2)
            matched: set[int] = set()
            for flat in np.argsort(d, axis=None):
                i, j = np.unravel_index(flat, d.shape)
                if d[i, j] > self.nearest.gate_m:
                    break
                if i in matched or j in claimed:
                    continue
                matched.add(int(i))
                claimed.add(int(j))
                track = self._tracks[i]
                track.history.append((stamp_s, xy[j]))
                track.last_seen_s, track.blob = stamp_s, blobs[j]
            for i, track in enumerate(self._tracks):
                if i not in matched:
                    track.blob = None
        else:
            for track in self._tracks:
                track.blob = None
        for j in range(len(blobs)):
            if j not in claimed:
                self._tracks.append(_Track(self._next_id, deque([(stamp_s, xy[j])]), stamp_s, blobs[j]))
                self._next_id += 1
        self._tracks = [t for t in self._tracks if stamp_s - t.last_seen_s <= self.nearest.death_s]
        for t in self._tracks:
            while len(t.history) > 1 and stamp_s - t.history[1][0] >= self.nearest.speed_window_s:
                t.history.popleft()
        kinematics, boxes = [], []
        for t in self._tracks:
            (t0, p0), (t1, p1) = t.history[0], t.history[-1]
            v = (p1 - p0) / (t1 - t0) if t1 > t0 else np.zeros(2)
            window = max(t1 - t0, 1.0 / self.params.rate_hz)
            sigma_m = self._ground_noise_m(p1)
            cov = np.eye(2) * 2.0 * sigma_m ** 2 / window ** 2  # the difference of two noisy positions
            kinematics.append(TrackKinematics(t.track_id, p1, v, cov, None if t.blob is None else t.blob.aspect_ratio))
            boxes.append(t.blob.box_xywh_px if t.blob is not None else None)
        activities, alerts = self._activities.step(stamp_s, kinematics)
        reports = tuple(TrackReport(k.track_id, tuple(float(c) for c in box), k.xy_ground_m, k.v_ground_m_s,
                                    activities[k.track_id], 0)
                        for k, box in zip(kinematics, boxes) if box is not None)
        return TrackerOutput(stamp_s, reports, alerts, blobs, foreground_fraction)

    def _ground_noise_m(self, xy_m: npt.NDArray[np.float64]) -> float:
        """The ground distance of `foot_noise_px` at this point (the larger axis of the homography's Jacobian)."""
        (uv,), _ = self.ground.ground_to_image(xy_m[None, :])
        J = self.ground.jacobian_ground_image(uv[None, :])[0]
        return float(np.linalg.norm(J, 2)) * self.nearest.foot_noise_px

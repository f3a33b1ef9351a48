"""Paper 002's low-resolution pedestrian tracker (section 3.2): one camera's frames in, tracks, activities and
alerts out. A thin pipeline, as kiss-icp's: the stages of the other modules in the paper's order.

Per frame (`PedestrianTracker.step`):
  1. segmentation (background.py): MOG2, shadows dropped, opening and closing, fragments clustered into blobs
     within the size bounds;
  2. eq. 1 (ground.py): each blob's foot point to the ground; its pixel noise to a ground covariance through the
     homography's Jacobian; blobs whose foot is at or above the horizon are dropped;
  3. every track predicted to the frame's stamp (kalman.py);
  4. association (assign.py): blobs that hold two confirmed tracks (a crossing) make them coast; the others are
     gated and assigned one to one; matched tracks are updated, unmatched blobs open tentative tracks;
  5. life cycle (assign.py): confirmation after birth_s, death after death_s (or at once when its prediction
     passes behind the camera); a track gets its id, counting from 1 in order of confirmation, when confirmed;
  6. activities and alerts of the confirmed tracks (activity.py).

The homography and the area of interest are the camera's calibration, given to the constructor; nothing here
reads ground truth. The reported box of a coasting track is its prediction (foot point through H^-1, smoothed
size); `coasting_frames` says how many frames it has coasted.

Decisions:
- Tracks keep their frozen filter state and counts in a tuple rebuilt every frame; new tentative tracks are
  appended in blob order, so the same frames give the same ids.
- Only confirmed tracks are reported and classified: a tentative track is not yet a pedestrian.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.tracking.activity import (ActivityClassifier, ActivityParams, Alert, AreaOfInterest,
                                                   TrackKinematics)
from rigbench.algorithms.tracking.assign import (AssociationParams, Lifecycle, Outcome, TrackCounts, advance,
                                                 associate, crossing_blobs, gated_distances)
from rigbench.algorithms.tracking.background import (BackgroundSegmenter, Blob, ForegroundModel,
                                                     SegmentationParams)
from rigbench.algorithms.tracking.ground import GroundHomography
from rigbench.algorithms.tracking.kalman import (GroundTrackState, KalmanParams, measurement_covariance, predict,
                                                 start_track, update)
from rigbench.algorithms.types import Activity


class TrackerError(ValueError):
    """Tracker parameters or frames the tracker cannot use."""


@dataclass(frozen=True, slots=True)
class TrackerParams:
    """Every stage's parameters. `activity` has no default: its loitering time is the scenario's."""

    activity: ActivityParams
    rate_hz: float = 30.0  # the paper's frame rate (section 3.2.1); sets the life cycle and MOG2's rate in frames
    segmentation: SegmentationParams = field(default_factory=SegmentationParams)
    kalman: KalmanParams = field(default_factory=KalmanParams)
    association: AssociationParams = field(default_factory=AssociationParams)

    def __post_init__(self) -> None:
        if not self.rate_hz > 0:
            raise TrackerError(f"rate_hz must be > 0, got {self.rate_hz}")


@dataclass(frozen=True, slots=True, eq=False)
class TrackReport:
    """One confirmed track at one frame."""

    track_id: int
    box_xywh_px: tuple[float, float, float, float]  # this frame's blob box, or the prediction while coasting
    xy_ground_m: npt.NDArray[np.float64]  # (2,) filtered ground position
    v_ground_m_s: npt.NDArray[np.float64]  # (2,) filtered ground velocity
    activity: Activity
    coasting_frames: int  # frames since its last blob, missed or inside a crossing (0: measured this frame)

    @property
    def speed_m_s(self) -> float:
        return float(np.hypot(*self.v_ground_m_s))


@dataclass(frozen=True, slots=True, eq=False)
class TrackerOutput:
    """The tracker's result for one frame. `blobs` are all of the frame's blobs (for the dual camera's zoom, and
    for inspection); `foreground_fraction` is the raw MOG2 mask's share of the image (near 1 after a sudden
    lighting change)."""

    stamp_s: float
    tracks: tuple[TrackReport, ...]
    alerts: tuple[Alert, ...]
    blobs: tuple[Blob, ...]
    foreground_fraction: float


@dataclass(frozen=True, slots=True, eq=False)
class _Track:
    state: GroundTrackState
    counts: TrackCounts
    track_id: int | None  # None while tentative
    blob: Blob | None  # this frame's blob, None while coasting
    unmeasured: int = 0  # frames since its last blob (missed or occluded)


class PedestrianTracker:
    """Paper 002's single-camera tracker: reset(), then step(stamp_s, image) per frame."""

    def __init__(self, params: TrackerParams, ground: GroundHomography,
                 area_of_interest: AreaOfInterest | None = None, *,
                 foreground: ForegroundModel | None = None) -> None:
        """`foreground` replaces MOG2 (the benchmark's naive model); None: MOG2 with params.segmentation."""
        self.params = params
        self.ground = ground
        self.lifecycle = Lifecycle.at_rate(params.association, params.rate_hz)
        self._segmenter = BackgroundSegmenter(params.segmentation, rate_hz=params.rate_hz, foreground=foreground)
        self._activities = ActivityClassifier(params.activity, area_of_interest)
        self.reset()

    def reset(self) -> None:
        self._segmenter.reset()
        self._activities.reset()
        self._tracks: tuple[_Track, ...] = ()
        self._next_id = 1
        self._stamp_s: float | None = None

    def step(self, stamp_s: float, image: npt.NDArray[np.uint8]) -> TrackerOutput:
        """Process one frame: (H, W, 3) RGB or (H, W) grey uint8, stamps strictly increasing.

        Raises:
          TrackerError: a stamp not after the previous one.
          SegmentationError: an image of the wrong type or of another shape than the first.
        """
        if self._stamp_s is not None and not stamp_s > self._stamp_s:
            raise TrackerError(f"stamp_s must increase: {stamp_s} after {self._stamp_s}")
        self._stamp_s = stamp_s
        blobs, foreground_fraction = self._segmenter.step(image)
        blobs, z, R = self._on_ground(blobs)
        predicted = [predict(t.state, stamp_s, self.params.kalman) for t in self._tracks]
        # a track predicted behind the camera's plane (w <= 0) can never be seen again by this camera: it ends
        _, in_front = self.ground.ground_to_image(np.array([p.x[:2] for p in predicted]).reshape(-1, 2))
        self._tracks = tuple(t for t, ok in zip(self._tracks, in_front) if ok)
        predicted = [p for p, ok in zip(predicted, in_front) if ok]

        used: set[int] = set()
        coasting: set[int] = set()
        confirmed = [i for i, t in enumerate(self._tracks) if t.counts.confirmed]
        if confirmed and blobs:
            boxes = np.array([self._predicted_box(predicted[i]) for i in confirmed])
            crossings = crossing_blobs(boxes, np.array([b.box_xywh_px for b in blobs], dtype=np.float64),
                                       self.params.association.crossing_cover)
            for blob_index, members in crossings.items():
                used.add(blob_index)
                coasting.update(confirmed[m] for m in members)
        track_rows = [i for i in range(len(self._tracks)) if i not in coasting]
        blob_cols = [j for j in range(len(blobs)) if j not in used]
        d2, inside = gated_distances(np.array([predicted[i].x[:2] for i in track_rows]).reshape(-1, 2),
                                     np.array([predicted[i].P[:2, :2] for i in track_rows]).reshape(-1, 2, 2),
                                     z[blob_cols], R[blob_cols], self.params.association)
        association = associate(d2, inside)
        blob_of = {track_rows[r]: blob_cols[c] for r, c in association.matches}

        tracks: list[_Track] = []
        for i, track in enumerate(self._tracks):
            j = blob_of.get(i)
            outcome = Outcome.MATCHED if j is not None else Outcome.OCCLUDED if i in coasting else Outcome.MISSED
            counts = advance(track.counts, outcome, self.lifecycle)
            if counts is None:
                continue
            state, blob, unmeasured = predicted[i], None, track.unmeasured + 1
            if j is not None:
                blob, unmeasured = blobs[j], 0
                state = update(state, z[j], R[j], blob.box_xywh_px[2:], self.params.kalman)
            track_id = track.track_id
            if track_id is None and counts.confirmed:
                track_id, self._next_id = self._next_id, self._next_id + 1
            tracks.append(_Track(state=state, counts=counts, track_id=track_id, blob=blob, unmeasured=unmeasured))
        for c in association.unmatched_blobs:
            j = blob_cols[c]
            counts = TrackCounts(confirmed=self.lifecycle.birth_hits <= 1)
            track_id = None
            if counts.confirmed:
                track_id, self._next_id = self._next_id, self._next_id + 1
            tracks.append(_Track(state=start_track(stamp_s, z[j], R[j], blobs[j].box_xywh_px[2:], self.params.kalman),
                                 counts=counts, track_id=track_id, blob=blobs[j]))
        self._tracks = tuple(tracks)
        return self._report(stamp_s, blobs, foreground_fraction)

    def _on_ground(self, blobs: tuple[Blob, ...]) -> tuple[tuple[Blob, ...], npt.NDArray[np.float64],
                                                           npt.NDArray[np.float64]]:
        """The blobs whose foot point is below the horizon, their ground points (B, 2) and covariances (B, 2, 2)."""
        feet = np.array([b.foot_px for b in blobs], dtype=np.float64).reshape(-1, 2)
        xy, valid = self.ground.image_to_ground(feet)
        R = measurement_covariance(self.ground.jacobian_ground_image(feet[valid]), self.params.kalman.foot_noise_px)
        return tuple(b for b, ok in zip(blobs, valid) if ok), xy[valid], R

    def _predicted_box(self, state: GroundTrackState) -> tuple[float, float, float, float]:
        (u, v), = self.ground.ground_to_image(state.x[None, :2])[0]
        w, h = state.size_px
        return (float(u - 0.5 * w), float(v - h), float(w), float(h))

    def _report(self, stamp_s: float, blobs: tuple[Blob, ...], foreground_fraction: float) -> TrackerOutput:
        confirmed = [t for t in self._tracks if t.track_id is not None]
        kinematics = [TrackKinematics(track_id=t.track_id, xy_ground_m=t.state.xy_ground_m,
                                      v_ground_m_s=t.state.v_ground_m_s,
                                      still_velocity_cov_m2_s2=t.state.still_velocity_cov_m2_s2,
                                      aspect_ratio=None if t.blob is None else t.blob.aspect_ratio)
                      for t in confirmed]
        activities, alerts = self._activities.step(stamp_s, kinematics)
        reports = tuple(TrackReport(track_id=t.track_id,
                                    box_xywh_px=(tuple(float(c) for c in t.blob.box_xywh_px) if t.blob is not None
                                                 else self._predicted_box(t.state)),
                                    xy_ground_m=t.state.xy_ground_m, v_ground_m_s=t.state.v_ground_m_s,
                                    activity=activities[t.track_id], coasting_frames=t.unmeasured)
                        for t in confirmed)
        return TrackerOutput(stamp_s=stamp_s, tracks=reports, alerts=alerts, blobs=blobs,
                             foreground_fraction=foreground_fraction)

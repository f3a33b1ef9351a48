"""Per-track activity and the operator's alerts (paper 002, section 3.2.3 and Table 1).

Each confirmed track's activities at a frame, from its ground position and velocity (the Kalman filter's, which
the paper calls the smoothed measures) and its blob's shape:
  - running: speed above the top walking speed, 2.25 m/s (section 3.2);
  - stopped: the velocity is consistent with zero: v^T C^-1 v <= chi2_2(stopped_confidence), where C is the
    velocity covariance that the position noise alone gives a person standing still at this track's range (the
    filter's M, rigbench/algorithms/tracking/kalman.py), so a still person reads stopped with that probability.
    C is anisotropic (a pixel spans more ground in depth than across), so a walker across the view is told from
    a still person sooner than one walking away from the camera, as the measurements allow;
  - loitering: the track has existed for `loiter_time_s` and every position of the last `loiter_time_s` lies in
    a circle of radius `loiter_radius_m` (cv2.minEnclosingCircle);
  - in the area of interest: the ground point inside the configured polygon (cv2.pointPolygonTest);
  - fallen: the blob's aspect ratio (height / width) below `fallen_aspect_ratio` for `fallen_min_s`, while the
    track is slower than running;
  - walking otherwise. The track's activity is the most urgent that applies (Table 1's priority, `most_urgent`).

Alerts (section 3.2.3, step 4: "issue a signal to the user"): an Alert(stamp_s, track_id, activity) when a
track's activity becomes one of priority >= `alert_level`, once per episode of that activity. An episode of an
activity lasts while it applies, bridging interruptions shorter than `episode_gap_s` (a walker along the edge of
the area, a speed about the threshold), so one episode gives one alert.

Decisions:
- fallen_aspect_ratio = 1: a person standing (1.75 m x 0.5 m) reads 3.5, lying across the view 0.5 / 1.75 =
  1 / 3.5; their geometric mean is 1, a factor 3.5 of margin either way. Lying along the line of sight still
  reads tall (a known limit of the aspect ratio, not of the threshold). The speed condition keeps out a cyclist
  side on, whose box is about as wide as tall (the paper's runner-or-cyclist limit, section 3.3.1.1).
- While a track coasts (no blob), the fallen timer neither runs nor resets: there is no shape to judge.
- The classifier keeps per-track state (its position history for loitering, the fallen timer, the episodes) in
  plain records owned by the instance; `reset` clears them and a track absent from a step is forgotten.

numpy, scipy and cv2 only; nothing here reads ground truth.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np
import numpy.typing as npt
from scipy.stats import chi2

from rigbench.algorithms.types import WALKING_TOP_SPEED_M_S, Activity, most_urgent


class ActivityError(ValueError):
    """Activity parameters, areas or inputs the classifier cannot use."""


@dataclass(frozen=True, slots=True)
class ActivityParams:
    """The classifier's thresholds. `loiter_time_s` is the scenario's (the paper: "a long period of time")."""

    loiter_time_s: float
    # Radius a loiterer stays within: pacing about a spot or a bench, a few steps (our choice; the paper gives
    # none): 2 m, so 4 m across. A walker passing by covers more than the diameter within loiter_time_s only if
    # loiter_time_s > 2 loiter_radius_m / speed (2.9 s at 1.4 m/s): shorter loitering times read walkers as
    # loiterers.
    loiter_radius_m: float = 2.0
    running_speed_m_s: float = WALKING_TOP_SPEED_M_S  # paper 002, section 3.2
    # A person standing still reads stopped 99 % of the time (module docstring).
    stopped_confidence: float = 0.99
    fallen_aspect_ratio: float = 1.0  # module docstring
    # Lying for 1 s: a fall takes about a second; crouching or bending keeps the box taller than wide.
    fallen_min_s: float = 1.0
    # The operator is signalled from running up: the paper's four signals (section 3.2.3: area of interest,
    # above walking speed, loitering, falling) are Table 1's levels 2 to 5.
    alert_level: Activity = Activity.RUNNING
    # Interruptions shorter than this do not end an episode: a second, several frames of a speed or a position
    # jittering about a threshold.
    episode_gap_s: float = 1.0

    def __post_init__(self) -> None:
        for name in ("loiter_time_s", "loiter_radius_m", "running_speed_m_s", "fallen_aspect_ratio"):
            if not getattr(self, name) > 0:
                raise ActivityError(f"{name} must be > 0, got {getattr(self, name)}")
        if not 0 < self.stopped_confidence < 1:
            raise ActivityError(f"stopped_confidence must be in (0, 1), got {self.stopped_confidence}")
        if not self.fallen_min_s >= 0 or not self.episode_gap_s >= 0:
            raise ActivityError(f"fallen_min_s and episode_gap_s must be >= 0, got {self.fallen_min_s}, "
                                f"{self.episode_gap_s}")
        if not isinstance(self.alert_level, Activity):
            raise ActivityError(f"alert_level must be an Activity ({[a.value for a in Activity]}), got "
                                f"{self.alert_level!r}; use Activity.parse for a name")


@dataclass(frozen=True, slots=True)
class Alert:
    """The operator's signal: at `stamp_s`, track `track_id` began `activity`."""

    stamp_s: float
    track_id: int
    activity: Activity


@dataclass(frozen=True, slots=True, eq=False)
class TrackKinematics:
    """What the classifier reads of one confirmed track at one frame."""

    track_id: int
    xy_ground_m: npt.NDArray[np.float64]  # (2,) filtered position on the ground
    v_ground_m_s: npt.NDArray[np.float64]  # (2,) filtered velocity
    still_velocity_cov_m2_s2: npt.NDArray[np.float64]  # (2, 2) velocity noise of a still person at this track
    aspect_ratio: float | None  # height / width of this frame's blob; None while the track coasts


@dataclass(frozen=True, slots=True, eq=False)
class AreaOfInterest:
    """A polygon on the ground plane: (K, 2) vertices in metres, K >= 3, in order (either orientation)."""

    vertices_xy_m: npt.NDArray[np.float64]

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices_xy_m, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3 or not np.all(np.isfinite(v)):
            raise ActivityError(f"area_of_interest vertices_xy_m must be finite (K, 2) with K >= 3, got shape "
                                f"{v.shape}")
        if abs(cv2.contourArea(v.astype(np.float32))) <= 0:
            raise ActivityError("area_of_interest vertices_xy_m enclose no area (collinear or repeated vertices)")
        object.__setattr__(self, "vertices_xy_m", v)
        v.setflags(write=False)

    def contains(self, xy_ground_m: npt.ArrayLike) -> bool:
        """True inside or on the boundary."""
        x, y = np.asarray(xy_ground_m, dtype=np.float64)
        return cv2.pointPolygonTest(self.vertices_xy_m.astype(np.float32).reshape(-1, 1, 2),
                                    (float(x), float(y)), False) >= 0


@dataclass(slots=True)
class _Episode:
    last_s: float  # the last frame the activity applied
    alerted: bool = False


@dataclass(slots=True)
class _TrackRecord:
    first_s: float
    history: deque[tuple[float, float, float]] = field(default_factory=deque)  # (stamp_s, x_m, y_m)
    low_aspect_since_s: float | None = None
    episodes: dict[Activity, _Episode] = field(default_factory=dict)


class ActivityClassifier:
    """Table 1's classes per confirmed track, and the alerts, frame by frame."""

    def __init__(self, params: ActivityParams, area_of_interest: AreaOfInterest | None = None) -> None:
        self.params = params
        self.area_of_interest = area_of_interest
        self._stopped_chi2 = float(chi2.ppf(params.stopped_confidence, df=2))
        self.reset()

    def reset(self) -> None:
        self._records: dict[int, _TrackRecord] = {}
        self._stamp_s: float | None = None

    def step(self, stamp_s: float, tracks: Sequence[TrackKinematics]) -> tuple[dict[int, Activity],
                                                                                tuple[Alert, ...]]:
        """Each track's activity at `stamp_s` and the alerts the frame raises (in track order).

        Raises:
          ActivityError: a stamp earlier than the previous step's, or a track id given twice.
        """
        if self._stamp_s is not None and stamp_s < self._stamp_s:
            raise ActivityError(f"stamp_s {stamp_s} is before the previous step's {self._stamp_s}")
        ids = [t.track_id for t in tracks]
        if len(set(ids)) != len(ids):
            raise ActivityError(f"track ids must be unique in a step, got {ids}")
        self._stamp_s = stamp_s
        present = set(ids)
        self._records = {i: r for i, r in self._records.items() if i in present}
        activities: dict[int, Activity] = {}
        alerts: list[Alert] = []
        for track in tracks:
            record = self._records.setdefault(track.track_id, _TrackRecord(first_s=stamp_s))
            applying = self._applying(stamp_s, track, record)
            activity = most_urgent(applying)
            activities[track.track_id] = activity
            if self._episode_alert(stamp_s, applying | {activity}, activity, record):
                alerts.append(Alert(stamp_s=stamp_s, track_id=track.track_id, activity=activity))
        return activities, tuple(alerts)

    def _applying(self, stamp_s: float, track: TrackKinematics, record: _TrackRecord) -> set[Activity]:
        p = self.params
        speed = float(np.hypot(*track.v_ground_m_s))
        applying: set[Activity] = set()
        if speed > p.running_speed_m_s:
            applying.add(Activity.RUNNING)
        elif self._consistent_with_zero(track.v_ground_m_s, track.still_velocity_cov_m2_s2):
            applying.add(Activity.STOPPED)
        x, y = (float(c) for c in track.xy_ground_m)
        record.history.append((stamp_s, x, y))
        while record.history[0][0] < stamp_s - p.loiter_time_s:
            record.history.popleft()
        if stamp_s - record.first_s >= p.loiter_time_s:
            points = np.array([(hx, hy) for _, hx, hy in record.history], dtype=np.float32)
            _, radius = cv2.minEnclosingCircle(points)
            if radius <= p.loiter_radius_m:
                applying.add(Activity.LOITERING)
        if self.area_of_interest is not None and self.area_of_interest.contains((x, y)):
            applying.add(Activity.IN_AREA_OF_INTEREST)
        if track.aspect_ratio is not None:
            if track.aspect_ratio >= p.fallen_aspect_ratio:
                record.low_aspect_since_s = None
            elif record.low_aspect_since_s is None:
                record.low_aspect_since_s = stamp_s
        if (record.low_aspect_since_s is not None and stamp_s - record.low_aspect_since_s >= p.fallen_min_s
                and speed <= p.running_speed_m_s):
            applying.add(Activity.FALLEN)
        return applying

    def _consistent_with_zero(self, v: npt.NDArray[np.float64], C: npt.NDArray[np.float64]) -> bool:
        # a tiny floor keeps C invertible at a track's first frame, when a still person's velocity is exactly 0
        C = np.asarray(C, dtype=np.float64) + 1e-12 * np.eye(2)
        return float(v @ np.linalg.solve(C, v)) <= self._stopped_chi2

    def _episode_alert(self, stamp_s: float, applying: Iterable[Activity], activity: Activity,
                       record: _TrackRecord) -> bool:
        """Extends or opens the episodes of the applying activities; True when `activity` needs an alert."""
        gap = self.params.episode_gap_s
        record.episodes = {a: e for a, e in record.episodes.items() if stamp_s - e.last_s <= gap}
        for a in applying:
            episode = record.episodes.setdefault(a, _Episode(last_s=stamp_s))
            episode.last_s = stamp_s
        episode = record.episodes[activity]
        if activity.priority >= self.params.alert_level.priority and not episode.alerted:
            episode.alerted = True
            return True
        return False

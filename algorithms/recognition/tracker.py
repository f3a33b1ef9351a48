"""Paper 003, section II-D.2 (../shared/papers/003_*.txt): Kalman tracks of static objects in the odometry frame,
and the angular displacement between two views of a tracked object (eq. 3).

Per frame (`MultiObjectTracker.update`):
  1. Every cluster centroid (robot base frame: x forward, y left) is moved to the odometry frame with the frame's
     odometry pose. Only x and y are kept: the robot, its odometry and the aspect graph are planar.
  2. Every track is predicted to the frame's stamp. Objects are static (the paper's first assumption), so the
     prediction keeps the position and only adds process noise, process_sigma_m_per_sqrt_s**2 per second of
     elapsed time: odometry drifts while a track is unseen, and a long-unseen track widens accordingly.
  3. Gating: a centroid may join a track only if it lies within gate_m (Euclidean, metres) of the track's current
     estimate. The paper compares with the track's last observation; the filtered estimate is the same point less
     the segmentation noise. The gate is Euclidean, not Mahalanobis, on purpose: it is the paper's second
     assumption (objects at least a minimum distance apart), and it keeps the paper's failure modes: two objects
     closer than the gate share a track (its person next to the fan, section III), and an object unseen for so
     long that odometry drift moved it by more than the gate opens a second track (its 'Chair4W').
  4. One-to-one assignment of the frame's centroids to tracks (scipy.optimize.linear_sum_assignment on the
     distances): one cluster never updates two tracks, one track takes at most one cluster per frame.
  5. A matched track gets a Kalman update (measurement = the centroid, noise measurement_sigma_m per axis); an
     unmatched centroid opens a new track at the centroid, with the measurement covariance.
Every observation is kept in its track's history (stamp, robot pose, centroid, the caller's opaque key), from
which `angular_displacements` gives the paper's delta_{k-1,k}.

Track ids count up from 0 in order of creation; within one frame new tracks are numbered in the order of the
centroids, so the same input always gives the same ids.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import linear_sum_assignment

from rigbench.algorithms.types import Pose2D

# A cost for pairs outside the gate: any assignment with fewer gated-out pairs costs less than one with more, so
# linear_sum_assignment first maximises the number of valid matches, then minimises their total distance.
_OUTSIDE_GATE_COST = 1e9


@dataclass(frozen=True, slots=True)
class TrackerParams:
    gate_m: float = 0.5  # a centroid joins a track only within this distance of its estimate, metres
    measurement_sigma_m: float = 0.05  # centroid noise per axis (segmentation, sync delays), metres
    # Random-walk process noise per axis: variance grows by sigma**2 per second. Small (objects are static) but
    # non-zero so that a track unseen for long widens (odometry drift); 2 mm/sqrt(s) is 6 cm after 15 min.
    process_sigma_m_per_sqrt_s: float = 0.002

    def __post_init__(self) -> None:
        if not self.gate_m > 0 or not self.measurement_sigma_m > 0 or not self.process_sigma_m_per_sqrt_s >= 0:
            raise ValueError(f"tracker parameters must be positive (process noise may be 0): {self}")


@dataclass(frozen=True, slots=True, eq=False)
class TrackObservation:
    """One observation of a tracked object: what eq. 3 and the HMM need from it."""

    stamp_s: float
    robot_pose: Pose2D  # odometry frame
    centroid_odom_m: npt.NDArray[np.float64]  # (2,) the cluster centroid in the odometry frame
    key: Hashable  # the caller's handle on the observation (e.g. frame index and cluster index)


@dataclass(frozen=True, slots=True, eq=False)
class Track:
    """A snapshot of one track: its Kalman estimate at the tracker's latest stamp and its full history."""

    id: int
    position_odom_m: npt.NDArray[np.float64]  # (2,)
    covariance_m2: npt.NDArray[np.float64]  # (2, 2), predicted to the tracker's latest stamp
    observations: tuple[TrackObservation, ...]

    @property
    def robot_xy_odom_m(self) -> npt.NDArray[np.float64]:
        """(k, 2) robot positions at the track's observations, odometry frame."""
        return np.array([(o.robot_pose.x_m, o.robot_pose.y_m) for o in self.observations], np.float64).reshape(-1, 2)

    @property
    def keys(self) -> tuple[Hashable, ...]:
        return tuple(o.key for o in self.observations)

    def angular_displacements_rad(self) -> npt.NDArray[np.float64]:
        """(k-1,) eq. 3 between consecutive observations, about the track's final position estimate."""
        return angular_displacements(self.robot_xy_odom_m, self.position_odom_m)


class _KalmanTrack:
    """The mutable filter behind one track: constant position, identity measurement model."""

    __slots__ = ("id", "x", "P", "observations")

    def __init__(self, track_id: int, centroid_odom_m: npt.NDArray[np.float64], R: npt.NDArray[np.float64]) -> None:
        self.id = track_id
        self.x = centroid_odom_m.copy()
        self.P = R.copy()  # the first measurement is all the track knows
        self.observations: list[TrackObservation] = []

    def predict(self, dt_s: float, q_m2_per_s: float) -> None:
        self.P = self.P + (q_m2_per_s * dt_s) * np.eye(2)

    def correct(self, z_odom_m: npt.NDArray[np.float64], R: npt.NDArray[np.float64]) -> None:
        S = self.P + R
        K = np.linalg.solve(S.T, self.P.T).T  # P S^-1 (S symmetric positive definite)
        self.x = self.x + K @ (z_odom_m - self.x)
        I_K = np.eye(2) - K
        # Joseph form: stays symmetric positive definite however many updates a track gets
        self.P = I_K @ self.P @ I_K.T + K @ R @ K.T

    def snapshot(self) -> Track:
        x, P = self.x.copy(), self.P.copy()
        x.setflags(write=False)
        P.setflags(write=False)
        return Track(self.id, x, P, tuple(self.observations))


def base_to_odom(pose: Pose2D, points_base_m: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """(K, 2) odometry-frame x, y of points given in the robot base frame as (K, 2) or (K, 3) (z is dropped)."""
    p = np.asarray(points_base_m, np.float64)
    if p.ndim != 2 or p.shape[1] not in (2, 3):
        raise ValueError(f"centroids must be (K, 2) or (K, 3), got shape {p.shape}")
    c, s = np.cos(pose.theta_rad), np.sin(pose.theta_rad)
    R_odom_base = np.array([[c, -s], [s, c]])
    return p[:, :2] @ R_odom_base.T + np.array([pose.x_m, pose.y_m])


class MultiObjectTracker:
    """The paper's multi-tracker: one Kalman filter per static object, in the odometry frame."""

    def __init__(self, params: TrackerParams | None = None) -> None:
        self.params = params or TrackerParams()
        self._R = self.params.measurement_sigma_m**2 * np.eye(2)
        self._q_m2_per_s = self.params.process_sigma_m_per_sqrt_s**2
        self._tracks: list[_KalmanTrack] = []
        self._stamp_s: float | None = None

    @property
    def tracks(self) -> tuple[Track, ...]:
        """Every track opened so far, in id order (ids are 0, 1, 2, ... in order of creation)."""
        return tuple(t.snapshot() for t in self._tracks)

    def track(self, track_id: int) -> Track:
        return self._tracks[track_id].snapshot()

    def update(self, stamp_s: float, pose: Pose2D, centroids_base: npt.ArrayLike,
               keys: Sequence[Hashable] | None = None) -> list[int]:
        """Feed one frame: its stamp, the robot's odometry pose, its clusters' centroids in the base frame ((K, 2)
        or (K, 3); K may be 0) and one opaque key per centroid (default: the centroid's index in the frame).
        Returns the track id of each centroid. Stamps must not decrease."""
        if self._stamp_s is not None and stamp_s < self._stamp_s:
            raise ValueError(f"stamps must not decrease: {stamp_s} after {self._stamp_s}")
        centroids = np.asarray(centroids_base, np.float64)
        if centroids.size == 0:
            centroids = np.zeros((0, 2))
        z_odom_m = base_to_odom(pose, centroids)
        keys = tuple(range(len(z_odom_m))) if keys is None else tuple(keys)
        if len(keys) != len(z_odom_m):
            raise ValueError(f"{len(keys)} keys for {len(z_odom_m)} centroids")

        dt_s = 0.0 if self._stamp_s is None else stamp_s - self._stamp_s
        for t in self._tracks:
            t.predict(dt_s, self._q_m2_per_s)
        self._stamp_s = stamp_s

        track_of = self._assign(z_odom_m)
        ids: list[int] = []
        for k, z in enumerate(z_odom_m):
            if (j := track_of.get(k)) is None:
                t = _KalmanTrack(len(self._tracks), z, self._R)
                self._tracks.append(t)
            else:
                t = self._tracks[j]
                t.correct(z, self._R)
            t.observations.append(TrackObservation(stamp_s, pose, _read_only(z), keys[k]))
            ids.append(t.id)
        return ids

    def _assign(self, z_odom_m: npt.NDArray[np.float64]) -> dict[int, int]:
        """{centroid index: track index} for the one-to-one matches within the gate (against the tracks that
        existed before this frame)."""
        if not len(z_odom_m) or not self._tracks:
            return {}
        x = np.array([t.x for t in self._tracks])
        distance_m = np.linalg.norm(z_odom_m[:, None, :] - x[None, :, :], axis=2)  # (K, n_tracks)
        inside = distance_m <= self.params.gate_m
        rows, cols = linear_sum_assignment(np.where(inside, distance_m, _OUTSIDE_GATE_COST))
        return {int(r): int(c) for r, c in zip(rows, cols) if inside[r, c]}


def _read_only(a: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    a = a.copy()
    a.setflags(write=False)
    return a


def wrap_rad(angle_rad: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(angle_rad, np.float64), 2 * np.pi)


def bearings_rad(robot_xy: npt.ArrayLike, object_xy: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """(k,) bearing of each robot position seen from the object, atan2(p_robot - p_obj), in (-pi, pi]."""
    d = np.asarray(robot_xy, np.float64).reshape(-1, 2) - np.asarray(object_xy, np.float64).reshape(2)
    return wrap_rad(np.arctan2(d[:, 1], d[:, 0]))


def angular_displacements(robot_xy: npt.ArrayLike, object_xy: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """(k-1,) eq. 3: delta_{k-1,k} = bearing(p_{k-1}) - bearing(p_k), wrapped to (-pi, pi].

    The paper writes atan(p_{k-1} - p_obj): the bearing of the robot seen from the object, i.e. the polar angle of
    the robot in the object-centred frame of the aspect graph (section II-C.2), hence atan2 here. With the sign of
    eq. 3, a robot circling the object counter-clockwise gives negative displacements. p_obj should be the track's
    final position estimate (as `Track.angular_displacements_rad` does): the paper's history is re-read with the
    refined position, and an early estimate biases every bearing taken close to the object.
    """
    return wrap_rad(-np.diff(bearings_rad(robot_xy, object_xy)))

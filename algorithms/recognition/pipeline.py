"""The recognition node: paper 003's stages in order, frame by frame (its Fig. 1).

Per RGB-D frame: segmentation (floor calibrated once on the first frame where it is found, paper II-B step 0), one
VFH per cluster, the K nearest database views with eq. 1 and their probabilities (eq. 2 made a likelihood), the
cluster's centroid into the odometry frame and the multi-object tracker. Per track, on demand, the three answers the
paper compares: `mono` (each observation alone: its nearest view), `multi` (eq. 2 averaged over the sequence, no
odometry) and `multi_odom` (the HMM with eq. 3's displacements, Viterbi). A real robot's log feeds it the same way:
depth frames, their intrinsics, the depth camera's mounting and the odometry pose at the frame's time.

The sensor position, not the base's, is what eq. 3 takes as the robot's position: the bearing around an object is
the bearing of the camera that sees it (they differ by the mounting offset).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.recognition import hmm, knn
from rigbench.algorithms.recognition.database import ViewDatabase
from rigbench.algorithms.recognition.segmentation import (
    SegmentationError,
    SegmentationParams,
    Segmenter,
    calibrate_floor,
)
from rigbench.algorithms.recognition.tracker import MultiObjectTracker, TrackerParams, angular_displacements
from rigbench.algorithms.recognition.types import Cluster, FloorPlane
from rigbench.algorithms.recognition.vfh import vfh
from rigbench.algorithms.types import CameraCalibration, Frame, Pose2D

# Bumped when the segmentation or the descriptor changes what a database holds (the database key hashes it, and
# the source of the modules the database comes from: scenarios/families/recognition/keys.py).
PIPELINE_VERSION = 2
METHODS = ("mono", "multi", "multi_odom")


def segmentation_params() -> SegmentationParams:
    """The segmentation every database and every run of this version uses."""
    return SegmentationParams()


@dataclass(frozen=True, slots=True)
class RecognitionParams:
    """k_neighbours: K of eq. 6 (the single view takes the first). epsilon_1, epsilon_2: eq. 5 and eq. 6.
    likelihood_floor: eq. 2 as a likelihood, clip(1 - d / d_max, floor, 1) (algorithms/recognition/knn.py says why).
    normaliser: the d_max of eq. 2. "database" is the paper's, the largest distance between two database views;
      measured on the twenty objects it is about 1000 times the distance of a 10th nearest view (243,000 against
      230), so 1 - d / d_max is within 0.1 % of 1 for every neighbour and the K likelihoods are uniform: only which
      views are neighbours counts. "neighbours" (the default) takes twice the K-th neighbour's distance, so the
      nearest view is up to twice as likely as the K-th: the ranking among the K counts too.
    gate_m: the tracker's association distance."""

    k_neighbours: int = 10
    epsilon_1: float = 1e-3
    epsilon_2: float = 1e-4
    likelihood_floor: float = 1e-3
    normaliser: str = "neighbours"
    gate_m: float = 0.5
    segmentation: SegmentationParams = field(default_factory=segmentation_params)

    def hmm_params(self) -> hmm.HmmParams:
        return hmm.HmmParams(epsilon_1=self.epsilon_1, epsilon_2=self.epsilon_2, k_neighbours=self.k_neighbours)


@dataclass(frozen=True, slots=True, eq=False)
class ViewObservation:
    """One cluster of one frame: its descriptor, its K nearest database states, and the track it joined."""

    stamp_s: float
    frame_index: int
    track_id: int
    histogram: npt.NDArray[np.float32]  # (308,)
    neighbours: npt.NDArray[np.int64]  # (K,) database states (object * n_view + view), nearest first
    distances: npt.NDArray[np.float64]  # (K,) eq. 1
    probabilities: npt.NDArray[np.float64]  # (K,) eq. 2 made a likelihood, normalised over the K
    robot_pose: Pose2D  # the odometry pose at the frame
    sensor_xy_odom: npt.NDArray[np.float64]  # (2,) where the camera was, odometry frame
    centroid_xy_odom: npt.NDArray[np.float64]  # (2,)
    cluster: Cluster


@dataclass(frozen=True, slots=True, eq=False)
class RecognitionOutput:
    """What the node reports for one frame."""

    stamp_s: float
    frame_index: int
    observations: tuple[ViewObservation, ...]
    track_xy_odom: Mapping[int, npt.NDArray[np.float64]]  # every track's current position estimate
    floor: FloorPlane | None
    timing_ms: Mapping[str, float]


@dataclass(frozen=True, slots=True)
class Decision:
    """One method's answer for a track: per observation the object and the view (database indices)."""

    method: str
    objects: tuple[int, ...]
    views: tuple[int, ...]

    @property
    def object(self) -> int:
        """The track's object: the last observation's (mono: the most frequent, ties to the lowest index)."""
        if self.method == "mono":
            counts = np.bincount(np.asarray(self.objects))
            return int(np.argmax(counts))
        return self.objects[-1]


def decide(observations: Sequence[ViewObservation], track_xy_odom: npt.ArrayLike, database: ViewDatabase,
           params: RecognitionParams, method: str) -> Decision:
    """The `method`'s answer (METHODS) for a track's observations, in order."""
    if not observations:
        raise ValueError("a decision needs at least one observation")
    seq = [(o.neighbours, o.probabilities) for o in observations]
    if method == "mono":
        result = hmm.mono(seq, database.n_obj, database.n_view)
    elif method == "multi":
        result = hmm.multi(seq, database.n_obj, database.n_view, params.hmm_params())
    elif method == "multi_odom":
        sensor_xy = np.array([o.sensor_xy_odom for o in observations])
        deltas = angular_displacements(sensor_xy, np.asarray(track_xy_odom, np.float64))
        result = hmm.decode(seq, deltas, database.n_obj, database.bearings_rad, params.hmm_params())
    else:
        raise ValueError(f"unknown method {method!r}; known: {', '.join(METHODS)}")
    return Decision(method, tuple(int(o) for o in result.objects), tuple(int(v) for v in result.views))


class RecognitionPipeline:
    """Frames and odometry in, observations and tracks out (see the module docstring)."""

    def __init__(self, database: ViewDatabase, calibration: CameraCalibration,
                 params: RecognitionParams = RecognitionParams()) -> None:
        if params.normaliser not in ("neighbours", "database"):
            raise ValueError(f"normaliser must be 'neighbours' or 'database', got {params.normaliser!r}")
        if params.k_neighbours > int(database.valid.sum()):
            raise ValueError(f"K = {params.k_neighbours} exceeds the database's {int(database.valid.sum())} views")
        self.database = database
        self.calibration = calibration
        self.params = params
        self._histograms, self._states = database.flat()
        self._d_max = knn.d_max_of(self._histograms)
        self.floor: FloorPlane | None = None
        self._segmenter: Segmenter | None = None
        self.tracker = MultiObjectTracker(TrackerParams(gate_m=params.gate_m))
        self.observations: dict[int, list[ViewObservation]] = {}
        self.calibration_failures = 0

    def _calibrate(self, frame: Frame) -> bool:
        try:
            self.floor = calibrate_floor(frame.depth_m, frame.intrinsics, self.calibration.T_base_camera,
                                         self.params.segmentation)
        except SegmentationError:
            self.calibration_failures += 1
            return False
        self._segmenter = Segmenter(frame.intrinsics, self.calibration.T_base_camera, self.floor,
                                    self.params.segmentation)
        return True

    def recognise(self, histogram: npt.NDArray[np.float32]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(states, distances, probabilities) of the K nearest database views of one descriptor."""
        idx, dist = knn.knn(histogram, self._histograms, self.params.k_neighbours)
        d_max = self._d_max if self.params.normaliser == "database" else 2.0 * max(float(dist[-1]), 1e-12)
        probs = knn.view_likelihoods(dist, d_max, floor=self.params.likelihood_floor)
        return self._states[idx], np.asarray(dist, np.float64), np.asarray(probs, np.float64)

    def step(self, frame: Frame, pose: Pose2D) -> RecognitionOutput:
        """One depth frame and the odometry pose at its time."""
        if frame.depth_m is None:
            raise ValueError(f"camera {frame.camera!r} delivers no depth")
        timing: dict[str, float] = {}
        if self._segmenter is None and not self._calibrate(frame):
            return RecognitionOutput(frame.stamp_s, frame.index, (), {}, None, timing)
        t0 = time.perf_counter()
        clusters = self._segmenter.segment(frame.depth_m)
        t1 = time.perf_counter()
        timing["segmentation"] = 1e3 * (t1 - t0)
        described = []
        for cluster in clusters:
            histogram = vfh(cluster.points_cam, cluster.normals_cam)
            described.append((cluster, histogram, *self.recognise(histogram)))
        t2 = time.perf_counter()
        timing["descriptor_knn"] = 1e3 * (t2 - t1)
        T_odom_base = pose.as_matrix()
        sensor_xy = (T_odom_base @ self.calibration.T_base_camera)[:2, 3].copy()
        centroids_base = np.array([c.centroid_base_m[:2] for c in clusters]).reshape(-1, 2)
        centroids_odom = (centroids_base @ T_odom_base[:2, :2].T + T_odom_base[:2, 3]).reshape(-1, 2)
        track_ids = self.tracker.update(frame.stamp_s, pose, centroids_base, list(range(len(clusters))))
        out = []
        for (cluster, histogram, states, dist, probs), track, xy in zip(described, track_ids, centroids_odom):
            obs = ViewObservation(frame.stamp_s, frame.index, int(track), histogram, states, dist, probs, pose,
                                  sensor_xy, xy, cluster)
            self.observations.setdefault(int(track), []).append(obs)
            out.append(obs)
        timing["tracking"] = 1e3 * (time.perf_counter() - t2)
        positions = {t.id: np.asarray(t.position_odom_m, np.float64).copy() for t in self.tracker.tracks}
        # The per-track answers are decoded on demand (`decision`): decoding every observed track at every frame
        # would cost a Viterbi pass over the whole track per frame, for a result only a recording shows.
        return RecognitionOutput(frame.stamp_s, frame.index, tuple(out), positions, self.floor, timing)

    def decision(self, track_id: int, method: str = "multi_odom", n: int | None = None) -> Decision:
        """A method's answer for a track from its first `n` observations (all by default)."""
        track = next(t for t in self.tracker.tracks if t.id == track_id)
        observations = self.observations[track_id][:n]
        return decide(observations, track.position_odom_m, self.database, self.params, method)

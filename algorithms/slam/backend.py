"""The SLAM back end of paper 004 (sections III-B and III-C), fed tick by tick: keyframes, loop closures, relaxation.

Per tick, from what a robot has: the odometry pose, the grey images of the loop-closure cameras when they are due
(None otherwise), and a callback that returns the current local free-space map (built by free_space.py; called only
when a vertex is created, since it is costly).
- A new vertex "when the distance traveled from the previous position is greater than some threshold beta (using the
  internal odometry), or when the dissimilarity between consecutive images is above a threshold alpha": the path
  length integrated over every odometry tick since the last vertex, and the EMD between the current images'
  signature and the last vertex's; the first frame makes vertex 0. No frame, no vertex.
- An odometry edge joins consecutive vertices (pose_graph.py), its sigmas grow with the path and the turn between
  them.
- Each vertex's signature goes to the loop-closure detector (loop_closure.py); an accepted closure is measured:
  ICP of the two local maps for a pass in the same direction, the mean horizontal flow between opposite cameras for
  an opposite pass (alignment.py); then the graph is relaxed.

Frames: the map frame is the odometry frame, vertex 0 at its odometry pose. `SlamOutput.poses` holds the poses of
the last relaxation, and for the vertices added since, the last relaxed vertex's pose composed with the odometry
from it. Never relaxed (loop closure off, or no closure yet), the poses are the keyframes' odometry poses, exactly.

The loop-closure cameras arrive as a tuple of images in counter-clockwise order of their mounting yaw, evenly
spaced round the robot, the forward one first: (front,), (front, back), or the four-corner rig (45, 135, 225, 315
deg). Camera k's opposite is then camera k + n/2; a rig with an odd count has no opposite pairs, so only
same-direction closures (the main diagonal) can be accepted: a front-only camera sees another scene on an opposite
pass, and an anti-diagonal match there could only be a coincidence.

Decisions (the paper is silent on them):
- beta = 0.15 m: the paper's autonomous run made 2,500 keyframes in about 20 minutes (Fig. 6), 0.15 m apart at the
  0.3 m/s of an exploring Pioneer; the 7-vertex window of a closure then spans about a metre, a desk's length.
- alpha = the retrieval threshold (8 grey levels): a new vertex as soon as the view no longer looks like the last
  vertex's place (turning in place, a door opening), so that no place goes unrecorded between two vertices.
- Verification before a closure enters the graph (`verify_closures`, ours, off by default). A detected closure whose
  metric check contradicts it is refused: ICP that ran and found the two contours disagree (fitness refusal), or an
  opposite pass where no camera pair tracks (LK finds none of the earlier image's corners in the current one). Without
  it, 7 of the 8 closures kept unmeasured in those two cases in nav/goal_pairs (seed 0) joined places 0.75 - 4.6 m
  apart or at the wrong heading, and 2 of 2 in slam/manual_loop. A check that could not run (too few contour points:
  the near floor camera in open floor sees no obstacle; a slide unobservable along a corridor) measures nothing, so
  the closure is kept with loose sigmas (source "appearance": relative identity, 0.15 m = beta and 10 deg = an eighth
  of the 80 deg field of view that still looks alike), as every closure is with verification off (the paper's method:
  the 7 x 7 check accepts the place, the Cauchy kernel of the loop edges bounds the harm of a wrong one). Measured
  (2026-12-24, seed 0 unless said): closure precision rises (slam/manual_loop 0.83 to 0.85; nav/goal_pairs 0.62 to
  1.0), but ATE does not fall (manual_loop 5.3 to 5.8 cm; goal_pairs, closed loop, 0.12 to 0.23 m, and seed 1 0.06 to
  0.36 m, where the one closure the robot's new path made was wrong) and navigation did worse (goal_pairs seed 0: 4
  collisions and 81 give-ups against 0 and 2; seed 1: 2 goals reached against 4). A closed loop's runs part ways at
  the first closure refused, so two seeds do not settle it; it stays off until they do.
- A gate against the graph (`loop_gate_chi2`, with verification on; off by default): the closure's measurement against
  the graph's current estimate of that relative pose, whose covariance (pose_graph.py, from the joint marginal) says
  how far the odometry may have drifted since; a squared Mahalanobis distance over a chi-square quantile is refused.
  Measured at 16.27 (3 degrees of freedom, 0.999): it refused every closure of slam/manual_loop (seed 0) that joined
  the mirrored desk row 2.8 - 4.9 m away (9 of 63) and none of the 52 right ones, but in nav/goal_pairs (seed 1) also
  five right closures in a row after a 27 m excursion. The odometry sigmas grow as a random walk (sqrt of the path)
  while the wheels' scale errors make the heading drift grow with the path itself, so far from the last closure the
  marginals understate the drift. The Cauchy kernel of the loop edges bounds what a wrong closure does instead.
- The price of verification is counted: the scorer reports how many refused closures were true revisits.
- Opposite passes: relative position (0, 0) with beta's sigma (the appearance says "same place" only to within a
  keyframe spacing), heading 180 deg + the flow's angle with a 2 deg sigma (LK's sub-pixel mean over ~100 tracks at
  fx ~ 95 px of the stored images is far finer; the sigma covers the parallax of nearby objects that the
  "rotation only" reading of the mean flow ignores). ICP edges: 2 cm and 1 deg (two cells of the 1 cm grid, and
  the yaw over a 1 m contour such a shift implies).
- The images a vertex keeps for the flow are downscaled by 0.5 (INTER_AREA): 160 x 120 keeps enough texture for
  LK (alignment.py) at a quarter of the memory, 2 x 19 kB a vertex, 96 MB for 2,500 vertices of a two-camera rig.
  A back end that can never use them (loop closure off, or no opposite camera pairs) keeps none.

numpy, OpenCV, Open3D and GTSAM through the stage modules; no simulator, no ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.slam.alignment import (
    AlignmentParams,
    FlowParams,
    align_local_maps,
    mean_horizontal_flow,
)
from rigbench.algorithms.slam.loop_closure import LoopCandidate, LoopClosureDetector, LoopClosureParams
from rigbench.algorithms.slam.pose_graph import Edge, OdometryNoise, PoseGraph, PoseGraphParams, Sigmas
from rigbench.algorithms.slam.signature import DEFAULT_BINS, emd_gl, place_signature
from rigbench.algorithms.slam.types import (
    LocalMap,
    LoopClosure,
    RejectedClosure,
    SlamInputError,
    SlamOutput,
    Vertex,
)
from rigbench.algorithms.types import Pose2D

_LOOP = LoopClosureParams()
_NOISE = OdometryNoise()
_ALIGN = AlignmentParams()


@dataclass(frozen=True, slots=True)
class SlamParams:
    """Every parameter of the back end, flat (numbers and flags, as a scenario file gives them); the stage modules
    document the defaults they share (loop_closure.py, pose_graph.py, alignment.py), this module the others."""

    beta_m: float = 0.15  # path length for a new vertex
    alpha_gl: float = _LOOP.retrieval_max_gl  # signature EMD (grey levels) to the last vertex for a new vertex
    loop_closure: bool = True  # False: the odometry-only baseline of Fig. 5
    bins: int = DEFAULT_BINS
    retrieval_max_gl: float = _LOOP.retrieval_max_gl
    diagonal_max_gl: float = _LOOP.diagonal_max_gl
    min_gap: int = _LOOP.min_gap
    cooldown: int = _LOOP.cooldown
    odom_sigma_xy_per_m: float = _NOISE.sigma_xy_per_m
    odom_sigma_theta_deg_per_m: float = math.degrees(_NOISE.sigma_theta_per_m)
    odom_sigma_theta_per_rad: float = _NOISE.sigma_theta_per_rad
    cauchy_k: float = PoseGraphParams().cauchy_k
    icp_sigma_xy_m: float = 0.02
    icp_sigma_theta_deg: float = 1.0
    flow_sigma_xy_m: float = 0.15  # beta's default
    flow_sigma_theta_deg: float = 2.0
    appearance_sigma_xy_m: float = 0.15  # beta's default
    appearance_sigma_theta_deg: float = 10.0
    icp_coarse_gate_m: float = _ALIGN.coarse_gate_m
    icp_fine_gate_m: float = _ALIGN.fine_gate_m
    icp_min_points: int = _ALIGN.min_points
    icp_min_fitness: float = _ALIGN.min_fitness
    icp_min_normal_spread: float = _ALIGN.min_normal_spread
    stored_image_scale: float = 0.5
    # Verification of a detected closure before it enters the graph (module docstring): drop one whose metric check
    # contradicts it; with loop_gate_chi2 > 0 also one whose measurement lies beyond that squared Mahalanobis
    # distance from the graph's estimate (16.27: the chi-square quantile of 3 degrees of freedom at 0.999). Both off
    # by default: the module docstring says what they did on the runs measured.
    verify_closures: bool = False
    loop_gate_chi2: float = 0.0

    def __post_init__(self) -> None:
        if not (self.beta_m > 0 and self.alpha_gl > 0):
            raise SlamInputError(f"beta_m and alpha_gl must be positive, got {self.beta_m}, {self.alpha_gl}")
        if not (math.isfinite(self.loop_gate_chi2) and self.loop_gate_chi2 >= 0):
            raise SlamInputError(f"loop_gate_chi2 must be >= 0 (0: no gate), got {self.loop_gate_chi2}")
        if not 0 < self.stored_image_scale <= 1:
            raise SlamInputError(f"stored_image_scale must lie in (0, 1], got {self.stored_image_scale}")
        sigmas = (self.icp_sigma_xy_m, self.icp_sigma_theta_deg, self.flow_sigma_xy_m, self.flow_sigma_theta_deg,
                  self.appearance_sigma_xy_m, self.appearance_sigma_theta_deg)
        if min(sigmas) <= 0:
            raise SlamInputError(f"loop-edge sigmas must be positive, got {sigmas}")
        self.loop_params(), self.odometry_noise(), self.graph_params(), self.alignment_params()  # validate

    def loop_params(self, headings: tuple[int, ...] = (0, 180)) -> LoopClosureParams:
        return LoopClosureParams(retrieval_max_gl=self.retrieval_max_gl, diagonal_max_gl=self.diagonal_max_gl,
                                 min_gap=self.min_gap, cooldown=self.cooldown, headings=headings, bins=self.bins)

    def odometry_noise(self) -> OdometryNoise:
        return OdometryNoise(sigma_xy_per_m=self.odom_sigma_xy_per_m,
                             sigma_theta_per_m=math.radians(self.odom_sigma_theta_deg_per_m),
                             sigma_theta_per_rad=self.odom_sigma_theta_per_rad)

    def graph_params(self) -> PoseGraphParams:
        return PoseGraphParams(cauchy_k=self.cauchy_k)

    def alignment_params(self) -> AlignmentParams:
        return AlignmentParams(coarse_gate_m=self.icp_coarse_gate_m, fine_gate_m=self.icp_fine_gate_m,
                               min_points=self.icp_min_points, min_fitness=self.icp_min_fitness,
                               min_normal_spread=self.icp_min_normal_spread)

    def sigmas(self, source: str) -> Sigmas:
        """The loop-edge sigmas (x_m, y_m, theta_rad) of a closure measured by `source`."""
        xy, theta_deg = {"icp": (self.icp_sigma_xy_m, self.icp_sigma_theta_deg),
                         "flow": (self.flow_sigma_xy_m, self.flow_sigma_theta_deg),
                         "appearance": (self.appearance_sigma_xy_m, self.appearance_sigma_theta_deg)}[source]
        return (xy, xy, math.radians(theta_deg))


def compose_xyt(a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """a * b for (3,) x, y, theta poses: b, given in the frame of a, in a's parent frame."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return np.array([a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]])


def between(a: Pose2D, b: Pose2D) -> Pose2D:
    """a^-1 * b: the pose b in the frame of a (heading wrapped to [-pi, pi])."""
    c, s = math.cos(a.theta_rad), math.sin(a.theta_rad)
    dx, dy = b.x_m - a.x_m, b.y_m - a.y_m
    return Pose2D(c * dx + s * dy, -s * dx + c * dy, math.remainder(b.theta_rad - a.theta_rad, math.tau))


def xyt(p: Pose2D) -> npt.NDArray[np.float64]:
    return np.array([p.x_m, p.y_m, p.theta_rad], dtype=np.float64)


class SlamBackend:
    """Keyframes, loop closures and the relaxed pose graph of one set of loop-closure cameras.

    Args:
      params: the back end's parameters.
      fx_px: focal length in pixels of the loop-closure cameras at the size they are given to `step` (they share
        one model: the flow's angle uses it).
    """

    def __init__(self, params: SlamParams, fx_px: float) -> None:
        if not (math.isfinite(fx_px) and fx_px > 0):
            raise SlamInputError(f"fx_px must be the cameras' positive focal length in pixels, got {fx_px}")
        self._params = params
        self._fx_px = float(fx_px)
        self._noise = params.odometry_noise()
        self._alignment = params.alignment_params()
        self._flow = FlowParams()
        self.reset()

    def reset(self) -> None:
        """Forget every vertex, edge and closure."""
        self._cameras: int | None = None
        self._detector: LoopClosureDetector | None = None
        self._graph: PoseGraph | None = None
        self._vertices: list[Vertex] = []
        self._closures: list[LoopClosure] = []
        self._poses = np.zeros((0, 3))  # replaced, never written in place: outputs already handed out stay valid
        self._stamps_s = np.zeros(0)
        self._relaxed_count = 0  # vertices covered by the last relaxation
        self._last_stamp_s = -math.inf
        self._last_odom: Pose2D | None = None
        self._path_m = 0.0  # since the last vertex
        self._turn_rad = 0.0

    @property
    def params(self) -> SlamParams:
        return self._params

    @property
    def vertices(self) -> tuple[Vertex, ...]:
        return tuple(self._vertices)

    @property
    def closures(self) -> tuple[LoopClosure, ...]:
        """Every loop closure accepted so far, in the order accepted."""
        return tuple(self._closures)

    @property
    def edges(self) -> tuple[Edge, ...]:
        """Odometry and loop edges of the pose graph, in the order added."""
        return () if self._graph is None else self._graph.edges

    def step(self, stamp_s: float, odom: Pose2D,
             images: tuple[npt.NDArray[np.uint8], ...] | None,
             local_map: Callable[[], LocalMap | None]) -> SlamOutput:
        """One tick.

        Args:
          stamp_s: the tick's time, non-decreasing.
          odom: the integrated wheel odometry pose now (odometry frame).
          images: the loop-closure cameras' (H, W) uint8 grey images if a frame is due now (order: see the module
            docstring), else None.
          local_map: returns the latest local free-space map (or None); called only when a vertex is created.

        Raises:
          SlamInputError: time going backwards, a non-finite pose, images not as described, the camera count
            changing, or a callback that returns something other than a LocalMap or None.
        """
        self._check_tick(stamp_s, odom)
        if self._last_odom is not None:
            step = between(self._last_odom, odom)
            self._path_m += math.hypot(step.x_m, step.y_m)
            self._turn_rad += abs(step.theta_rad)
        self._last_odom = odom
        if images is None:
            return self._output(stamp_s, None, (), False)
        signature = place_signature(self._check_images(images), self._params.bins)
        if not self._vertex_due(signature):
            return self._output(stamp_s, None, (), False)
        index = self._add_vertex(stamp_s, odom, images, signature, local_map)
        accepted: list[LoopClosure] = []
        rejected: list[RejectedClosure] = []
        relaxed = False
        if self._params.loop_closure:
            for candidate in self._detector.add(index, signature):
                closure, contradiction = self._measure(candidate)
                sigmas = self._params.sigmas(closure.source)
                reason = contradiction if self._params.verify_closures else None
                if reason is None and self._params.verify_closures and self._params.loop_gate_chi2 > 0:
                    chi2 = self._graph.loop_chi2(closure.previous, closure.current, closure.relative, sigmas)
                    if chi2 > self._params.loop_gate_chi2:
                        reason = f"chi2 {chi2:.1f} against the graph > {self._params.loop_gate_chi2}"
                if reason is not None:
                    rejected.append(RejectedClosure(closure, reason))
                    continue
                self._graph.add_loop(closure.previous, closure.current, closure.relative, sigmas)
                accepted.append(closure)
            if accepted:
                self._closures.extend(accepted)
                self._poses = self._graph.relax()
                self._relaxed_count = len(self._poses)
                relaxed = True
        return self._output(stamp_s, index, tuple(accepted), relaxed, tuple(rejected))

    def _check_tick(self, stamp_s: float, odom: Pose2D) -> None:
        if not math.isfinite(stamp_s) or stamp_s < self._last_stamp_s:
            raise SlamInputError(f"stamps must be finite and non-decreasing: got {stamp_s} after {self._last_stamp_s}")
        if not all(math.isfinite(v) for v in (odom.x_m, odom.y_m, odom.theta_rad)):
            raise SlamInputError(f"the odometry pose must be finite, got {odom}")
        self._last_stamp_s = stamp_s

    def _check_images(self, images: tuple[npt.NDArray[np.uint8], ...]) -> tuple[npt.NDArray[np.uint8], ...]:
        if not isinstance(images, (tuple, list)) or len(images) == 0:
            raise SlamInputError(f"images must be a non-empty tuple of the loop-closure cameras' grey images or "
                                 f"None, got {type(images).__name__}")
        if self._cameras is None:
            self._cameras = len(images)
            # Opposite pairs exist only for an even count (module docstring): else same-direction closures only.
            headings = (0, 180) if self._cameras % 2 == 0 else (0,)
            self._detector = LoopClosureDetector(self._params.loop_params(headings))
        elif len(images) != self._cameras:
            raise SlamInputError(f"this back end's rig has {self._cameras} loop-closure cameras, got "
                                 f"{len(images)} images")
        return tuple(images)

    def _vertex_due(self, signature: npt.NDArray[np.float32]) -> bool:
        if not self._vertices:
            return True
        return (self._path_m > self._params.beta_m
                or emd_gl(signature, self._vertices[-1].signature) > self._params.alpha_gl)

    def _add_vertex(self, stamp_s: float, odom: Pose2D, images: tuple[npt.NDArray[np.uint8], ...],
                    signature: npt.NDArray[np.float32], local_map: Callable[[], LocalMap | None]) -> int:
        index = len(self._vertices)
        local = local_map()
        if local is not None and not isinstance(local, LocalMap):
            raise SlamInputError(f"local_map() must return a LocalMap or None, got {type(local).__name__}")
        small: tuple[npt.NDArray[np.uint8], ...] = ()
        if self._params.loop_closure and self._cameras % 2 == 0:  # only an opposite pass's flow reads them
            scale = self._params.stored_image_scale
            small = tuple(image.copy() if scale == 1 else cv2.resize(image, None, fx=scale, fy=scale,
                                                                     interpolation=cv2.INTER_AREA)
                          for image in images)
        for image in small:
            image.setflags(write=False)
        signature.setflags(write=False)
        self._vertices.append(Vertex(index, stamp_s, odom, signature, local, small))
        if self._graph is None:
            self._graph = PoseGraph(odom, self._params.graph_params())
        else:
            previous = self._vertices[-2].odom
            self._graph.add_odometry(index - 1, index, between(previous, odom),
                                     self._noise.sigmas(self._path_m, self._turn_rad))
        self._append_pose(odom)
        self._stamps_s = np.append(self._stamps_s, stamp_s)
        self._stamps_s.setflags(write=False)
        self._path_m = self._turn_rad = 0.0
        return index

    def _append_pose(self, odom: Pose2D) -> None:
        """The new vertex's pose: its odometry, or the last relaxed vertex's pose and the odometry from it."""
        if self._relaxed_count == 0:
            pose = xyt(odom)
        else:
            anchor = self._relaxed_count - 1
            pose = compose_xyt(self._poses[anchor], xyt(between(self._vertices[anchor].odom, odom)))
        self._poses = np.vstack([self._poses, pose])

    def _measure(self, candidate: LoopCandidate) -> tuple[LoopClosure, str | None]:
        """The loop edge of an accepted candidate (its relative pose and how it was measured), and why the
        measurement contradicts the candidate (None: it does not, or it could not be made)."""
        current, previous = self._vertices[candidate.current], self._vertices[candidate.previous]
        if candidate.heading_deg == 0:
            if current.local_map is not None and previous.local_map is not None:
                result = align_local_maps(current.local_map, previous.local_map, self._alignment)
                if result.converged:
                    return self._closure(candidate, result.relative, "icp"), None
                if result.fitness_refused:
                    return (self._closure(candidate, Pose2D(0.0, 0.0, 0.0), "appearance"),
                            f"the local maps do not align: {result.reason}")
            return self._closure(candidate, Pose2D(0.0, 0.0, 0.0), "appearance"), None
        n = len(current.images)
        fx_px = self._fx_px * self._params.stored_image_scale
        flows = [mean_horizontal_flow(previous.images[(k + n // 2) % n], current.images[k], fx_px, self._flow)
                 for k in range(n)]
        tracked = [f for f in flows if f.ok]
        if not tracked:
            return (self._closure(candidate, Pose2D(0.0, 0.0, math.pi), "appearance"),
                    f"no opposite camera pair tracks (tracks: {[f.tracks for f in flows]})")
        # Every horizontal camera sees the same yaw as the same shift: the pairs' means pooled by their tracks.
        mean_dx_px = sum(f.mean_dx_px * f.tracks for f in tracked) / sum(f.tracks for f in tracked)
        dtheta = math.atan(mean_dx_px / fx_px)
        return self._closure(candidate, Pose2D(0.0, 0.0, math.remainder(math.pi + dtheta, math.tau)), "flow"), None

    @staticmethod
    def _closure(candidate: LoopCandidate, relative: Pose2D, source: str) -> LoopClosure:
        return LoopClosure(current=candidate.current, previous=candidate.previous, relative=relative,
                           heading_deg=candidate.heading_deg, diagonal_max=candidate.diagonal_max, source=source)

    def _output(self, stamp_s: float, keyframe: int | None, closures: tuple[LoopClosure, ...],
                relaxed: bool, rejected: tuple[RejectedClosure, ...] = ()) -> SlamOutput:
        self._poses.setflags(write=False)
        return SlamOutput(stamp_s=stamp_s, keyframe=keyframe, poses=self._poses, closures=closures, relaxed=relaxed,
                          rejected=rejected,
                          stamps_s=self._stamps_s)

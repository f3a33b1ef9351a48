"""The pose graph of the topological map and its relaxation (paper 004 section III-C), with GTSAM.

The paper relaxes its graph with TORO (gradient descent on the constraint network); GTSAM's Pose2 factors solve the
same least-squares problem (the sum of squared, covariance-weighted SE(2) edge errors) with a sparse direct solver:
vertex v is the gtsam key v, an edge i -> j is a BetweenFactorPose2 saying "the pose of j in the frame of i".

Decisions:
- Prior on vertex 0 at its odometry pose (tight, 0.1 mm / 0.1 mrad): the map frame is the odometry frame of the
  first vertex (types.py), so vertex 0 stays where odometry put it and the gauge is fixed.
- Odometry sigmas grow with the distance travelled between the two vertices (the brief's model; its rates are
  parameters, `OdometryNoise`), plus a term in the turned angle (a differential drive's wheel slip grows with the
  rotation, also in place where the distance is 0) and a small floor (a zero sigma would make the factor singular).
- Loop edges get a robust Cauchy kernel (gtsam.noiseModel.mEstimator.Cauchy), not Huber: a wrong closure (perceptual
  aliasing between the desk rows) puts metres of error on one edge. Huber's influence is bounded but constant, so
  that error keeps pulling with a constant force and a loop edge much tighter than the odometry chain still bends
  the trajectory onto it; Cauchy's influence falls back towards 0 for large residuals (psi(r) = r / (1 + r^2/k^2)),
  so a gross outlier is all but ignored while a closure consistent with the odometry's uncertainty still closes.
  k = 2.3849 (whitened units) is the standard tuning that keeps 95 % efficiency on Gaussian residuals. The price of
  a redescending kernel: a correct closure after a drift far beyond the odometry sigmas is also rejected, so the
  sigmas must be honest (or generous).
- Batch Levenberg-Marquardt from the current estimate at each relaxation (not iSAM2): relaxations happen only at
  accepted closures, the previous solution plus the vertices chained by odometry since is an excellent initial
  guess (a few iterations), batch LM relinearises the robust weights of every loop edge at every iteration (iSAM2
  relinearises only variables that moved past a threshold, which matters for a kernel that switches edges on and
  off), and the result is a deterministic function of the graph. 2,500 Pose2 nodes relax in tens of milliseconds
  (scenarios/families/slam/bench_backend.py).
- LM stops when an iteration lowers the cost by less than 0.1 % (relative) or 1e-5 (absolute, GTSAM's default).
  GTSAM's default relative 1e-5 costs one more iteration (about a quarter of the time at 2,500 nodes) for a change
  of the poses under a millimetre (measured on the benchmark's graph), far below the centimetre the map is drawn
  at.

numpy and gtsam only; no simulator, no ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import gtsam
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.slam.types import SlamInputError
from rigbench.algorithms.types import Pose2D

Sigmas = tuple[float, float, float]  # x (m), y (m), theta (rad), in the frame of the edge's first vertex


@dataclass(frozen=True, slots=True)
class OdometryNoise:
    """Standard deviations of an odometry edge, proportional to the distance travelled and the angle turned.

    Defaults (chosen, the paper gives none): 5 % of the distance in x and y and 2 deg per metre in heading, the
    order of a Pioneer-class differential drive's encoder odometry on a hard floor; 5 % of the turned angle; floors
    of 1 mm and 1 mrad.
    """

    sigma_xy_per_m: float = 0.05
    sigma_theta_per_m: float = math.radians(2.0)
    sigma_theta_per_rad: float = 0.05
    sigma_xy_floor_m: float = 1e-3
    sigma_theta_floor_rad: float = 1e-3

    def __post_init__(self) -> None:
        values = (self.sigma_xy_per_m, self.sigma_theta_per_m, self.sigma_theta_per_rad)
        if min(values) < 0 or min(self.sigma_xy_floor_m, self.sigma_theta_floor_rad) <= 0:
            raise SlamInputError(f"odometry noise rates must be >= 0 and floors > 0, got {self}")

    def sigmas(self, distance_m: float, turned_rad: float) -> Sigmas:
        """(sigma_x_m, sigma_y_m, sigma_theta_rad) of an edge over `distance_m` of path and `turned_rad` of turn."""
        xy = self.sigma_xy_floor_m + self.sigma_xy_per_m * abs(distance_m)
        theta = (self.sigma_theta_floor_rad + self.sigma_theta_per_m * abs(distance_m)
                 + self.sigma_theta_per_rad * abs(turned_rad))
        return (xy, xy, theta)


@dataclass(frozen=True, slots=True)
class PoseGraphParams:
    """Gauge prior, loop-edge kernel and LM stopping rule (see the module docstring)."""

    prior_sigmas: Sigmas = (1e-4, 1e-4, 1e-4)
    cauchy_k: float = 2.3849
    max_iterations: int = 100
    relative_error_tol: float = 1e-3
    absolute_error_tol: float = 1e-5

    def __post_init__(self) -> None:
        if min(self.prior_sigmas) <= 0 or not self.cauchy_k > 0 or self.max_iterations < 1:
            raise SlamInputError(f"prior sigmas and the Cauchy k must be positive and max_iterations >= 1, got {self}")


@dataclass(frozen=True, slots=True)
class Edge:
    """One constraint of the graph: the pose of vertex j in the frame of vertex i, with its sigmas."""

    i: int
    j: int
    relative: Pose2D
    sigmas: Sigmas
    kind: Literal["odometry", "loop"]


def _pose2(p: Pose2D) -> gtsam.Pose2:
    return gtsam.Pose2(float(p.x_m), float(p.y_m), float(p.theta_rad))


def _diagonal(sigmas: Sigmas) -> gtsam.noiseModel.Diagonal:
    s = np.asarray(sigmas, dtype=np.float64)
    if s.shape != (3,) or not np.isfinite(s).all() or (s <= 0).any():
        raise SlamInputError(f"sigmas must be three finite positive numbers (x_m, y_m, theta_rad), got {sigmas}")
    return gtsam.noiseModel.Diagonal.Sigmas(s)


class PoseGraph:
    """Vertices 0..N-1 (vertex 0 anchored by a prior), odometry and loop edges, relaxed by batch LM.

    The estimate of a vertex is its pose after the last relaxation, or, for a vertex added since, the estimate of
    its odometry predecessor composed with the odometry edge.
    """

    def __init__(self, origin: Pose2D, params: PoseGraphParams = PoseGraphParams()) -> None:
        self._params = params
        self._loop_kernel = gtsam.noiseModel.mEstimator.Cauchy.Create(params.cauchy_k)
        self._graph = gtsam.NonlinearFactorGraph()
        self._graph.add(gtsam.PriorFactorPose2(0, _pose2(origin), _diagonal(params.prior_sigmas)))
        self._values = gtsam.Values()
        self._values.insert(0, _pose2(origin))
        self._count = 1
        self._edges: list[Edge] = []

    def __len__(self) -> int:
        return self._count

    @property
    def edges(self) -> tuple[Edge, ...]:
        return tuple(self._edges)

    def _check_vertex(self, v: int, what: str) -> None:
        if not 0 <= v < self._count:
            raise SlamInputError(f"{what} vertex {v} is not in the graph (vertices 0..{self._count - 1})")

    def add_odometry(self, i: int, j: int, rel: Pose2D, sigmas: Sigmas) -> None:
        """Add vertex j = len(graph), `rel` (the pose of j in the frame of i) away from the existing vertex i;
        its initial estimate is estimate(i) composed with rel."""
        self._check_vertex(i, "odometry edge's first")
        if j != self._count:
            raise SlamInputError(f"an odometry edge adds the next vertex {self._count}, got j = {j}")
        T_i_j = _pose2(rel)
        self._graph.add(gtsam.BetweenFactorPose2(i, j, T_i_j, _diagonal(sigmas)))
        self._values.insert(j, self._values.atPose2(i).compose(T_i_j))
        self._count += 1
        self._edges.append(Edge(i, j, rel, tuple(map(float, sigmas)), "odometry"))

    def add_loop(self, i: int, j: int, rel: Pose2D, sigmas: Sigmas) -> None:
        """Add a loop edge between existing vertices: `rel` is the pose of j in the frame of i, its noise is
        `sigmas` under the Cauchy kernel."""
        self._check_vertex(i, "loop edge's first")
        self._check_vertex(j, "loop edge's second")
        if i == j:
            raise SlamInputError(f"a loop edge joins two different vertices, got {i} twice")
        noise = gtsam.noiseModel.Robust.Create(self._loop_kernel, _diagonal(sigmas))
        self._graph.add(gtsam.BetweenFactorPose2(i, j, _pose2(rel), noise))
        self._edges.append(Edge(i, j, rel, tuple(map(float, sigmas)), "loop"))

    def relative_covariance(self, i: int, j: int) -> npt.NDArray[np.float64]:
        """(3, 3) covariance of the graph's current estimate of the pose of j in the frame of i, in the tangent space
        of that relative pose (x, y, theta), from the joint marginal of i and j.

        With T = X_i^-1 X_j and GTSAM's right perturbations X <- X Exp(d), d_T = A d_i + d_j with A = -Ad(T^-1), so
        S_T = A S_ii A' + S_jj + A S_ij + S_ji A'.
        """
        self._check_vertex(i, "relative covariance's first")
        self._check_vertex(j, "relative covariance's second")
        if i == j:
            raise SlamInputError(f"a relative covariance needs two different vertices, got {i} twice")
        T_i_j = self._values.atPose2(i).between(self._values.atPose2(j))
        joint = gtsam.Marginals(self._graph, self._values).jointMarginalCovariance(gtsam.KeyVector([i, j]))
        A = -T_i_j.inverse().AdjointMap()
        S_ii, S_ij, S_jj = joint.at(i, i), joint.at(i, j), joint.at(j, j)
        cov = A @ S_ii @ A.T + S_jj + A @ S_ij + S_ij.T @ A.T
        return 0.5 * (cov + cov.T)

    def loop_chi2(self, i: int, j: int, rel: Pose2D, sigmas: Sigmas) -> float:
        """The squared Mahalanobis distance of a loop measurement (`rel`: the pose of j in the frame of i, with
        `sigmas`) from the graph's current estimate of that relative pose, before the edge is added: the residual
        Log(rel^-1 T), which BetweenFactorPose2 whitens, against relative_covariance(i, j) + diag(sigmas)^2."""
        cov = self.relative_covariance(i, j) + np.diag(np.square(_diagonal(sigmas).sigmas()))
        T_i_j = self._values.atPose2(i).between(self._values.atPose2(j))
        residual = gtsam.Pose2.Logmap(_pose2(rel).between(T_i_j))
        return float(residual @ np.linalg.solve(cov, residual))

    def estimate(self) -> npt.NDArray[np.float64]:
        """(N, 3) x_m, y_m, theta_rad of every vertex in the map frame, vertex order."""
        return gtsam.utilities.extractPose2(self._values)  # Values iterate in key order: 0..N-1

    def relax(self) -> npt.NDArray[np.float64]:
        """Batch Levenberg-Marquardt from the current estimate; the result becomes the estimate. Returns (N, 3)."""
        lm = gtsam.LevenbergMarquardtParams()
        lm.setMaxIterations(self._params.max_iterations)
        lm.setRelativeErrorTol(self._params.relative_error_tol)
        lm.setAbsoluteErrorTol(self._params.absolute_error_tol)
        self._values = gtsam.LevenbergMarquardtOptimizer(self._graph, self._values, lm).optimize()
        return self.estimate()

    def error(self) -> float:
        """The graph's total cost at the current estimate (half the sum of squared whitened residuals, robust
        loss on loop edges)."""
        return float(self._graph.error(self._values))

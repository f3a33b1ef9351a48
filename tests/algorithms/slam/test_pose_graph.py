"""The pose graph (rigbench.algorithms.slam.pose_graph): a square driven with drifting odometry and closed by one
exact loop edge, a wrong loop edge down-weighted by the Cauchy kernel, determinism, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.slam.pose_graph import OdometryNoise, PoseGraph, PoseGraphParams
from rigbench.algorithms.slam.types import SlamInputError
from rigbench.algorithms.types import Pose2D

STEP_M = 0.2
SIDE_STEPS = 20  # a 4 m square, 80 edges, back at the start


def compose(a: np.ndarray, rel: Pose2D) -> np.ndarray:
    c, s = math.cos(a[2]), math.sin(a[2])
    return np.array([a[0] + c * rel.x_m - s * rel.y_m, a[1] + s * rel.x_m + c * rel.y_m, a[2] + rel.theta_rad])


def square(seed: int = 0):
    """Truth (81, 3) and odometry relative poses (80 edges) of a square drive: each step 0.2 m forward, a
    quarter turn in place after each side; odometry over-reads every turn by 3 % and drifts 1 deg per metre
    (systematic, as a real encoder's), plus a little noise."""
    rng = np.random.default_rng(seed)
    truth, odometry = [np.zeros(3)], []
    for k in range(4 * SIDE_STEPS):
        turn = math.pi / 2 if (k + 1) % SIDE_STEPS == 0 else 0.0
        rel_true = Pose2D(STEP_M, 0.0, turn)
        truth.append(compose(truth[-1], rel_true))
        odometry.append(Pose2D(STEP_M * 1.01 + rng.normal(0, 0.002), rng.normal(0, 0.002),
                               turn * 1.03 + math.radians(1.0) * STEP_M + rng.normal(0, 0.001)))
    return np.array(truth), odometry


def build(odometry, params: PoseGraphParams = PoseGraphParams()) -> PoseGraph:
    graph = PoseGraph(Pose2D(0.0, 0.0, 0.0), params)
    noise = OdometryNoise()
    for k, rel in enumerate(odometry):
        graph.add_odometry(k, k + 1, rel, noise.sigmas(math.hypot(rel.x_m, rel.y_m), rel.theta_rad))
    return graph


def position_error_m(poses: np.ndarray, truth: np.ndarray) -> np.ndarray:
    return np.linalg.norm(poses[:, :2] - truth[:, :2], axis=1)


def test_estimate_before_relaxation_is_the_odometry_chain():
    truth, odometry = square()
    poses = build(odometry).estimate()
    chained = [np.zeros(3)]
    for rel in odometry:
        chained.append(compose(chained[-1], rel))
    np.testing.assert_allclose(poses[:, :2], np.array(chained)[:, :2], atol=1e-9)
    assert poses.shape == (81, 3)


def test_one_exact_loop_edge_recovers_the_square_much_better_than_odometry():
    truth, odometry = square()
    graph = build(odometry)
    odometry_error = position_error_m(graph.estimate(), truth)
    assert odometry_error[-1] > 0.5  # the drive does drift: the end is far from the start
    graph.add_loop(0, 80, Pose2D(0.0, 0.0, 0.0), (0.01, 0.01, math.radians(0.5)))  # back at the start, exactly
    relaxed_error = position_error_m(graph.relax(), truth)
    assert relaxed_error[-1] < 0.03  # the loop edge's own sigma, about
    assert relaxed_error.mean() < 0.35 * odometry_error.mean()
    assert relaxed_error[0] < 1e-3  # the prior holds vertex 0


def test_a_wrong_loop_edge_is_down_weighted_by_the_cauchy_kernel():
    truth, odometry = square()
    wrong = Pose2D(0.0, 0.0, 0.0)  # "vertex 60 is where vertex 20 was": they are 4 m apart (aliasing)
    robust = build(odometry)
    before = robust.estimate()
    robust.add_loop(20, 60, wrong, (0.02, 0.02, math.radians(1.0)))
    after = robust.relax()
    quadratic = build(odometry, PoseGraphParams(cauchy_k=1e9))  # the same edge with a kernel that never bends
    quadratic.add_loop(20, 60, wrong, (0.02, 0.02, math.radians(1.0)))
    shift_quadratic = position_error_m(quadratic.relax(), before).max()
    gap_m = np.linalg.norm(before[60, :2] - before[20, :2])
    assert shift_quadratic > 0.9 * gap_m  # least squares folds vertex 60 onto vertex 20
    # Cauchy leaves the trajectory near odometry: its residual pull k^2 / r at r = gap / sigma is a few percent of
    # the quadratic one, and the two vertices stay apart.
    assert position_error_m(after, before).max() < 0.1 * shift_quadratic
    assert np.linalg.norm(after[60, :2] - after[20, :2]) > 0.9 * gap_m


def test_relaxation_is_deterministic():
    truth, odometry = square(seed=3)
    results = []
    for _ in range(2):
        graph = build(odometry)
        graph.add_loop(0, 80, Pose2D(0.0, 0.0, 0.0), (0.01, 0.01, 0.01))
        graph.add_loop(10, 70, Pose2D(0.0, 0.0, 0.0), (0.5, 0.5, 0.5))  # a loose, wrong one too
        results.append(graph.relax())
    np.testing.assert_array_equal(results[0], results[1])


def test_odometry_sigmas_grow_with_distance_and_turn():
    noise = OdometryNoise(sigma_xy_per_m=0.05, sigma_theta_per_m=0.02, sigma_theta_per_rad=0.1,
                          sigma_xy_floor_m=1e-3, sigma_theta_floor_rad=1e-3)
    assert noise.sigmas(0.0, 0.0) == (1e-3, 1e-3, 1e-3)
    assert noise.sigmas(2.0, 0.0) == pytest.approx((0.101, 0.101, 0.041))
    assert noise.sigmas(0.0, -math.pi) == pytest.approx((1e-3, 1e-3, 1e-3 + 0.1 * math.pi))


def test_bad_edges_are_refused():
    graph = PoseGraph(Pose2D(1.0, 2.0, 0.5))
    with pytest.raises(SlamInputError, match="next vertex 1"):
        graph.add_odometry(0, 5, Pose2D(0.1, 0, 0), (0.01, 0.01, 0.01))
    with pytest.raises(SlamInputError, match="not in the graph"):
        graph.add_loop(0, 3, Pose2D(0, 0, 0), (0.01, 0.01, 0.01))
    with pytest.raises(SlamInputError, match="sigmas"):
        graph.add_odometry(0, 1, Pose2D(0.1, 0, 0), (0.01, 0.0, 0.01))
    graph.add_odometry(0, 1, Pose2D(0.1, 0, 0), (0.01, 0.01, 0.01))
    with pytest.raises(SlamInputError, match="two different"):
        graph.add_loop(1, 1, Pose2D(0, 0, 0), (0.01, 0.01, 0.01))
    np.testing.assert_allclose(graph.relax(), [[1.0, 2.0, 0.5], [1.0 + 0.1 * math.cos(0.5), 2.0 + 0.1 * math.sin(0.5),
                                                0.5]], atol=1e-9)
    assert [e.kind for e in graph.edges] == ["odometry"]


def _compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    c, s = math.cos(a[2]), math.sin(a[2])
    return np.array([a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]])


def _pose2_log(x: float, y: float, theta: float) -> np.ndarray:
    """SE(2) Log (x, y, theta): the tangent vector GTSAM's Pose2.Logmap gives, written out."""
    if abs(theta) < 1e-9:
        return np.array([x, y, theta])
    half = theta / 2.0
    a = half / math.tan(half)
    return np.array([a * x + half * y, -half * x + a * y, theta])


def _pose2_exp(d: np.ndarray) -> np.ndarray:
    """SE(2) Exp of a tangent vector (x, y, theta), as (x, y, theta)."""
    x, y, theta = d
    if abs(theta) < 1e-9:
        return np.array([x, y, theta])
    s, c = math.sin(theta), math.cos(theta)
    return np.array([(s * x - (1 - c) * y) / theta, ((1 - c) * x + s * y) / theta, theta])


def test_relative_covariance_matches_sampled_odometry_chains():
    # Truth derived by sampling: a chain of three edges with a turn, each edge perturbed on the right by its own
    # Gaussian noise, composed; the spread of the end pose relative to the start, in the tangent space of the
    # noise-free relative pose, is the covariance the graph's marginals must give (to first order).
    edges = [np.array([1.0, 0.0, math.pi / 2]), np.array([0.5, 0.2, 0.3]), np.array([0.8, -0.1, -0.4])]
    sigmas = [(0.05, 0.02, 0.03), (0.02, 0.04, 0.02), (0.03, 0.03, 0.05)]
    graph = PoseGraph(Pose2D(0.0, 0.0, 0.0))
    for k, (e, s) in enumerate(zip(edges, sigmas)):
        graph.add_odometry(k, k + 1, Pose2D(*e), s)
    model = graph.relative_covariance(0, 3)
    rng = np.random.default_rng(0)
    mean = np.zeros(3)
    for e in edges:
        mean = _compose(mean, e)
    samples = []
    for _ in range(20000):
        pose = np.zeros(3)
        for e, s in zip(edges, sigmas):
            d = rng.normal(0.0, s)
            pose = _compose(_compose(pose, e), _pose2_exp(d))
        c, sn = math.cos(mean[2]), math.sin(mean[2])
        dx, dy = pose[0] - mean[0], pose[1] - mean[1]
        samples.append(_pose2_log(c * dx + sn * dy, -sn * dx + c * dy, math.remainder(pose[2] - mean[2], math.tau)))
    sampled = np.cov(np.array(samples), rowvar=False)
    np.testing.assert_allclose(model, sampled, atol=0.1 * np.abs(sampled).max())
    assert np.linalg.eigvalsh(model).min() > 0


def test_loop_chi2_of_one_edge_is_the_offset_over_both_variances():
    # One odometry edge 0 -> 1, measured again by a loop edge offset by 0.3 m along x: the residual is 0.3 m, the
    # variance that of the odometry edge plus the loop edge's (plus the gauge prior's 1e-8, negligible).
    graph = PoseGraph(Pose2D(0.0, 0.0, 0.0))
    graph.add_odometry(0, 1, Pose2D(1.0, 0.0, 0.0), (0.1, 0.2, 0.05))
    assert graph.loop_chi2(0, 1, Pose2D(1.3, 0.0, 0.0), (0.1, 0.1, 0.1)) == pytest.approx(0.09 / 0.02, rel=1e-3)
    assert graph.loop_chi2(0, 1, Pose2D(1.0, 0.0, 0.0), (0.1, 0.1, 0.1)) == pytest.approx(0.0, abs=1e-12)
    # A closure claiming the robot turned round where the chain says it did not: far beyond any gate.
    assert graph.loop_chi2(0, 1, Pose2D(1.0, 0.0, math.pi), (0.1, 0.1, 0.1)) > 100
    with pytest.raises(SlamInputError, match="two different vertices"):
        graph.relative_covariance(1, 1)

"""DWA on synthetic obstacle points: free space, a wall ahead, the robot's limits, stopping at the goal."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.navigation.dwa import DwaParams, DwaResult, DynamicWindow
from rigbench.algorithms.navigation.footprint import Footprint
from rigbench.algorithms.slam.types import SlamInputError
from rigbench.algorithms.types import Pose2D

PARAMS = DwaParams()
DT = PARAMS.control_period_s
# Between two collision samples the body's farthest point moves at most path_step_m, so the body can come up to
# that much nearer an obstacle than both samples show.
SAMPLING_M = PARAMS.path_step_m
NO_OBSTACLES = np.zeros((0, 2))


def body_gap_m(pose: Pose2D, points: np.ndarray, footprint: Footprint = PARAMS.footprint) -> float:
    """The gap between the body and the nearest point, by brute force: the rectangle filled with points 5 mm apart
    (0 when a point is inside)."""
    xs = np.arange(-footprint.rear_m, footprint.front_m + 1e-9, 0.005)
    ys = np.arange(-footprint.half_width_m, footprint.half_width_m + 1e-9, 0.005)
    body = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    world = body @ np.array([[c, s], [-s, c]]) + (pose.x_m, pose.y_m)
    return float(np.min(np.linalg.norm(world[:, None] - points[None], axis=2)))


def poses_on_arc(pose: Pose2D, v: float, w: float, t_s: np.ndarray) -> list[Pose2D]:
    """The poses of a constant-velocity arc at times t_s (heading with them)."""
    out = []
    for t in t_s:
        half = 0.5 * w * t
        chord = v * t * np.sinc(half / np.pi)
        out.append(Pose2D(pose.x_m + chord * math.cos(pose.theta_rad + half),
                          pose.y_m + chord * math.sin(pose.theta_rad + half), pose.theta_rad + 2 * half))
    return out


def wall_x(x_m: float, y_lo_m: float, y_hi_m: float) -> np.ndarray:
    """Obstacle-boundary points of a wall along x = x_m, 5 cm apart."""
    y = np.arange(y_lo_m, y_hi_m + 1e-9, 0.05)
    return np.column_stack([np.full_like(y, x_m), y])


def step(pose: Pose2D, v: float, w: float) -> Pose2D:
    """One control period of a unicycle at constant (v, w): the exact arc."""
    half = 0.5 * w * DT
    chord = v * DT * np.sinc(half / np.pi)
    return Pose2D(pose.x_m + chord * math.cos(pose.theta_rad + half),
                  pose.y_m + chord * math.sin(pose.theta_rad + half), pose.theta_rad + 2 * half)


def drive(dwa: DynamicWindow, pose: Pose2D, goal: np.ndarray, obstacles: np.ndarray, seconds: float
          ) -> tuple[list[Pose2D], list[DwaResult]]:
    """Closed loop: the commands applied exactly (they are within the limits; test_limits checks that)."""
    v = w = 0.0
    poses, results = [pose], []
    for _ in range(int(round(seconds / DT))):
        result = dwa.plan(pose, (v, w), goal, obstacles, final=True)
        v, w = result.command.v_m_s, result.command.omega_rad_s
        pose = step(pose, v, w)
        poses.append(pose)
        results.append(result)
    return poses, results


def test_arcs_are_the_constant_velocity_circles() -> None:
    pose = Pose2D(1.0, 2.0, 0.3)
    result = DynamicWindow().plan(pose, (0.3, 0.5), np.array([3.0, 3.0]), NO_OBSTACLES, final=False)
    k_samples, t_samples = PARAMS.v_samples * PARAMS.omega_samples, round(PARAMS.horizon_s / PARAMS.rollout_step_s) + 1
    assert result.arcs_xy_m.shape == (k_samples, t_samples, 2)
    np.testing.assert_allclose(result.arcs_xy_m[:, 0], np.broadcast_to([1.0, 2.0], (k_samples, 2)), atol=1e-12)
    t = np.arange(t_samples) * PARAMS.rollout_step_s
    for k in (0, k_samples // 2, k_samples - 1):
        v, w = result.velocities[k]
        # Centre of the turn: v / w to the left of the heading; every sample lies at radius v / w from it.
        centre = np.array([1.0 - v / w * math.sin(0.3), 2.0 + v / w * math.cos(0.3)])
        np.testing.assert_allclose(np.linalg.norm(result.arcs_xy_m[k] - centre, axis=1), abs(v / w), atol=1e-9)
        np.testing.assert_allclose(np.linalg.norm(result.arcs_xy_m[k, -1] - result.arcs_xy_m[k, 0]),
                                   2 * abs(v / w) * abs(math.sin(w * t[-1] / 2)), atol=1e-9)


def test_free_space_drives_towards_the_goal() -> None:
    dwa = DynamicWindow()
    ahead = dwa.plan(Pose2D(0, 0, 0), (0.0, 0.0), np.array([3.0, 0.0]), NO_OBSTACLES, final=True)
    # From rest with the goal straight ahead: full acceleration, no turn.
    assert ahead.command.v_m_s == pytest.approx(PARAMS.max_accel_m_s2 * DT)
    assert ahead.command.omega_rad_s == pytest.approx(0.0, abs=1e-12)
    left = dwa.plan(Pose2D(0, 0, 0), (0.2, 0.0), np.array([0.0, 3.0]), NO_OBSTACLES, final=True)
    assert left.command.omega_rad_s == pytest.approx(PARAMS.max_yaw_accel_rad_s2 * DT)  # full turn to the left
    poses, _ = drive(dwa, Pose2D(0, 0, 0), np.array([3.0, 1.0]), NO_OBSTACLES, seconds=6.0)
    d = [math.hypot(3.0 - p.x_m, 1.0 - p.y_m) for p in poses]
    assert d[-1] < 0.5 * d[0]
    assert max(np.diff(d)) < 1e-9  # never moves away from the goal


def test_a_wall_ahead_makes_it_turn_or_slow_and_no_chosen_arc_touches_it() -> None:
    wall = wall_x(1.0, -2.0, 2.0)
    dwa = DynamicWindow()
    result = dwa.plan(Pose2D(0, 0, 0), (0.5, 0.0), np.array([3.0, 0.0]), wall, final=False)
    # Straight on at 0.5 m/s covers 1 m in the horizon and touches the wall after 1.0 - 0.31 m: rejected.
    straight = np.flatnonzero(np.isclose(result.velocities[:, 1], 0.0) & (result.velocities[:, 0] >= 0.45))
    assert len(straight) and np.all(~result.admissible[straight])
    assert result.command.v_m_s < 0.5 or abs(result.command.omega_rad_s) > 0
    # In closed loop, towards a goal behind the wall: the body never comes within the margin of the wall (less what
    # it can gain between two check samples), over the stretch each chosen arc promised, and never touches it.
    poses, results = drive(dwa, Pose2D(0, 0, 0), np.array([3.0, 0.0]), wall, seconds=8.0)
    for pose, r in zip(poses[::10], results[::10]):
        if r.chosen >= 0:
            v, w = r.velocities[r.chosen]
            t_s = np.linspace(0.0, PARAMS.horizon_s, 21)
            gaps = [body_gap_m(p, wall) for p in poses_on_arc(pose, v, w, t_s)]
            assert min(gaps) >= PARAMS.margin_m - SAMPLING_M, (v, w, gaps)
    assert min(body_gap_m(p, wall) for p in poses[::5]) > 0.0


def test_a_turn_in_place_that_would_sweep_the_rear_into_a_leg_is_rejected() -> None:
    # A desk leg (5 cm) behind the robot's left rear corner, 0.05 m clear of the body at rest: the corner is 0.345 m
    # from the axle, so turning left swings it into the leg; a disc of 0.26 m about the axle (the model before) sees
    # the leg 0.35 m away and would have let the robot turn.
    fp = PARAMS.footprint
    corner = np.array([-fp.rear_m, fp.half_width_m])
    leg_centre = corner + np.array([0.0, 0.05 + 0.025])
    a = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    leg = leg_centre + 0.025 * np.column_stack([np.cos(a), np.sin(a)])
    pose = Pose2D(0.0, 0.0, 0.0)
    assert body_gap_m(pose, leg) == pytest.approx(0.05, abs=0.006)
    # From rest, the goal behind the robot: only turns in place (and standing still) are in the window.
    result = DynamicWindow().plan(pose, (0.0, 0.0), np.array([-3.0, 0.5]), leg, final=False)
    v, w = result.velocities.T
    # A right turn (omega < 0) carries the left rear corner towards +y, into the leg; a left turn carries it away.
    assert np.all(~result.admissible[(v == 0) & (w < 0)])
    assert np.all(result.admissible[(v == 0) & (w > 0)])
    # What DWA rejected sweeps the body nearer the leg than it starts; what it kept keeps the margin.
    start_gap = body_gap_m(pose, leg)
    for k in np.flatnonzero(v == 0):
        gap = min(body_gap_m(p, leg) for p in poses_on_arc(pose, 0.0, w[k], np.linspace(0, PARAMS.horizon_s, 41)))
        if result.admissible[k]:
            assert gap >= PARAMS.margin_m - SAMPLING_M, (w[k], gap)
        else:
            assert gap < start_gap, (w[k], gap)


def test_no_admissible_arc_means_full_braking() -> None:
    # Walls all round at 0.35 m: every moving arc touches one within its horizon.
    angles = np.linspace(0, 2 * np.pi, 72, endpoint=False)
    ring = 0.35 * np.column_stack([np.cos(angles), np.sin(angles)])
    result = DynamicWindow().plan(Pose2D(0, 0, 0), (0.3, 0.2), np.array([3.0, 0.0]), ring, final=False)
    moving = result.velocities[:, 0] > 0
    assert np.all(~result.admissible[moving]) and result.chosen == -1
    assert result.command.v_m_s == pytest.approx(0.3 - PARAMS.max_accel_m_s2 * DT)
    assert result.command.omega_rad_s == pytest.approx(0.2 - PARAMS.max_yaw_accel_rad_s2 * DT)
    # brake_to_stop: a stop, for the drive to slew at its limits, whatever the measured speed
    stop = DynamicWindow(DwaParams(brake_to_stop=True)).plan(Pose2D(0, 0, 0), (0.3, 0.2), np.array([3.0, 0.0]), ring,
                                                             final=False)
    assert stop.chosen == -1 and (stop.command.v_m_s, stop.command.omega_rad_s) == (0.0, 0.0)


def test_with_per_point_margin_a_point_under_the_body_does_not_open_the_way_to_a_leg() -> None:
    """A false obstacle point under the body (9 cm inside its left side) and a desk leg 0.55 m ahead of the front,
    which the straight arcs at about 0.3 m/s reach within the 2 s horizon, a few cm deep: with the gap taken from the
    nearest point (the default) they are kept, since none takes the leg deeper into the body than the point under it
    already is; with per_point_margin (off by default) the margin holds for the leg, and they are rejected."""
    fp = Footprint()
    leg = np.array([[fp.front_m + 0.55, y] for y in np.linspace(-0.025, 0.025, 6)])
    points = np.vstack([[[0.0, 0.1]], leg])
    kw = dict(final=False)
    for per_point, rejected in ((False, False), (True, True)):  # (per_point_margin, straight arcs rejected)
        result = DynamicWindow(DwaParams(per_point_margin=per_point)).plan(Pose2D(0, 0, 0), (0.3, 0.0),
                                                                           np.array([3.0, 0.0]), points, **kw)
        straight = (result.velocities[:, 1] == 0) & (result.velocities[:, 0] > 0.2)
        assert straight.any() and np.all(~result.admissible[straight]) == rejected


def test_commands_respect_the_speed_and_acceleration_limits() -> None:
    rng = np.random.default_rng(0)
    dwa = DynamicWindow()
    obstacles = rng.uniform(-3, 3, size=(200, 2))
    for _ in range(200):
        v0 = rng.uniform(0, PARAMS.max_v_m_s)
        w0 = rng.uniform(-PARAMS.max_omega_rad_s, PARAMS.max_omega_rad_s)
        pose = Pose2D(*rng.uniform(-1, 1, 2), rng.uniform(-np.pi, np.pi))
        result = dwa.plan(pose, (v0, w0), rng.uniform(-3, 3, 2), obstacles, final=bool(rng.integers(2)))
        c = result.command
        assert abs(c.v_m_s - v0) <= PARAMS.max_accel_m_s2 * DT + 1e-12
        assert abs(c.omega_rad_s - w0) <= PARAMS.max_yaw_accel_rad_s2 * DT + 1e-12
        assert 0.0 <= c.v_m_s <= PARAMS.max_v_m_s and abs(c.omega_rad_s) <= PARAMS.max_omega_rad_s + 1e-12
        assert result.chosen == -1 or result.scores[result.chosen] == result.scores.max()


def test_stops_at_the_goal() -> None:
    goal = np.array([2.0, 0.0])
    poses, results = drive(DynamicWindow(), Pose2D(0, 0, 0), goal, NO_OBSTACLES, seconds=10.0)
    final = results[-1].command
    assert final.v_m_s == 0.0 and final.omega_rad_s == 0.0
    assert math.hypot(poses[-1].x_m - 2.0, poses[-1].y_m) < PARAMS.goal_tolerance_m
    # It stops at the goal rather than overshooting: the speed cap sqrt(2 a d) brakes onto the goal point.
    assert max(p.x_m for p in poses) < 2.0 + 1e-3


def test_bad_input_is_refused() -> None:
    dwa = DynamicWindow()
    with pytest.raises(SlamInputError, match=r"\(M, 2\)"):
        dwa.plan(Pose2D(0, 0, 0), (0, 0), np.array([1.0, 0.0]), np.zeros((5, 3)), final=True)
    with pytest.raises(SlamInputError, match="target"):
        dwa.plan(Pose2D(0, 0, 0), (0, 0), np.array([np.nan, 0.0]), NO_OBSTACLES, final=True)
    with pytest.raises(ValueError, match="stopping time"):
        DwaParams(horizon_s=1.0)

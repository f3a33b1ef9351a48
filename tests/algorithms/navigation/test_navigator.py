"""The navigator in closed loop with a tiny simulated unicycle on a hand-made two-room map with a doorway."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import ndimage
from scipy.spatial import cKDTree

from rigbench.algorithms.navigation.dwa import DwaParams, DynamicWindow
from rigbench.algorithms.navigation.explore import Explorer, ExplorerParams
from rigbench.algorithms.navigation.navigator import Navigator, NavigatorParams, NavStep
from rigbench.algorithms.navigation.planner import GridPlanner, PlannerParams
from rigbench.algorithms.slam.occupancy import FREE, OBSTACLE
from rigbench.algorithms.slam.types import GridGeometry
from rigbench.algorithms.types import Pose2D

RES_M = 0.02
GEOMETRY = GridGeometry(RES_M, (0.0, 0.0), (150, 200))  # 4 m (x) by 3 m (y)
DOOR_Y_M = (1.06, 1.94)  # the office's 0.88 m passage
A, B = (1.0, 0.6), (3.1, 2.4)  # one in each room
DT = DwaParams().control_period_s


def two_rooms() -> np.ndarray:
    labels = np.zeros(GEOMETRY.shape, np.int8)
    labels[:2, :] = labels[-2:, :] = labels[:, :2] = labels[:, -2:] = OBSTACLE
    labels[:, 100:105] = OBSTACLE  # the dividing wall, x in [2.0, 2.1)
    labels[int(round(DOOR_Y_M[0] / RES_M)):int(round(DOOR_Y_M[1] / RES_M)), 100:105] = FREE
    return labels


def boundary_xy(labels: np.ndarray) -> np.ndarray:
    """Obstacle cells next to non-obstacle cells: what the local map hands DWA (here the whole map is local)."""
    obstacle = labels == OBSTACLE
    return GEOMETRY.cell_centres_m()[obstacle & ~ndimage.binary_erosion(obstacle, border_value=1)]


def body_clearance_m(pose: Pose2D, labels: np.ndarray) -> float:
    """A lower bound of the gap between the robot's body (DWA's footprint, filled with points 1 cm apart) and the
    nearest obstacle cell (a cell's square lies within half its diagonal of its centre)."""
    fp = DwaParams().footprint
    xs = np.arange(-fp.rear_m, fp.front_m + 1e-9, 0.01)
    ys = np.arange(-fp.half_width_m, fp.half_width_m + 1e-9, 0.01)
    body = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    world = body @ np.array([[c, s], [-s, c]]) + (pose.x_m, pose.y_m)
    centres = GEOMETRY.cell_centres_m()[labels == OBSTACLE]
    return float(cKDTree(centres).query(world)[0].min()) - RES_M / math.sqrt(2.0)


def drive(nav: Navigator, labels: np.ndarray, seconds: float, *, pose: Pose2D = Pose2D(*A, 0.0),
          obstacle_xy: np.ndarray | None = None, stop_on: tuple[str, ...] = ("done",)
          ) -> tuple[list[Pose2D], list[NavStep]]:
    """Integrate the commands exactly (constant-velocity arcs); they are within the limits (test_dwa checks that)."""
    obstacles = boundary_xy(labels) if obstacle_xy is None else obstacle_xy
    v = w = 0.0
    poses, steps = [pose], []
    for tick in range(int(round(seconds / DT))):
        step = nav.command(tick * DT, pose, (v, w), labels, GEOMETRY, obstacles)
        steps.append(step)
        if step.state in stop_on:
            break
        v, w = step.command.v_m_s, step.command.omega_rad_s
        half = 0.5 * w * DT
        chord = v * DT * np.sinc(half / np.pi)
        pose = Pose2D(pose.x_m + chord * math.cos(pose.theta_rad + half),
                      pose.y_m + chord * math.sin(pose.theta_rad + half), pose.theta_rad + 2 * half)
        poses.append(pose)
    return poses, steps


def goal_pairs(**params: object) -> Navigator:
    return Navigator(NavigatorParams(**params), GridPlanner(), DynamicWindow(), [B, A])


def test_goal_pairs_through_the_doorway_without_touching_an_obstacle() -> None:
    labels = two_rooms()
    poses, steps = drive(goal_pairs(max_goals=2), labels, seconds=40.0)
    assert [s.state for s in steps if s.state in ("reached", "blocked", "done")] == ["reached", "reached", "done"]
    reached = [(s.goal.x_m, s.goal.y_m) for s in steps if s.state == "reached"]
    assert reached == [B, A]
    xy = np.array([(p.x_m, p.y_m) for p in poses])
    assert np.any(xy[:, 0] > 2.3) and np.any(xy[:, 0] < 1.8)  # it did cross to the other room and back
    rc = np.floor(xy[:, ::-1] / RES_M).astype(int)
    assert np.all(labels[rc[:, 0], rc[:, 1]] != OBSTACLE)  # the centre never in an obstacle cell
    clearance_m = min(body_clearance_m(p, labels) for p in poses[::2])
    assert clearance_m > 0.0, clearance_m  # the body never overlaps one either
    assert all(s.path is not None for s in steps if s.state == "reached")  # a viewer can still draw the path
    at_goal = [p for p, s in zip(poses, steps) if s.state == "reached"]
    for p, goal in zip(at_goal, reached):
        assert math.hypot(p.x_m - goal[0], p.y_m - goal[1]) < DwaParams().goal_tolerance_m


def test_an_unreachable_goal_is_given_up_and_the_next_one_taken() -> None:
    labels = two_rooms()
    labels[10:70, 140:190] = OBSTACLE
    labels[15:65, 145:185] = FREE  # a closed 0.8 x 1.0 m box in the east room: free inside, but enclosed
    nav = Navigator(NavigatorParams(), GridPlanner(), DynamicWindow(), [(3.3, 0.8), B])
    retry_s = NavigatorParams().retry_after_s
    _, steps = drive(nav, labels, seconds=retry_s + 2 * DT)
    assert steps[0].state == "blocked" and "unreachable" in steps[0].reason
    assert steps[0].goal.x_m == 3.3 and steps[0].command.v_m_s == 0.0
    # braking in place until the retry time, then the next goal
    waiting = [k for k, s in enumerate(steps) if s.state == "waiting"]
    assert waiting == list(range(1, len(waiting) + 1)) and len(waiting) * DT == pytest.approx(retry_s, abs=1.01 * DT)
    after = steps[len(waiting) + 1]
    assert after.state == "planning" and (after.goal.x_m, after.goal.y_m) == B


def test_with_stop_without_goal_a_goal_given_up_at_speed_is_a_stop() -> None:
    """stop_without_goal (off by default): a goal given up while the robot moves, and the wait after it, command a
    stop (the drive slews it at its acceleration limits), not DWA's brake to the measured speed less one period's
    deceleration, which leaves the robot rolling on a lagging speed with no arc checked."""
    labels = two_rooms()
    labels[10:70, 140:190] = OBSTACLE
    labels[15:65, 145:185] = FREE  # the enclosed box of the test above
    boundary = boundary_xy(labels)
    for stop in (False, True):
        nav = Navigator(NavigatorParams(stop_without_goal=stop), GridPlanner(), DynamicWindow(), [(3.3, 0.8), B])
        given_up = nav.command(0.0, Pose2D(*A, 0.0), (0.4, 0.1), labels, GEOMETRY, boundary)
        waiting = nav.command(DT, Pose2D(*A, 0.0), (0.39, 0.1), labels, GEOMETRY, boundary)
        assert (given_up.state, waiting.state) == ("blocked", "waiting")
        for step, v in ((given_up, 0.4), (waiting, 0.39)):
            expected = (0.0, 0.0) if stop else (v - DwaParams().max_accel_m_s2 * DT,
                                                 0.1 - DwaParams().max_yaw_accel_rad_s2 * DT)
            assert (step.command.v_m_s, step.command.omega_rad_s) == pytest.approx(expected)


def test_with_dwa_velocity_commanded_the_window_and_the_brake_start_from_the_last_command() -> None:
    """dwa_velocity "commanded" (ours, off by default): DWA's window and brake start from the navigator's last
    command, the drive's set-point, not from the measured speed, which lags the wheels. A measured speed that stays
    at zero (the odometry's mean over its window, lagging) holds the window at one period's acceleration with
    "measured"; with "commanded" the robot speeds up by up to a * dt per period, and at the goal brakes from its last
    command by a full period's deceleration."""
    a_dt = DwaParams().max_accel_m_s2 * DT
    labels = two_rooms()
    goal = (1.6, 0.6)  # straight ahead of A in the same room, 0.4 m from the dividing wall
    speeds = {}
    for source in ("measured", "commanded"):
        nav = Navigator(NavigatorParams(dwa_velocity=source), GridPlanner(), DynamicWindow(), [goal])
        steps = [nav.command(k * DT, Pose2D(*A, 0.0), (0.0, 0.0), labels, GEOMETRY, boundary_xy(labels))
                 for k in range(6)]
        speeds[source] = [s.command.v_m_s for s in steps]
        if source == "commanded":
            last = steps[-1].command
            at_goal = nav.command(6 * DT, Pose2D(goal[0] - 0.05, goal[1], 0.0), (0.0, 0.0), labels, GEOMETRY,
                                  boundary_xy(labels))
            assert at_goal.state == "reached"
            assert at_goal.command.v_m_s == pytest.approx(last.v_m_s - a_dt)
    assert max(speeds["measured"]) <= a_dt + 1e-12
    assert speeds["commanded"] == pytest.approx([a_dt * (k + 1) for k in range(6)])


def test_with_brake_from_command_the_brake_starts_from_the_last_command_and_the_window_from_the_measure() -> None:
    """brake_from_command (ours, off by default): the window is built on the measured velocity as before, the brake
    on the last command: a measured speed above the command (it lags a robot that slows down) brakes from the
    command."""
    a_dt = DwaParams().max_accel_m_s2 * DT
    labels = two_rooms()
    goal = (1.6, 0.6)
    for from_command in (False, True):
        nav = Navigator(NavigatorParams(brake_from_command=from_command), GridPlanner(), DynamicWindow(), [goal])
        first = nav.command(0.0, Pose2D(*A, 0.0), (0.2, 0.0), labels, GEOMETRY, boundary_xy(labels))
        assert first.command.v_m_s <= 0.2 + a_dt + 1e-12  # the window about the measured 0.2 m/s
        at_goal = nav.command(DT, Pose2D(goal[0] - 0.05, goal[1], 0.0), (0.4, 0.0), labels, GEOMETRY,
                              boundary_xy(labels))
        assert at_goal.state == "reached"
        start = first.command.v_m_s if from_command else 0.4
        assert at_goal.command.v_m_s == pytest.approx(start - a_dt)


def test_a_goal_not_reached_in_time_is_given_up() -> None:
    # The global map shows the doorway open, but the local map sees it blocked: DWA cannot get through.
    labels = two_rooms()
    door = np.column_stack([np.full(45, 2.05), np.linspace(*DOOR_Y_M, 45)])
    nav = goal_pairs(goal_time_limit_s=6.0)
    poses, steps = drive(nav, labels, seconds=7.0, obstacle_xy=np.vstack([boundary_xy(labels), door]),
                         stop_on=("blocked",))
    assert steps[-1].state == "blocked" and "not reached within 6 s" in steps[-1].reason
    assert (steps[-1].goal.x_m, steps[-1].goal.y_m) == B
    assert all(p.x_m < 2.05 - DwaParams().footprint.front_m for p in poses)  # it stayed on its side of the door


def test_replans_when_the_map_blocks_the_path_and_not_for_a_change_elsewhere() -> None:
    labels = two_rooms()
    nav = goal_pairs()
    _, steps = drive(nav, labels, seconds=0.1)
    assert [s.state for s in steps] == ["planning", "driving"]
    first = steps[0].path.waypoints_xy_m
    elsewhere = labels.copy()
    elsewhere[130:135, 20:25] = OBSTACLE  # a small new obstacle far from the path
    pose = Pose2D(*A, 0.0)
    assert nav.command(0.2, pose, (0.0, 0.0), elsewhere, GEOMETRY, boundary_xy(elsewhere)).state == "driving"
    across = elsewhere.copy()
    mid = 0.5 * (first[0] + first[1])
    r, c = int(mid[1] / RES_M), int(mid[0] / RES_M)
    across[r - 5:r + 5, c - 5:c + 5] = OBSTACLE  # a 20 cm block on the first leg
    step = nav.command(0.3, pose, (0.0, 0.0), across, GEOMETRY, boundary_xy(across))
    assert step.state == "planning"
    samples = np.vstack([a + np.linspace(0, 1, 50)[:, None] * (b - a)
                         for a, b in zip(step.path.waypoints_xy_m[:-1], step.path.waypoints_xy_m[1:])])
    block_centre = np.array([(c + 0.5) * RES_M, (r + 0.5) * RES_M])
    assert np.min(np.linalg.norm(samples - block_centre, axis=1)) > 0.1 + PlannerParams().inflation_m


def test_exploration_mode() -> None:
    with pytest.raises(ValueError, match="unknown floor"):
        Navigator(NavigatorParams(), GridPlanner(), DynamicWindow(), Explorer(ExplorerParams(),
                                                                              np.random.default_rng(0)))
    explorer = Explorer(ExplorerParams(), np.random.default_rng(0))
    nav = Navigator(NavigatorParams(), GridPlanner(ExplorerParams().planner), DynamicWindow(), explorer)
    _, steps = drive(nav, two_rooms(), seconds=0.1)
    assert steps[0].state == "planning" and steps[0].goal.kind in ("explore", "revisit", "far")
    assert steps[1].state == "driving" and steps[1].dwa is not None


def test_bad_goal_lists_are_refused() -> None:
    with pytest.raises(ValueError, match="non-empty"):
        Navigator(NavigatorParams(), GridPlanner(), DynamicWindow(), [])
    with pytest.raises(ValueError, match="max_goals"):
        NavigatorParams(max_goals=0)


def test_a_robot_that_does_not_move_backs_off_and_remembers_where_it_stalled() -> None:
    # an invisible obstacle: the commands go out, the pose stays (a robot pressed against a leg the map lacks)
    nav = goal_pairs()
    labels = two_rooms()
    pose = Pose2D(*A, 0.5)
    states = []
    period_s = 1.013 * DT  # ticks that do not divide the stall window
    for tick in range(int(round(10.0 / period_s))):
        step = nav.command(tick * period_s, pose, (0.0, 0.0), labels, GEOMETRY, boundary_xy(labels))
        states.append(step.state)
        if step.state == "recovering":
            break
    assert states[-1] == "recovering"
    assert (len(states) - 1) * period_s == pytest.approx(NavigatorParams().stall_time_s, abs=period_s)
    assert step.command.v_m_s < 0 and step.command.omega_rad_s == 0.0
    ahead = DwaParams().footprint.front_m + NavigatorParams().blocked_margin_m
    assert nav.blocked_xy == pytest.approx(np.array([[A[0] + ahead * math.cos(0.5), A[1] + ahead * math.sin(0.5)]]))
    # backing off for backoff_s (the pose going back with the commands), then planning again, round the blocked point
    t0 = len(states) * period_s
    backed_m = 0.0
    for k in range(int(round(NavigatorParams().backoff_s / DT)) - 1):
        step = nav.command(t0 + k * DT, pose, (0.0, 0.0), labels, GEOMETRY, boundary_xy(labels))
        assert step.state == "recovering" and step.command.v_m_s == NavigatorParams().backoff_v_m_s
        backed_m -= step.command.v_m_s * DT
        pose = Pose2D(A[0] - backed_m * math.cos(0.5), A[1] - backed_m * math.sin(0.5), 0.5)
    step = nav.command(t0 + 2.0, pose, (0.0, 0.0), labels, GEOMETRY, boundary_xy(labels))
    assert step.state == "planning" and step.path is not None
    # the first plan ran 0.12 m from where the robot stalled; the new one keeps the planner's inflation distance
    w = step.path.waypoints_xy_m
    t = np.linspace(0.0, 1.0, 200)[:, None, None]
    along = (w[:-1] + t * (w[1:] - w[:-1])).reshape(-1, 2)
    assert np.min(np.linalg.norm(along - nav.blocked_xy[0], axis=1)) >= PlannerParams().inflation_m


def test_the_back_off_stops_where_the_way_back_is_blocked_and_a_second_stall_gives_the_goal_up() -> None:
    nav = goal_pairs()
    labels = two_rooms()
    pose = Pose2D(*A, 0.0)
    fp = DwaParams().footprint
    # a desk leg 3 cm behind where the back-off would take the rear after 12 cm: reversing must stop short of it
    leg = np.array([[A[0] - fp.rear_m - 0.12 - NavigatorParams().backoff_gap_m - 0.03, A[1]]])
    obstacles = np.vstack([boundary_xy(labels), leg])
    t, step = 0.0, None
    while step is None or step.state != "recovering":  # pressed against something invisible: a stall
        step = nav.command(t, pose, (0.0, 0.0), labels, GEOMETRY, obstacles)
        t += DT
    assert t == pytest.approx(NavigatorParams().stall_time_s, abs=2 * DT)
    backed_m = 0.0
    while step.state == "recovering":
        if step.command.v_m_s < 0:
            backed_m += -step.command.v_m_s * DT
            pose = Pose2D(A[0] - backed_m, A[1], 0.0)
        step = nav.command(t, pose, (step.command.v_m_s, 0.0), labels, GEOMETRY, obstacles)
        t += DT
    # stopped before the rear came within the margin of the leg, after most of the free way
    assert 0.12 - DwaParams().path_step_m <= backed_m <= 0.12 + 0.03, backed_m
    assert body_clearance_m(pose, labels) > 0 and pose.x_m - fp.rear_m - leg[0, 0] > NavigatorParams().backoff_gap_m
    # stalled again (still not moving): the goal is given up, and the next one taken after the retry time
    while step.state not in ("blocked",):
        step = nav.command(t, pose, (0.0, 0.0), labels, GEOMETRY, obstacles)
        t += DT
    assert "stalled 2 times" in step.reason and (step.goal.x_m, step.goal.y_m) == B


def test_a_robot_held_still_by_the_map_is_no_obstacle_for_dwa_but_the_spot_is_avoided() -> None:
    # the body boxed in by map points 4 cm off all round (inside DWA's margin): DWA finds no motion, the robot stalls
    nav = goal_pairs()
    labels = two_rooms()
    fp = DwaParams().footprint
    gap = 0.04
    xs = np.arange(-fp.rear_m - gap, fp.front_m + gap + 1e-9, 0.01)
    ys = np.arange(-fp.half_width_m - gap, fp.half_width_m + gap + 1e-9, 0.01)
    box = np.vstack([np.column_stack([xs, np.full_like(xs, ys[0])]), np.column_stack([xs, np.full_like(xs, ys[-1])]),
                     np.column_stack([np.full_like(ys, xs[0]), ys]), np.column_stack([np.full_like(ys, xs[-1]), ys])])
    obstacles = np.vstack([boundary_xy(labels), box + A])
    t, step = 0.0, None
    while step is None or step.state != "recovering":
        step = nav.command(t, Pose2D(*A, 0.0), (0.0, 0.0), labels, GEOMETRY, obstacles)
        assert step.state == "recovering" or step.command.v_m_s < 1e-9  # DWA held it
        t += DT
    assert len(nav.blocked_xy) == 0  # not pushing against anything: no obstacle for DWA
    assert nav.avoided_xy == pytest.approx(np.array([[A[0] + fp.front_m + NavigatorParams().blocked_margin_m, A[1]]]))
    assert nav.stalls == 1  # what the nav scorer reports as `stalls`


def test_a_listed_goal_the_robot_stands_at_is_passed_over() -> None:
    nav = Navigator(NavigatorParams(), GridPlanner(), DynamicWindow(), [A, B])
    step = nav.command(0.0, Pose2D(*A, 0.0), (0.0, 0.0), two_rooms(), GEOMETRY, boundary_xy(two_rooms()))
    assert step.state == "planning" and (step.goal.x_m, step.goal.y_m) == B


def test_a_half_turn_in_place_is_not_a_stall() -> None:
    nav = goal_pairs()
    labels = two_rooms()
    for tick in range(int(round(0.8 * NavigatorParams().stall_time_s / DT))):
        pose = Pose2D(*A, 0.02 * tick)  # 0.4 rad/s on the spot
        assert nav.command(tick * DT, pose, (0.0, 0.4), labels, GEOMETRY, boundary_xy(labels)).state != "recovering"

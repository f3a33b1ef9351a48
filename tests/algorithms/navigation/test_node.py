"""The navigation node between the SLAM node and the navigator: the velocity it reports from the wheel odometry, and
the label grid padded so that a goal not yet mapped can be planned to."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.navigation.dwa import DynamicWindow
from rigbench.algorithms.navigation.navigator import Navigator, NavigatorParams
from rigbench.algorithms.navigation.node import NavNode, NavNodeParams
from rigbench.algorithms.navigation.planner import GridPlanner, PlannerParams
from rigbench.algorithms.slam.pipeline import NodeOutput
from rigbench.algorithms.slam.types import FREE, OBSTACLE, UNKNOWN, GridGeometry
from rigbench.algorithms.types import Pose2D


def node(**params) -> NavNode:
    navigator = Navigator(NavigatorParams(), GridPlanner(PlannerParams(unknown_cost=3.0)), DynamicWindow(),
                          [(1.0, 0.0), (0.0, 0.0)])
    return NavNode(navigator, ("floor",), NavNodeParams(**params))


def tick(stamp_s: float, odom: Pose2D) -> NodeOutput:
    return NodeOutput(stamp_s, {}, {}, {}, "front_back", None, odom, odom)


def test_the_velocity_is_the_odometrys_over_its_window() -> None:
    n = node(velocity_window_s=0.1)
    v, omega = 0.4, 0.5
    for k in range(20):  # a circular arc at 50 Hz
        t = k * 0.02
        theta = omega * t
        r = v / omega
        n.observe(tick(t, Pose2D(r * math.sin(theta), r * (1 - math.cos(theta)), theta)))
    v_est, omega_est = n.velocity()
    assert v_est == pytest.approx(v, rel=0.02) and omega_est == pytest.approx(omega, rel=1e-6)


def test_no_map_means_no_motion() -> None:
    n = node()
    n.observe(tick(0.0, Pose2D(0.0, 0.0, 0.0)))
    command = n.command()
    assert (command.v_m_s, command.omega_rad_s) == (0.0, 0.0)


def test_the_grid_is_padded_with_unknown_to_hold_the_goals() -> None:
    n = node(cover_xy_m=((4.0, -3.0),), cover_margin_m=1.0)
    geometry = GridGeometry(0.1, (-1.0, -1.0), (20, 20))  # x, y in [-1, 1]
    labels = np.full((20, 20), FREE, np.int8)
    padded, grown = n._covering(labels, geometry)
    x0, y0 = grown.origin_xy_m
    assert x0 == pytest.approx(-1.0) and y0 == pytest.approx(-4.0)  # down to -3 - 1 m
    assert x0 + grown.shape[1] * 0.1 >= 5.0 - 1e-9  # out to 4 + 1 m
    r, c = grown.cell_of(0.05, 0.05)
    assert padded[r, c] == FREE and padded[grown.cell_of(4.0, -3.0)] == UNKNOWN
    assert np.count_nonzero(padded == FREE) == 400  # every mapped cell kept, in place


def test_the_floor_under_the_body_at_the_keyframes_is_free_for_the_planner() -> None:
    n = node()
    geometry = GridGeometry(0.02, (-1.0, -1.0), (100, 100))
    labels = np.full((100, 100), FREE, np.int8)
    labels[48:52, 30:70] = OBSTACLE  # a false obstacle across y = 0, x in [-0.4, 0.4]
    labels[90:95, 10:15] = OBSTACLE  # a real one far from the robot
    poses = np.array([[-0.3, 0.0, 0.0], [0.2, 0.0, 0.3]])
    cleared = n._cleared(labels, geometry, poses)
    fp = n.navigator.dwa.params.footprint
    under = np.zeros(labels.shape, bool)
    under[fp.cells(poses, geometry)] = True
    assert np.all(cleared[under] == FREE) and np.count_nonzero(labels[under] == OBSTACLE) > 20
    assert np.array_equal(cleared[~under], labels[~under])  # nothing else changed
    # after a relaxation the keyframes moved: the swept cells follow them, the old ones are no longer cleared
    moved = poses + np.array([0.0, 0.5, 0.0])
    again = n._cleared(labels, geometry, moved)
    assert np.count_nonzero(again == OBSTACLE) == np.count_nonzero(labels == OBSTACLE)
    # a new keyframe adds its own cells
    grown = n._cleared(labels, geometry, np.vstack([moved, [[0.0, 0.0, 0.0]]]))
    assert grown[geometry.cell_of(0.0, 0.0)] == FREE and grown[geometry.cell_of(-0.3, 0.0)] == OBSTACLE


def test_dwa_s_map_is_fused_in_the_odometry_frame_and_placed_at_the_slam_pose() -> None:
    from types import SimpleNamespace

    from rigbench.algorithms.slam.types import LocalMap, SlamOutput

    n = node()
    local_geometry = GridGeometry(0.01, (0.0, -0.5), (100, 160))  # x 0 .. 1.6 m ahead, y +-0.5 m
    llr = np.full(local_geometry.shape, 5.0, np.float32)  # seen free ...
    llr[45:55, 95:105] = -5.0  # ... but for a 10 cm obstacle 1.0 m ahead of the keyframe
    seen = LocalMap(local_geometry, llr)
    nothing = LocalMap(local_geometry, np.full(local_geometry.shape, np.nan, np.float32))
    global_map = SimpleNamespace(labels=lambda: np.full((50, 50), FREE, np.int8),
                                 geometry=GridGeometry(0.1, (-2.0, -2.0), (50, 50)))
    # The odometry went straight 0.5 m; a (wrong) closure bent the first keyframe's SLAM pose 0.3 m to the left.
    odoms = [Pose2D(0.0, 0.0, 0.0), Pose2D(0.5, 0.0, 0.0)]
    slam_poses = np.array([[0.0, 0.3, 0.0], [0.5, 0.0, 0.0]])
    for k, (odom, local) in enumerate(zip(odoms, (seen, nothing))):
        backend = SlamOutput(float(k), k, slam_poses[:k + 1])
        n.observe(NodeOutput(float(k), {"p": backend}, {"floor": global_map}, {"floor": local}, "p", k,
                             Pose2D(*slam_poses[k]), odom))
    obstacles = n._obstacles_xy
    assert len(obstacles)
    centre = obstacles.mean(axis=0)
    # 0.5 m ahead of the robot, where the odometry says it is; the SLAM poses would have put it at y = 0.3
    assert centre == pytest.approx([1.0, 0.0], abs=0.03)


def _a_foot_and_its_shadow(with_shadow: bool):
    """A local map seen free but for a foot 0.95 - 1.0 m ahead and the floor hidden behind it to 1.3 m (its shadow,
    if asked for), and a scored global map that is all free."""
    from types import SimpleNamespace

    from rigbench.algorithms.slam.types import LocalMap

    local_geometry = GridGeometry(0.01, (0.0, -0.5), (100, 160))  # x 0 .. 1.6 m ahead, y +-0.5 m
    llr = np.full(local_geometry.shape, 5.0, np.float32)
    llr[40:60, 95:100] = -5.0
    llr[40:60, 100:130] = np.nan
    shadow = np.zeros(local_geometry.shape, bool)
    shadow[40:60, 100:130] = True
    global_map = SimpleNamespace(labels=lambda: np.full((50, 50), FREE, np.int8),
                                 geometry=GridGeometry(0.1, (-2.0, -2.0), (50, 50)))
    return LocalMap(local_geometry, llr, shadow if with_shadow else None), global_map


@pytest.mark.parametrize("with_shadow", [True, False])
def test_a_local_map_s_shadow_is_an_obstacle_for_dwa(with_shadow: bool) -> None:
    """The floor hidden just behind an obstacle's foot (LocalMap.shadow, FreeSpaceParams.shadow_m) is obstacle evidence
    in DWA's medium map: DWA keeps clear of the whole of it, not of the foot only."""
    from rigbench.algorithms.slam.types import SlamOutput

    n = node()
    local, global_map = _a_foot_and_its_shadow(with_shadow)
    pose = Pose2D(0.0, 0.0, 0.0)
    n.observe(NodeOutput(0.0, {"p": SlamOutput(0.0, 0, np.zeros((1, 3)))}, {"floor": global_map}, {"floor": local},
                         "p", 0, pose, pose))
    far_x_m = n._obstacles_xy[:, 0].max()
    if with_shadow:
        assert far_x_m == pytest.approx(1.29, abs=0.03)
    else:
        assert far_x_m < 1.03


@pytest.mark.parametrize("plan_on_shadow", [True, False])
def test_the_planner_reads_the_shadow_only_when_asked(plan_on_shadow: bool) -> None:
    """NavNodeParams.plan_on_shadow: the planner's labels come from the local maps with their shadow as obstacle
    evidence, fused at the keyframes' SLAM poses and re-anchored when the graph is relaxed; off, they are the scored
    global map's."""
    from rigbench.algorithms.slam.types import SlamOutput

    n = node(plan_on_shadow=plan_on_shadow)
    local, global_map = _a_foot_and_its_shadow(True)

    def labels_at(x_m: float, y_m: float) -> int:
        g = n._geometry
        return int(n._labels[int((y_m - g.origin_xy_m[1]) // g.resolution_m),
                             int((x_m - g.origin_xy_m[0]) // g.resolution_m)])

    pose = Pose2D(0.0, 0.0, 0.0)
    n.observe(NodeOutput(0.0, {"p": SlamOutput(0.0, 0, np.zeros((1, 3)))}, {"floor": global_map},
                         {"floor": local}, "p", 0, pose, pose))
    assert labels_at(1.2, 0.0) == (OBSTACLE if plan_on_shadow else FREE)
    assert labels_at(0.5, 0.0) == FREE
    # a relaxation moves the keyframe 0.5 m to the left: the planner's map follows it
    moved = np.array([[0.0, 0.5, 0.0]])
    n.observe(NodeOutput(1.0, {"p": SlamOutput(1.0, None, moved, relaxed=True)}, {"floor": global_map}, {}, "p",
                         None, Pose2D(0.0, 0.5, 0.0), pose))
    n.observe(NodeOutput(2.0, {"p": SlamOutput(2.0, 1, np.vstack([moved, moved]))}, {"floor": global_map}, {}, "p",
                         1, Pose2D(0.0, 0.5, 0.0), pose))
    assert labels_at(1.2, 0.5) == (OBSTACLE if plan_on_shadow else FREE)
    assert labels_at(1.2, 0.0) != OBSTACLE

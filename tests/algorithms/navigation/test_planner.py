"""The global planner on hand-made label grids, where the free corridors and gaps are known exactly."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from rigbench.algorithms.navigation.planner import GoalError, GridPlanner, PlannerParams, StartError
from rigbench.algorithms.slam.occupancy import FREE, OBSTACLE, UNKNOWN
from rigbench.algorithms.slam.types import GridGeometry, SlamInputError

RES_M = 0.02
GEOMETRY = GridGeometry(RES_M, (0.0, 0.0), (150, 250))  # 5 m (x) by 3 m (y)
WALL_COLS = slice(120, 125)  # x in [2.4, 2.5) m


def room(gap_y_m: tuple[float, float] | None) -> np.ndarray:
    """A walled room split by a wall at x = 2.4..2.5 m, with a gap over gap_y_m (None: no gap)."""
    labels = np.zeros(GEOMETRY.shape, np.int8)
    labels[:2, :] = labels[-2:, :] = labels[:, :2] = labels[:, -2:] = OBSTACLE
    labels[:, WALL_COLS] = OBSTACLE
    if gap_y_m is not None:
        labels[int(round(gap_y_m[0] / RES_M)):int(round(gap_y_m[1] / RES_M)), WALL_COLS] = FREE
    return labels


def obstacle_xy(labels: np.ndarray) -> np.ndarray:
    return GEOMETRY.cell_centres_m()[labels == OBSTACLE]


def sample_path(waypoints: np.ndarray, step_m: float = 0.005) -> np.ndarray:
    pieces = [a + np.linspace(0, 1, max(2, int(np.linalg.norm(b - a) / step_m)))[:, None] * (b - a)
              for a, b in zip(waypoints[:-1], waypoints[1:])]
    return np.vstack(pieces)


def test_path_goes_through_the_gap_and_keeps_the_inflation_distance() -> None:
    labels = room(gap_y_m=(1.6, 2.5))
    planner = GridPlanner()
    path = planner.plan((1.0, 0.5), (4.0, 0.5), labels, GEOMETRY)
    wp = path.waypoints_xy_m
    np.testing.assert_allclose(wp[0], [1.0, 0.5])
    np.testing.assert_allclose(wp[-1], [4.0, 0.5])
    points = sample_path(wp)
    crossing = points[np.abs(points[:, 0] - 2.45) < 0.01]
    assert len(crossing) and np.all((crossing[:, 1] > 1.6) & (crossing[:, 1] < 2.5)), crossing[:, 1]
    # Every point of the path keeps the inflation distance from every obstacle cell's edge. Pooling to 5 cm planning
    # cells only shrinks free space, and a shortcut is checked at half-cell steps, so no point may come closer
    # than the inflation less half a fine cell (obstacle centre to edge) less half a planning cell (sampling).
    d_m = cKDTree(obstacle_xy(labels)).query(points)[0]
    floor_m = planner.params.inflation_m + 0.5 * RES_M - 0.5 * planner.params.cell_m
    assert d_m.min() >= floor_m, (d_m.min(), floor_m)
    # Simplified to a handful of waypoints. The shortest way passes the gap's lowest point the robot's centre may
    # take, (2.45, 1.6 + 0.31); the clearance cost buys centring in the gap with a little length (20 % at most).
    assert len(wp) <= 6, wp
    shortest_m = np.hypot(1.45, 1.41) + np.hypot(1.55, 1.41)
    assert shortest_m < path.length_m < 1.2 * shortest_m, (path.length_m, shortest_m)


def test_open_floor_gives_a_straight_segment() -> None:
    labels = room(gap_y_m=(0.0, 3.0))  # the wall removed entirely
    labels[:, WALL_COLS] = FREE
    labels[:2, :] = labels[-2:, :] = OBSTACLE
    path = GridPlanner().plan((1.0, 1.5), (4.0, 1.4), labels, GEOMETRY)
    np.testing.assert_allclose(path.waypoints_xy_m, [[1.0, 1.5], [4.0, 1.4]])
    assert path.length_m == pytest.approx(np.hypot(3.0, 0.1))


def test_path_runs_down_the_middle_of_a_passage() -> None:
    labels = np.full(GEOMETRY.shape, OBSTACLE, np.int8)
    labels[53:97, 10:240] = FREE  # a 0.88 m corridor, y in [1.06, 1.94), centre line y = 1.50
    path = GridPlanner().plan((0.6, 1.42), (4.3, 1.58), labels, GEOMETRY)
    middle = sample_path(path.waypoints_xy_m)
    middle = middle[(middle[:, 0] > 1.5) & (middle[:, 0] < 3.5)]
    # The clearance cost is symmetric about the centre line; a planning cell (5 cm) is the grid's resolution.
    np.testing.assert_allclose(middle[:, 1], 1.50, atol=0.05)


def test_inflation_closes_a_gap_narrower_than_the_robot() -> None:
    labels = room(gap_y_m=(1.3, 1.8))  # 0.5 m: under the 2 x 0.31 m the robot's centre needs
    with pytest.raises(GoalError, match="unreachable") as err:
        GridPlanner().plan((1.0, 1.5), (4.0, 1.5), labels, GEOMETRY)
    assert err.value.problem == "unreachable"
    # The same gap is open to a robot half as wide: the inflation closed it, not the grid.
    small = GridPlanner(PlannerParams(robot_radius_m=0.13, margin_m=0.02))
    path = small.plan((1.0, 1.5), (4.0, 1.5), labels, GEOMETRY)
    assert path.length_m < 3.3


def test_unreachable_goal_in_a_closed_room() -> None:
    labels = room(gap_y_m=None)
    with pytest.raises(GoalError, match="unreachable") as err:
        GridPlanner().plan((1.0, 1.5), (4.0, 1.5), labels, GEOMETRY)
    assert err.value.problem == "unreachable"


@pytest.mark.parametrize("goal, problem", [((6.0, 1.0), "outside"), ((-0.1, 1.0), "outside"),
                                           ((2.45, 0.5), "obstacle"), ((2.7, 0.5), "obstacle")])
def test_goal_outside_the_map_or_in_an_obstacle(goal: tuple[float, float], problem: str) -> None:
    # (2.45, 0.5) is on the wall; (2.7, 0.5) is 0.2 m from it, within the robot's 0.31 m.
    with pytest.raises(GoalError) as err:
        GridPlanner().plan((1.0, 0.5), goal, room(gap_y_m=(1.6, 2.5)), GEOMETRY)
    assert err.value.problem == problem, str(err.value)


def test_a_goal_near_an_obstacle_is_planned_to_within_the_goal_tolerance() -> None:
    """nav2's goal tolerance: a goal the map puts within the inflation distance of the wall, or on it, is planned to
    at the nearest reachable cell within goal_tolerance_m; one with no such cell is still refused."""
    labels = room(gap_y_m=(1.6, 2.5))
    planner = GridPlanner(PlannerParams(goal_tolerance_m=0.275))
    for goal in ((2.7, 0.5), (2.2, 0.5)):  # 0.2 m from either face of the wall: within the 0.31 m
        path = planner.plan((1.0, 0.5), goal, labels, GEOMETRY)
        end = path.waypoints_xy_m[-1]
        assert np.linalg.norm(end - goal) <= 0.275
        # the end keeps the inflation distance (less the pooling slack of the test above) from every obstacle
        d_m = cKDTree(obstacle_xy(labels)).query(sample_path(path.waypoints_xy_m))[0]
        assert d_m.min() >= planner.params.inflation_m + 0.5 * RES_M - 0.5 * planner.params.cell_m
        assert (end[0] < 2.4) == (goal[0] < 2.4)  # on the goal's side of the wall
    with pytest.raises(GoalError) as err:  # on the wall: the nearest cell the robot may stand on is 0.36 m away
        planner.plan((1.0, 0.5), (2.45, 0.5), labels, GEOMETRY)
    assert err.value.problem == "obstacle"
    with pytest.raises(GoalError) as err:  # nothing reachable within 0.275 m of a point 0.6 m into a closed room
        planner.plan((1.0, 1.5), (3.2, 1.5), room(gap_y_m=None), GEOMETRY)
    assert err.value.problem == "unreachable"
    with pytest.raises(GoalError) as err:
        planner.plan((1.0, 0.5), (6.0, 1.0), labels, GEOMETRY)
    assert err.value.problem == "outside"
    with pytest.raises(ValueError, match="goal tolerance"):
        PlannerParams(goal_tolerance_m=-0.1)


def test_unknown_floor_forbidden_or_allowed_at_a_cost() -> None:
    labels = room(gap_y_m=(1.6, 2.5))
    labels[2:-2, 60:120] = UNKNOWN  # the only way to the gap crosses unmapped floor
    with pytest.raises(GoalError) as err:
        GridPlanner().plan((0.5, 1.5), (4.0, 1.5), labels, GEOMETRY)
    assert err.value.problem == "unreachable"
    with pytest.raises(GoalError) as err:
        GridPlanner().plan((0.5, 1.5), (1.5, 1.5), labels, GEOMETRY)
    assert err.value.problem == "unknown"
    explorer_planner = GridPlanner(PlannerParams(unknown_cost=3.0))
    path = explorer_planner.plan((0.5, 1.5), (4.0, 1.5), labels, GEOMETRY)
    free_path = explorer_planner.plan((0.5, 1.5), (4.0, 1.5), room(gap_y_m=(1.6, 2.5)), GEOMETRY)
    assert path.cost > free_path.cost  # the unknown stretch costs three times as much


def test_a_start_inside_the_margin_still_plans_and_a_start_off_the_map_does_not() -> None:
    labels = room(gap_y_m=(1.6, 2.5))
    path = GridPlanner().plan((2.15, 0.5), (1.0, 2.0), labels, GEOMETRY)  # 0.25 m from the wall: in the margin
    np.testing.assert_allclose(path.waypoints_xy_m[0], [2.15, 0.5])
    with pytest.raises(StartError, match="outside the map"):
        GridPlanner().plan((-1.0, 0.5), (1.0, 2.0), labels, GEOMETRY)


def test_bad_labels_are_refused() -> None:
    with pytest.raises(SlamInputError, match="int8"):
        GridPlanner().plan((1.0, 1.0), (2.0, 1.0), np.zeros(GEOMETRY.shape, np.int32), GEOMETRY)
    with pytest.raises(SlamInputError, match="shape"):
        GridPlanner().plan((1.0, 1.0), (2.0, 1.0), np.zeros((10, 10), np.int8), GEOMETRY)
    bad = np.zeros(GEOMETRY.shape, np.int8)
    bad[5, 5] = 7
    with pytest.raises(SlamInputError, match="FREE"):
        GridPlanner().plan((1.0, 1.0), (2.0, 1.0), bad, GEOMETRY)
    with pytest.raises(ValueError, match="unknown_cost"):
        PlannerParams(unknown_cost=0.5)

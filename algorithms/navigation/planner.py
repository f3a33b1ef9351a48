"""Global path planning on the SLAM label grid (paper 004, section III-E): a path from the robot to a goal.

Paper 004 plans "the best route from a current robot position to a target location" with DWA on the local map and
says nothing about a global planner; DWA alone is a local method and gets caught in the office's desk rows, so the
navigation stage adds the usual global layer: Dijkstra on the global free-space map, whose waypoints DWA follows.

Input: an int8 label grid (algorithms/slam/occupancy.py's FREE, OBSTACLE, UNKNOWN; row = y, column = x) with its
`GridGeometry`, in the map frame (the frame of the SLAM poses). numpy / scipy only; no ground truth.

Decisions:
- Obstacles are inflated by the robot radius plus a margin with scipy.ndimage's Euclidean distance transform, on
  the fine grid; the robot's centre may only enter cells farther than that from every OBSTACLE cell.
- The search runs on a coarser planning grid (`cell_m`, 5 cm): a 10 x 10 m map at the local maps' 1 cm is 10^6
  cells, too many for a search at every replan; a planning cell takes the smallest obstacle distance of its fine
  cells, so pooling only ever shrinks free space (by at most one planning cell).
- Dijkstra from scipy.sparse.csgraph (the library search; A*'s heuristic would only save time, and one search from
  the start also answers "what is reachable" for the explorer). 8-connected, diagonal steps only where both
  orthogonal neighbours are traversable (no cutting past an obstacle's corner).
- Cell costs: 1 on FREE; UNKNOWN either forbidden (`unknown_cost=None`, the default: goal-directed navigation
  between map points must stay on mapped floor) or allowed at a cost factor (exploration: the unmapped floor is
  where the goals are). Cells near the inflated obstacles cost more (a linear band), so paths run half-way between
  obstacles, which the paper wants for repeatable passes and loop closures (section III-A).
- Waypoints: line-of-sight simplification of the cell path, where a shortcut is accepted only if every cell it
  crosses is traversable and no more costly than the costliest cell of the path it replaces (it keeps the path's
  clearance and never crosses unknown floor the path avoided).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt
from scipy import ndimage
from scipy.sparse import coo_array
from scipy.sparse.csgraph import dijkstra

from rigbench.algorithms.slam.occupancy import FREE, OBSTACLE, UNKNOWN
from rigbench.algorithms.slam.types import GridGeometry, SlamInputError

GoalProblem = Literal["outside", "obstacle", "unknown", "unreachable"]


class PlanningError(ValueError):
    """No path can be planned for the request."""


class GoalError(PlanningError):
    """The goal cannot be planned to: `problem` says why (outside the map, in or too near an obstacle, on unknown
    floor while unknown is forbidden, or not connected to the robot)."""

    def __init__(self, problem: GoalProblem, message: str) -> None:
        super().__init__(message)
        self.problem: GoalProblem = problem


class StartError(PlanningError):
    """The robot's position is outside the map or enclosed by obstacles on it."""


@dataclass(frozen=True, slots=True)
class PlannerParams:
    # Pioneer 3-DX as a circle about its wheel axle for the path: 0.26 m covers the 485 x 381 mm body's sides
    # (0.19 m) and front (0.20 m) as it drives along the path; its rear corners reach 0.345 m, which only matters
    # when it turns, and DWA checks turns with the body's rectangle (footprint.py).
    robot_radius_m: float = 0.26
    # Map noise at obstacle boundaries (the paper's grids are 1 cm; boundaries scatter by a few cm): chosen.
    margin_m: float = 0.05
    # None: UNKNOWN cells are forbidden. A number: they cost this many times a FREE cell (exploration). Forbidden by
    # default: goal-directed navigation between map points must stay on mapped floor.
    unknown_cost: float | None = None
    # Planning cell: 5 cm keeps 3 cells of centre-line freedom in the office's 0.88 m passages after inflation
    # (0.88 - 2 * 0.31 = 0.26 m) and a 10 x 10 m map at 200 x 200 cells: chosen.
    cell_m: float = 0.05
    # Cells within this distance beyond the inflated obstacles cost up to (1 + clearance_cost) times more: a path
    # through a 0.88 m passage then runs down its middle. Chosen: a band as wide as the robot's radius.
    clearance_band_m: float = 0.3
    clearance_cost: float = 2.0
    # Ours (0, the default: off): a goal the map puts in or within the inflation distance of an obstacle, or cuts
    # off from the robot, is planned to instead at the reachable planning cell nearest to it whose centre lies within
    # this distance, as nav2's planners take a goal tolerance. A false obstacle near a goal then no longer gives the
    # goal up; a navigator that counts a goal reached within its own tolerance needs this one smaller by half a cell.
    goal_tolerance_m: float = 0.0

    def __post_init__(self) -> None:
        if not (self.robot_radius_m > 0 and self.margin_m >= 0 and self.cell_m > 0
                and self.clearance_band_m > 0 and self.clearance_cost >= 0 and self.goal_tolerance_m >= 0):
            raise ValueError(f"planner parameters must be positive (margin, clearance cost and goal tolerance may be "
                             f"0): {self}")
        if self.unknown_cost is not None and not self.unknown_cost >= 1.0:
            raise ValueError(f"unknown_cost must be None (forbidden) or >= 1 (no cheaper than FREE), got "
                             f"{self.unknown_cost}")

    @property
    def inflation_m(self) -> float:
        """Distance from an obstacle the robot's centre must keep: radius plus margin."""
        return self.robot_radius_m + self.margin_m


def check_labels(labels: npt.NDArray[np.int8], geometry: GridGeometry) -> None:
    """Raise SlamInputError unless `labels` is an int8 grid of `geometry.shape` holding only FREE, OBSTACLE, UNKNOWN."""
    if not isinstance(labels, np.ndarray) or labels.dtype != np.int8 or labels.shape != tuple(geometry.shape):
        raise SlamInputError(f"labels must be an int8 array of the grid's shape {tuple(geometry.shape)}, got "
                             f"{getattr(labels, 'dtype', type(labels))} {getattr(labels, 'shape', '')}")
    if labels.size and (labels.min() < FREE or labels.max() > UNKNOWN):
        raise SlamInputError(f"labels must be FREE (0), OBSTACLE (1) or UNKNOWN (2); found values in "
                             f"[{labels.min()}, {labels.max()}]")


def cells_of(geometry: GridGeometry, xy_m: npt.ArrayLike) -> npt.NDArray[np.int64]:
    """(N, 2) row, column of the cells holding (N, 2) map-frame points (possibly outside the grid)."""
    xy = np.asarray(xy_m, np.float64).reshape(-1, 2)
    origin = np.asarray(geometry.origin_xy_m, np.float64)
    rc = np.floor((xy - origin) / geometry.resolution_m).astype(np.int64)
    return rc[:, ::-1]


def inside(geometry: GridGeometry, rc: npt.NDArray[np.int64]) -> npt.NDArray[np.bool_]:
    """(N,) whether each (row, column) lies in the grid."""
    rows, cols = geometry.shape
    return (rc[:, 0] >= 0) & (rc[:, 0] < rows) & (rc[:, 1] >= 0) & (rc[:, 1] < cols)


@dataclass(frozen=True, slots=True, eq=False)
class Traversability:
    """The planning grid derived from one label grid: where the robot's centre may go and at what cost.

    geometry: the planning grid (cell_m cells, same origin as the label grid).
    cost: (rows, cols) float64 cost factor of entering each cell; inf where the robot's centre may not be.
    unknown: (rows, cols) bool, planning cells mostly UNKNOWN on the label grid.
    """

    geometry: GridGeometry
    cost: npt.NDArray[np.float64]
    unknown: npt.NDArray[np.bool_]

    def __post_init__(self) -> None:
        self.cost.setflags(write=False)
        self.unknown.setflags(write=False)

    @property
    def traversable(self) -> npt.NDArray[np.bool_]:
        return np.isfinite(self.cost)

    def cost_at(self, xy_m: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """(N,) cost factor at map-frame points; inf outside the grid."""
        rc = cells_of(self.geometry, xy_m)
        ok = inside(self.geometry, rc)
        out = np.full(len(rc), np.inf)
        out[ok] = self.cost[rc[ok, 0], rc[ok, 1]]
        return out

    def segment_max_cost(self, a_xy_m: npt.ArrayLike, b_xy_m: npt.ArrayLike) -> float:
        """The largest cost factor on the straight segment a -> b (inf if it leaves traversable cells)."""
        a, b = np.asarray(a_xy_m, np.float64), np.asarray(b_xy_m, np.float64)
        # Half-cell steps: a straight line cannot pass a whole cell between two samples.
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / (0.5 * self.geometry.resolution_m))) + 1)
        s = np.linspace(0.0, 1.0, n)[:, None]
        return float(self.cost_at(a + s * (b - a)).max())


@dataclass(frozen=True, slots=True, eq=False)
class Path:
    """A planned path in the map frame.

    waypoints_xy_m: (W, 2) float64, the robot's position first, the goal last (W >= 2), straight segments between.
    length_m: the length along the waypoints.
    cost: the search's cost of the cell path (metres times cost factors).
    """

    waypoints_xy_m: npt.NDArray[np.float64]
    length_m: float
    cost: float

    def __post_init__(self) -> None:
        self.waypoints_xy_m.setflags(write=False)


class GridPlanner:
    """Dijkstra on the inflated label grid. Stateless: every call takes the current map."""

    def __init__(self, params: PlannerParams = PlannerParams()) -> None:
        self.params = params

    def traversability(self, labels: npt.NDArray[np.int8], geometry: GridGeometry) -> Traversability:
        """The planning grid of a label grid (see the module docstring)."""
        check_labels(labels, geometry)
        p = self.params
        res = geometry.resolution_m
        factor = max(1, int(round(p.cell_m / res)))
        # Distance from each fine cell's centre to the nearest OBSTACLE cell's centre; inf with no obstacle at all.
        if np.any(labels == OBSTACLE):
            dist_m = ndimage.distance_transform_edt(labels != OBSTACLE) * res
        else:
            dist_m = np.full(labels.shape, np.inf)
        rows, cols = labels.shape
        pr, pc = -rows % factor, -cols % factor  # pad to whole planning cells: beyond the map is unknown floor
        dist_m = np.pad(dist_m, ((0, pr), (0, pc)), constant_values=np.inf)
        unknown = np.pad(labels == UNKNOWN, ((0, pr), (0, pc)), constant_values=True)
        shape = (dist_m.shape[0] // factor, factor, dist_m.shape[1] // factor, factor)
        block_dist_m = dist_m.reshape(shape).min(axis=(1, 3))
        block_unknown = unknown.reshape(shape).mean(axis=(1, 3)) > 0.5
        # An obstacle cell's centre is half a fine cell inside the obstacle: measure clearance to its edge.
        clearance_m = block_dist_m - 0.5 * res - p.inflation_m
        cost = 1.0 + p.clearance_cost * np.clip(1.0 - clearance_m / p.clearance_band_m, 0.0, 1.0)
        if p.unknown_cost is None:
            cost[block_unknown] = np.inf
        else:
            cost[block_unknown] *= p.unknown_cost
        cost[clearance_m < 0] = np.inf
        planning = GridGeometry(res * factor, geometry.origin_xy_m, (shape[0], shape[2]))
        return Traversability(planning, cost, block_unknown)

    def costs_from(self, trav: Traversability, start_xy_m: npt.ArrayLike
                   ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int32], int]:
        """One Dijkstra search from the robot over the planning grid.

        Returns:
          costs: (rows, cols) float64 path cost to every planning cell, inf where unreachable.
          predecessors: (rows * cols,) int32 flat index of each cell's predecessor (-9999 where none).
          start: flat index of the cell the search started from (the robot's cell, or the nearest traversable cell
            within the inflation distance when map noise put the robot's own cell in an inflated obstacle).
        Raises:
          StartError: the robot is outside the map or no traversable cell lies within the inflation distance.
        """
        start = self._start_cell(trav, np.asarray(start_xy_m, np.float64))
        graph = _grid_graph(trav)
        costs, predecessors = dijkstra(graph, directed=False, indices=start, return_predecessors=True)
        return costs.reshape(trav.geometry.shape), predecessors, start

    def plan(self, start_xy_m: npt.ArrayLike, goal_xy_m: npt.ArrayLike, labels: npt.NDArray[np.int8],
             geometry: GridGeometry) -> Path:
        """A path from the robot's position to the goal on the label grid (see `plan_on`)."""
        return self.plan_on(self.traversability(labels, geometry), start_xy_m, goal_xy_m, labels, geometry)

    def plan_on(self, trav: Traversability, start_xy_m: npt.ArrayLike, goal_xy_m: npt.ArrayLike,
                labels: npt.NDArray[np.int8], geometry: GridGeometry) -> Path:
        """A path on an already computed planning grid of `labels`.

        Args:
          trav: `self.traversability(labels, geometry)`.
          start_xy_m: (2,) the robot's position, map frame, metres.
          goal_xy_m: (2,) the goal, map frame, metres.
          labels, geometry: the label grid `trav` was made from (for the goal's own label).
        Raises:
          GoalError: the goal is outside the map, on or within the inflation distance of an obstacle, on unknown
            floor while unknown is forbidden, or not connected to the robot (the last three only where no reachable
            cell lies within goal_tolerance_m of it).
          StartError: see `costs_from`.
        Returns:
          The path, ending at the goal, or at the centre of the cell planned to instead (goal_tolerance_m).
        """
        start_xy = np.asarray(start_xy_m, np.float64).reshape(2)
        goal_xy = np.asarray(goal_xy_m, np.float64).reshape(2)
        try:
            self._check_goal(trav, goal_xy, labels, geometry)
            refused = None
        except GoalError as err:
            if err.problem == "outside" or self.params.goal_tolerance_m == 0:
                raise
            refused = err
        costs, predecessors, start = self.costs_from(trav, start_xy)
        goal_rc = cells_of(trav.geometry, goal_xy)[0]
        end_xy = goal_xy
        if refused is not None or not np.isfinite(costs[goal_rc[0], goal_rc[1]]):
            near = self._reachable_near(trav, costs, goal_xy)
            if near is None:
                if refused is not None:
                    raise refused
                raise GoalError("unreachable", f"goal ({goal_xy[0]:.2f}, {goal_xy[1]:.2f}) m is unreachable from "
                                f"({start_xy[0]:.2f}, {start_xy[1]:.2f}) m: no traversable path on the map "
                                f"(obstacles inflated by {self.params.inflation_m:.2f} m"
                                f"{'' if self.params.unknown_cost is not None else ', unknown floor forbidden'})")
            goal_rc, end_xy = near
        cols = trav.geometry.shape[1]
        goal = int(goal_rc[0]) * cols + int(goal_rc[1])
        flat = [goal]
        while flat[-1] != start:
            flat.append(int(predecessors[flat[-1]]))
        flat_path = np.array(flat[::-1])
        if len(flat_path) == 1:
            flat_path = np.repeat(flat_path, 2)
        centres_xy = (np.column_stack([flat_path % cols, flat_path // cols]) + 0.5) * trav.geometry.resolution_m \
            + np.asarray(trav.geometry.origin_xy_m)
        # The exact start and goal replace their cells' centres (a start and goal in one cell: a single segment).
        points_xy = np.vstack([start_xy, centres_xy[1:-1], end_xy])
        cell_costs = trav.cost.reshape(-1)[flat_path]
        waypoints = _line_of_sight(trav, points_xy, cell_costs)
        length_m = float(np.linalg.norm(np.diff(waypoints, axis=0), axis=1).sum())
        return Path(waypoints, length_m, float(costs[goal_rc[0], goal_rc[1]]))

    def _reachable_near(self, trav: Traversability, costs: npt.NDArray[np.float64], goal_xy: npt.NDArray[np.float64]
                        ) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.float64]] | None:
        """The reachable planning cell whose centre is nearest to the goal within goal_tolerance_m (the cheaper path
        among equally near ones), as (row, col) and its centre; None where there is none."""
        g = trav.geometry
        if self.params.goal_tolerance_m == 0:
            return None
        reach = int(np.ceil(self.params.goal_tolerance_m / g.resolution_m)) + 1
        rc = cells_of(g, goal_xy)[0]
        r0, r1 = max(rc[0] - reach, 0), min(rc[0] + reach + 1, g.shape[0])
        c0, c1 = max(rc[1] - reach, 0), min(rc[1] + reach + 1, g.shape[1])
        rr, cc = np.nonzero(np.isfinite(costs[r0:r1, c0:c1]))
        if len(rr) == 0:
            return None
        rr, cc = rr + r0, cc + c0
        centres = (np.column_stack([cc, rr]) + 0.5) * g.resolution_m + np.asarray(g.origin_xy_m)
        d_m = np.linalg.norm(centres - goal_xy, axis=1)
        within = d_m <= self.params.goal_tolerance_m
        if not within.any():
            return None
        k = np.flatnonzero(within)[np.lexsort((costs[rr[within], cc[within]], d_m[within]))[0]]
        return np.array([rr[k], cc[k]]), centres[k]

    def _check_goal(self, trav: Traversability, goal_xy: npt.NDArray[np.float64], labels: npt.NDArray[np.int8],
                    geometry: GridGeometry) -> None:
        rc = cells_of(geometry, goal_xy)
        where = f"goal ({goal_xy[0]:.2f}, {goal_xy[1]:.2f}) m"
        if not inside(geometry, rc)[0]:
            x0, y0 = geometry.origin_xy_m
            rows, cols = geometry.shape
            raise GoalError("outside", f"{where} is outside the map [{x0:.2f}, {x0 + cols * geometry.resolution_m:.2f}]"
                            f" x [{y0:.2f}, {y0 + rows * geometry.resolution_m:.2f}] m")
        label = labels[rc[0, 0], rc[0, 1]]
        if label == OBSTACLE:
            raise GoalError("obstacle", f"{where} lies in an obstacle cell")
        if label == UNKNOWN and self.params.unknown_cost is None:
            raise GoalError("unknown", f"{where} lies on unmapped floor and this planner forbids unknown cells "
                            "(PlannerParams.unknown_cost=None); give a goal on mapped free floor")
        if not np.isfinite(trav.cost_at(goal_xy)[0]):
            raise GoalError("obstacle", f"{where} lies within {self.params.inflation_m:.2f} m (robot radius + margin)"
                            " of an obstacle: the robot cannot stand there")

    def _start_cell(self, trav: Traversability, start_xy: npt.NDArray[np.float64]) -> int:
        g = trav.geometry
        rc = cells_of(g, start_xy)[0]
        if not inside(g, rc[None])[0]:
            raise StartError(f"robot position ({start_xy[0]:.2f}, {start_xy[1]:.2f}) m is outside the map")
        cols = g.shape[1]
        if trav.traversable[rc[0], rc[1]]:
            return int(rc[0]) * cols + int(rc[1])
        # Map noise (or the margin) can put the robot's own cell inside an inflated obstacle: start from the nearest
        # traversable cell within the inflation distance, which the robot can reach since it stands there already.
        reach = int(np.ceil(self.params.inflation_m / g.resolution_m))
        r0, r1 = max(rc[0] - reach, 0), min(rc[0] + reach + 1, g.shape[0])
        c0, c1 = max(rc[1] - reach, 0), min(rc[1] + reach + 1, g.shape[1])
        rr, cc = np.nonzero(trav.traversable[r0:r1, c0:c1])
        if len(rr) == 0:
            raise StartError(f"robot position ({start_xy[0]:.2f}, {start_xy[1]:.2f}) m has no traversable cell "
                             f"within {self.params.inflation_m:.2f} m on the map: enclosed by obstacles")
        d2 = (rr + r0 - rc[0]) ** 2 + (cc + c0 - rc[1]) ** 2
        k = int(np.argmin(d2))
        if d2[k] * g.resolution_m ** 2 > self.params.inflation_m ** 2:
            raise StartError(f"robot position ({start_xy[0]:.2f}, {start_xy[1]:.2f}) m has no traversable cell "
                             f"within {self.params.inflation_m:.2f} m on the map: enclosed by obstacles")
        return int(rr[k] + r0) * cols + int(cc[k] + c0)


def _grid_graph(trav: Traversability) -> coo_array:
    """The 8-connected graph of traversable planning cells; edge weight = step length x mean cost of its cells."""
    cost = trav.cost
    rows, cols = cost.shape
    ok = np.isfinite(cost)
    index = np.arange(rows * cols).reshape(rows, cols)
    res = trav.geometry.resolution_m
    heads, tails, weights = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        # Cells (r, c) -> (r + dr, c + dc), both inside the grid.
        a = (slice(0, rows - dr), slice(max(0, -dc), cols - max(0, dc)))
        b = (slice(dr, rows), slice(max(0, dc), cols + min(0, dc)))
        both = ok[a] & ok[b]
        if dr and dc:  # a diagonal step needs both orthogonal neighbours free: no cutting past a corner
            both &= ok[a[0], b[1]] & ok[b[0], a[1]]
        step_m = res * (np.sqrt(2.0) if dr and dc else 1.0)
        heads.append(index[a][both])
        tails.append(index[b][both])
        weights.append(step_m * 0.5 * (cost[a][both] + cost[b][both]))
    n = rows * cols
    return coo_array((np.concatenate(weights), (np.concatenate(heads), np.concatenate(tails))), shape=(n, n)).tocsr()


def _line_of_sight(trav: Traversability, points_xy: npt.NDArray[np.float64],
                   cell_costs: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Greedy string pulling: from each kept point, the farthest later point reachable by a straight shortcut whose
    cells are no costlier than the costliest cell of the path it replaces."""
    kept = [0]
    n = len(points_xy)
    while kept[-1] < n - 1:
        i = kept[-1]
        j = i + 1
        while j + 1 < n and trav.segment_max_cost(points_xy[i], points_xy[j + 1]) <= cell_costs[i:j + 2].max():
            j += 1
        kept.append(j)
    return points_xy[kept].copy()

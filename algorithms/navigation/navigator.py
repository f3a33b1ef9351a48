"""The navigation state machine a host drives at every control tick (paper 004, section III-E).

Goals come from the exploration heuristic (`Explorer`) or from a list of map points that is cycled (goal-directed
navigation: A -> B -> A -> ..., the paper's "move repeatably between any pair of points indicated in the map"). For
each goal the global planner gives a path on the global map, and DWA drives along it on the local map's obstacle
boundaries. numpy only, no ground truth.

`Navigator.command` per tick:
- no goal: take the next one (none: "done", braking; `max_goals` reached, or the explorer found no reachable goal
  this tick, when it tries again at the next);
- the goal's time limit passed, or planning failed (goal outside the map, in an obstacle, unreachable; the robot
  enclosed): give it up, "blocked", braking (a stop with `stop_without_goal`); the next goal is taken
  `retry_after_s` later ("waiting" until then, the same): with every goal of a list blocked on the map, the robot
  would otherwise give one up at every tick; a listed goal the robot already stands at is passed over for the next
  one (it was "reached" once already);
- the map changed since the plan: replan ("planning") when it is another grid or more than
  `replan_changed_fraction` of its cells changed label, or when the rest of the path now crosses cells the robot
  may not enter;
- within the goal tolerance (DwaParams.goal_tolerance_m): "reached", braking;
- stalled (the pose has moved less than `stall_motion_m` over the last `stall_time_s` of driving, turning
  or not): "recovering": reverse straight at `backoff_v_m_s` for `backoff_s` while the body's way back is clear
  of the obstacle points, with a blocked point remembered ahead of where the robot stalled, then plan again; the
  goal's `max_stalls`-th stall gives it up ("blocked") instead;
- otherwise DWA towards a point `lookahead_m` ahead along the path of the robot's projection onto it ("driving",
  or "planning" on a tick that planned); once that point is the goal itself, DWA also keeps to speeds that can
  stop there.

Decisions:
- DWA steers to a lookahead point on the path (as pure pursuit does), not to the path's corners: heading for a
  corner, the robot arrives at a doorway too fast and misaligned for the window to turn it in, and the arcs into
  the doorway are then all rejected. The projection only moves forward, within one lookahead of where it was,
  so a path that passes near itself cannot make it skip a stretch.
- One fixed time limit per goal: the paper gives none; 90 s covers a crossing of the 10 x 10 m office with detours
  at DWA's cautious speeds (about 0.3 m/s on average).
- Stall recovery (ours, as a robot's navigation stack has its recovery behaviours): pressed against an obstacle
  the floor camera did not map (a desk leg in its blind zone or of the floor's colour, a pose off after a wrong loop
  closure), or hemmed in by points of the map within DWA's margin, DWA's window holds only creeping commands that
  do not move the robot, and nothing else would end it before the goal's time limit. The obstacle is where the
  robot was heading: a point at the body's front plus `blocked_margin_m` ahead. When the stall window's commands
  would have carried the robot twice the stall distance, it was pushing against something: DWA then treats the
  point as an obstacle for the rest of the run (a bumper's memory from odometry alone). When DWA itself held the
  robot (creeping, no admissible motion), the point is no obstacle (one 5 cm ahead of the front, inside DWA's
  margin, froze the robot there for good in nav/explore). Either way the planner makes it costly
  (`stall_cost`), never forbidden: forbidden points between desk legs walled the robot in on the map, and every
  goal was then given up at once (exploration gave up hundreds in 90 s that way); without the cost the planner
  sends the robot straight back to the spot after every back-off.
- The back-off is checked with the body (DWA's footprint) against the same obstacle points, at every tick: it stops
  where the way back is blocked, since unchecked it reversed into the desk leg behind. A goal that
  stalls the robot twice is given up: the planner's path runs where DWA will not go (a gap the map shows wider
  than it is, as a chair base seen only at its near rim), and backing off and planning the same path again would
  only stall there until the goal's time limit (60 s of creeping in the smoke `nav/explore`, seed 1).
- The host passes the keyframe positions (`visited_xy`, e.g. SlamOutput.poses[:, :2]) for the explorer's revisits:
  loop closures can only happen at keyframes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt
from scipy.spatial import cKDTree

from rigbench.algorithms.navigation.dwa import DwaResult, DynamicWindow
from rigbench.algorithms.navigation.explore import Explorer, Goal
from rigbench.algorithms.navigation.footprint import contact_gap_m
from rigbench.algorithms.navigation.planner import (GridPlanner, Path, PlanningError, Traversability, cells_of,
                                                    check_labels)
from rigbench.algorithms.slam.types import GridGeometry, SlamInputError
from rigbench.algorithms.types import Pose2D, WheelCommand

NavState = Literal["planning", "driving", "recovering", "reached", "blocked", "waiting", "done"]


@dataclass(frozen=True, slots=True)
class NavigatorParams:
    # DWA's target runs this far ahead along the path: the braking distance from full speed plus the robot's radius
    # (0.5^2 / (2 * 0.3) + 0.31 = 0.73 m), so the turn for a corner starts before the robot must brake for it: chosen.
    lookahead_m: float = 0.8
    goal_time_limit_s: float = 90.0  # see the module docstring
    # Replan when more than this fraction of the map's cells changed label since the plan (new floor mapped, the
    # global map re-anchored after a loop closure): 1 % of a 10 x 10 m map is 1 m^2: chosen.
    replan_changed_fraction: float = 0.01
    max_goals: int | None = None  # stop ("done") after this many goals, reached or given up; None: never
    # Stalled: less than 5 cm in 8 s of driving. Turning in place does not count as moving: pressed against a leg
    # the robot pivots about it, and its odometry turns with it, while DWA creeps. A half turn to face a new path
    # takes about 5 s at DWA's turning rates, less than the window: chosen. Back off 1.5 s at 0.15 m/s (22 cm,
    # enough to turn free of a leg at the robot's side); the blocked point 5 cm beyond the robot's radius ahead.
    stall_time_s: float = 8.0
    stall_motion_m: float = 0.05
    backoff_s: float = 1.5
    backoff_v_m_s: float = -0.15
    blocked_margin_m: float = 0.05
    # The back-off keeps the body this far from every obstacle point (or no nearer one it is already within): less
    # than DWA's margin, since backing out of a stall is the way out of a place where the map put points within
    # the margin on every side (a false obstacle along the robot's flank froze DWA in nav/goal_pairs); a boundary's
    # scatter: chosen.
    backoff_gap_m: float = 0.02
    max_stalls: int = 2  # per goal (see the module docstring)
    # Planning cells within the planner's inflation distance of a blocked point cost this many times more: paths go
    # round where the robot stalled if a detour of up to this factor exists, and through it otherwise (see the
    # module docstring): chosen.
    stall_cost: float = 5.0
    # After a goal is given up, the next is taken this much later (the map may have grown): about the time between
    # keyframes at DWA's cruising speed; chosen.
    retry_after_s: float = 1.0
    # Without a goal ("blocked", "waiting", "done"; ours, off by default) command a stop, which the drive slews at its
    # acceleration limits (sim/drive.py), instead of DWA's brake: that brake follows the lagging measured speed and
    # slows the robot at about half the limit (DwaParams.brake_to_stop), and no arc is checked while there is no
    # goal. A goal given up at 0.40 m/s rolled the robot 0.6 m on into a chair base in the 1 s wait, and once into a
    # desk leg (nav/explore seeds 1 and 3, traced 2026-12-25 in the README's findings).
    stop_without_goal: bool = False
    # The velocity DWA builds its window and its brake on (ours; "measured" by default): the measured one (the
    # odometry's mean over the node's window, lagging the wheels), or the navigator's own last command, the drive's
    # set-point, which the drive reaches within a period whenever the command lies within one period's acceleration
    # of it (sim/drive.py slews at the limits, as the Pioneer's firmware does). On the measured speed the window's
    # slowest arc and the brake decelerate at about half the limit (DwaParams.brake_to_stop), and 4 of 5 contacts
    # traced on nav_sweep came while DWA braked. On the command, nav_sweep collided 7 times against 8 but was in
    # contact 172.5 s against 45.9 (measured 2026-12-25, the README's navigation findings): off.
    dwa_velocity: Literal["measured", "commanded"] = "measured"
    # Only the brake from the last command (ours; off by default): the window stays on the measured velocity, and
    # braking follows the drive's set-point down at the full deceleration. nav_sweep: 7 collisions, 51.5 s in contact
    # (the same findings): off.
    brake_from_command: bool = False

    def __post_init__(self) -> None:
        if not (self.lookahead_m > 0 and self.goal_time_limit_s > 0 and 0 <= self.replan_changed_fraction
                < 1):
            raise ValueError(f"navigator parameters out of range: {self}")
        if self.dwa_velocity not in ("measured", "commanded"):
            raise ValueError(f"dwa_velocity must be 'measured' or 'commanded', got {self.dwa_velocity!r}")
        if self.max_goals is not None and self.max_goals < 1:
            raise ValueError(f"max_goals must be None or >= 1, got {self.max_goals}")
        if (self.max_stalls < 1 or not self.backoff_v_m_s < 0 or self.retry_after_s < 0 or self.backoff_gap_m < 0
                or not self.stall_cost >= 1):
            raise ValueError(f"max_stalls and stall_cost must be >= 1, backoff_v_m_s < 0, retry_after_s and "
                             f"backoff_gap_m >= 0, got {self}")


@dataclass(frozen=True, slots=True, eq=False)
class NavStep:
    """What the navigator decided at one tick.

    goal: the goal being pursued (the one just reached or given up on "reached" / "blocked"; None when "done").
    waypoint: (2,) the point on the path DWA steered to this tick, map frame (None when braking without DWA).
    path: the current plan (None until one exists).
    reason: why a goal was given up ("blocked"), else "".
    """

    command: WheelCommand
    goal: Goal | None
    waypoint: npt.NDArray[np.float64] | None
    state: NavState
    dwa: DwaResult | None
    path: Path | None = None
    reason: str = ""


class Navigator:
    """Goal sequencing, global planning and DWA. State: the current goal, its plan and the map it was made on."""

    def __init__(self, params: NavigatorParams, planner: GridPlanner, dwa: DynamicWindow,
                 goals: Explorer | Sequence[tuple[float, float]]) -> None:
        """Args:
          goals: an Explorer (autonomous exploration), or (x, y) map points visited in turn, cyclically.
        Raises:
          ValueError: an empty goal list, or an explorer with a planner that forbids unknown floor.
        """
        self.params = params
        self.planner = planner
        self.dwa = dwa
        if isinstance(goals, Explorer):
            if planner.params.unknown_cost is None:
                raise ValueError("exploration needs a planner that crosses unknown floor: GridPlanner(PlannerParams("
                                 "unknown_cost=...)), e.g. the explorer's own ExplorerParams.planner")
            self._explorer: Explorer | None = goals
            self._targets = np.zeros((0, 2))
        else:
            targets = np.asarray(goals, np.float64)
            if targets.ndim != 2 or targets.shape[1] != 2 or len(targets) == 0 or not np.all(np.isfinite(targets)):
                raise ValueError(f"goals must be an Explorer or a non-empty list of finite (x, y) map points, got "
                                 f"shape {targets.shape}")
            self._explorer = None
            self._targets = targets
        self.reset()

    def reset(self) -> None:
        self._goal: Goal | None = None
        self._goal_since_s = 0.0
        self._goals_done = 0
        self._next_target = 0
        self._path: Path | None = None
        self._progress_m = 0.0  # arc length along the path of the robot's projection onto it
        self._plan_labels: npt.NDArray[np.int8] | None = None
        self._plan_geometry: GridGeometry | None = None
        # (stamp, pose, the forward speed commanded at the tick before) while driving, the last stall_time_s
        self._driving: list[tuple[float, Pose2D, float]] = []
        self._last_v_m_s = 0.0
        self._last_command = WheelCommand(0.0, 0.0)  # what the last tick commanded (dwa_velocity "commanded")
        self._backoff_until_s = -np.inf
        self._stalls = 0  # stalls since the current goal was taken
        self._retry_at_s = -np.inf  # no goal is taken before this (after one was given up)
        self._blocked_xy = np.zeros((0, 2))  # where the robot stalled pushing: obstacles for DWA, costly to plan over
        self._avoid_xy = np.zeros((0, 2))  # where it stalled at all: costly to plan over

    @property
    def blocked_xy(self) -> npt.NDArray[np.float64]:
        """(K, 2) the points the robot stalled against while pushing, map frame (DWA's obstacles)."""
        return self._blocked_xy.copy()

    @property
    def stalls(self) -> int:
        """Stalls since the last reset, over all goals (one avoided point each)."""
        return len(self._avoid_xy)

    @property
    def avoided_xy(self) -> npt.NDArray[np.float64]:
        """(K, 2) the points ahead of every stall, map frame (costly for the planner)."""
        return self._avoid_xy.copy()

    def command(self, stamp_s: float, pose: Pose2D, velocity: tuple[float, float], labels: npt.NDArray[np.int8],
                geometry: GridGeometry, obstacle_xy: npt.ArrayLike, *, visited_xy: npt.ArrayLike = ()) -> NavStep:
        """The wheel command for the next control period.

        Args:
          stamp_s: the host's time, seconds.
          pose: the robot's SLAM pose in the map frame.
          velocity: the robot's current (v m/s, omega rad/s) (unused with dwa_velocity "commanded").
          labels, geometry: the global label grid (FREE, OBSTACLE, UNKNOWN) in the map frame.
          obstacle_xy: (M, 2) obstacle-boundary points of the local map, map frame (DWA's obstacles).
          visited_xy: (N, 2) keyframe positions, oldest first, for the explorer's revisits.
        Raises:
          SlamInputError: labels, obstacle points or keyframe positions of the wrong shape.
        """
        if self.params.dwa_velocity == "commanded":
            velocity = (self._last_command.v_m_s, self._last_command.omega_rad_s)
        step = self._decide(stamp_s, pose, velocity, labels, geometry, obstacle_xy, visited_xy)
        self._last_command = step.command
        return step

    def _decide(self, stamp_s: float, pose: Pose2D, velocity: tuple[float, float], labels: npt.NDArray[np.int8],
                geometry: GridGeometry, obstacle_xy: npt.ArrayLike, visited_xy: npt.ArrayLike) -> NavStep:
        check_labels(labels, geometry)
        last = (self._last_command.v_m_s, self._last_command.omega_rad_s)
        brake_velocity = last if self.params.brake_from_command else velocity
        brake = self.dwa.brake(brake_velocity)
        idle = WheelCommand(0.0, 0.0) if self.params.stop_without_goal else brake
        if self._goal is None:
            if self.params.max_goals is not None and self._goals_done >= self.params.max_goals:
                return NavStep(idle, None, None, "done", None)
            if stamp_s < self._retry_at_s:
                return NavStep(idle, None, None, "waiting", None)
            self._goal = self._take_goal(pose, labels, geometry, visited_xy, stamp_s)
            if self._goal is None:
                return NavStep(idle, None, None, "done", None)
            self._goal_since_s = stamp_s
            self._path = None
        goal = self._goal
        goal_xy = np.array([goal.x_m, goal.y_m])
        here = np.array([pose.x_m, pose.y_m])

        if stamp_s - self._goal_since_s > self.params.goal_time_limit_s:
            return self._give_up(idle, f"not reached within {self.params.goal_time_limit_s:.0f} s", stamp_s)
        if np.linalg.norm(goal_xy - here) < self.dwa.params.goal_tolerance_m:
            path = self._path
            self._finish_goal()
            return NavStep(brake, goal, None, "reached", None, path)

        obstacle_xy = np.asarray(obstacle_xy, np.float64)
        if obstacle_xy.size == 0:
            obstacle_xy = obstacle_xy.reshape(0, 2)
        if obstacle_xy.ndim != 2 or obstacle_xy.shape[1] != 2 or not np.all(np.isfinite(obstacle_xy)):
            raise SlamInputError(f"obstacle_xy must be finite (M, 2) map-frame points, got shape {obstacle_xy.shape}")
        if len(self._blocked_xy):
            obstacle_xy = np.vstack([obstacle_xy, self._blocked_xy])
        if stamp_s >= self._backoff_until_s and self._stalled(stamp_s, pose):
            self._stalls += 1
            ahead = self.dwa.params.footprint.front_m + self.params.blocked_margin_m
            spot = here + ahead * np.array([np.cos(pose.theta_rad), np.sin(pose.theta_rad)])
            self._avoid_xy = np.vstack([self._avoid_xy, spot])
            if self._pushing():
                self._blocked_xy = np.vstack([self._blocked_xy, spot])
            if self._stalls >= self.params.max_stalls:
                return self._give_up(idle, f"stalled {self._stalls} times on the way", stamp_s)
            self._backoff_until_s = stamp_s + self.params.backoff_s
            self._path, self._driving, self._last_v_m_s = None, [], 0.0
        if stamp_s < self._backoff_until_s:
            if self._way_back_clear(pose, obstacle_xy):
                return NavStep(WheelCommand(self.params.backoff_v_m_s, 0.0), goal, None, "recovering", None,
                               self._path)
            self._backoff_until_s = -np.inf  # blocked behind: stop backing off, and plan from here
            return NavStep(brake, goal, None, "recovering", None, self._path)

        path = self._path
        planned = False
        if path is None or self._map_invalidates_plan(path, labels, geometry):
            try:
                trav = _avoiding(self.planner.traversability(labels, geometry), self._avoid_xy,
                                 self.planner.params.inflation_m, self.params.stall_cost)
                path = self.planner.plan_on(trav, here, goal_xy, labels, geometry)
            except PlanningError as err:
                return self._give_up(idle, str(err), stamp_s)
            self._path, self._progress_m, planned = path, 0.0, True
            self._plan_labels, self._plan_geometry = labels.copy(), geometry

        self._progress_m = _project(path, here, self._progress_m, self.params.lookahead_m)
        target_m = self._progress_m + self.params.lookahead_m
        waypoint = _point_at(path, target_m)
        result = self.dwa.plan(pose, velocity, waypoint, obstacle_xy, final=target_m >= path.length_m,
                               brake_velocity=brake_velocity)
        self._last_v_m_s = result.command.v_m_s
        return NavStep(result.command, goal, waypoint, "planning" if planned else "driving", result, path)

    def _way_back_clear(self, pose: Pose2D, obstacle_xy: npt.NDArray[np.float64]) -> bool:
        """Whether the body can reverse straight by one collision-check step (path_step_m, more than the stopping
        distance from the back-off speed) and keep `backoff_gap_m` from every obstacle point (or get no nearer one it
        is already within)."""
        dwa, gap_m = self.dwa.params, self.params.backoff_gap_m
        if not len(obstacle_xy):
            return True
        s_m = np.linspace(0.0, dwa.path_step_m, 3)
        xy = np.array([pose.x_m, pose.y_m]) - s_m[:, None] * np.array([np.cos(pose.theta_rad), np.sin(pose.theta_rad)])
        theta = np.full(len(s_m), pose.theta_rad)
        if dwa.per_point_margin:
            start = np.array([pose.x_m, pose.y_m, pose.theta_rad])
            return not dwa.footprint.within_each(xy[1:], theta[1:], obstacle_xy, start, gap_m).any()
        tree = cKDTree(obstacle_xy)
        start_m = float(dwa.footprint.clearance_m(xy[:1], theta[:1], tree, gap_m)[0])
        return not dwa.footprint.within(xy[1:], theta[1:], tree, contact_gap_m(gap_m, start_m)).any()

    def _pushing(self) -> bool:
        """Whether the stall window's commands would have carried the robot twice the stall distance: it was pushing
        against something, not held still by DWA itself (which finds no admissible motion among the map's points)."""
        t = np.array([stamp for stamp, _, _ in self._driving])
        v = np.array([v for _, _, v in self._driving])
        return float(np.sum(v[1:] * np.diff(t))) > 2.0 * self.params.stall_motion_m

    def _stalled(self, stamp_s: float, pose: Pose2D) -> bool:
        """Whether the robot has been driving for stall_time_s without moving (see the module docstring)."""
        self._driving.append((stamp_s, pose, self._last_v_m_s))
        # keep the newest pose at least stall_time_s old as the window's start
        while len(self._driving) > 1 and stamp_s - self._driving[1][0] >= self.params.stall_time_s:
            self._driving.pop(0)
        if stamp_s - self._driving[0][0] < self.params.stall_time_s:
            return False
        xy = np.array([[p.x_m, p.y_m] for _, p, _ in self._driving])
        return float(np.max(np.linalg.norm(xy - xy[0], axis=1))) < self.params.stall_motion_m

    def _take_goal(self, pose: Pose2D, labels: npt.NDArray[np.int8], geometry: GridGeometry,
                   visited_xy: npt.ArrayLike, stamp_s: float) -> Goal | None:
        if self._explorer is not None:
            try:
                return self._explorer.next_goal(pose, labels, geometry, visited_xy, stamp_s)
            except PlanningError:  # the robot enclosed on the map: nothing to explore from here
                return None
        for _ in range(len(self._targets)):
            x, y = self._targets[self._next_target]
            self._next_target = (self._next_target + 1) % len(self._targets)
            if math.hypot(x - pose.x_m, y - pose.y_m) >= self.dwa.params.goal_tolerance_m or len(self._targets) == 1:
                break
        return Goal(float(x), float(y), "given")

    def _map_invalidates_plan(self, path: Path, labels: npt.NDArray[np.int8], geometry: GridGeometry) -> bool:
        """Whether the map changed enough since `path` was planned to plan again (see the module docstring)."""
        if geometry != self._plan_geometry or self._plan_labels is None:
            return True
        if np.array_equal(labels, self._plan_labels):
            return False
        if np.count_nonzero(labels != self._plan_labels) > self.params.replan_changed_fraction * labels.size:
            return True
        return self._path_blocked(path, self.planner.traversability(labels, geometry))

    def _path_blocked(self, path: Path, trav: Traversability) -> bool:
        """Whether the rest of the path now crosses cells the robot's centre may not enter. The first stretch, within
        the inflation distance of the robot's projection, is left to DWA: map noise may put the robot itself inside
        an inflated margin."""
        ahead = _rest_of(path, self._progress_m + self.planner.params.inflation_m)
        return any(not np.isfinite(trav.segment_max_cost(a, b)) for a, b in zip(ahead[:-1], ahead[1:]))

    def _give_up(self, command: WheelCommand, reason: str, stamp_s: float) -> NavStep:
        goal = self._goal
        self._finish_goal()
        self._retry_at_s = stamp_s + self.params.retry_after_s
        return NavStep(command, goal, None, "blocked", None, None, reason)

    def _finish_goal(self) -> None:
        self._driving = []
        self._last_v_m_s = 0.0
        self._stalls = 0
        self._backoff_until_s = -np.inf
        self._goal = None
        self._path = None
        self._plan_labels = None
        self._goals_done += 1


def _avoiding(trav: Traversability, blocked_xy: npt.NDArray[np.float64], radius_m: float, factor: float
              ) -> Traversability:
    """The planning grid with the cells whose centres lie within radius_m of a blocked point costing `factor` times
    more."""
    if not len(blocked_xy):
        return trav
    g = trav.geometry
    rows, cols = g.shape
    near = np.zeros(g.shape, bool)
    reach = int(np.ceil(radius_m / g.resolution_m)) + 1
    for x, y in blocked_xy:  # a few points: each one's window of cells
        r0, c0 = cells_of(g, [x, y])[0]
        r = np.arange(max(r0 - reach, 0), min(r0 + reach + 1, rows))
        c = np.arange(max(c0 - reach, 0), min(c0 + reach + 1, cols))
        if not (len(r) and len(c)):
            continue
        cx = g.origin_xy_m[0] + (c + 0.5) * g.resolution_m
        cy = g.origin_xy_m[1] + (r + 0.5) * g.resolution_m
        near[np.ix_(r, c)] |= np.hypot(cx[None, :] - x, cy[:, None] - y) <= radius_m
    return Traversability(g, np.where(near, trav.cost * factor, trav.cost), trav.unknown.copy())


def _cumulative_m(path: Path) -> npt.NDArray[np.float64]:
    """(W,) arc length at each waypoint."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path.waypoints_xy_m, axis=0), axis=1))])


def _point_at(path: Path, s_m: float) -> npt.NDArray[np.float64]:
    """(2,) the point at arc length s_m along the path (clamped to its ends)."""
    cum = _cumulative_m(path)
    xy = path.waypoints_xy_m
    return np.array([np.interp(s_m, cum, xy[:, 0]), np.interp(s_m, cum, xy[:, 1])])


def _rest_of(path: Path, s_m: float) -> npt.NDArray[np.float64]:
    """(n, 2) the polyline from arc length s_m to the goal."""
    cum = _cumulative_m(path)
    return np.vstack([_point_at(path, s_m), path.waypoints_xy_m[cum > s_m]])


def _project(path: Path, xy: npt.NDArray[np.float64], previous_m: float, window_m: float) -> float:
    """Arc length of the point nearest to xy on the stretch [previous_m, previous_m + window_m] of the path."""
    cum = _cumulative_m(path)
    a, b = path.waypoints_xy_m[:-1], path.waypoints_xy_m[1:]
    seg_m = cum[1:] - cum[:-1]
    # Each segment's parameter range inside the stretch, then the projection clamped to it.
    lo = np.clip((previous_m - cum[:-1]) / np.maximum(seg_m, 1e-12), 0.0, 1.0)
    hi = np.clip((previous_m + window_m - cum[:-1]) / np.maximum(seg_m, 1e-12), 0.0, 1.0)
    t = np.einsum("ij,ij->i", xy - a, b - a) / np.maximum(seg_m ** 2, 1e-24)
    t = np.clip(t, lo, hi)
    d = np.linalg.norm(a + t[:, None] * (b - a) - xy, axis=1)
    d[(cum[1:] < previous_m) | (cum[:-1] > previous_m + window_m)] = np.inf  # segments outside the stretch
    k = int(np.argmin(d))
    return max(previous_m, float(cum[k] + t[k] * seg_m[k]))

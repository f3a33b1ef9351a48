"""The navigation node on top of paper 004's SLAM node (algorithms/slam/pipeline.py): what a robot would run to
drive itself on its own map.

Per SLAM tick (`observe`): the robot's pose (the primary back end's estimate), its velocity from the wheel odometry,
and at each new keyframe the maps the navigator reads: the global label grid of the primary floor camera (planning,
exploration) and the obstacle boundary of the medium map, "the free space around the robot based on a local window
of a fixed number of recent keyframes ... binarized to obtain boundaries" (III-E), for DWA. Per control tick
(`command`): the navigator's decision at its own period, the last one held in between.

Decisions:
- The medium map (DWA's) is fused in the wheel-odometry frame, about the robot's odometry pose, and placed in the
  map frame at its SLAM pose, as ROS keeps its local costmap in `odom` (REP 105): odometry drifts slowly and
  smoothly over the few metres the recent keyframes span (about 0.4 deg per metre of heading here), while a loop
  closure, right or wrong, can bend the recent keyframes' SLAM poses against one another. Fused at the SLAM poses,
  the first 240 s of nav/explore (seed 0) had the robot drive into a desk leg twice while its SLAM pose was 0.31 m
  off the truth after a closure; fused in the odometry frame, the same 240 s had no collision.
  The global map (the planner's) stays in the map frame, as it must to be re-anchored at every relaxation.
- The maps are refreshed at keyframes only: a keyframe comes every beta of travel or on an appearance change (a
  turn), which is when the floor camera has seen new floor; between keyframes the same boundary serves DWA.
- The velocity is the odometry's over its last `velocity_window_s`: what the encoders say, not what was commanded
  (a robot pushing against an obstacle does not move). The navigator may build DWA's window on its own last command
  instead (NavigatorParams.dwa_velocity); the stall check reads the poses either way.
- A prior map (a map file from an earlier run, algorithms/slam/map_file.py) fills the planner's grid where the
  live map knows nothing yet; what the live map has seen wins, so a moved obstacle is planned around as it is now.
  DWA reads only the live medium map: it avoids what the cameras see, never a remembered obstacle.
- Goal events (reached, given up) are queued until the next `observe` hands them out, so that none is lost between
  a control tick and the next observation.
- Footprint clearing (as ROS costmaps clear the robot's footprint): the floor the body stood on at every keyframe
  pose is FREE on the planner's map, whatever the map says: an obstacle cell there is one of the map's false ones.
  Without it a false obstacle 0.15 m from the axle, under the body, left the planner no start cell, and the
  explorer found no goal for the last 19 of 20 minutes (nav/explore, seed 0). The cells follow the relaxed poses
  (swept again whenever the keyframe poses moved); the scored maps are left as they are.
- The shadow of a local map (FreeSpaceParams.shadow_m, off by default: the floor hidden within shadow_m behind an
  obstacle's foot) is obstacle evidence for DWA, of full (clipped) weight, so that one confident sighting of the
  cell as floor makes it unknown again and two make it free: on a map that keeps only the feet of obstacles
  (occlusion_per_run) DWA would otherwise steer into the part of a chair's base it has not seen. With
  `plan_on_shadow` the planner reads a map of its own, every keyframe's local map with its shadow, fused and
  re-anchored at each relaxation as the global map is. Both measured 2026-12-24 (the README's navigation findings);
  neither is on in a scenario.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.navigation.navigator import Navigator, NavStep
from rigbench.algorithms.slam.map_file import LabelMap, overlay
from rigbench.algorithms.slam.occupancy import GlobalMap, OccupancyParams, medium_map, obstacle_boundary
from rigbench.algorithms.slam.pipeline import NodeOutput
from rigbench.algorithms.slam.types import FREE, OBSTACLE, UNKNOWN, GridGeometry, LocalMap
from rigbench.algorithms.types import Pose2D, WheelCommand


@dataclass(frozen=True, slots=True)
class NavNodeParams:
    # "a fixed number of recent keyframes" (the paper gives no number): 40 keyframes are up to 6 m of travel at
    # beta = 0.15 m (less on turns, where keyframes also come on appearance changes), the medium grid's width, so
    # what the robot passed stays under DWA while it turns round in it. With 10 (1.5 m) a chair base seen on the
    # way in had left the map when the robot turned back into it (the smoke nav/explore, seed 1): chosen.
    recent_keyframes: int = 40
    medium_half_extent_m: float = 3.0  # the medium grid: 6 x 6 m around the robot, beyond DWA's 2 s horizon
    control_period_s: float = 0.05  # DWA's period (DwaParams.control_period_s)
    velocity_window_s: float = 0.1
    # Goals the map must reach (goal-directed navigation on a map still being built): the label grid is padded with
    # UNKNOWN floor to hold each within `cover_margin_m`, so the planner can head for a goal not yet seen.
    cover_xy_m: tuple[tuple[float, float], ...] = ()
    cover_margin_m: float = 1.0
    # The planner reads a map of its own, fused as the global map is but with each local map's shadow as obstacle
    # evidence (see the module docstring), instead of the scored global map. Off: measured 2026-12-24, the README's
    # navigation findings.
    plan_on_shadow: bool = False


@dataclass(frozen=True, slots=True, eq=False)
class NavReport:
    """What the node did since the last observation: the goal events (reached / blocked steps, in order) and the
    latest step (for a viewer: DWA's arcs, the path); stalls: the navigator's stalls so far in the run;
    obstacles_xy_m: (N, 2) the obstacle points DWA keeps its arcs from, in the map frame (placed with the SLAM pose
    of the last keyframe that refreshed them; what a collision log compares a contact with)."""

    events: tuple[NavStep, ...]
    step: NavStep | None
    stalls: int = 0
    obstacles_xy_m: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2)))


class NavNode:
    def __init__(self, navigator: Navigator, floor_cameras: tuple[str, ...], params: NavNodeParams = NavNodeParams(),
                 occupancy: OccupancyParams = OccupancyParams(), prior: LabelMap | None = None) -> None:
        """floor_cameras: the primary floor camera (whose global map the planner reads) first; the medium map for
        DWA fuses the recent keyframes of all of them (a near camera sees what a far one's blind zone hides).
        prior: a map of the place in the map frame, read where the live map is unknown."""
        self.navigator = navigator
        self.prior = prior
        self.floor_cameras = tuple(floor_cameras)
        self.params = params
        self.occupancy = occupancy
        # each recent keyframe's local maps with its wheel-odometry pose (the medium map's frame, see the docstring)
        self._recent: deque[list[tuple[Pose2D, LocalMap]]] = deque(maxlen=params.recent_keyframes)
        self._odom: deque[tuple[float, Pose2D]] = deque()
        self._stamp_s: float | None = None
        self._pose: Pose2D | None = None
        self._labels: npt.NDArray[np.int8] | None = None
        self._geometry: GridGeometry | None = None
        self._obstacles_xy = np.zeros((0, 2))
        self._visited_xy = np.zeros((0, 2))
        self._last_nav_s = -math.inf
        self._command = WheelCommand(0.0, 0.0)
        self._events: list[NavStep] = []
        self._step: NavStep | None = None
        self._swept: npt.NDArray[np.bool_] | None = None  # cells under the body at the keyframes, planner's grid
        self._swept_geometry: GridGeometry | None = None
        self._swept_poses = np.zeros((0, 3))  # the keyframe poses the cells were swept at
        self._planning_map: GlobalMap | None = None  # NavNodeParams.plan_on_shadow

    def observe(self, out: NodeOutput) -> NavReport:
        self._stamp_s = out.stamp_s
        self._pose = out.pose
        if out.odom is not None:
            self._odom.append((out.stamp_s, out.odom))
            while len(self._odom) > 2 and out.stamp_s - self._odom[1][0] >= self.params.velocity_window_s:
                self._odom.popleft()
        primary = out.backends.get(out.primary)
        if primary is not None and primary.relaxed and self._planning_map is not None:
            self._planning_map.rebuild(primary.poses)
        if out.primary_keyframe is not None:
            shadowed = {c: self._with_shadow(m) for c in self.floor_cameras
                        if (m := out.local_maps.get(c)) is not None}
            if out.odom is not None:
                self._recent.append([(out.odom, m) for m in shadowed.values()])
            first = shadowed.get(self.floor_cameras[0])
            if self.params.plan_on_shadow and primary is not None and first is not None:
                if self._planning_map is None:
                    self._planning_map = GlobalMap(params=self.occupancy)
                self._planning_map.add(out.primary_keyframe, first, primary.poses[out.primary_keyframe])
            self._refresh_maps(out)
        events, self._events = tuple(self._events), []
        return NavReport(events, self._step, self.navigator.stalls, self._obstacles_xy)

    def _with_shadow(self, local_map: LocalMap) -> LocalMap:
        """The local map with its shadow as obstacle evidence of full (clipped) weight."""
        if local_map.shadow is None:
            return local_map
        return LocalMap(local_map.geometry, np.where(local_map.shadow, np.float32(-self.occupancy.llr_clip),
                                                     local_map.llr).astype(np.float32))

    def _refresh_maps(self, out: NodeOutput) -> None:
        primary = out.backends[out.primary]
        poses = primary.poses
        global_map = self._planning_map if self._planning_map is not None else out.maps[self.floor_cameras[0]]
        labels, geometry = global_map.labels(), global_map.geometry
        if self.prior is not None:
            labels, geometry = overlay(labels, geometry, self.prior)
        labels, geometry = self._covering(labels, geometry)
        self._labels, self._geometry = self._cleared(labels, geometry, poses), geometry
        self._visited_xy = poses[:, :2].copy()
        if self._pose is None or out.odom is None:
            return
        h, r = self.params.medium_half_extent_m, self.occupancy.resolution_m
        n = int(round(2 * h / r))
        geometry = GridGeometry(r, (-h, -h), (n, n))
        recent = [pair for keyframe in self._recent for pair in keyframe]
        if not recent:
            return
        odom_poses = np.array([[p.x_m, p.y_m, p.theta_rad] for p, _ in recent])
        fused = medium_map([m for _, m in recent], odom_poses, out.odom, geometry, self.occupancy)
        boundary_base = obstacle_boundary(fused.labels(), geometry)
        c, s = math.cos(self._pose.theta_rad), math.sin(self._pose.theta_rad)
        R = np.array([[c, -s], [s, c]])
        self._obstacles_xy = boundary_base @ R.T + np.array([self._pose.x_m, self._pose.y_m])

    def _cleared(self, labels: npt.NDArray[np.int8], geometry: GridGeometry, poses: npt.NDArray[np.float64]
                 ) -> npt.NDArray[np.int8]:
        """The labels with the cells under the body at every keyframe pose FREE (see the module docstring)."""
        done = self._swept_poses
        if (self._swept is None or geometry != self._swept_geometry or len(poses) < len(done)
                or not np.array_equal(poses[:len(done)], done)):  # another grid, or the poses were relaxed
            self._swept = np.zeros(geometry.shape, bool)
            self._swept_geometry, done = geometry, done[:0]
        rows, cols = self.navigator.dwa.params.footprint.cells(poses[len(done):], geometry)
        self._swept[rows, cols] = True
        self._swept_poses = poses.copy()
        return np.where(self._swept & (labels == OBSTACLE), np.int8(FREE), labels).astype(np.int8)

    def _covering(self, labels: npt.NDArray[np.int8], geometry: GridGeometry
                  ) -> tuple[npt.NDArray[np.int8], GridGeometry]:
        """The label grid padded with UNKNOWN (whole cells) to hold every cover point within the margin."""
        if not self.params.cover_xy_m:
            return labels, geometry
        r = geometry.resolution_m
        pts = np.asarray(self.params.cover_xy_m, np.float64)
        m = self.params.cover_margin_m
        x0, y0 = geometry.origin_xy_m
        rows, cols = geometry.shape
        left = max(0, int(math.ceil((x0 - (pts[:, 0].min() - m)) / r)))
        bottom = max(0, int(math.ceil((y0 - (pts[:, 1].min() - m)) / r)))
        right = max(0, int(math.ceil((pts[:, 0].max() + m - (x0 + cols * r)) / r)))
        top = max(0, int(math.ceil((pts[:, 1].max() + m - (y0 + rows * r)) / r)))
        if not (left or bottom or right or top):
            return labels, geometry
        padded = np.pad(labels, ((bottom, top), (left, right)), constant_values=UNKNOWN)
        return padded, GridGeometry(r, (x0 - left * r, y0 - bottom * r), padded.shape)

    def velocity(self) -> tuple[float, float]:
        """(v m/s, omega rad/s) from the odometry over the last window."""
        if len(self._odom) < 2:
            return (0.0, 0.0)
        (t0, a), (t1, b) = self._odom[0], self._odom[-1]
        dt = t1 - t0
        if dt <= 0:
            return (0.0, 0.0)
        forward = math.cos(a.theta_rad) * (b.x_m - a.x_m) + math.sin(a.theta_rad) * (b.y_m - a.y_m)
        return (forward / dt, math.remainder(b.theta_rad - a.theta_rad, math.tau) / dt)

    def command(self) -> WheelCommand:
        """The wheel set-point for the next control tick: the navigator's, at its period (stop until a map exists)."""
        if self._stamp_s is None or self._pose is None or self._labels is None:
            return WheelCommand(0.0, 0.0)
        if self._stamp_s - self._last_nav_s < self.params.control_period_s - 1e-9:
            return self._command
        self._last_nav_s = self._stamp_s
        step = self.navigator.command(self._stamp_s, self._pose, self.velocity(), self._labels, self._geometry,
                                      self._obstacles_xy, visited_xy=self._visited_xy)
        self._step = step
        if step.state in ("reached", "blocked"):
            self._events.append(step)
        self._command = step.command
        return self._command


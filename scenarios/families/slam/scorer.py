"""Scoring of SLAM and navigation runs (paper 004) against what only the simulator knows.

Per tick: the true base pose at every vertex a back end adds (so each back end is scored at its own keyframes), the
closures each accepts, contacts between the robot and the scene, and in the closed loop the navigator's goal
events. At the end: ATE / RPE at the keyframes (evo), Table I's checkpoints, loop-closure precision and recall
against the true revisits, and every floor camera's global map against the simulator's occupancy grid. With
segmentation rendered (`sensors.segmentation`), the colour oracles of colour_bound.py for every floor camera.

Decisions:
- The true grid rasterises the static scene between 2 cm and the robot's body height plus 0.1 m: what a robot
  of this height can collide with (desk tops at 0.72 m are not obstacles for a Pioneer; their legs are). The floor
  camera sees the floor under a desk, so this is the grid its map should match.
- A collision is a contact episode between a robot geom and a static geom other than the floor (collision_log.py,
  which also writes what each touched and whether DWA's map held it there). `contact_time_s` adds up the time in
  contact, so a long push still shows.
- The map frame is the odometry frame, which starts at the true spawn pose: T_world_map is the identity for the
  maps and the checkpoints. ATE is evo's APE aligned at the first pose (the first keyframe comes a frame after
  the start), as `evo_ape tum trajectory_<back end>_true.tum trajectory_<back end>.tum --align_origin` gives it.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from rigbench.algorithms.navigation.node import NavReport
from rigbench.algorithms.slam.pipeline import ODOMETRY_BACKEND
from rigbench.algorithms.slam.types import UNKNOWN, GridGeometry, LoopClosure
from rigbench.algorithms.types import Observation, Pose2D
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.common.trajectory import path_length_m
from rigbench.scenarios.families.slam.collision_log import CollisionLog
from rigbench.scenarios.families.slam.colour_bound import ColourSamples
from rigbench.scenarios.families.slam.host import SlamHostOutput
from rigbench.scenarios.families.slam.loop_metrics import (
    checkpoint_errors,
    checkpoint_metric_values,
    closures_correct,
    loop_closure_scores,
    loop_metric_values,
)
from rigbench.scenarios.families.slam.map_io import write_run_map
from rigbench.scenarios.families.slam.map_metrics import labels_in_world, map_metric_values, map_scores
from rigbench.scenarios.families.slam.trajectory_io import planar_errors
from rigbench.scenarios.families.slam.task import scene_floor_bounds
from rigbench.sim.ground_truth import GeomClasses, OccupancyGrid, Truth, occupancy_grid
from rigbench.sim.robot_spec import ROBOT_SPECS

GRID_BAND_BOTTOM_M = 0.02
GRID_BAND_MARGIN_M = 0.1
# The truth grid's ring around the floor (true_grid): more than the 5 cm obstacle tolerance (map_metrics.TOL_M), so
# a wall's foot mapped a few cm off finds the occupied ring within tolerance.
FLOOR_MARGIN_M = 0.1
EXPLORED_AT_S = 60.0
CHECKPOINT_STREAM = 4004  # the checkpoints' random stream, beside the run's seed


def true_grid(ctx: RunContext) -> OccupancyGrid:
    """The simulator's occupancy grid of the scene at the map's resolution, over the scene's floor and a ring of
    FLOOR_MARGIN_M around it, where everything off the floor counts as occupied.

    The office's walls stand just off its floor plane (their inner faces are its edges, scenes/office.xml), so a grid
    over the floor alone held no wall: a wall mapped a cell inside the floor counted as a false obstacle metres from
    the nearest occupied cell, and the walls had no boundary to measure boundary errors against. Off the floor there
    is nothing to stand on, so it is not free space, whatever stands there.
    """
    robot = ROBOT_SPECS[ctx.spec.world.robot]
    world = ctx.world
    floor = scene_floor_bounds(ctx.spec.world.scene)
    bounds = None if floor is None else (floor[0] - FLOOR_MARGIN_M, floor[1] - FLOOR_MARGIN_M,
                                         floor[2] + FLOOR_MARGIN_M, floor[3] + FLOOR_MARGIN_M)
    grid = occupancy_grid(world.model, world.data, resolution_m=ctx.spec.slam.map_resolution_m,
                          z_band_m=(GRID_BAND_BOTTOM_M, robot.body_height_m + GRID_BAND_MARGIN_M),
                          bounds_xy_m=bounds, robot_prefix=world.names.robot)
    if floor is None:
        return grid
    rows, cols = grid.occupied.shape
    x = grid.origin_xy_m[0] + (np.arange(cols) + 0.5) * grid.resolution_m
    y = grid.origin_xy_m[1] + (np.arange(rows) + 0.5) * grid.resolution_m
    off_floor = ~(((y >= floor[1]) & (y <= floor[3]))[:, None] & ((x >= floor[0]) & (x <= floor[2]))[None, :])
    return OccupancyGrid(grid.occupied | off_floor, grid.resolution_m, grid.origin_xy_m)


class _BackendTrack:
    """One back end as the scorer follows it: the true pose at each of its vertices, its latest poses, closures."""

    def __init__(self) -> None:
        self.stamps_s: list[float] = []
        self.true_xytheta: list[tuple[float, float, float]] = []
        self.poses = np.zeros((0, 3))
        self.closures: list[LoopClosure] = []
        self.rejected: list[LoopClosure] = []  # detected, refused by the back end's verification

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Stamps, true poses and estimated poses of the vertices both know."""
        n = min(len(self.stamps_s), len(self.poses))
        return np.array(self.stamps_s[:n]), np.array(self.true_xytheta[:n]).reshape(-1, 3), self.poses[:n]

    def ate_m(self) -> float:
        stamps, true, est = self.arrays()
        return planar_errors(stamps, true, est).ate_m if len(stamps) >= 2 else math.nan

    def loop_scores(self):
        _, true, _ = self.arrays()
        return loop_closure_scores(true, [(c.current, c.previous, c.heading_deg) for c in self.closures
                                          if c.current < len(true)])

    def rejected_true(self) -> int:
        """How many of the refused closures the truth would have called correct (what verification cost)."""
        _, true, _ = self.arrays()
        pairs = [(c.current, c.previous, c.heading_deg) for c in self.rejected if c.current < len(true)]
        return int(np.count_nonzero(closures_correct(true, pairs))) if pairs else 0


class SlamScorer:
    def __init__(self, ctx: RunContext) -> None:
        self.ctx = ctx
        spec = ctx.spec
        self.slam = spec.slam
        self.entries = {c.name: c for c in spec.cameras}
        self.robot = ROBOT_SPECS[spec.world.robot]
        model = ctx.world.model
        classes = GeomClasses(model, ctx.world.names.robot)
        self._robot_geom = classes.cls == GeomClasses.ROBOT
        self._obstacle_geom = (classes.cls == GeomClasses.STATIC) & (model.geom_type != mujoco.mjtGeom.mjGEOM_PLANE)
        self.backends: dict[str, _BackendTrack] = {}
        self.collision_log = CollisionLog(model, self._robot_geom, self._obstacle_geom)
        self._true_path: list[np.ndarray] = []
        self._last_node = None
        self._explored_60 = math.nan
        self._goal_errors: list[float] = []
        self._goals_reached = 0
        self._goals_given_up = 0
        self._stalls = 0
        self.grid = true_grid(ctx)  # the scene is static: rasterised once
        self._colours = self._colour_samples(ctx, classes) if spec.sensors.segmentation else {}

    def _colour_samples(self, ctx: RunContext, classes: GeomClasses) -> dict[str, ColourSamples]:
        """Per floor camera, the samples of the colour oracles (colour_bound.py), on the pixels its classifier
        samples."""
        from rigbench.algorithms.slam.free_space import FreeSpaceClassifier
        from rigbench.scenarios.families.slam.calibration import ensure_calibration
        from rigbench.scenarios.families.slam.host import node_params

        model = ctx.world.model
        floor_geom = (classes.cls == GeomClasses.STATIC) & (model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)
        self._free_space = dict(node_params(ctx).floor)
        out = {}
        for name, params in self._free_space.items():
            homography = ensure_calibration(ctx.spec.world.robot, self.entries[name])
            classifier = FreeSpaceClassifier(homography, ctx.calibration[name].intrinsics, params)
            out[name] = ColourSamples(classifier.pixels, classifier.pixel_cells, floor_geom, self._obstacle_geom)
        return out

    # -- per tick ----------------------------------------------------------------------------------------------------
    def observe(self, obs: Observation, truth: Truth, output: object) -> dict[str, float]:
        if truth.T_world_base is not None:
            self._true_path.append(truth.T_world_base)
        host = output if isinstance(output, SlamHostOutput) else None
        self.collision_log.observe(obs.stamp_s, truth, None if host is None else host.nav,
                                   None if host is None else host.node.pose)
        if host is None:
            return {}
        node = output.node
        for name, samples in self._colours.items():
            frame, segmentation = obs.frames.get(name), truth.segmentation.get(name)
            if frame is not None and segmentation is not None:  # the node classified this frame at this tick
                samples.add(frame.image, segmentation, node.local_maps[name].llr.reshape(-1))
        self._last_node = node
        series: dict[str, float] = {}
        p = truth.base_pose
        for name, out in node.backends.items():
            if out is None:
                continue
            track = self.backends.setdefault(name, _BackendTrack())
            if out.keyframe is not None and p is not None:
                track.stamps_s.append(obs.stamp_s)
                track.true_xytheta.append((p.x_m, p.y_m, p.theta_rad))
            track.poses = out.poses
            track.closures.extend(out.closures)
            track.rejected.extend(r.closure for r in out.rejected)
            if name == self.slam.primary and out.keyframe is not None and p is not None:
                est = out.poses[out.keyframe]
                series["slam_error_m"] = float(math.hypot(est[0] - p.x_m, est[1] - p.y_m))
        if math.isnan(self._explored_60) and obs.stamp_s >= EXPLORED_AT_S:  # stays NaN (left out) in a shorter run
            self._explored_60 = self._map_scores(node, self.slam.floor_cameras[0]).explored_area_m2
        if output.nav is not None:
            self._goal_events(output.nav, truth)
            self._stalls = output.nav.stalls
        return series

    def _goal_events(self, nav: NavReport, truth: Truth) -> None:
        """Each goal the navigator reached or gave up since the last tick, scored where the robot truly is."""
        for step in nav.events:
            if step.state == "reached":
                self._goals_reached += 1
                if truth.base_pose is not None and step.goal is not None:
                    self._goal_errors.append(math.hypot(truth.base_pose.x_m - step.goal.x_m,
                                                        truth.base_pose.y_m - step.goal.y_m))
            else:
                self._goals_given_up += 1

    # -- the end -----------------------------------------------------------------------------------------------------
    def _explored_fraction(self, node) -> float:
        """The truly free floor the primary map knows (free or obstacle) over all of the room's free floor."""
        grid = self.grid
        global_map = node.maps[self.slam.floor_cameras[0]]
        truth_geometry = GridGeometry(grid.resolution_m, grid.origin_xy_m, grid.occupied.shape)
        labels = labels_in_world(global_map.labels(), global_map.geometry, Pose2D(0.0, 0.0, 0.0), truth_geometry)
        free = ~grid.occupied
        return float(np.count_nonzero(free & (labels != UNKNOWN))) / max(int(np.count_nonzero(free)), 1)

    def _map_scores(self, node, camera: str):
        grid = self.grid
        global_map = node.maps[camera]
        truth_geometry = GridGeometry(grid.resolution_m, grid.origin_xy_m, grid.occupied.shape)
        labels_world = labels_in_world(global_map.labels(), global_map.geometry, Pose2D(0.0, 0.0, 0.0), truth_geometry)
        radius = 0.5 * math.hypot(self.robot.body_length_m, self.robot.body_width_m)
        return map_scores(labels_world, grid.occupied, truth_geometry, robot_radius_m=radius)

    def finish(self, out_dir: Path | None = None) -> dict[str, float]:
        primary = self.backends.get(self.slam.primary)
        if primary is None or len(primary.stamps_s) < 2:
            raise RuntimeError("the SLAM node made fewer than two keyframes: no trajectory to score")
        metrics: dict[str, float] = {"keyframes": float(len(primary.poses))}
        for name, track in self.backends.items():
            metrics[f"ate_m_{name}"] = track.ate_m()
            if name != ODOMETRY_BACKEND:
                metrics.update(loop_metric_values(track.loop_scores(), name))
                metrics[f"lc_rejected_{name}"] = float(len(track.rejected))
                metrics[f"lc_rejected_true_{name}"] = float(track.rejected_true())
        metrics.update(loop_metric_values(primary.loop_scores()))
        stamps, true, est = primary.arrays()
        errors = planar_errors(stamps, true, est)
        metrics["ate_m"], metrics["rpe_m_per_m"] = errors.ate_m, errors.rpe_trans_m_per_m
        odometry = metrics.get(f"ate_m_{ODOMETRY_BACKEND}", math.nan)
        metrics["ate_ratio_to_odometry"] = metrics["ate_m"] / odometry if odometry > 0 else math.nan
        rng = np.random.default_rng([self.ctx.seed, CHECKPOINT_STREAM])
        metrics.update(checkpoint_metric_values(checkpoint_errors(true, est, Pose2D(0.0, 0.0, 0.0), rng=rng,
                                                                  count=self.slam.checkpoints)))
        if "front" in self.backends and "front_back" in self.backends:
            front, both = self.backends["front"], self.backends["front_back"]
            metrics["closures_front_back_over_front"] = (len(both.closures) / len(front.closures) if front.closures
                                                         else math.inf if both.closures else 1.0)
            metrics["ate_front_back_over_front"] = both.ate_m() / front.ate_m() if front.ate_m() > 0 else math.nan
        metrics["collisions"] = float(len(self.collision_log.episodes))
        metrics["contact_time_s"] = self.collision_log.contact_time_s
        metrics["path_length_m"] = path_length_m(self._true_path)
        grid = self.grid
        for camera in self.slam.floor_cameras:
            metrics.update(map_metric_values(self._map_scores(self._last_node, camera),
                                             self.entries[camera].floor_preset))
        for camera, samples in self._colours.items():
            params = self._free_space[camera]
            bound = samples.bound(params.n_gaussians, params.min_variance, params.random_state)
            if bound is not None:
                metrics.update(bound.metric_values(self.entries[camera].floor_preset))
        if self.slam.nav is not None:
            metrics["explored_fraction"] = self._explored_fraction(self._last_node)
            metrics["explored_area_m2_60s"] = self._explored_60
            metrics["goals_reached"] = float(self._goals_reached)
            metrics["goals_given_up"] = float(self._goals_given_up)
            metrics["stalls"] = float(self._stalls)
            metrics["goal_error_m"] = float(np.mean(self._goal_errors)) if self._goal_errors else math.nan
            metrics["time_between_collisions_s"] = self.ctx.spec.duration_s / (metrics["collisions"] + 1)
            unseen = self.collision_log.unseen()
            metrics["collisions_unseen"] = math.nan if unseen is None else float(unseen)
        if out_dir is not None:
            self._write(out_dir, primary, grid)
        # A ratio of nothing (precision without closures, an error without goals, the area at 60 s of a shorter run)
        # is left out rather than reported as NaN: a criterion that asks for it fails as missing, and a batch's
        # other seeds still give the metric its baseline.
        return {k: v for k, v in metrics.items() if math.isfinite(v)}

    def _write(self, out_dir: Path, primary: _BackendTrack, grid: OccupancyGrid) -> None:
        from rigbench.scenarios.families.slam.plots import plot_maps, plot_trajectories
        from rigbench.scenarios.families.slam.trajectory_io import write_tum

        for name, track in self.backends.items():  # each back end has its own keyframes, so its own truth file
            stamps, true, est = track.arrays()
            write_tum(out_dir / f"trajectory_{name}.tum", stamps, est)
            write_tum(out_dir / f"trajectory_{name}_true.tum", stamps, true)
        plot_trajectories(out_dir / "slam_trajectories.png", primary, self.backends, grid)
        plot_maps(out_dir / "slam_maps.png", self._last_node, grid,
                  {c: self.entries[c].floor_preset for c in self.slam.floor_cameras})
        self.collision_log.write_csv(out_dir / "collisions.csv")
        for camera in self.slam.floor_cameras:  # what a later run can navigate on (`slam.nav.prior_map`)
            write_run_map(out_dir / f"map_{camera}.yaml", self._last_node.maps[camera], self.ctx, camera)

"""Placement benchmark (issue 11 item 11): time against the number of cameras and of paths, beside the naive way.

- The iterative form (eq. 5, `place_cameras_2d` with its grid search and refinement) for 1, 2, 4 and 8 cameras and
  5, 20 and 80 paths: median milliseconds over `repeats`, the configurations interleaved within each repeat so
  that a busy machine slows them alike; the time per camera and the ratio t(n) / t(1) show the growth in n, and
  the evaluation counts (exactly n k m on the grid) show it without the noise of a clock.
- The naive way, the joint grid search over all cameras' poses together (`place_cameras_joint_2d`, k^n tuples),
  beside the iterative form on the same coarse grid without refinement, for 1 and 2 cameras and 5 paths, timed
  interleaved in the same run; with their objectives (the joint search's is the grid's optimum, so the ratio says
  what the iterative form gives up).

The scene is synthetic: a 20 x 20 m courtyard where the cameras may stand anywhere, paths of 2 to 6 m (the
default minimum length up to a long walk) centred in its middle 12 x 12 m at random headings, seen by a
320 x 240 camera with a 60 degree horizontal field of view. Nothing is rendered.
"""

from __future__ import annotations

import math
import time

import numpy as np

from rigbench.algorithms.placement.optimise import FeasibleRegion, Search2D, place_cameras_2d, place_cameras_joint_2d
from rigbench.algorithms.placement.paths import PathSegment
from rigbench.algorithms.types import CameraIntrinsics

WIDTH_PX, HEIGHT_PX, HFOV_DEG = 320, 240, 60.0
COURTYARD_M = 20.0
# The timed grid: 0.5 m and 10 degree steps (1,681 positions x 36 headings) keep a run of all sizes to seconds on a
# shared 2-core machine; the default grid (0.25 m, 5 degrees) costs 8 times as much per camera, alike for every n.
TIMED_SEARCH = Search2D(spacing_m=0.5, yaw_steps=36)
# The naive way's grid: 2 m and 30 degree steps (121 positions x 12 headings = 1,452 poses), so that its k^2 pose
# pairs for two cameras still run in about a second.
NAIVE_SPACING_M, NAIVE_YAW_STEPS, NAIVE_PATHS = 2.0, 12, 5


def _intrinsics() -> CameraIntrinsics:
    f_px = WIDTH_PX / 2 / math.tan(math.radians(HFOV_DEG / 2))
    return CameraIntrinsics(WIDTH_PX, HEIGHT_PX, f_px, f_px, WIDTH_PX / 2, HEIGHT_PX / 2)


def _paths(n: int, rng: np.random.Generator) -> list[PathSegment]:
    centre = rng.uniform(4.0, COURTYARD_M - 4.0, (n, 2))
    return [PathSegment(float(phi), float(x), float(y), float(length))
            for phi, (x, y), length in zip(rng.uniform(-np.pi, np.pi, n), centre, rng.uniform(2.0, 6.0, n))]


def bench_placement(cameras: tuple[int, ...] = (1, 2, 4, 8), paths: tuple[int, ...] = (5, 20, 80),
                    naive_cameras: tuple[int, ...] = (1, 2), repeats: int = 3, seed: int = 0) -> dict:
    """Median milliseconds of the iterative placement per (cameras, paths), and the naive joint search beside it."""
    rng = np.random.default_rng(seed)
    intrinsics = _intrinsics()
    region = FeasibleRegion.box(0.0, 0.0, COURTYARD_M, COURTYARD_M)
    path_sets = {m: _paths(m, rng) for m in paths}
    timings: dict[tuple[int, int], list[float]] = {(n, m): [] for n in cameras for m in paths}
    evaluations: dict[tuple[int, int], int] = {}
    for _ in range(repeats):
        for n, m in timings:
            t0 = time.perf_counter()
            placement = place_cameras_2d(path_sets[m], n, region, intrinsics, TIMED_SEARCH)
            timings[n, m].append(time.perf_counter() - t0)
            evaluations[n, m] = placement.evaluations
    result: dict = {"repeats": repeats, "grid_poses": len(region.grid(TIMED_SEARCH.spacing_m)) * TIMED_SEARCH.yaw_steps}
    for (n, m), seconds in timings.items():
        ms = 1e3 * float(np.median(seconds))
        result[f"iterative_ms_n{n}_m{m}"] = round(ms, 1)
        result[f"iterative_ms_per_camera_n{n}_m{m}"] = round(ms / n, 1)
        result[f"iterative_time_ratio_n{n}_to_n{cameras[0]}_m{m}"] = round(
            ms / (1e3 * float(np.median(timings[cameras[0], m]))), 2)
        result[f"iterative_evaluations_n{n}_m{m}"] = evaluations[n, m]

    naive_paths = path_sets.get(NAIVE_PATHS) or _paths(NAIVE_PATHS, rng)
    coarse = Search2D(spacing_m=NAIVE_SPACING_M, yaw_steps=NAIVE_YAW_STEPS, refine=False)
    joint_s: dict[int, list[float]] = {n: [] for n in naive_cameras}
    greedy_s: dict[int, list[float]] = {n: [] for n in naive_cameras}
    for _ in range(repeats):
        for n in naive_cameras:
            t0 = time.perf_counter()
            joint = place_cameras_joint_2d(naive_paths, n, region, intrinsics, spacing_m=NAIVE_SPACING_M,
                                           yaw_steps=NAIVE_YAW_STEPS)
            t1 = time.perf_counter()
            greedy = place_cameras_2d(naive_paths, n, region, intrinsics, coarse)
            t2 = time.perf_counter()
            joint_s[n].append(t1 - t0)
            greedy_s[n].append(t2 - t1)
            result[f"naive_evaluations_n{n}"] = joint.evaluations
            result[f"naive_iterative_evaluations_n{n}"] = greedy.evaluations
            result[f"naive_objective_n{n}"] = round(joint.objective, 4)
            result[f"naive_iterative_objective_n{n}"] = round(greedy.objective, 4)
    result["naive_grid_poses"] = len(region.grid(NAIVE_SPACING_M)) * NAIVE_YAW_STEPS
    for n in naive_cameras:
        joint_ms, greedy_ms = 1e3 * float(np.median(joint_s[n])), 1e3 * float(np.median(greedy_s[n]))
        result[f"naive_ms_n{n}"] = round(joint_ms, 1)
        result[f"naive_iterative_ms_n{n}"] = round(greedy_ms, 1)
        result[f"naive_time_ratio_n{n}"] = round(joint_ms / greedy_ms, 1)
    return result

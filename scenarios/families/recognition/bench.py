"""`rigbench bench recognition`: milliseconds per stage of paper 003's pipeline, each beside a naive way in the same
run, on frames rendered here (an Xtion at QVGA 1.5 m from each of a few objects, its noise model on).

- segmentation per frame: the pipeline's (downsampled before normals and planes) against the same steps on every
  valid pixel (the naive way: no voxel grid);
- VFH per cluster: the vectorised histogram against PCL's loop written out per point (vfh_reference);
- Viterbi per track of 30 observations over 20 objects x 8 views: the block-diagonal form against the dense N x N
  one.
Medians over repeats; the machine is reported beside the figures (rigbench.scenarios.provenance).
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

BENCH_OBJECTS = ("office_chair", "penguin", "suitcase", "fan", "box_medium")


def _median_ms(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def _frames(n: int):
    """n depth frames of the objects (QVGA Xtion, noise on) and the camera's calibration."""
    from rigbench.scenarios.families.recognition.database_build import (
        ALONE_SPACING_M,
        free_joint_adr,
        place_robot,
        view_pose,
    )
    from rigbench.sim import presets
    from rigbench.sim.objects import ObjectPlacement, add_objects
    from rigbench.sim.sensors import SensorConfig, SensorSuite
    from rigbench.sim.world import World, WorldConfig, compile_mjcf, compose

    cam = presets.xtion("rgbd", width_px=320, height_px=240, rate_hz=30.0, yaw_deg=90.0, pitch_deg=0.0)
    config = WorldConfig(scene="object_room", robot="pioneer3dx", spawn=(0.0, 0.0, 0.0), rig=None, cameras=(cam,))
    root, names = compose(config)
    centres = [((i - 2) * ALONE_SPACING_M, 0.0) for i in range(len(BENCH_OBJECTS))]
    placements = [ObjectPlacement(f"b{i}", k, x, y, 0.0) for i, (k, (x, y)) in enumerate(zip(BENCH_OBJECTS, centres))]
    add_objects(placements)(root)
    world = World(compile_mjcf(root), names, config)
    suite = SensorSuite(world, SensorConfig(), scenario="bench/recognition", seed=0)
    try:
        calibration = suite.calibration()["rgbd"]
        adr = free_joint_adr(world)
        frames, step = [], 0
        for i in range(n):
            centre = np.array(centres[i % len(centres)])
            place_robot(world, adr, *view_pose(centre, 2 * math.pi * i / max(n, 1), 1.5, calibration.T_base_camera))
            while "rgbd" not in suite.due_cameras(step):
                step += 1
            obs, _ = suite.capture(step)
            step += 1
            frames.append(obs.frames["rgbd"])
    finally:
        suite.close()
    return frames, calibration


def bench_recognition(frames: int = 20, clusters: int = 20) -> dict:
    from rigbench.algorithms.recognition import hmm
    from rigbench.algorithms.recognition.pipeline import segmentation_params
    from rigbench.algorithms.recognition.segmentation import Segmenter, calibrate_floor
    from rigbench.algorithms.recognition.vfh import vfh, vfh_reference
    from rigbench.scenarios.provenance import machine

    rendered, calibration = _frames(frames)
    params = segmentation_params()
    floor = calibrate_floor(rendered[0].depth_m, rendered[0].intrinsics, calibration.T_base_camera, params)
    fast = Segmenter(rendered[0].intrinsics, calibration.T_base_camera, floor, params)
    naive = Segmenter(rendered[0].intrinsics, calibration.T_base_camera, floor,
                      dataclasses.replace(params, voxel_m=1e-4))  # a voxel far below a pixel: every point kept
    seg_fast = [_median_ms(lambda f=f: fast.segment(f.depth_m), 3) for f in rendered]
    seg_naive = [_median_ms(lambda f=f: naive.segment(f.depth_m), 1) for f in rendered[:3]]
    found = [c for f in rendered for c in fast.segment(f.depth_m)][:clusters]
    if not found:
        raise RuntimeError("the benchmark frames gave no cluster")
    points = [len(c.points_cam) for c in found]
    vfh_fast = [_median_ms(lambda c=c: vfh(c.points_cam, c.normals_cam), 5) for c in found]
    vfh_loop = [_median_ms(lambda c=c: vfh_reference(c.points_cam, c.normals_cam), 1) for c in found[:3]]
    rng = np.random.default_rng(0)
    n_obj, n_view, k, steps = 20, 8, 8, 30
    observations = [(rng.choice(n_obj * n_view, k, replace=False), rng.dirichlet(np.ones(k))) for _ in range(steps)]
    deltas = rng.normal(0.0, math.radians(5.0), steps - 1)
    bearings = np.arange(n_view) * 2 * math.pi / n_view
    block = _median_ms(lambda: hmm.decode(observations, deltas, n_obj, bearings), 7)
    dense = _median_ms(lambda: hmm.decode_dense(observations, deltas, n_obj, bearings), 3)
    return {
        "machine": machine(),
        "segmentation_ms_per_frame": round(float(np.median(seg_fast)), 2),
        "segmentation_naive_ms_per_frame": round(float(np.median(seg_naive)), 2),
        "segmentation_speedup": round(float(np.median(seg_naive) / np.median(seg_fast)), 1),
        "cluster_points_median": int(np.median(points)),
        "vfh_ms_per_cluster": round(float(np.median(vfh_fast)), 3),
        "vfh_loop_ms_per_cluster": round(float(np.median(vfh_loop)), 2),
        "vfh_speedup": round(float(np.median(vfh_loop) / np.median(vfh_fast)), 1),
        "viterbi_ms_per_track": round(block, 3),
        "viterbi_dense_ms_per_track": round(dense, 3),
        "viterbi_speedup": round(dense / block, 1),
        "goal_vfh_ms_per_cluster": 2.0,
    }

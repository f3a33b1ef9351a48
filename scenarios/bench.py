"""`rigbench bench render`: rig steps per second of this renderer against the naive way, in the same run.

A rig step renders 4 Guidance units' left grey cameras (2 of them with depth), the floor camera and the RGB-D
sensor's colour and depth, in the office scene, while the robot moves along the office loop (set kinematically, so
every view changes each step). The naive way is one `mujoco.Renderer` per camera with MuJoCo's default visual
settings (shadows, 4x multisampling), depth as a second render.
"""

from __future__ import annotations

import os
import platform
import time

import numpy as np

from rigbench.sim import presets
from rigbench.sim.conventions import yaw_to_quat_wxyz
from rigbench.sim.render import NaiveRenderer, TiledRenderer, ViewRequest
from rigbench.sim.rig import RigConfig
from rigbench.sim.world import World, WorldConfig

BENCH_RIG = RigConfig(units=("front", "back", "left", "right"), depth_units=("front", "back"))
BENCH_CAMERAS = (presets.floor_camera(), presets.xtion())


def _world(sensor_visuals: bool) -> tuple[World, list[ViewRequest]]:
    world = World.build(WorldConfig(scene="office", robot="patrolbot", rig=BENCH_RIG, cameras=BENCH_CAMERAS,
                                    sensor_visuals=sensor_visuals))
    cams = world.names.cameras
    requests = [ViewRequest(cams[f"{u}/left"], 320, 240, grey=True, depth=u in BENCH_RIG.depth_units)
                for u in BENCH_RIG.units]
    requests.append(ViewRequest(cams["floor"], 320, 240))
    requests.append(ViewRequest(cams["rgbd"], 640, 480, depth=True))
    return world, requests


def _path(world: World, steps: int) -> np.ndarray:
    """(steps, 3) x, y, yaw along the scene's loop at 0.4 m/s and 20 Hz."""
    names = sorted(world.model.site(i).name for i in range(world.model.nsite)
                   if world.model.site(i).name.startswith("loop_"))
    pts = np.array([world.data.site(n).xpos[:2] for n in names] + [world.data.site(names[0]).xpos[:2]])
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = (np.arange(steps) * 0.4 / 20.0) % seg.sum()
    cum = np.concatenate([[0], np.cumsum(seg)])
    i = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    frac = (s - cum[i]) / seg[i]
    xy = pts[i] + (pts[i + 1] - pts[i]) * frac[:, None]
    yaw = np.arctan2(*(pts[i + 1] - pts[i]).T[::-1])
    return np.column_stack([xy, yaw])


def _time(world: World, renderer, path: np.ndarray, steps: int, warmup: int) -> float:
    qpos = world.data.joint(world.names.robot).qpos
    times = []
    for k in range(warmup + steps):
        x, y, yaw = path[k % len(path)]
        qpos[:3] = [x, y, 0.002]
        qpos[3:7] = yaw_to_quat_wxyz(yaw)
        world.forward()
        t0 = time.perf_counter()
        renderer.render(world.data)
        if k >= warmup:
            times.append(time.perf_counter() - t0)
    return 1.0 / float(np.median(times))


def bench_render(steps: int = 200, naive_steps: int = 12) -> dict:
    fast_world, requests = _world(sensor_visuals=True)
    path = _path(fast_world, max(steps, naive_steps) + 20)
    with TiledRenderer(fast_world.model, requests) as r:
        tiled = _time(fast_world, r, path, steps, warmup=10)
    with TiledRenderer(fast_world.model, requests, cull=False) as r:
        tiled_nocull = _time(fast_world, r, path, max(steps // 2, 10), warmup=5)
    with NaiveRenderer(fast_world.model, requests) as r:
        per_camera_fast = _time(fast_world, r, path, max(steps // 2, 10), warmup=5)
    naive_world, naive_requests = _world(sensor_visuals=False)
    with NaiveRenderer(naive_world.model, naive_requests) as r:
        naive = _time(naive_world, r, path, naive_steps, warmup=2)
    return {
        "machine": f"{platform.machine()} {os.cpu_count()} cpu, MUJOCO_GL={os.environ.get('MUJOCO_GL')}",
        "rig": "4 grey 320x240 (2 with depth) + floor 320x240 RGB + RGB-D 640x480 RGB+depth, office scene",
        "rigbench_steps_per_s": tiled,
        "rigbench_no_cull_steps_per_s": tiled_nocull,
        "per_camera_renderers_sensor_visuals_steps_per_s": per_camera_fast,
        "naive_steps_per_s": naive,
        "ratio_vs_naive": tiled / naive,
        "rtf_at_20hz": tiled / 20.0,
    }

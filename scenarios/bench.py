"""`rigbench bench render`: rig steps per second of this renderer against the naive way, in the same run.

A rig step renders 4 Guidance units' left grey cameras (2 of them with depth), the floor camera and the RGB-D
sensor's colour and depth, in the office scene, while the robot moves along the office loop (set kinematically, so
every view changes each step). The naive way is one `mujoco.Renderer` per camera with MuJoCo's default visual
settings (shadows, 4x multisampling), depth as a second render. Beside steps per second (the median step) it reports
CPU time per step (all threads; steadier than wall time when other work shares the machine), where the tiled
renderer's time goes by stage, and the tiled renderer with nearest-mipmap texture sampling, which is not the default
because it changes pixels.
"""

from __future__ import annotations

import contextlib
import os
import platform
import time
from dataclasses import dataclass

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


@dataclass(frozen=True)
class _Timing:
    steps_per_s: float  # 1 / the median wall time of a rig step
    cpu_ms_per_step: float  # mean CPU time of the process (all its threads, llvmpipe's included) per rig step
    stage_ms_per_step: dict[str, float]  # TiledRenderer only: mean wall ms per rig step by render stage


class _Timer:
    """One renderer's rig steps, timed in blocks that take turns with the other renderers' blocks, so that every
    renderer sees the same load from whatever else runs on the machine and their ratios hold even when it is busy."""

    def __init__(self, world: World, renderer: TiledRenderer | NaiveRenderer, *, steps_per_block: int) -> None:
        self._world, self._renderer, self.steps_per_block = world, renderer, steps_per_block
        self._times: list[float] = []
        self._cpu_s = 0.0
        self._stage_s = dict.fromkeys(getattr(renderer, "seconds", {}), 0.0)

    def _step(self, path: np.ndarray, k: int) -> float:
        qpos = self._world.data.joint(self._world.names.robot).qpos
        x, y, yaw = path[k % len(path)]
        qpos[:3] = [x, y, 0.002]
        qpos[3:7] = yaw_to_quat_wxyz(yaw)
        self._world.forward()
        t0 = time.perf_counter()
        self._renderer.render(self._world.data)
        return time.perf_counter() - t0

    def warm_up(self, path: np.ndarray, steps: int) -> None:
        for k in range(steps):
            self._step(path, k)

    def block(self, path: np.ndarray, first: int) -> None:
        """Rig steps first, first + 1, ... of `path`, timed. One untimed step comes first, as the first frame after
        another renderer ran finds cold caches; not for a block of a single step (the naive renderer's take
        seconds)."""
        if self.steps_per_block > 1:
            self._step(path, first - 1)
        stages_before = dict(getattr(self._renderer, "seconds", {}))
        cpu_before = time.process_time()
        # CPU time counts the pose updates too (world.forward, a few tens of microseconds a step).
        self._times += [self._step(path, k) for k in range(first, first + self.steps_per_block)]
        self._cpu_s += time.process_time() - cpu_before
        for name, seconds in getattr(self._renderer, "seconds", {}).items():
            self._stage_s[name] += seconds - stages_before[name]

    def result(self) -> _Timing:
        n = len(self._times)
        return _Timing(1.0 / float(np.median(self._times)), 1e3 * self._cpu_s / n,
                       {name: 1e3 * seconds / n for name, seconds in self._stage_s.items()})


def bench_render(steps: int = 200, naive_steps: int = 12) -> dict:
    """Rig steps per second of each renderer, in `naive_steps` rounds: per round, every renderer renders its share
    of the same stretch of the path (the tiled renderer about `steps / naive_steps` rig steps, the other fast ones
    half that, the naive one a single step)."""
    fast_world, requests = _world(sensor_visuals=True)
    naive_world, naive_requests = _world(sensor_visuals=False)
    rounds = max(naive_steps, 1)
    tiled_block = max(-(-steps // rounds), 2)
    half_block = max(tiled_block // 2, 2)
    path = _path(fast_world, rounds * tiled_block + 20)
    with contextlib.ExitStack() as stack:
        def timer(world: World, renderer: TiledRenderer | NaiveRenderer, steps_per_block: int) -> _Timer:
            return _Timer(world, stack.enter_context(renderer), steps_per_block=steps_per_block)

        timers = {
            "tiled": timer(fast_world, TiledRenderer(fast_world.model, requests), tiled_block),
            "no_cull": timer(fast_world, TiledRenderer(fast_world.model, requests, cull=False), half_block),
            "nearest_mipmap": timer(fast_world, TiledRenderer(fast_world.model, requests, trilinear=False),
                                    half_block),
            "per_camera": timer(fast_world, NaiveRenderer(fast_world.model, requests), half_block),
            "naive": timer(naive_world, NaiveRenderer(naive_world.model, naive_requests), 1),
        }
        for t in timers.values():
            t.warm_up(path, min(5, 2 * t.steps_per_block))
        order = list(timers.values())
        for r in range(rounds):
            # Alternate the order, so that no renderer always follows the same one.
            for t in order if r % 2 == 0 else order[::-1]:
                t.block(path, first=1 + r * tiled_block)
        results = {name: t.result() for name, t in timers.items()}
    tiled, naive, per_camera_fast = results["tiled"], results["naive"], results["per_camera"]
    tiled_nocull, tiled_nearest_mipmap = results["no_cull"], results["nearest_mipmap"]
    return {
        "machine": f"{platform.machine()} {os.cpu_count()} cpu, MUJOCO_GL={os.environ.get('MUJOCO_GL')}",
        "rig": "4 grey 320x240 (2 with depth) + floor 320x240 RGB + RGB-D 640x480 RGB+depth, office scene",
        "rigbench_steps_per_s": tiled.steps_per_s,
        "rigbench_no_cull_steps_per_s": tiled_nocull.steps_per_s,
        # Not the default: it changes pixels where textures are minified (sim.render.TiledRenderer).
        "rigbench_nearest_mipmap_steps_per_s": tiled_nearest_mipmap.steps_per_s,
        "per_camera_renderers_sensor_visuals_steps_per_s": per_camera_fast.steps_per_s,
        "naive_steps_per_s": naive.steps_per_s,
        "ratio_vs_naive": tiled.steps_per_s / naive.steps_per_s,
        "ratio_vs_per_camera_sensor_visuals": tiled.steps_per_s / per_camera_fast.steps_per_s,
        "rtf_at_20hz": tiled.steps_per_s / 20.0,
        # Less sensitive to other load on the machine than wall time: compare these across runs.
        "rigbench_cpu_ms_per_step": tiled.cpu_ms_per_step,
        "rigbench_nearest_mipmap_cpu_ms_per_step": tiled_nearest_mipmap.cpu_ms_per_step,
        "per_camera_renderers_sensor_visuals_cpu_ms_per_step": per_camera_fast.cpu_ms_per_step,
        # Where a rig step's wall time goes (sim.render.RENDER_STAGES, means); llvmpipe fills the pixels during
        # raster_readback.
        **{f"rigbench_{stage}_ms_per_step": ms for stage, ms in tiled.stage_ms_per_step.items()},
    }

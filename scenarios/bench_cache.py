"""`rigbench bench cache`: a parameter sweep of one method replayed from a stream cache against the same sweep run live.

The scenario is run once with `--cache` (the recording: a live run plus writing the stream), then every point of the
sweep runs twice, live and from the cache, interleaved so that a slow minute of the machine hits both alike. Each
point's metrics must be the same both ways (the cache is a stand-in only if they are); the speed-up is the live
sweep's wall time over the cached sweep's, with and without the recording's cost.
"""

from __future__ import annotations

import os
import platform
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

DEFAULT_SCENARIO = "camera_switch/static_block"
DEFAULT_PARAM = "selection.params.v_min_px"  # paper 000's speed threshold: the parameter one would sweep first
DEFAULT_VALUES = tuple(float(v) for v in np.round(np.linspace(0.5, 2.75, 10), 3))


def _metrics(result) -> dict[str, float]:
    if result.error is not None:
        raise RuntimeError(f"the run failed: {result.error}")
    return {k: v for k, v in result.metrics.items() if k != "rtf"}


def bench_cache(scenario: str = DEFAULT_SCENARIO, param: str = DEFAULT_PARAM,
                values: tuple[float, ...] = DEFAULT_VALUES) -> dict:
    from rigbench.scenarios import api

    folder = Path(tempfile.mkdtemp(prefix="rigbench-bench-cache-"))
    try:
        cache = folder / "stream"
        t0 = time.perf_counter()
        _metrics(api.run(scenario, cache=cache))  # raises if the recording run failed
        record_s = time.perf_counter() - t0
        cache_mb = sum(f.stat().st_size for f in cache.iterdir()) / 1e6
        live_s, cached_s, identical = [], [], True
        for value in values:
            t0 = time.perf_counter()
            live = _metrics(api.run(scenario, set={param: value}))
            live_s.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            replay = _metrics(api.run(scenario, set={param: value}, from_cache=cache))
            cached_s.append(time.perf_counter() - t0)
            identical = identical and replay == live
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    live_total, cached_total = float(sum(live_s)), float(sum(cached_s))
    return {
        "machine": f"{platform.machine()} {os.cpu_count()} cpu, MUJOCO_GL={os.environ.get('MUJOCO_GL')}",
        "scenario": scenario, "param": param, "points": len(values),
        "record_s": record_s, "cache_mb": cache_mb,
        "live_sweep_s": live_total, "cached_sweep_s": cached_total,
        "live_run_median_s": float(np.median(live_s)), "cached_run_median_s": float(np.median(cached_s)),
        "speedup": live_total / cached_total,
        "speedup_with_recording": live_total / (cached_total + record_s),
        "identical_metrics": identical,
    }


def bench_scenario(scenario: str, seed: int | None = None) -> dict:
    """One scenario at its own settings, its parts apart: a live run (writing a stream cache), then the method and the
    scorer alone on that cache (nothing rendered or stepped). Wall seconds per stage of each, and the real-time
    factor each part would allow on its own."""
    from rigbench.scenarios import api

    folder = Path(tempfile.mkdtemp(prefix="rigbench-bench-scenario-"))
    try:
        live = api.run(scenario, seed=seed, cache=folder / "stream")
        if live.error is not None:
            raise RuntimeError(f"the live run failed: {live.error}")
        replay = api.run(scenario, seed=seed, from_cache=folder / "stream")
        if replay.error is not None:
            raise RuntimeError(f"the replay failed: {replay.error}")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    sim_s = live.sim_s
    simulation = ("render", "sensor_models", "sensors_other", "people", "physics", "control")
    simulation_s = sum(live.stages_s[k] for k in simulation)
    out = {"machine": f"{platform.machine()} {os.cpu_count()} cpu, MUJOCO_GL={os.environ.get('MUJOCO_GL')}",
           "scenario": live.scenario, "seed": live.seed, "sim_s": sim_s,
           "live_wall_s": live.wall_s, "live_rtf": sim_s / live.wall_s,
           "replay_wall_s": replay.wall_s, "replay_rtf": sim_s / replay.wall_s,
           "simulation_s": simulation_s, "simulation_rtf": sim_s / simulation_s if simulation_s else float("inf"),
           "same_metrics": _metrics(live) == _metrics(replay)}
    for stage, seconds in live.stages_s.items():
        out[f"live_{stage}_s"] = seconds
    for stage in ("build", "cache", "method", "scorer", "finish"):
        out[f"replay_{stage}_s"] = replay.stages_s[stage]
    return out

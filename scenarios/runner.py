"""Run one scenario: build the world, drive it, render the sensors due at each tick, score, write the result.

The result is one JSON document (DESIGN.md). It is written atomically; a run that raises is recorded as failed
with its error and traceback (exit code 3), and nothing else is lost.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from rigbench.scenarios import __version__
from rigbench.scenarios.atomic import write_json
from rigbench.scenarios.build import people_configs, sensor_config, waypoints_xy, world_config
from rigbench.scenarios.errors import EXIT_FAILED_CRITERIA, EXIT_PASSED, EXIT_RUN_ERROR
from rigbench.scenarios.motion import Motion
from rigbench.scenarios.scoring import make_scorer
from rigbench.scenarios.spec import ScenarioSpec, compare
from rigbench.scenarios.selection import SelectionHost
from rigbench.sim.seeding import rng_for
from rigbench.sim.sensors import SensorSuite
from rigbench.sim.world import World, compile_mjcf, compose

CONTROL_RATE_HZ = 50.0


@dataclass
class RunResult:
    scenario: str
    seed: int
    passed: bool
    status: str  # "passed" | "failed" (criteria) | "error" (the run itself failed)
    metrics: dict[str, float] = field(default_factory=dict)
    criteria: list[dict[str, Any]] = field(default_factory=list)
    sim_s: float = 0.0
    wall_s: float = 0.0
    frames: dict[str, int] = field(default_factory=dict)
    frames_expected: dict[str, int] = field(default_factory=dict)
    parameters: dict[str, Any] = field(default_factory=dict)
    error: str | None = None
    traceback: str | None = None

    @property
    def exit_code(self) -> int:
        return {"passed": EXIT_PASSED, "failed": EXIT_FAILED_CRITERIA}.get(self.status, EXIT_RUN_ERROR)

    def to_json(self) -> dict[str, Any]:
        doc = {"scenario": self.scenario, "seed": self.seed, "rigbench": __version__, "passed": self.passed,
               "status": self.status, "metrics": self.metrics, "criteria": self.criteria, "sim_s": self.sim_s,
               "wall_s": self.wall_s, "frames": self.frames, "frames_expected": self.frames_expected,
               "parameters": self.parameters}
        if self.error is not None:
            doc["error"], doc["traceback"] = self.error, self.traceback
        return doc


def evaluate(spec: ScenarioSpec, metrics: dict[str, float]) -> list[dict[str, Any]]:
    out = []
    for c in spec.criteria:
        actual = metrics.get(c.metric)
        if actual is None:
            out.append({"name": c.metric, "metric": c.metric, "success": c.success, "acceptable": c.acceptable,
                        "actual": None, "level": "missing", "passed": False})
            continue
        success = compare(actual, c.success)
        acceptable = success or (c.acceptable is not None and compare(actual, c.acceptable))
        out.append({"name": c.metric, "metric": c.metric, "success": c.success, "acceptable": c.acceptable,
                    "actual": actual, "level": "success" if success else ("acceptable" if acceptable else "failed"),
                    "passed": acceptable})
    return out


def run(spec: ScenarioSpec, *, seed: int | None = None, out_dir: Path | None = None,
        rerun_path: Path | None = None, parameters: dict[str, Any] | None = None) -> RunResult:
    """Run a validated scenario. Never raises for a failure of the run itself: that becomes status 'error'."""
    seed = spec.seed if seed is None else seed
    result = RunResult(spec.name, seed, False, "error", parameters=dict(parameters or {}))
    t0 = time.perf_counter()
    try:
        _simulate(spec, seed, result, out_dir, rerun_path)
        result.criteria = evaluate(spec, result.metrics)
        result.passed = all(c["passed"] for c in result.criteria)
        result.status = "passed" if result.passed else "failed"
    except Exception as exc:  # noqa: BLE001 - a failed run is recorded, never lost
        result.error = f"{type(exc).__name__}: {exc}"
        result.traceback = traceback.format_exc()
    result.wall_s = time.perf_counter() - t0
    if result.status != "error" and result.wall_s > 0:
        result.metrics["rtf"] = result.sim_s / result.wall_s
        result.criteria = evaluate(spec, result.metrics)
        result.passed = all(c["passed"] for c in result.criteria)
        result.status = "passed" if result.passed else "failed"
    if out_dir is not None:
        write_json(Path(out_dir) / "metrics.json", result.to_json())
    return result


def _simulate(spec: ScenarioSpec, seed: int, result: RunResult, out_dir: Path | None,
              rerun_path: Path | None) -> None:
    recording = None
    config = world_config(spec)
    root, names = compose(config)
    persons = people_configs(spec, seed, names.cameras)
    if persons:
        from rigbench.sim.people import People, attach_people

        attach_people(persons)(root)
    world = World(compile_mjcf(root), names, config)
    selecting = spec.scorer in ("camera_switch", "camera_select")
    # Selection oracles read every camera's segmentation, true depth and clean image.
    sensors = sensor_config(spec, segmentation=selecting or (rerun_path is not None and spec.record.segmentation))
    if selecting:
        sensors = replace(sensors, truth_depth=spec.scorer == "camera_switch")
    suite = SensorSuite(world, sensors, scenario=spec.name, seed=seed)
    try:
        people = People(world.model, world.data, persons, rng_for(spec.name, seed, "people")) if persons else None
        motion = Motion(spec.motion, world, waypoints_xy(spec, world) if spec.motion.kind == "waypoints" else None)
        host = SelectionHost(spec) if spec.selection is not None else None
        scorer = make_scorer(spec, world, suite, out_dir)
        if rerun_path is not None:
            from rigbench.scenarios.recording import Recording  # rerun is only imported when a recording is asked for

            recording = Recording(rerun_path, spec, world, suite)
        dt = world.model.opt.timestep
        steps = int(round(spec.duration_s / dt))
        control_every = max(1, int(round(1.0 / (CONTROL_RATE_HZ * dt))))
        for step in range(steps):
            if step % control_every == 0:
                motion.update(world, control_every * dt)
            if people is not None:
                people.update(world.time_s)
            obs, truth = suite.capture(step)
            selection = host.step(obs) if host is not None else None
            if truth is not None:
                series = scorer.observe(obs, truth, selection)
                if recording is not None:
                    recording.log(obs, truth, series)
                    if selection is not None:
                        recording.log_selection(selection)
            world.step()
        metrics = scorer.finish()
        metrics.update(motion.metrics())
        expected = suite.expected(steps)
        result.frames, result.frames_expected = dict(suite.delivered), expected
        metrics["frames_ratio_min"] = min(
            (suite.delivered[k] / v for k, v in expected.items() if v > 0), default=1.0)
        result.metrics = {k: float(v) for k, v in metrics.items()}
        result.sim_s = steps * dt
        if recording is not None:
            recording.log_metrics(result.metrics)
    finally:
        suite.close()
        if recording is not None:
            recording.close()

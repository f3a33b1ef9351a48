"""Run one scenario: build the world, step it, render the sensors due at each tick, score, write the result.

The loop, per physics step: at control ticks the host's commands (or the scripted motion) and the PTZ heads, then
the people, capture, host.step, scorer.observe, the recording, world.step. It names no family: the scenario's
`scorer:` picks one from the registry, and the family supplies the host, the scorer, the truth to render and the
Rerun views.

The result is one JSON document (metrics.json). It is written atomically; a run that raises is recorded as failed
with its error and traceback (exit code 3), and nothing else is lost.
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rigbench.algorithms.types import Commands
from rigbench.scenarios import __version__
from rigbench.scenarios.atomic import write_json
from rigbench.scenarios.build import build_world, sensor_config, waypoints_xy
from rigbench.scenarios.cameras import camera_rates
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.errors import EXIT_FAILED_CRITERIA, EXIT_PASSED, EXIT_RUN_ERROR
from rigbench.scenarios.families import FAMILIES, FamilyRegistry
from rigbench.scenarios.families.base import TruthRequest
from rigbench.scenarios.motion import Motion
from rigbench.scenarios.provenance import gl_renderer, run_provenance
from rigbench.scenarios.spec import ScenarioSpec, compare
from rigbench.sim.ptz import ptz_heads
from rigbench.sim.seeding import rng_for
from rigbench.sim.sensors import SensorSuite

CONTROL_RATE_HZ = 50.0
# Where a run's wall time goes, in the order of the loop (`rigbench run --profile` prints them). render,
# sensor_models and sensors_other are measured inside the sensor suite (sim/sensors.py); build is everything before
# the first step (world, sensors, host, scorer); finish is the scorer's metrics, tables and figures at the end.
STAGES = ("build", "control", "people", "render", "sensor_models", "sensors_other", "method", "scorer", "recording",
          "physics", "finish")
DEADLINE_CHECK_EVERY = 50  # physics steps between looks at the clock (0.1 s of sim time at 2 ms)
PROGRESS_EVERY_S = 0.5  # sim seconds between progress reports (a terminal's progress bar; none in CI logs)

# progress(sim_s, duration_s, wall_s): how far a run is, for a progress bar; called from the run's own loop.
Progress = Callable[[float, float, float], None]


class RunTimeout(Exception):
    """The run took longer than its `timeout_s` (recorded as the run's error: status "error", exit code 3)."""


@dataclass
class RunResult:
    scenario: str
    seed: int
    passed: bool
    status: str  # "passed" | "failed" (criteria) | "error" (the run itself failed)
    scorer: str = ""
    family: str = ""
    scenario_hash: str = ""  # ScenarioSpec.content_hash() of what ran: --resume re-runs a result made from another
    metrics: dict[str, float] = field(default_factory=dict)
    criteria: list[dict[str, Any]] = field(default_factory=list)
    sim_s: float = 0.0
    wall_s: float = 0.0
    frames: dict[str, int] = field(default_factory=dict)
    frames_expected: dict[str, int] = field(default_factory=dict)
    parameters: dict[str, Any] = field(default_factory=dict)
    figures: list[str] = field(default_factory=list)  # PNGs the run wrote next to metrics.json
    # Wall seconds per stage of the run (STAGES); machine-dependent, so not metrics: never baselined or gated.
    stages_s: dict[str, float] = field(default_factory=dict)
    # provenance.run_provenance: versions, git state of the scenario's folder, machine, GL renderer, scenario hash
    provenance: dict[str, Any] | None = None
    error: str | None = None
    traceback: str | None = None

    @property
    def exit_code(self) -> int:
        return {"passed": EXIT_PASSED, "failed": EXIT_FAILED_CRITERIA}.get(self.status, EXIT_RUN_ERROR)

    def to_json(self) -> dict[str, Any]:
        doc = {"scenario": self.scenario, "seed": self.seed, "rigbench": __version__, "scorer": self.scorer,
               "family": self.family, "scenario_hash": self.scenario_hash, "passed": self.passed, "status": self.status, "metrics": self.metrics,
               "criteria": self.criteria, "sim_s": self.sim_s, "wall_s": self.wall_s, "frames": self.frames,
               "frames_expected": self.frames_expected, "parameters": self.parameters, "figures": self.figures,
               "stages_s": self.stages_s}
        if self.provenance is not None:
            doc["provenance"] = self.provenance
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
        rerun_path: Path | None = None, parameters: dict[str, Any] | None = None,
        families: FamilyRegistry = FAMILIES, scenario_file: Path | None = None,
        timeout_s: float | None = None, progress: Progress | None = None) -> RunResult:
    """Run a validated scenario (from `loader.load`, with the same registry). Never raises for a failure of the run
    itself: that becomes status 'error'.

    scenario_file: the YAML file the spec was loaded from, whose repository's commit the provenance records; by
    default the file of that name under scenarios/suites/ (or that folder) when there is one. progress: called every
    PROGRESS_EVERY_S of sim time with (sim seconds so far, duration, wall seconds so far)."""
    seed = spec.seed if seed is None else seed
    result = RunResult(spec.name, seed, False, "error", scorer=spec.scorer, scenario_hash=spec.content_hash(),
                       parameters=dict(parameters or {}))
    result.provenance = run_provenance(scenario_hash=result.scenario_hash,
                                       scenario_file=scenario_file or _default_scenario_file(spec.name))
    t0 = time.perf_counter()
    try:
        _simulate(spec, seed, result, out_dir, rerun_path, families, t0, timeout_s, progress)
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


def _default_scenario_file(name: str) -> Path:
    from rigbench.scenarios.loader import SUITES_DIR

    try:
        candidate = SUITES_DIR / f"{name}.yaml"
        return candidate if candidate.is_file() else SUITES_DIR
    except (OSError, ValueError):
        return SUITES_DIR


def _simulate(spec: ScenarioSpec, seed: int, result: RunResult, out_dir: Path | None, rerun_path: Path | None,
              families: FamilyRegistry, t0: float, timeout_s: float | None,
              progress: Progress | None = None) -> None:
    deadline = t0 + timeout_s if timeout_s is not None else None
    family = families.for_scorer(spec.scorer)
    result.family = family.name
    spec = family.prepare(spec, seed)
    recording = None
    built = build_world(spec, seed)
    world, persons = built.world, built.persons
    truth_needs = family.truth_needs(spec)
    if rerun_path is not None and spec.record.segmentation:
        truth_needs = truth_needs | TruthRequest(segmentation=True)
    suite = SensorSuite(world, sensor_config(spec, truth_needs), scenario=spec.name, seed=seed)
    try:
        if result.provenance is not None and getattr(suite, "renderer", None) is not None:
            result.provenance["machine"]["gl_renderer"] = gl_renderer()  # the suite's GL context is current now
        calibration = suite.calibration()
        ctx = RunContext(spec=spec, seed=seed, family=family, world=world, sensors=suite, calibration=calibration,
                         camera_rates_hz=camera_rates(spec), ptz_cameras=tuple(world.names.ptz), persons=persons)
        people = None
        if persons:
            from rigbench.sim.people import People

            people = People(world.model, world.data, persons, rng_for(spec.name, seed, "people"))
        motion = Motion(spec.motion, world, waypoints_xy(spec, world) if spec.motion.kind == "waypoints" else None)
        heads = ptz_heads(world, {name: (calibration[name].intrinsics.width_px, calibration[name].intrinsics.height_px)
                                  for name in world.names.ptz})
        host = family.make_host(ctx)
        scorer = family.make_scorer(ctx)
        if rerun_path is not None:
            from rigbench.scenarios.recording import Recording  # rerun is only imported when a recording is asked for

            views = family.make_record_views(ctx) if family.make_record_views is not None else None
            recording = Recording(rerun_path, ctx, views)
        dt = world.model.opt.timestep
        steps = int(round(spec.duration_s / dt))
        control_every = max(1, int(round(1.0 / (CONTROL_RATE_HZ * dt))))
        control_dt = control_every * dt
        clock = time.perf_counter
        spent = dict.fromkeys(STAGES, 0.0)
        spent["build"] = clock() - t0
        progress_every = max(1, int(round(PROGRESS_EVERY_S / dt)))
        for step in range(steps):
            if progress is not None and step % progress_every == 0:
                progress(step * dt, spec.duration_s, clock() - t0)
            # A deadline on the wall clock, looked at in the loop (not a signal: one can land where it is swallowed).
            if deadline is not None and step % DEADLINE_CHECK_EVERY == 0 and time.perf_counter() > deadline:
                raise RunTimeout(f"the run took longer than its timeout of {timeout_s:g} s (at sim time "
                                 f"{world.time_s:.2f} s of {spec.duration_s:g} s)")
            t = clock()
            if step % control_every == 0:
                # The closed loop: what the host asked for after the last observation, applied before this step.
                commands = host.commands() if host is not None else Commands()
                motion.update(world, control_dt, commands.wheels)
                for name, head in heads.items():
                    head.step(commands.ptz.get(name), control_dt)
            t, spent["control"] = clock(), spent["control"] + clock() - t
            if people is not None:
                people.update(world.time_s)
                t, spent["people"] = clock(), spent["people"] + clock() - t
            obs, truth = suite.capture(step)  # its stages are counted inside the suite
            t = clock()
            output = None
            if host is not None and (obs.frames or obs.odometry is not None or obs.ranges):
                output = host.step(obs)
                t, spent["method"] = clock(), spent["method"] + clock() - t
            if truth is not None:
                series = scorer.observe(obs, truth, output)
                t, spent["scorer"] = clock(), spent["scorer"] + clock() - t
                if recording is not None:
                    recording.log(obs, truth, series, output)
                    t, spent["recording"] = clock(), spent["recording"] + clock() - t
            world.step()
            spent["physics"] += clock() - t
        t = clock()
        metrics = dict(scorer.finish(Path(out_dir) if out_dir is not None else None))
        metrics.update(motion.metrics())
        expected = suite.expected(steps)
        result.frames, result.frames_expected = dict(suite.delivered), expected
        metrics["frames_ratio_min"] = min(
            (suite.delivered[k] / v for k, v in expected.items() if v > 0), default=1.0)
        result.metrics = {k: float(v) for k, v in metrics.items()}
        result.sim_s = steps * dt
        if out_dir is not None:
            result.figures = [name for name in family.figures if (Path(out_dir) / name).is_file()]
        if recording is not None:
            recording.log_metrics(result.metrics)
        spent["finish"] = clock() - t
        if progress is not None:
            progress(result.sim_s, spec.duration_s, clock() - t0)
        spent.update(suite.seconds)
        result.stages_s = {stage: round(spent[stage], 4) for stage in STAGES}
    finally:
        suite.close()
        if recording is not None:
            recording.close()

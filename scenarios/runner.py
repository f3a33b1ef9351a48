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
from dataclasses import asdict, dataclass, field, replace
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
from rigbench.scenarios.stream_cache import (
    CacheError,
    StreamReader,
    StreamWriter,
    encode_commands,
    observation_key,
)
from rigbench.sim.ptz import ptz_heads
from rigbench.sim.seeding import rng_for
from rigbench.sim.sensors import SensorSuite

CONTROL_RATE_HZ = 50.0
# Where a run's wall time goes, in the order of the loop (`rigbench run --profile` prints them). render,
# sensor_models and sensors_other are measured inside the sensor suite (sim/sensors.py); build is everything before
# the first step (world, sensors, host, scorer); cache is writing a stream cache (--cache) or reading one
# (--from-cache); finish is the scorer's metrics, tables and figures at the end.
STAGES = ("build", "control", "people", "render", "sensor_models", "sensors_other", "cache", "method", "scorer",
          "recording", "physics", "finish")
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
        timeout_s: float | None = None, progress: Progress | None = None, cache: Path | None = None,
        from_cache: StreamReader | None = None) -> RunResult:
    """Run a validated scenario (from `loader.load`, with the same registry). Never raises for a failure of the run
    itself: that becomes status 'error'.

    scenario_file: the YAML file the spec was loaded from, whose repository's commit the provenance records; by
    default the file of that name under scenarios/suites/ (or that folder) when there is one. progress: called every
    PROGRESS_EVERY_S of sim time with (sim seconds so far, duration, wall seconds so far). cache: also write the
    observation stream and the scorer's truth into this folder (scenarios/stream_cache.py). from_cache: feed a cache's
    records to the host and the scorer instead of rendering (check it first with `check_cache`)."""
    seed = spec.seed if seed is None else seed
    result = RunResult(spec.name, seed, False, "error", scorer=spec.scorer, scenario_hash=spec.content_hash(),
                       parameters=dict(parameters or {}))
    result.provenance = run_provenance(scenario_hash=result.scenario_hash,
                                       scenario_file=scenario_file or _default_scenario_file(spec.name))
    t0 = time.perf_counter()
    try:
        _simulate(spec, seed, result, out_dir, rerun_path, families, t0, timeout_s, progress, cache, from_cache)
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


def check_replayable(spec: ScenarioSpec, *, families: FamilyRegistry = FAMILIES, option: str = "--cache") -> None:
    """Raise stream_cache.CacheError when the scenario's family cannot be scored from a stream cache."""
    family = families.for_scorer(spec.scorer)
    if family.not_replayable is not None:
        raise CacheError(spec.name, option, f"family {family.name} cannot be replayed from a stream cache: "
                         f"{family.not_replayable}")


def check_cache(spec: ScenarioSpec, seed: int | None, reader: StreamReader, *, rerun_path: Path | None = None,
                families: FamilyRegistry = FAMILIES) -> None:
    """Raise stream_cache.CacheError (bad input) unless the cache was made from this scenario's observations and holds
    the truth its scorer needs: before any simulation."""
    seed = spec.seed if seed is None else seed
    family = families.for_scorer(spec.scorer)
    check_replayable(spec, families=families, option="--from-cache")
    prepared = family.prepare(spec, seed)
    reader.check(observation_key(prepared, seed), asdict(_truth_needs(family, prepared, rerun_path)))


def _default_scenario_file(name: str) -> Path:
    from rigbench.scenarios.loader import SUITES_DIR

    try:
        candidate = SUITES_DIR / f"{name}.yaml"
        return candidate if candidate.is_file() else SUITES_DIR
    except (OSError, ValueError):
        return SUITES_DIR


def _simulate(spec: ScenarioSpec, seed: int, result: RunResult, out_dir: Path | None, rerun_path: Path | None,
              families: FamilyRegistry, t0: float, timeout_s: float | None,
              progress: Progress | None = None, cache: Path | None = None,
              from_cache: StreamReader | None = None) -> None:
    deadline = t0 + timeout_s if timeout_s is not None else None
    family = families.for_scorer(spec.scorer)
    result.family = family.name
    spec = family.prepare(spec, seed)
    recording = writer = None
    built = build_world(spec, seed)
    world, persons = built.world, built.persons
    truth_needs = _truth_needs(family, spec, rerun_path)
    if from_cache is not None:
        from_cache.check(observation_key(spec, seed), asdict(truth_needs))
    config = sensor_config(spec, truth_needs)
    scorer_needs = family.truth_needs(spec)
    if truth_needs.segmentation and not (scorer_needs.segmentation or scorer_needs.people or spec.sensors.segmentation):
        # Only the recording wants segmentation, and it logs every (image_every x segmentation_every)-th frame's.
        config = replace(config, segmentation_every=spec.record.image_every * spec.record.segmentation_every)
    # What a stream cache of this run holds: segmentation of a fraction of the frames is none a scorer could use.
    cached_truth = {**asdict(truth_needs), "segmentation": truth_needs.segmentation and config.segmentation_every == 1}
    # A replay builds the world (the scorer's geom lookups, the calibration) but no renderer.
    suite = SensorSuite(world, config, scenario=spec.name, seed=seed, render=from_cache is None)
    try:
        if result.provenance is not None and getattr(suite, "renderer", None) is not None:
            result.provenance["machine"]["gl_renderer"] = gl_renderer()  # the suite's GL context is current now
        if from_cache is not None and result.provenance is not None:
            result.provenance["from_cache"] = {"folder": str(from_cache.folder),
                                               "recorded": from_cache.manifest.get("provenance")}
        calibration = suite.calibration()
        ctx = RunContext(spec=spec, seed=seed, family=family, world=world, sensors=suite, calibration=calibration,
                         camera_rates_hz=camera_rates(spec), ptz_cameras=tuple(world.names.ptz), persons=persons)
        host = family.make_host(ctx)
        scorer = family.make_scorer(ctx)
        if rerun_path is not None:
            from rigbench.scenarios.recording import Recording  # rerun is only imported when a recording is asked for

            views = family.make_record_views(ctx) if family.make_record_views is not None else None
            recording = Recording(rerun_path, ctx, views)
        if cache is not None:
            writer = StreamWriter(cache, {"scenario": spec.name, "seed": seed,
                                          "observation": observation_key(spec, seed), "truth": cached_truth,
                                          "timestep_s": world.model.opt.timestep, "provenance": result.provenance})
        loop = _Loop(spec, world.model.opt.timestep, host, scorer, recording, writer, t0, deadline, timeout_s,
                     progress)
        if from_cache is None:
            motion_metrics, delivered, expected = _run_live(loop, spec, world, suite, persons, calibration, seed)
        else:
            motion_metrics, delivered, expected = _run_replay(loop, spec, world, suite, from_cache)
        spent, clock = loop.spent, time.perf_counter
        t = clock()
        metrics = dict(scorer.finish(Path(out_dir) if out_dir is not None else None))
        metrics.update(motion_metrics)
        result.frames, result.frames_expected = dict(delivered), dict(expected)
        metrics["frames_ratio_min"] = min(
            (delivered[k] / v for k, v in expected.items() if v > 0), default=1.0)
        result.metrics = {k: float(v) for k, v in metrics.items()}
        result.sim_s = loop.steps * loop.dt
        if out_dir is not None:
            result.figures = [name for name in family.figures if (Path(out_dir) / name).is_file()]
        if recording is not None:
            recording.log_metrics(result.metrics)
        spent["finish"] = clock() - t
        if writer is not None:
            t = clock()
            writer.close(steps=loop.steps, delivered=dict(delivered), expected=dict(expected),
                         motion_metrics={k: float(v) for k, v in motion_metrics.items()})
            writer = None
            spent["cache"] += clock() - t
        if progress is not None:
            progress(result.sim_s, spec.duration_s, clock() - t0)
        spent.update(suite.seconds)
        result.stages_s = {stage: round(spent[stage], 4) for stage in STAGES}
    finally:
        if writer is not None:
            writer.abort()
        suite.close()
        if recording is not None:
            recording.close()


def _truth_needs(family: Any, spec: ScenarioSpec, rerun_path: Path | None) -> TruthRequest:
    needs = family.truth_needs(spec)
    if rerun_path is not None and spec.record.segmentation:
        needs = needs | TruthRequest(segmentation=True)
    return needs


class _Loop:
    """What a live run and a replay share per physics step: the clock, the deadline, the progress reports, the
    host's commands at control ticks, and one observation through the host, the scorer and the recording."""

    def __init__(self, spec: ScenarioSpec, dt: float, host: Any, scorer: Any, recording: Any,
                 writer: StreamWriter | None, t0: float, deadline: float | None, timeout_s: float | None,
                 progress: Progress | None) -> None:
        self.spec, self.host, self.scorer, self.recording, self.writer = spec, host, scorer, recording, writer
        self.t0, self.deadline, self.timeout_s, self.progress = t0, deadline, timeout_s, progress
        self.dt = dt
        self.steps = int(round(spec.duration_s / self.dt))
        self.control_every = max(1, int(round(1.0 / (CONTROL_RATE_HZ * self.dt))))
        self.control_dt = self.control_every * self.dt
        self.progress_every = max(1, int(round(PROGRESS_EVERY_S / self.dt)))
        self.spent = dict.fromkeys(STAGES, 0.0)
        self.spent["build"] = time.perf_counter() - t0

    def tick(self, step: int, sim_s: float) -> None:
        """Progress and the deadline, at the top of each physics step."""
        if self.progress is not None and step % self.progress_every == 0:
            self.progress(step * self.dt, self.spec.duration_s, time.perf_counter() - self.t0)
        # A deadline on the wall clock, looked at in the loop (not a signal: one can land where it is swallowed).
        if self.deadline is not None and step % DEADLINE_CHECK_EVERY == 0 and time.perf_counter() > self.deadline:
            raise RunTimeout(f"the run took longer than its timeout of {self.timeout_s:g} s (at sim time "
                             f"{sim_s:.2f} s of {self.spec.duration_s:g} s)")

    def commands(self, step: int) -> Commands | None:
        """The host's commands at a control tick (None between them): the closed loop, applied before this step."""
        if step % self.control_every != 0:
            return None
        t = time.perf_counter()
        commands = self.host.commands() if self.host is not None else Commands()
        if self.writer is not None:
            self.writer.command(step, commands)
        self.spent["control"] += time.perf_counter() - t
        return commands

    def observe(self, step: int, obs: Any, truth: Any) -> None:
        clock, spent = time.perf_counter, self.spent
        t = clock()
        if self.writer is not None and (obs.frames or obs.odometry is not None or obs.ranges or truth is not None):
            self.writer.record(step, obs, truth)
            t, spent["cache"] = clock(), spent["cache"] + clock() - t
        output = None
        if self.host is not None and (obs.frames or obs.odometry is not None or obs.ranges):
            output = self.host.step(obs)
            t, spent["method"] = clock(), spent["method"] + clock() - t
        if truth is not None:
            series = self.scorer.observe(obs, truth, output)
            t, spent["scorer"] = clock(), spent["scorer"] + clock() - t
            if self.recording is not None:
                self.recording.log(obs, truth, series, output)
                spent["recording"] += clock() - t


def _run_live(loop: _Loop, spec: ScenarioSpec, world: Any, suite: SensorSuite, persons: Any, calibration: Any,
              seed: int) -> tuple[dict[str, float], dict[str, int], dict[str, int]]:
    """Step the world: commands, people, capture, the host and scorer, physics. Returns the motion's metrics and the
    frames delivered and owed."""
    people = None
    if persons:
        from rigbench.sim.people import People

        people = People(world.model, world.data, persons, rng_for(spec.name, seed, "people"),
                        loiter_s=spec.people.loiter_s)
    lighting = None
    if spec.world.lighting:
        from rigbench.sim.lighting import LightSchedule, LightStep, apply_lighting

        lighting = LightSchedule.for_model(world.model, tuple(LightStep(s.light, s.at_s, s.scale)
                                                              for s in spec.world.lighting))
    motion = Motion(spec.motion, world, waypoints_xy(spec, world) if spec.motion.kind == "waypoints" else None)
    heads = ptz_heads(world, {name: (calibration[name].intrinsics.width_px, calibration[name].intrinsics.height_px)
                              for name in world.names.ptz})
    mounts = world_mounts(world, spec, calibration, seed)
    clock, spent = time.perf_counter, loop.spent
    spent["build"] = clock() - loop.t0
    for step in range(loop.steps):
        loop.tick(step, world.time_s)
        commands = loop.commands(step)
        t = clock()
        if commands is not None:
            motion.update(world, loop.control_dt, commands.wheels)
            for name, head in heads.items():
                head.step(commands.ptz.get(name), loop.control_dt)
            if mounts is not None:
                mounts.step(commands.carts, commands.tripods, loop.control_dt)
            t, spent["control"] = clock(), spent["control"] + clock() - t
        if people is not None:
            people.update(world.time_s)
            spent["people"] += clock() - t
        if lighting is not None:
            apply_lighting(world.model, lighting, world.time_s)
        obs, truth = suite.capture(step, people)  # its stages are counted inside the suite
        loop.observe(step, obs, truth)
        t = clock()
        world.step()
        spent["physics"] += clock() - t
    return motion.metrics(), dict(suite.delivered), suite.expected(loop.steps)


def world_mounts(world: Any, spec: ScenarioSpec, calibration: Any, seed: int) -> Any:
    """The carts and tripods of the world (sim/carts.py), each cart with its own slip stream; None without any."""
    if not world.config.mounts:
        return None
    from rigbench.sim.carts import build_mounts

    sites = {m.name: m.site for m in world.config.mounts}
    cameras_on: dict[str, dict[int, tuple[int, int]]] = {}
    for entry in spec.cameras:
        for name, site in sites.items():
            if entry.mount == site:
                intr = calibration[entry.name].intrinsics
                cameras_on.setdefault(name, {})[world.camera_id(entry.name)] = (intr.width_px, intr.height_px)
    return build_mounts(world.model, world.data, world.config.mounts, cameras_on,
                        lambda name: rng_for(spec.name, seed, f"mount.{name}"))


class CacheReplayError(RuntimeError):
    """The host commanded what the recorded run did not: the frames it would see are not in the cache."""


def _run_replay(loop: _Loop, spec: ScenarioSpec, world: Any, suite: SensorSuite,
                reader: StreamReader) -> tuple[dict[str, float], dict[str, int], dict[str, int]]:
    """Feed a stream cache's records to the host and the scorer at their steps; nothing is rendered or stepped."""
    if int(reader.manifest["steps"]) != loop.steps:
        raise CacheReplayError(f"the cache holds {reader.manifest['steps']} physics steps, this run {loop.steps}")
    clock, spent = time.perf_counter, loop.spent
    spent["build"] = clock() - loop.t0
    records = reader.records()
    t = clock()
    pending = next(records, None)
    spent["cache"] += clock() - t
    for step in range(loop.steps):
        loop.tick(step, step * loop.dt)
        commands = loop.commands(step)
        if commands is not None and encode_commands(commands) != reader.commands.get(step):
            raise CacheReplayError(
                f"at sim time {step * loop.dt:.3f} s the method commanded {encode_commands(commands)}, the recorded "
                f"run {reader.commands.get(step)}: in a closed loop the method changes what the sensors see, so this "
                "cache cannot stand in for a live run of it")
        if pending is not None and pending.step == step:
            t = clock()
            truth = None if pending.truth is None else suite.replayed_truth(pending.truth)
            obs = pending.obs
            pending = next(records, None)
            spent["cache"] += clock() - t
            loop.observe(step, obs, truth)
    if pending is not None:
        raise CacheReplayError(f"the cache has records after the run's last step ({pending.step})")
    return (dict(reader.manifest["motion_metrics"]), {k: int(v) for k, v in reader.manifest["delivered"].items()},
            {k: int(v) for k, v in reader.manifest["expected"].items()})

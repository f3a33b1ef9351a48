"""The Python API of rigbench, the one the command line uses (README.md, "Python API").

- `load(scenario, set={...})` -> the validated ScenarioSpec (`set` maps dotted keys, as `--set` takes them, to
  values; `overrides` takes `--set`-style "key=value" strings).
- `run(spec_or_name, seed=..., out=None, rerun=None)` -> the run's RunResult (metrics, criteria, frames, status).
  Nothing is written unless `out` (a new or empty folder, `force` to replace one) or `rerun` (a .rrd file) is given.
  A run that fails is a result with status "error", never an exception.
- `batch(suite_or_files, seeds=..., workers=..., engine=...)` -> BatchResult: the results table as a pandas
  DataFrame, the summary (summary.json's document) and the outcome (counts, exit code). Without `out` it runs in a
  temporary folder that is removed afterwards.
- `check(results, baseline)` -> CheckResult: the regression gate's verdicts and whether it fails.
- `scenarios(tag=...)` and `suite_runs(suite)`: what `rigbench list` shows.

Bad input raises `RigbenchError` (scenarios.errors.ScenarioError, also `rigbench.RigbenchError`) or a subclass,
with the message the command line prints before exiting 2. Modules are imported when a function is called, so
importing this module (or `rigbench`) imports no simulator.
"""

from __future__ import annotations

import math
import shutil
import tempfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rigbench.scenarios.errors import ScenarioError

if TYPE_CHECKING:  # pragma: no cover - for readers and type checkers only
    import pandas

    from rigbench.scenarios.batch import BatchOutcome, Plan
    from rigbench.scenarios.gate import MetricBaseline, Verdict
    from rigbench.scenarios.runner import RunResult
    from rigbench.scenarios.spec import ScenarioSpec

RigbenchError = ScenarioError  # the root of every bad-input error (exit code 2 at the command line)

__all__ = ["RigbenchError", "BatchInputError", "BatchResult", "CheckResult", "load", "run", "batch",
           "check", "plan", "check_outputs", "check_engine", "scenarios", "suite_runs", "set_to_overrides"]


class BatchInputError(RigbenchError):
    """A batch that cannot start: a bad suite, seeds or engine, Ray refused or unreachable, or another batch on the
    same folder. Its message is the command line's (`error: <message>`, exit 2)."""

    def __init__(self, message: str, *, file: str = "", field: str = "") -> None:  # noqa: A002 - as ScenarioError
        self.file, self.field, self.message = file, field, message
        ValueError.__init__(self, message)


# ------------------------------------------------------------------------------------------------------ scenarios


def set_to_overrides(values: Mapping[str, Any] | None) -> list[str]:
    """{"rig.width_px": 160, "selection.params": {"orb_features": 125}} -> ["rig.width_px=160",
    "selection.params={orb_features: 125}"]: each value dumped as YAML, what `--set` parses."""
    import yaml

    out = []
    for key, value in (values or {}).items():
        if not isinstance(key, str):
            raise RigbenchError("set", repr(key), "keys of set={...} are dotted field names (strings), such as "
                                "'rig.width_px'")
        try:  # numpy scalars and arrays (a sweep's np.linspace) are plain numbers and lists to a scenario file
            plain = value.tolist() if hasattr(value, "tolist") else value
            text = yaml.safe_dump(plain, default_flow_style=True, width=math.inf, allow_unicode=True)
        except yaml.YAMLError as exc:
            raise RigbenchError("set", key, f"a {type(value).__name__} is not a value a scenario file can hold: "
                                f"{exc}") from None
        if text.endswith("\n...\n"):  # a plain scalar ends its document explicitly
            text = text[: -len("...\n")]
        out.append(f"{key}={text.strip()}")
    return out


def load(scenario: str | Path, set: Mapping[str, Any] | None = None, *,  # noqa: A002 - the name the API documents
         overrides: Sequence[str] = (), plugins: bool = True) -> ScenarioSpec:
    """The validated scenario: a name (`camera_switch/static_block`) or a YAML file, with `overrides` ("key=value"
    strings, as `--set`) and then `set` applied. plugins=False refuses a file that names its method by import path,
    without importing it. Raises RigbenchError naming the file and the field."""
    from rigbench.scenarios.loader import load as load_file

    return load_file(str(scenario), [*overrides, *set_to_overrides(set)], allow_plugins=plugins)


def check_outputs(out: str | Path | None = None, rerun: str | Path | None = None, *, force: bool = False,
                  cache: str | Path | None = None) -> None:
    """Refuse, before anything is simulated, an output folder, recording or stream cache folder that cannot be used
    (a file where a folder is needed, not writable, not empty unless force). Raises OutputPathError (a
    RigbenchError)."""
    from rigbench.scenarios.outputs import check_output_dir, check_output_file

    if out is not None:
        check_output_dir(Path(out), force=force)
    if rerun is not None:
        check_output_file(Path(rerun), option="--rerun", force=force)
    if cache is not None:
        check_output_dir(Path(cache), option="--cache", force=force)


def run(spec_or_name: ScenarioSpec | str | Path, *, seed: int | None = None, out: str | Path | None = None,
        rerun: str | Path | None = None, set: Mapping[str, Any] | None = None,  # noqa: A002
        overrides: Sequence[str] = (), force: bool = False, timeout: float | None = None, plugins: bool = True,
        parameters: Mapping[str, Any] | None = None, scenario_file: str | Path | None = None,
        progress: Callable[[float, float, float], None] | None = None, cache: str | Path | None = None,
        from_cache: str | Path | None = None) -> RunResult:
    """Run one scenario (a spec from `load`, or a name or file loaded with `set` / `overrides`) and return its
    RunResult: `.status` ("passed", "failed", "error"), `.metrics`, `.criteria`, `.frames`, `.exit_code`,
    `.to_json()` (the metrics.json document).

    Writes nothing unless asked: `out` is a new or empty folder (force: replace one whole), filled through a hidden
    staging folder; `rerun` a Rerun recording (.rrd). Outputs are checked before the world is built. `timeout`
    (seconds of wall time, checked in the run's loop) stops the run and records it as an error. `parameters` are recorded in
    the result (default: `set`, or the "key=value" overrides). `progress(sim_s, duration_s, wall_s)` is called as the
    run goes (every half second of sim time). `cache` (a new or empty folder; force: replace one) also stores the
    run's observation stream and the scorer's truth; `from_cache` runs the host and the scorer on such a stream
    instead of rendering, and refuses (CacheError, naming every field that differs) one made from another scene,
    rig, seed, people script or sensor setting (scenarios/stream_cache.py documents the format). Raises
    RigbenchError on bad input only: a run that fails is a result with status "error" (`.error`, `.traceback`)."""
    from rigbench.scenarios.spec import ScenarioSpec

    from rigbench.scenarios.loader import resolve

    if isinstance(spec_or_name, ScenarioSpec):
        if set or overrides:
            raise TypeError("set= and overrides= apply to a scenario name or file; pass them to load() for a spec")
        spec = spec_or_name
    else:
        spec = load(spec_or_name, set, overrides=overrides, plugins=plugins)
        scenario_file = scenario_file or resolve(str(spec_or_name))
    if parameters is None:
        parameters = {**dict(s.split("=", 1) for s in overrides if "=" in s), **dict(set or {})}
    if cache is not None and from_cache is not None:
        raise ScenarioError("--cache", "--from-cache", "give one of them: a replay records nothing new")
    check_outputs(out, rerun, force=force, cache=cache)
    from rigbench.scenarios import runner  # the simulator is imported only for valid input

    rerun_path = Path(rerun) if rerun is not None else None
    reader = None
    if cache is not None or from_cache is not None:
        runner.check_replayable(spec, option="--cache" if cache is not None else "--from-cache")
    if from_cache is not None:
        from rigbench.scenarios.stream_cache import StreamReader

        reader = StreamReader(Path(from_cache))
        runner.check_cache(spec, seed, reader, rerun_path=rerun_path)
    streams = dict(cache=Path(cache) if cache is not None else None, from_cache=reader)
    if out is None:
        return runner.run(spec, seed=seed, out_dir=None, rerun_path=rerun_path, parameters=dict(parameters),
                          timeout_s=timeout, scenario_file=Path(scenario_file) if scenario_file else None,
                          progress=progress, **streams)
    from rigbench.scenarios.outputs import staged_dir

    with staged_dir(Path(out)) as stage:
        if rerun_path is not None and rerun_path.resolve().is_relative_to(Path(out).resolve()):
            # A recording inside the run folder is written into the staging folder and moves into place with it
            # (written straight to `out`, it would be replaced with the folder).
            rerun_path = stage / rerun_path.resolve().relative_to(Path(out).resolve())
        return runner.run(spec, seed=seed, out_dir=stage, rerun_path=rerun_path, parameters=dict(parameters),
                          timeout_s=timeout, scenario_file=Path(scenario_file) if scenario_file else None,
                          progress=progress, **streams)


def scenarios(tag: str | None = None, *, plugins: bool = False) -> list[dict[str, Any]]:
    """Every scenario known (scenarios/suites/**.yaml) as {"name", "tags", "duration_s", "description", "error"}:
    error is None, or the message of a file that does not validate (then tags are [] and duration_s None; such a
    file is listed whatever the tag, as `rigbench list` shows it). With a tag, only the valid scenarios that have
    it. plugins=False imports no module a file names."""
    from rigbench.scenarios.loader import load as load_file
    from rigbench.scenarios.loader import scenario_names

    out = []
    for name in scenario_names():
        try:
            spec = load_file(name, allow_plugins=plugins)
        except ScenarioError as exc:
            out.append({"name": name, "tags": [], "duration_s": None, "description": "", "error":
                        f"{exc.field}: {exc.message}"})
            continue
        if tag and tag not in spec.tags:
            continue
        out.append({"name": name, "tags": list(spec.tags), "duration_s": spec.duration_s,
                    "description": spec.description, "error": None})
    return out


def suite_runs(suite: str, *, plugins: bool = False) -> dict[str, Any]:
    """The runs of a suite (a name or a .suite.yaml file): {"suite", "runs": N, "groups": [{"scenario", "variant",
    "seeds", "duration_s", "overrides", "error"}]}, one group per scenario and variant. Raises BatchInputError."""
    from rigbench.scenarios.batch import PlanError, expand, load_suite, suite_names, suite_path
    from rigbench.scenarios.loader import load as load_file

    try:
        path = suite_path(suite)
        if path is None:
            raise PlanError(f"unknown suite {suite!r}; known: {', '.join(suite_names())}")
        suite_file = load_suite(path)
        planned = expand([suite])
    except PlanError as exc:
        raise BatchInputError(str(exc)) from exc
    groups: dict[tuple[str, str], list] = {}
    for planned_run in planned.runs:
        groups.setdefault((planned_run.scenario, planned_run.variant), []).append(planned_run)
    rows = []
    for (scenario, variant), runs in groups.items():
        duration, error = None, None
        try:
            duration = load_file(runs[0].source, runs[0].overrides, allow_plugins=plugins).duration_s
        except ScenarioError as exc:
            error = f"{exc.field}: {exc.message}"
        rows.append({"scenario": scenario, "variant": variant or None, "seeds": [r.seed for r in runs],
                     "duration_s": duration, "overrides": list(runs[0].overrides), "error": error})
    return {"suite": suite_file.name, "runs": len(planned.runs), "groups": rows}


# --------------------------------------------------------------------------------------------------------- batches


def _seeds(seeds: str | int | Iterable[int] | None) -> tuple[int, ...] | None:
    from rigbench.scenarios.batch import PlanError, parse_seeds

    if seeds is None:
        return None
    if isinstance(seeds, str):
        return parse_seeds(seeds)
    values = [seeds] if isinstance(seeds, int) else list(seeds)
    if not values or any(isinstance(s, bool) or not isinstance(s, int) for s in values):
        raise PlanError(f"seeds: {values!r}: expected seeds as integers, or a text such as 0-9, 3 or 0,2,5")
    return parse_seeds(",".join(str(s) for s in values))


def check_engine(engine: str, *, address: str | None = None, trusted_cluster: bool = False) -> None:
    """Refuse an unknown engine, or Ray's options without engine "ray". Raises BatchInputError."""
    from rigbench.scenarios.batch import ENGINES

    if engine not in ENGINES:
        raise BatchInputError(f"--engine {engine!r}: expected one of {', '.join(ENGINES)}")
    if address is not None and engine != "ray":
        raise BatchInputError("--address needs --engine ray")
    if trusted_cluster and engine != "ray":
        raise BatchInputError("--trusted-cluster needs --engine ray")


def plan(suite_or_files: str | Path | Sequence[str | Path], *, seeds: str | int | Iterable[int] | None = None,
         set: Mapping[str, Any] | None = None, overrides: Sequence[str] = ()) -> Plan:  # noqa: A002
    """The runs of a batch: suites and scenario names or files x seeds, with overrides for every run. Raises
    BatchInputError."""
    from rigbench.scenarios.batch import PlanError, expand

    targets = [suite_or_files] if isinstance(suite_or_files, (str, Path)) else list(suite_or_files)
    try:
        return expand([str(t) for t in targets], seeds=_seeds(seeds),
                      overrides=[*overrides, *set_to_overrides(set)])
    except PlanError as exc:
        raise BatchInputError(str(exc)) from exc


@dataclass
class BatchResult:
    """What `batch` returns: the results table (one row per run: results.parquet), the summary (summary.json),
    the outcome (counts, `.exit_code`) and the folder it is in (None when it ran in a temporary folder)."""

    table: pandas.DataFrame
    summary: dict[str, Any]
    outcome: BatchOutcome
    out: Path | None = None

    @property
    def exit_code(self) -> int:
        return self.outcome.exit_code


def batch(suite_or_files: str | Path | Sequence[str | Path], *, seeds: str | int | Iterable[int] | None = None,
          set: Mapping[str, Any] | None = None, overrides: Sequence[str] = (),  # noqa: A002
          workers: int | None = None, engine: str = "local", out: str | Path | None = None,
          timeout: float | None = None, resume: bool = False, address: str | None = None,
          trusted_cluster: bool = False, progress: bool = False) -> BatchResult:
    """Run many scenarios x seeds in parallel (as `rigbench batch`) and return the table and the summary.

    `seeds` is "0-9", an int or a list of ints (default: the suite's); `workers` default the CPU count; `engine`
    "local" or "ray". With `out` the batch's files stay there (results.parquet, summary.json, junit.xml, runs/);
    without it they go to a temporary folder, removed once the table is read back. progress=True draws the
    progress bar on standard error. Raises BatchInputError (a RigbenchError) when the batch cannot start; failed
    or errored runs are rows of the table (`status`), never exceptions."""
    check_engine(engine, address=address, trusted_cluster=trusted_cluster)
    batch_plan = plan(suite_or_files, seeds=seeds, set=set, overrides=overrides)
    temporary = tempfile.mkdtemp(prefix="rigbench-batch-") if out is None else None
    out_dir = Path(out) if out is not None else Path(temporary)
    try:
        outcome = execute(batch_plan, out_dir, engine=engine, workers=workers, timeout=timeout, address=address,
                          resume=resume, progress=progress, trusted_cluster=trusted_cluster)
        return BatchResult(_read_table(out_dir), _read_summary(out_dir), outcome,
                           out_dir if temporary is None else None)
    finally:
        if temporary is not None:
            shutil.rmtree(temporary, ignore_errors=True)


def execute(batch_plan: Any, out_dir: Path, *, engine: str = "local", workers: int | None = None,
            timeout: float | None = None, address: str | None = None, resume: bool = False,
            trusted_cluster: bool = False, progress: bool = False, console: Any = None) -> Any:
    """Run a plan (from `plan`) into out_dir and return the BatchOutcome; what `batch` and `rigbench batch` share.
    `workers` defaults to the CPU count. Raises BatchInputError when the batch cannot start (Ray refused or
    unreachable, another batch holds out_dir's lock)."""
    import os

    from rigbench.scenarios.batch import PlanError, run_batch
    from rigbench.scenarios.batch.ray_engine import RayUnavailableError

    try:
        return run_batch(batch_plan, Path(out_dir), engine=engine, workers=workers or os.cpu_count() or 1,
                         timeout_s=timeout, address=address, resume=resume, progress=progress, console=console,
                         trusted_cluster=trusted_cluster)
    except (RayUnavailableError, ConnectionError, PlanError) as exc:
        raise BatchInputError(str(exc)) from exc


def _read_table(out_dir: Path) -> pandas.DataFrame:
    import pandas as pd

    path = out_dir / "results.parquet"
    return pd.read_parquet(path) if path.is_file() else pd.DataFrame()


def _read_summary(out_dir: Path) -> dict[str, Any]:
    from rigbench.scenarios.gate import load_summary

    return load_summary(out_dir)


# ------------------------------------------------------------------------------------------------------------ gate


@dataclass
class CheckResult:
    """The gate's verdicts (gate.Verdict: scenario, metric, verdict, expected, tolerance, now, delta, note),
    whether it fails (as `rigbench check` exits 1) and the "scenario:metric" names that fail it."""

    verdicts: list[Verdict]
    failed: bool
    failing: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return not self.failed

    def to_json(self) -> list[dict[str, Any]]:
        """The verdicts as `rigbench check --json` prints them."""
        return [v.to_json() for v in self.verdicts]


def check(results: BatchResult | str | Path | Mapping[str, Any],
          baseline: str | Path | Mapping[str, Mapping[str, MetricBaseline]] | None = None, *,
          lenient: bool = False) -> CheckResult:
    """Check a batch against a baseline, as `rigbench check` does: `results` is a BatchResult, a batch folder (with
    summary.json) or a summary document; `baseline` a baseline file, load_baseline's mapping, or None for the
    suite's committed one (scenarios/baselines/<suite>.json). lenient=True lets scenarios and metrics the
    baseline lacks pass. Raises GateInputError (a RigbenchError) on a missing or malformed summary or baseline."""
    from rigbench.scenarios.batch.contract import GateInputError
    from rigbench.scenarios.gate import check as gate_check
    from rigbench.scenarios.gate import default_baseline_path, failing_names, gate_fails, load_baseline, \
        read_summary

    if isinstance(results, BatchResult):
        summary: Any = results.summary
    elif isinstance(results, (str, Path)):
        summary = read_summary(Path(results))
    else:
        summary = results
        if not isinstance(summary, Mapping) and not hasattr(summary, "suite"):
            raise GateInputError("results", "(top level)", f"expected a batch result, a batch folder or a summary "
                                 f"mapping, got a {type(summary).__name__}")
    if baseline is None or isinstance(baseline, (str, Path)):
        path = baseline
        if path is None:
            suite = summary.suite if hasattr(summary, "suite") else summary.get("suite")
            path = default_baseline_path(suite)
            if path is None:
                raise GateInputError("summary", "suite", "the batch has no suite name: pass baseline=FILE" if not suite
                                     else f"suite name {suite!r} is not a plain name: pass baseline=FILE")
        expected = load_baseline(Path(path))
    else:
        expected = baseline
    try:
        verdicts = gate_check(summary, expected)
    except ValueError as exc:  # a summary mapping not of summary.json's shape (pydantic)
        if isinstance(exc, ScenarioError):
            raise
        raise GateInputError("summary", "(top level)", str(exc).splitlines()[0]) from exc
    strict = not lenient
    return CheckResult(verdicts, gate_fails(verdicts, strict=strict), failing_names(verdicts, strict=strict))

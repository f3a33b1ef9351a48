"""The `rigbench` command line. Exit codes: 0 passed, 1 a criterion failed, 2 bad input, 3 the run failed."""

from __future__ import annotations

import os

# Headless rendering is chosen here, at the entry point, before anything imports mujoco (MuJoCo reads MUJOCO_GL when it is first imported).
os.environ.setdefault("MUJOCO_GL", "egl")

import inspect  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from collections.abc import Callable  # noqa: E402
from typing import Annotated, NoReturn, Optional  # noqa: E402

import typer  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.markup import escape  # noqa: E402
from rich.table import Table  # noqa: E402

from rigbench.scenarios.errors import EXIT_BAD_INPUT, EXIT_RUN_ERROR, ScenarioError  # noqa: E402

app = typer.Typer(add_completion=False, no_args_is_help=True, help="rigbench: a MuJoCo testbed for multi-camera "
                  "robot perception.")
bench_app = typer.Typer(no_args_is_help=True, help="Throughput benchmarks, side by side with the naive way.")
app.add_typer(bench_app, name="bench")
console = Console(stderr=True)


def _print_version(value: bool) -> None:
    if value:
        from rigbench import __version__

        typer.echo(f"rigbench {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: Annotated[bool, typer.Option("--version", callback=_print_version, is_eager=True,
                                                help="Print the version and exit.")] = False) -> None:
    pass


PLUGINS_HELP = ("a scenario may name its method by import path (package.module:Class); importing that module runs "
                "its code, as running a Python script does. --no-plugins refuses such files without importing them")


def _load_or_exit(scenario: str, overrides: list[str] | None, *, plugins: bool = True):
    """The validated scenario, or exit 2 with the file and field named (nothing imported or written beyond that)."""
    from rigbench.scenarios.loader import load

    try:
        return load(scenario, overrides or [], allow_plugins=plugins)
    except ScenarioError as exc:
        _bad_input(exc)


def _bad_input(exc: Exception) -> NoReturn:
    console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
    raise typer.Exit(EXIT_BAD_INPUT) from None


@app.command("list")
def list_cmd(tag: Annotated[Optional[str], typer.Option(help="only scenarios with this tag")] = None,
             suite: Annotated[Optional[str], typer.Option(help="the runs of this suite (smoke, full, or a "
                                                          ".suite.yaml file)")] = None,
             plugins: Annotated[bool, typer.Option("--plugins/--no-plugins", help="also import the modules that "
                                                   "scenario files name, to check them (off: listing runs no code "
                                                   "a file names)")] = False,
             json_out: Annotated[bool, typer.Option("--json", help="print the list as one JSON document on stdout "
                                                    "(the table goes to stderr)")] = False) -> None:
    """Scenarios known (scenarios/suites/**.yaml), or the runs of a suite. Listing imports no module a scenario file
    names unless --plugins is given."""
    from rigbench.scenarios import api

    if suite is not None:
        _list_suite(suite, plugins=plugins, json_out=json_out)
        return
    table = Table("scenario", "tags", "duration [s]", "description")
    rows = api.scenarios(tag, plugins=plugins)
    for row in rows:
        if row["error"] is not None:
            table.add_row(row["name"], "", "", f"[red]invalid: {row['error']}[/]")
            continue
        table.add_row(row["name"], ",".join(row["tags"]), f"{row['duration_s']:g}",
                      row["description"].split("\n")[0][:70])
    _out(json_out).print(table)
    if json_out:
        _print_json({"scenarios": rows})


def _list_suite(suite: str, *, plugins: bool, json_out: bool = False) -> None:
    from rigbench.scenarios import api

    try:
        doc = api.suite_runs(suite, plugins=plugins)
    except ScenarioError as exc:
        console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    table = Table("scenario", "variant", "seeds", "duration [s]", "overrides",
                  title=f"suite {doc['suite']}: {doc['runs']} runs")
    for group in doc["groups"]:
        duration = f"[red]invalid: {group['error']}[/]" if group["error"] is not None else f"{group['duration_s']:g}"
        table.add_row(group["scenario"], group["variant"] or "-", ",".join(str(s) for s in group["seeds"]), duration,
                      "\n".join(o if len(o) <= 48 else o[:47] + "…" for o in group["overrides"]) or "-")
    _out(json_out).print(table)
    if json_out:
        _print_json(doc)


def _out(json_out: bool) -> Console:
    """Where a command's tables go: stdout, or stderr when stdout carries the --json document."""
    return console if json_out else Console()


def _json_safe(value):
    """NaN and infinities as null, so that the document is strict JSON (jq and JSON.parse refuse NaN)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def _print_json(doc) -> None:
    print(json.dumps(_json_safe(doc), indent=2, allow_nan=False, default=str))


@app.command("run", help=f"Run one scenario and write metrics.json (and the family's tables and figures) into "
             f"--out. Note: {PLUGINS_HELP}.")
def run_cmd(
    scenario: Annotated[str, typer.Argument(help="scenario name (drive/office_loop) or a YAML file")],
    seed: Annotated[Optional[int], typer.Option(min=0, max=2**32 - 1, help="seed (default: the file's)")] = None,
    out: Annotated[Optional[Path], typer.Option(help="output folder (default out/runs/<scenario>/seed_<n>); "
                                                "must be new or empty")] = None,
    rerun: Annotated[Optional[Path], typer.Option("--rerun", help="write a Rerun recording (.rrd) here")] = None,
    set_: Annotated[Optional[list[str]], typer.Option("--set", help="override a field: key.sub=value")] = None,
    force: Annotated[bool, typer.Option("--force", help="replace a non-empty --out folder (and an existing "
                                        "--rerun file) instead of refusing")] = False,
    timeout: Annotated[Optional[float], typer.Option(min=0.001, help="seconds the run may take before it is "
                                                     "stopped and recorded as an error (exit 3)")] = None,
    plugins: Annotated[bool, typer.Option("--plugins/--no-plugins", help=PLUGINS_HELP)] = True,
    json_out: Annotated[bool, typer.Option("--json", help="print the result (the metrics.json document, NaN as "
                                           "null) on stdout; the table goes to stderr")] = False,
    profile: Annotated[bool, typer.Option("--profile", help="also print where the run's wall time went, by stage "
                                          "(metrics.json holds it too: stages_s)")] = False,
    cache: Annotated[Optional[Path], typer.Option("--cache", help="also store the observation stream and the "
                                                  "scorer's truth in this new or empty folder")] = None,
    from_cache: Annotated[Optional[Path], typer.Option("--from-cache", help="run the method and the scorer on a "
                                                       "folder --cache wrote, without rendering (refused, exit 2, "
                                                       "if it was made from another scene, rig, seed or people)")]
    = None,
) -> None:
    from rigbench.scenarios import api

    try:
        spec = api.load(scenario, overrides=set_ or [], plugins=plugins)
    except ScenarioError as exc:
        _bad_input(exc)
    seed = spec.seed if seed is None else seed
    out = out or Path("out/runs") / spec.name / f"seed_{seed}"
    try:  # every output is checked before the world is built: a bad path costs no simulation
        api.check_outputs(out, rerun, force=force, cache=cache)
        if cache is not None and from_cache is not None:
            raise ScenarioError("--cache", "--from-cache", "give one of them: a replay records nothing new")
    except ScenarioError as exc:
        _bad_input(exc)
    source = f" from the stream cache {from_cache}" if from_cache is not None else ""
    console.print(f"running [bold]{spec.name}[/] seed {seed}: {spec.duration_s:g} s of sim time{source}")
    from rigbench.scenarios.loader import resolve

    from rigbench.scenarios.run_progress import RunProgress

    with RunProgress(f"{spec.name} seed {seed}") as progress:  # a bar on a terminal only, never in CI logs
        try:
            result = api.run(spec, seed=seed, out=out, rerun=rerun, force=force, timeout=timeout, parameters=dict(
                s.split("=", 1) for s in (set_ or [])), scenario_file=resolve(scenario),
                progress=progress, cache=cache, from_cache=from_cache)  # through a staging folder
        except ScenarioError as exc:  # a stream cache that cannot serve this run, found before any simulation
            _bad_input(exc)
    tables = _out(json_out)
    table = Table("metric", "value", title=f"{spec.name} (seed {seed}): {result.status}")
    for k, v in result.metrics.items():
        table.add_row(k, f"{v:.4g}")
    tables.print(table)
    if profile:
        tables.print(_profile_table(result.stages_s, result.wall_s, result.sim_s))
    for c in result.criteria:
        mark = {"success": "[green]success[/]", "acceptable": "[yellow]acceptable[/]"}.get(c["level"], "[red]FAILED[/]")
        tables.print(f"  {c['metric']} = {c['actual']}  (success {c['success']}"
                     f"{', acceptable ' + c['acceptable'] if c['acceptable'] else ''}): {mark}")
    if result.error:
        console.print(f"[bold red]run failed:[/] {escape(result.error)}\n{escape(result.traceback or '')}",
                      highlight=False, soft_wrap=True)
    wrote = [str(out / "metrics.json")]
    if rerun is not None and result.status != "error" and rerun.is_file():
        wrote.append(str(rerun))
    elif rerun is not None:
        console.print(f"[yellow]no complete recording:[/] the run failed before {rerun} was finished")
    if cache is not None and result.status != "error":
        wrote.append(f"the stream cache {cache}")
    console.print(f"wrote {', '.join(wrote[:-1]) + ' and ' if len(wrote) > 1 else ''}{wrote[-1]}")
    if json_out:
        _print_json(result.to_json())
    raise typer.Exit(result.exit_code)


def _profile_table(stages_s: dict[str, float], wall_s: float, sim_s: float) -> Table:
    """Seconds and share of the run's wall time per stage, and the real-time factor each stage alone would allow."""
    table = Table("stage", "wall [s]", "share", "ms per sim second",
                  title=f"where the time went: {wall_s:.2f} s wall for {sim_s:.2f} s of sim time")
    for stage, seconds in stages_s.items():
        share = seconds / wall_s if wall_s > 0 else 0.0
        per_sim_ms = 1e3 * seconds / sim_s if sim_s > 0 else 0.0
        table.add_row(stage, f"{seconds:.3f}", f"{100 * share:.1f} %", f"{per_sim_ms:.1f}")
    rest = wall_s - sum(stages_s.values())
    table.add_row("(outside the stages)", f"{rest:.3f}", f"{100 * rest / wall_s:.1f} %" if wall_s > 0 else "-", "")
    return table


@app.command("batch")
def batch_cmd(
    targets: Annotated[list[str], typer.Argument(help="a suite (smoke, full, a .suite.yaml) or scenario names/files")],
    seeds: Annotated[Optional[str], typer.Option(help="seeds for every run: 0-9, 3, 0,2,5 (default: the suite's)")]
    = None,
    set_: Annotated[Optional[list[str]], typer.Option("--set", help="override a field of every run: key.sub=value")]
    = None,
    workers: Annotated[Optional[int], typer.Option(min=1, help="runs at once (default: the CPU count)")] = None,
    engine: Annotated[str, typer.Option(help="local (spawned processes) or ray")] = "local",
    address: Annotated[Optional[str], typer.Option(help="an existing Ray cluster (host:port or ray://...); "
                                                   "default: a local Ray on 127.0.0.1")] = None,
    out: Annotated[Optional[Path], typer.Option(help="output folder (default out/batch/<suite>)")] = None,
    resume: Annotated[bool, typer.Option("--resume", help="skip runs whose metrics.json is current (same scenario "
                                         "and rigbench version); re-run the others")] = False,
    trusted_cluster: Annotated[bool, typer.Option("--trusted-cluster", help="allow an --address that is not this "
                                                  "machine's loopback: the cluster is yours, has token authentication "
                                                  "on and its ports are firewalled (README, Running a suite on a Ray "
                                                  "cluster)")] = False,
    timeout: Annotated[Optional[float], typer.Option(min=0.001, help="seconds a run may take before it is killed "
                                                     "and recorded as an error")] = None,
    json_out: Annotated[bool, typer.Option("--json", help="print the outcome (counts, exit code, out folder, "
                                           "summary) as one JSON document on stdout")] = False,
) -> None:
    """Run many scenarios x seeds in parallel; write metrics.json per run, results table, summary.json, junit.xml.

    Exit codes: 0 all passed, 1 a run failed its criteria, 3 a run errored or timed out, 2 bad input or another
    batch on --out, 130 Ctrl-C, 143 SIGTERM.
    """
    from rigbench.scenarios import api

    try:
        api.check_engine(engine, address=address, trusted_cluster=trusted_cluster)
        plan = api.plan(targets, seeds=seeds, overrides=set_ or [])
    except ScenarioError as exc:
        _bad_input(exc)
    out = out or Path("out/batch") / (plan.suite or "adhoc")
    workers = workers or os.cpu_count() or 1
    console.print(f"batch [bold]{plan.suite or 'adhoc'}[/]: {len(plan.runs)} runs on {engine} with {workers} "
                  f"workers -> {out}", highlight=False)
    try:  # Ray refused or unreachable, --out locked by another batch: exit 2
        outcome = api.execute(plan, out, engine=engine, workers=workers, timeout=timeout, address=address,
                              resume=resume, console=console, trusted_cluster=trusted_cluster, progress=True)
    except ScenarioError as exc:
        _bad_input(exc)
    verdict = "interrupted" if outcome.interrupted else "done"
    console.print(f"{verdict}: {outcome.passed} passed, {outcome.failed} failed, {outcome.errors} errors"
                  f"{f', {outcome.skipped} resumed' if outcome.skipped else ''} of {outcome.planned} in "
                  f"{outcome.wall_s:.1f} s; wrote {out}/results.parquet, summary.json, junit.xml", highlight=False)
    if json_out:
        try:
            summary = json.loads((out / "summary.json").read_text())
        except (OSError, ValueError):
            summary = None
        _print_json({"suite": plan.suite, "out": str(out), "exit_code": outcome.exit_code,
                     "interrupted": outcome.interrupted, "planned": outcome.planned, "executed": outcome.executed,
                     "skipped": outcome.skipped, "stale": outcome.stale, "passed": outcome.passed,
                     "failed": outcome.failed, "errors": outcome.errors, "wall_s": outcome.wall_s,
                     "files": {name: str(out / name) for name in ("results.parquet", "results.csv", "summary.json",
                                                                   "junit.xml")},
                     "summary": summary})
    raise typer.Exit(outcome.exit_code)


@app.command("snapshot")
def snapshot_cmd(
    scenario: Annotated[str, typer.Argument(help="scenario name or YAML file")],
    out: Annotated[Path, typer.Option(help="PNG to write")] = Path("out/snapshot.png"),
    set_: Annotated[Optional[list[str]], typer.Option("--set", help="override a field: key.sub=value")] = None,
    plugins: Annotated[bool, typer.Option("--plugins/--no-plugins", help=PLUGINS_HELP)] = True,
) -> None:
    """Render one tick of every camera of a scenario into a labelled PNG."""
    spec = _load_or_exit(scenario, set_, plugins=plugins)
    from rigbench.scenarios.outputs import OutputPathError, check_output_file

    try:
        check_output_file(out, option="--out", force=True)
    except OutputPathError as exc:
        _bad_input(exc)
    from rigbench.scenarios.snapshot import snapshot

    console.print(f"wrote {snapshot(spec, out)}")


@app.command("prepare")
def prepare_cmd(
    scenario: Annotated[str, typer.Argument(help="scenario name or YAML file")],
    seed: Annotated[Optional[int], typer.Option(help="the seed whose layout to resolve (default: the file's)")] = None,
    set_: Annotated[Optional[list[str]], typer.Option("--set", help="override a field: key.sub=value")] = None,
    plugins: Annotated[bool, typer.Option("--plugins/--no-plugins", help=PLUGINS_HELP)] = True,
) -> None:
    """Run a scenario's offline stage (a view database, ...) now, instead of at the start of its first run."""
    spec = _load_or_exit(scenario, set_, plugins=plugins)
    from rigbench.scenarios.families import FAMILIES

    family = FAMILIES.for_scorer(spec.scorer)
    t0 = time.perf_counter()
    try:
        family.prepare(spec, spec.seed if seed is None else seed)
    except Exception as exc:  # noqa: BLE001 - reported as a failed run would be, with exit code 3
        console.print(f"[bold red]prepare failed:[/] {escape(f'{type(exc).__name__}: {exc}')}", highlight=False,
                      soft_wrap=True)
        raise typer.Exit(EXIT_RUN_ERROR) from None
    console.print(f"prepared {spec.name} (family {family.name}) in {time.perf_counter() - t0:.1f} s")


@bench_app.command("render")
def bench_render_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print the result as JSON")] = False,
    steps: Annotated[int, typer.Option(help="rig steps per renderer")] = 200,
    naive_steps: Annotated[int, typer.Option(help="rig steps for the naive renderer (it is slow)")] = 12,
) -> None:
    """Rig steps per second: this renderer against one mujoco.Renderer per camera with MuJoCo's defaults."""
    from rigbench.scenarios.bench import bench_render

    _report(bench_render(steps=steps, naive_steps=naive_steps), json_out)


@bench_app.command("sensors")
def bench_sensors_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print the result as JSON")] = False,
    frames: Annotated[int, typer.Option(min=1, help="frames per model and size")] = 50,
) -> None:
    """Milliseconds per frame of the depth and image noise models, beside their naive (previous) form."""
    from rigbench.scenarios.bench_sensors import bench_sensors

    _report(bench_sensors(frames=frames), json_out)


def _bench_command(function: Callable[..., dict]) -> Callable[..., None]:
    """A `rigbench bench` command for a family's benchmark: its keyword arguments become options, plus --json."""
    params = [p.replace(kind=inspect.Parameter.KEYWORD_ONLY)
              for p in inspect.signature(function, eval_str=True).parameters.values()]
    json_param = inspect.Parameter("json_out", inspect.Parameter.KEYWORD_ONLY, default=False, annotation=Annotated[
        bool, typer.Option("--json", help="print the result as JSON")])

    def command(**options) -> None:
        json_out = options.pop("json_out")
        _report(function(**options), json_out)

    command.__signature__ = inspect.Signature([json_param, *params])  # what typer reads
    command.__doc__ = function.__doc__
    return command


def _register_family_benches() -> None:
    from rigbench.scenarios.families import FAMILIES

    for family in FAMILIES:
        for name, function in family.bench.items():
            bench_app.command(name)(_bench_command(function))


_register_family_benches()


@bench_app.command("batch")
def bench_batch_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print the result as JSON")] = False,
    suite: Annotated[str, typer.Option(help="suite to run")] = "smoke",
    seeds: Annotated[Optional[str], typer.Option(help="seeds (default: the suite's)")] = None,
    ray: Annotated[bool, typer.Option("--ray/--no-ray", help="also run it on a local Ray")] = True,
) -> None:
    """Wall time of a suite with 1 and 2 local workers and on Ray: speed-up and per-run overheads."""
    from rigbench.scenarios.batch import PlanError, parse_seeds
    from rigbench.scenarios.bench_batch import bench_batch

    try:
        result = bench_batch(suite=suite, seeds=parse_seeds(seeds) if seeds is not None else None, ray=ray)
    except PlanError as exc:
        console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    _report(result, json_out)


@bench_app.command("cache")
def bench_cache_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print the result as JSON")] = False,
    scenario: Annotated[str, typer.Option(help="scenario to record once and sweep")] = "camera_switch/static_block",
    param: Annotated[str, typer.Option(help="the field to sweep (as --set takes it)")] = "selection.params.v_min_px",
    values: Annotated[str, typer.Option(help="comma-separated values (default: 10 from 0.5 to 2.75)")] = "",
) -> None:
    """A parameter sweep from a stream cache against the same sweep run live: speed-up, same metrics."""
    from rigbench.scenarios.bench_cache import DEFAULT_VALUES, bench_cache

    try:
        points = tuple(float(v) for v in values.split(",")) if values else DEFAULT_VALUES
    except ValueError:
        _bad_input(ScenarioError("--values", "values", f"expected numbers separated by commas, got {values!r}"))
    try:
        _load_or_exit(scenario, [f"{param}={points[0]}"])
        result = bench_cache(scenario=scenario, param=param, values=points)
    except ScenarioError as exc:
        _bad_input(exc)
    _report(result, json_out)


@bench_app.command("scenario")
def bench_scenario_cmd(
    scenario: Annotated[str, typer.Argument(help="scenario name or YAML file, at its own settings")],
    json_out: Annotated[bool, typer.Option("--json", help="print the result as JSON")] = False,
    seed: Annotated[Optional[int], typer.Option(min=0, max=2**32 - 1, help="seed (default: the file's)")] = None,
) -> None:
    """One scenario's parts apart: a live run, then its method and scorer alone on a stream cache of it."""
    from rigbench.scenarios.bench_cache import bench_scenario

    _load_or_exit(scenario, [])
    try:
        result = bench_scenario(scenario, seed=seed)
    except ScenarioError as exc:  # a family that a stream cache cannot stand in for
        _bad_input(exc)
    _report(result, json_out)


def _report(result: dict, json_out: bool) -> None:
    if json_out:
        print(json.dumps(result, indent=2))
        return
    table = Table("measure", "value")
    for k, v in result.items():
        table.add_row(k, f"{v:.4g}" if isinstance(v, float) else str(v))
    Console().print(table)


from rigbench.scenarios.cli_gate import register as _register_gate  # noqa: E402  - check, baseline, report

_register_gate(app)


def main() -> None:
    # A scenario may name its own selection method by import path (`mypolicies:MyPolicy`): modules in the current
    # folder resolve as they would with `python -m`, after everything installed (appended, never shadowing).
    if os.getcwd() not in sys.path:
        sys.path.append(os.getcwd())
    try:
        app()
    except KeyboardInterrupt:
        console.print("interrupted")
        sys.exit(130)


if __name__ == "__main__":
    main()

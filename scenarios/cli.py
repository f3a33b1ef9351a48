"""The `rigbench` command line. Exit codes: 0 passed, 1 a criterion failed, 2 bad input, 3 the run failed."""

from __future__ import annotations

import os

# Headless rendering is chosen here, at the entry point, before anything imports mujoco (DESIGN.md).
os.environ.setdefault("MUJOCO_GL", "egl")

import json  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Annotated, Optional  # noqa: E402

import typer  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.table import Table  # noqa: E402

from scenarios.errors import EXIT_BAD_INPUT, ScenarioError  # noqa: E402

app = typer.Typer(add_completion=False, no_args_is_help=True, help="rigbench: a MuJoCo testbed for multi-camera "
                  "robot perception.")
bench_app = typer.Typer(no_args_is_help=True, help="Throughput benchmarks, side by side with the naive way.")
app.add_typer(bench_app, name="bench")
console = Console(stderr=True)


def _load_or_exit(scenario: str, overrides: list[str] | None):
    """The validated scenario, or exit 2 with the file and field named (nothing imported or written beyond that)."""
    from scenarios.loader import load

    try:
        return load(scenario, overrides or [])
    except ScenarioError as exc:
        console.print(f"[bold red]error:[/] {exc}", highlight=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


@app.command("list")
def list_cmd(tag: Annotated[Optional[str], typer.Option(help="only scenarios with this tag")] = None) -> None:
    """Scenarios known (scenarios/suites/**.yaml)."""
    from scenarios.loader import load, scenario_names

    table = Table("scenario", "tags", "duration [s]", "description")
    for name in scenario_names():
        try:
            spec = load(name)
        except ScenarioError as exc:
            table.add_row(name, "", "", f"[red]invalid: {exc.field}: {exc.message}[/]")
            continue
        if tag and tag not in spec.tags:
            continue
        table.add_row(name, ",".join(spec.tags), f"{spec.duration_s:g}", spec.description.split("\n")[0][:70])
    Console().print(table)


@app.command("run")
def run_cmd(
    scenario: Annotated[str, typer.Argument(help="scenario name (drive/office_loop) or a YAML file")],
    seed: Annotated[Optional[int], typer.Option(help="seed (default: the file's)")] = None,
    out: Annotated[Optional[Path], typer.Option(help="output folder (default out/runs/<scenario>/seed_<n>)")] = None,
    rerun: Annotated[Optional[Path], typer.Option("--rerun", help="write a Rerun recording (.rrd) here")] = None,
    set_: Annotated[Optional[list[str]], typer.Option("--set", help="override a field: key.sub=value")] = None,
) -> None:
    """Run one scenario and write metrics.json."""
    spec = _load_or_exit(scenario, set_)
    from scenarios.runner import run  # the simulator is imported only for valid input
    seed = spec.seed if seed is None else seed
    out = out or Path("out/runs") / spec.name / f"seed_{seed}"
    console.print(f"running [bold]{spec.name}[/] seed {seed}: {spec.duration_s:g} s of sim time")
    result = run(spec, seed=seed, out_dir=out, rerun_path=rerun, parameters=dict(
        s.split("=", 1) for s in (set_ or [])))
    table = Table("metric", "value", title=f"{spec.name} (seed {seed}): {result.status}")
    for k, v in result.metrics.items():
        table.add_row(k, f"{v:.4g}")
    Console().print(table)
    for c in result.criteria:
        mark = {"success": "[green]success[/]", "acceptable": "[yellow]acceptable[/]"}.get(c["level"], "[red]FAILED[/]")
        Console().print(f"  {c['metric']} = {c['actual']}  (success {c['success']}"
                        f"{', acceptable ' + c['acceptable'] if c['acceptable'] else ''}): {mark}")
    if result.error:
        console.print(f"[bold red]run failed:[/] {result.error}\n{result.traceback}")
    console.print(f"wrote {out / 'metrics.json'}" + (f" and {rerun}" if rerun else ""))
    raise typer.Exit(result.exit_code)


@app.command("snapshot")
def snapshot_cmd(
    scenario: Annotated[str, typer.Argument(help="scenario name or YAML file")],
    out: Annotated[Path, typer.Option(help="PNG to write")] = Path("out/snapshot.png"),
    set_: Annotated[Optional[list[str]], typer.Option("--set", help="override a field: key.sub=value")] = None,
) -> None:
    """Render one tick of every camera of a scenario into a labelled PNG."""
    spec = _load_or_exit(scenario, set_)
    from scenarios.snapshot import snapshot

    console.print(f"wrote {snapshot(spec, out)}")


@bench_app.command("render")
def bench_render_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print the result as JSON")] = False,
    steps: Annotated[int, typer.Option(help="rig steps per renderer")] = 200,
    naive_steps: Annotated[int, typer.Option(help="rig steps for the naive renderer (it is slow)")] = 12,
) -> None:
    """Rig steps per second: this renderer against one mujoco.Renderer per camera with MuJoCo's defaults."""
    from scenarios.bench import bench_render

    _report(bench_render(steps=steps, naive_steps=naive_steps), json_out)


@bench_app.command("algorithms")
def bench_algorithms_cmd(
    json_out: Annotated[bool, typer.Option("--json", help="print the result as JSON")] = False,
    frames: Annotated[int, typer.Option(help="frames per method")] = 60,
) -> None:
    """Milliseconds per 4-camera frame for each camera-selection method."""
    from scenarios.bench_algorithms import bench_algorithms

    _report(bench_algorithms(frames=frames), json_out)


def _report(result: dict, json_out: bool) -> None:
    if json_out:
        print(json.dumps(result, indent=2))
        return
    table = Table("measure", "value")
    for k, v in result.items():
        table.add_row(k, f"{v:.4g}" if isinstance(v, float) else str(v))
    Console().print(table)


def main() -> None:
    try:
        app()
    except KeyboardInterrupt:
        console.print("interrupted")
        sys.exit(130)


if __name__ == "__main__":
    main()

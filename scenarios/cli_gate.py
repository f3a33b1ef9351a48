"""The gate commands of `rigbench`: check, baseline, report, schema. `register(app)` adds them to the typer app.

Exit codes (README.md): 0 the check passed (or the file was written); 1 a regression, something missing, or (unless
--lenient) something the baseline does not have; 2 bad input (a DIR without summary.json, an unreadable or
malformed baseline, summary, plan.json or metrics.json), with the file and the field named.
With `check --json` the verdict list goes to stdout as JSON and the table to stderr, so the JSON can be piped.
`rigbench schema baseline|summary` prints the JSON Schema of a baseline file or of a batch's summary.json.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from rigbench.scenarios.errors import EXIT_BAD_INPUT, EXIT_FAILED_CRITERIA, EXIT_PASSED

SCHEMA_NAMES = ("baseline", "summary", "scenario", "suite")
_STYLE = {"ok": "green", "improved": "cyan", "REGRESSED": "bold red", "missing now": "bold red",
          "missing scenario": "bold red", "not in baseline": "yellow"}


def _num(value: float | None) -> str:
    if value is None:
        return "-"
    return "nan" if not math.isfinite(value) else f"{value:.4g}"


def _console(*, stderr: bool) -> Console:
    # CI logs are not terminals and rich would squeeze the table into 80 columns, folding metric names.
    console = Console(stderr=stderr)
    if not console.is_terminal:
        console.width = 160
    return console


def _bad_input(console: Console, exc: Exception) -> typer.Exit:
    console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
    return typer.Exit(EXIT_BAD_INPUT)


def register(app: typer.Typer) -> None:
    """Add `check`, `baseline`, `report` and `schema` to the rigbench command line."""

    @app.command("check")
    def check_cmd(
        batch_dir: Annotated[Path, typer.Argument(help="a batch directory (with summary.json)")],
        baseline: Annotated[Optional[Path], typer.Option(
            help="baseline file (default scenarios/baselines/<suite>.json)")] = None,
        lenient: Annotated[bool, typer.Option(
            "--lenient", help="for local exploration only: report scenarios and metrics the baseline does not have "
            "without failing on them (strict is the default, and what CI runs; what is missing, regressed or NaN "
            "fails either way)")] = False,
        strict: Annotated[bool, typer.Option(
            "--strict", help="deprecated, no effect: strict is the default (use --lenient to relax it)")] = False,
        json_out: Annotated[bool, typer.Option("--json", help="also print the verdicts as JSON on stdout")] = False,
    ) -> None:
        """Compare a batch with a committed baseline; exit 1 on any regression, anything missing, any NaN or inf
        result, or (unless --lenient) anything the baseline does not have."""
        from rigbench.scenarios.gate import VERDICT_NEW, GateInputError, check, default_baseline_path, \
            failing_names, gate_fails, library_warnings, load_baseline, read_summary

        err = _console(stderr=True)
        if strict and lenient:
            err.print("[bold red]error:[/] --strict and --lenient contradict each other (--strict is the default "
                      "and deprecated)", highlight=False)
            raise typer.Exit(EXIT_BAD_INPUT)
        if strict:
            err.print("[yellow]note:[/] --strict is deprecated and has no effect: strict is the default",
                      highlight=False)
        try:
            summary = read_summary(batch_dir)
            path = baseline or default_baseline_path(summary.suite)
            if path is None:
                raise GateInputError(str(batch_dir / "summary.json"), "suite",
                                     "the batch has no suite name: pass --baseline FILE")
            expected = load_baseline(path)
        except GateInputError as exc:
            raise _bad_input(err, exc) from None
        verdicts = check(summary, expected)
        table = Table("scenario", "metric", "baseline", "tolerance", "now", "delta", "worse", "verdict",
                      title=escape(f"{batch_dir} against {path}"))
        for v in verdicts:
            style = _STYLE.get(v.verdict, "")
            # Scenario keys hold "[variant]", which rich would take for markup and drop.
            table.add_row(escape(v.scenario), escape(v.metric), _num(v.expected), _num(v.tolerance), _num(v.now),
                          _num(v.delta), v.worse or "-", f"[{style}]{v.verdict}[/]" if style else v.verdict)
        (err if json_out else _console(stderr=False)).print(table)
        for v in verdicts:
            if v.note:
                err.print(f"[yellow]note:[/] {escape(f'{v.scenario}:{v.metric}: {v.note}')}", highlight=False,
                          soft_wrap=True)
        differences = library_warnings(summary, path)
        if differences:
            err.print("[yellow]warning:[/] the batch and its baseline were made with different library versions: "
                      + escape("; ".join(differences)) + " (not a failure; refresh the baseline if the numbers "
                      "moved because of it)", highlight=False, soft_wrap=True)
        if summary.errors:
            err.print(f"[yellow]note:[/] {summary.errors} of {summary.runs} runs errored "
                      f"(see {escape(str(batch_dir / 'runs'))}/*/metrics.json); their scenarios' pass_rate shows it.")
        new = sum(v.verdict == VERDICT_NEW for v in verdicts)
        if lenient and new:
            err.print(f"[yellow]lenient:[/] {new} not in baseline, not failing (they fail without --lenient, as in "
                      "CI)", highlight=False)
        failed = gate_fails(verdicts, strict=not lenient)
        counts: dict[str, int] = {}
        for v in verdicts:
            counts[v.verdict] = counts.get(v.verdict, 0) + 1
        err.print(("[bold red]check failed[/]: " if failed else "[green]check passed[/]: ")
                  + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())), highlight=False)
        if failed:
            err.print("failing: " + escape(", ".join(failing_names(verdicts, strict=not lenient))), highlight=False,
                      soft_wrap=True)
        if json_out:
            print(json.dumps([v.to_json() for v in verdicts], indent=2, allow_nan=False))
        raise typer.Exit(EXIT_FAILED_CRITERIA if failed else EXIT_PASSED)

    @app.command("baseline")
    def baseline_cmd(
        batch_dir: Annotated[Path, typer.Argument(help="a batch directory (with summary.json)")],
        out: Annotated[Optional[Path], typer.Option(
            help="baseline file to write (default scenarios/baselines/<suite>.json)")] = None,
        allow_errors: Annotated[bool, typer.Option(help="make a baseline even though some runs errored")] = False,
    ) -> None:
        """Write a baseline from a batch: expected = mean over seeds, tolerance from the seed spread."""
        from rigbench.scenarios.atomic import write_json
        from rigbench.scenarios.gate import GateInputError, default_baseline_path, make_baseline

        err = _console(stderr=True)
        try:
            draft = make_baseline(batch_dir, allow_errors=allow_errors)
            path = out or default_baseline_path(draft.doc.get("suite"))
            if path is None:
                raise GateInputError(str(batch_dir / "summary.json"), "suite",
                                     "the batch has no suite name: pass --out FILE")
        except GateInputError as exc:
            raise _bad_input(err, exc) from None
        write_json(path, draft.doc)
        for item in draft.skipped:
            err.print(f"[yellow]left out:[/] {escape(item)}", highlight=False)
        n = sum(len(m) for m in draft.doc["scenarios"].values())
        err.print(f"wrote {escape(str(path))}: {len(draft.doc['scenarios'])} scenarios, {n} metrics", highlight=False)

    @app.command("report")
    def report_cmd(
        batch_dir: Annotated[Path, typer.Argument(help="a batch directory (with summary.json)")],
        out: Annotated[Optional[Path], typer.Option(help="HTML file to write (default DIR/report.html)")] = None,
    ) -> None:
        """Write a self-contained HTML page of a batch, with plots."""
        from rigbench.scenarios.gate import GateInputError
        from rigbench.scenarios.report import write_report

        err = _console(stderr=True)
        try:
            path = write_report(batch_dir, out=out)
        except GateInputError as exc:
            raise _bad_input(err, exc) from None
        err.print(f"wrote {escape(str(path))}", highlight=False)

    @app.command("schema")
    def schema_cmd(
        name: Annotated[str, typer.Argument(help="which file: baseline, summary, scenario or suite")],
    ) -> None:
        """Print the JSON Schema of a baseline file (`baseline`), a batch's summary.json (`summary`), a scenario file
        (`scenario`, as committed in scenarios/schemas/) or a suite file (`suite`)."""
        from rigbench.scenarios import schema as file_schemas
        from rigbench.scenarios.batch.contract import json_schema

        if name not in SCHEMA_NAMES:
            _console(stderr=True).print(f"[bold red]error:[/] no schema {escape(repr(name))}; expected one of "
                                        f"{', '.join(SCHEMA_NAMES)}", highlight=False)
            raise typer.Exit(EXIT_BAD_INPUT)
        if name in file_schemas.SCHEMAS:
            print(file_schemas.render(name), end="")
        else:
            print(json.dumps(json_schema(name), indent=2))


__all__ = ["register"]

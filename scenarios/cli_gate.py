"""The gate commands of `rigbench`: check, baseline, report. `register(app)` adds them to the typer app.

Exit codes (README.md): 0 the check passed (or the file was written); 1 a regression or something missing;
2 bad input (a DIR without summary.json, an unreadable baseline), with the file named.
With `check --json` the verdict list goes to stdout as JSON and the table to stderr, so the JSON can be piped.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.table import Table

from rigbench.scenarios.errors import EXIT_BAD_INPUT, EXIT_FAILED_CRITERIA, EXIT_PASSED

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
    console.print(f"[bold red]error:[/] {exc}", highlight=False)
    return typer.Exit(EXIT_BAD_INPUT)


def register(app: typer.Typer) -> None:
    """Add `check`, `baseline` and `report` to the rigbench command line."""

    @app.command("check")
    def check_cmd(
        batch_dir: Annotated[Path, typer.Argument(help="a batch directory (with summary.json)")],
        baseline: Annotated[Optional[Path], typer.Option(
            help="baseline file (default scenarios/baselines/<suite>.json)")] = None,
        strict: Annotated[bool, typer.Option(help="fail on metrics or scenarios not in the baseline")] = False,
        json_out: Annotated[bool, typer.Option("--json", help="also print the verdicts as JSON on stdout")] = False,
    ) -> None:
        """Compare a batch with a committed baseline; exit 1 on any regression or anything missing."""
        from rigbench.scenarios.gate import GateInputError, check, default_baseline_path, gate_fails, load_baseline, \
            load_summary

        err = _console(stderr=True)
        try:
            summary = load_summary(batch_dir)
            path = baseline or default_baseline_path(summary.get("suite"))
            if path is None:
                raise GateInputError(str(batch_dir / "summary.json"), "suite",
                                     "the batch has no suite name: pass --baseline FILE")
            expected = load_baseline(path)
        except GateInputError as exc:
            raise _bad_input(err, exc) from None
        verdicts = check(summary, expected)
        table = Table("scenario", "metric", "baseline", "tolerance", "now", "delta", "worse", "verdict",
                      title=f"{batch_dir} against {path}")
        for v in verdicts:
            style = _STYLE.get(v.verdict, "")
            table.add_row(v.scenario, v.metric, _num(v.expected), _num(v.tolerance), _num(v.now), _num(v.delta),
                          v.worse or "-", f"[{style}]{v.verdict}[/]" if style else v.verdict)
        (err if json_out else _console(stderr=False)).print(table)
        errors = int(summary.get("errors") or 0)
        if errors:
            err.print(f"[yellow]note:[/] {errors} of {summary.get('runs', '?')} runs errored "
                      f"(see {batch_dir / 'runs'}/*/metrics.json); their scenarios' pass_rate shows it.")
        failed = gate_fails(verdicts, strict=strict)
        counts: dict[str, int] = {}
        for v in verdicts:
            counts[v.verdict] = counts.get(v.verdict, 0) + 1
        err.print(("[bold red]check failed[/]: " if failed else "[green]check passed[/]: ")
                  + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())), highlight=False)
        if failed:
            names = sorted({f"{v.scenario}:{v.metric}" for v in verdicts
                            if v.failing or (strict and v.verdict == "not in baseline")})
            err.print("failing: " + ", ".join(names), highlight=False, soft_wrap=True)
        if json_out:
            print(json.dumps([v.to_json() for v in verdicts], indent=2))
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
            err.print(f"[yellow]left out:[/] {item}", highlight=False)
        n = sum(len(m) for m in draft.doc["scenarios"].values())
        err.print(f"wrote {path}: {len(draft.doc['scenarios'])} scenarios, {n} metrics", highlight=False)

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
        err.print(f"wrote {path}", highlight=False)


__all__ = ["register"]

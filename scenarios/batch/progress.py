"""Batch progress on stderr: a rich progress bar (done, failed, ETA) on a terminal, one line per run otherwise."""

from __future__ import annotations

from collections.abc import Sequence
from types import TracebackType
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn


_STALE_LISTED = 10


class BatchProgress:
    """Context manager; call `update(run_id, doc)` once per finished run.

    stale: (run_id, reason) of the results `--resume` found but runs again (another scenario or rigbench version,
      a malformed metrics.json); said once at the start, with the reasons.
    """

    def __init__(self, total: int, *, skipped: int = 0, stale: Sequence[tuple[str, str]] = (),
                 console: Console | None = None, enabled: bool = True) -> None:
        self.console = console or Console(stderr=True)
        self.total, self.skipped, self.enabled = total, skipped, enabled
        self.stale = list(stale)
        self.done = self.failed = self.errors = 0
        self._progress: Progress | None = None
        self._task: Any = None

    def __enter__(self) -> "BatchProgress":
        if self.enabled and self.skipped:
            self.console.print(f"resuming: {self.skipped} runs already have a result", highlight=False)
        if self.enabled and self.stale:
            listed = "; ".join(f"{run_id} ({why})" for run_id, why in self.stale[:_STALE_LISTED])
            more = f"; and {len(self.stale) - _STALE_LISTED} more" if len(self.stale) > _STALE_LISTED else ""
            self.console.print(f"resuming: re-running {len(self.stale)} runs whose result no longer matches: "
                               f"{listed}{more}", highlight=False, markup=False, soft_wrap=True)
        if self.enabled and self.console.is_terminal:
            self._progress = Progress(TextColumn("[bold]batch"), BarColumn(), MofNCompleteColumn(),
                                      TextColumn("{task.fields[counts]}"), TimeElapsedColumn(),
                                      TextColumn("ETA"), TimeRemainingColumn(), console=self.console)
            self._progress.__enter__()
            self._task = self._progress.add_task("batch", total=self.total, counts=self._counts())
        return self

    def _counts(self) -> str:
        return f"[green]{self.done - self.failed - self.errors} passed[/] [yellow]{self.failed} failed[/] " \
               f"[red]{self.errors} errors[/]"

    def update(self, run_id: str, doc: dict[str, Any]) -> None:
        self.done += 1
        status = doc.get("status", "error")
        self.failed += status == "failed"
        self.errors += status == "error"
        if not self.enabled:
            return
        if self._progress is not None:
            self._progress.update(self._task, advance=1, counts=self._counts())
            if status == "error":
                self._progress.console.print(f"[red]error[/] {run_id}: {doc.get('error')}", highlight=False)
            return
        line = f"[{self.done}/{self.total}] {run_id}: {status} ({float(doc.get('wall_s', 0.0)):.1f} s)"
        if status == "error":
            line += f": {doc.get('error')}"
        self.console.print(line, highlight=False, markup=False, soft_wrap=True)

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self._progress is not None:
            self._progress.__exit__(exc_type, exc, tb)

"""A single run's progress on stderr: sim time, real-time factor and ETA as a rich bar on a terminal, nothing
otherwise (CI logs stay quiet). The runner calls it from its loop every half second of sim time."""

from __future__ import annotations

import os
from types import TracebackType
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn


class RunProgress:
    """Context manager; pass the instance as `progress=` to runner.run / api.run (it is called with (sim_s,
    duration_s, wall_s)). Draws only on an interactive terminal and never when $CI is set."""

    def __init__(self, label: str, *, console: Console | None = None) -> None:
        self.console = console or Console(stderr=True)
        self.label = label
        self.enabled = self.console.is_terminal and not os.environ.get("CI")
        self._progress: Progress | None = None
        self._task: Any = None

    def __enter__(self) -> RunProgress:
        if self.enabled:
            self._progress = Progress(TextColumn(f"[bold]{self.label}"), BarColumn(),
                                      TextColumn("{task.fields[status]}"), TimeElapsedColumn(),
                                      console=self.console, transient=True)
            self._progress.__enter__()
            self._task = self._progress.add_task(self.label, total=1.0, status="building")
        return self

    def __call__(self, sim_s: float, duration_s: float, wall_s: float) -> None:
        if self._progress is None:
            return
        rtf = sim_s / wall_s if wall_s > 0 else 0.0
        eta = (duration_s - sim_s) / rtf if rtf > 0 else float("nan")
        status = f"sim {sim_s:.1f} / {duration_s:g} s  rtf {rtf:.2f}  ETA {eta:.0f} s" if sim_s > 0 else "starting"
        self._progress.update(self._task, completed=sim_s / duration_s if duration_s > 0 else 1.0, status=status)

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self._progress is not None:
            self._progress.__exit__(exc_type, exc, tb)
            self._progress = None

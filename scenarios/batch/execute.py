"""`rigbench batch`: run a plan on an engine, keep every finished result, write the table, summary and JUnit XML.

Layout under DIR (the shared contract): plan.json, runs/<run_id>/metrics.json (+ what the scorer writes),
results.parquet, results.csv, summary.json, junit.xml. Each run's metrics.json is written atomically by whoever
finishes it, so a killed batch loses only the runs in flight, and `resume` skips every run that has one.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rich.console import Console

from rigbench.scenarios.batch.engines import Engine, LocalEngine, run_dir
from rigbench.scenarios.batch.junit import write_junit
from rigbench.scenarios.batch.plan import Plan, PlannedRun
from rigbench.scenarios.batch.progress import BatchProgress
from rigbench.scenarios.batch.table import write_summary, write_table
from rigbench.scenarios.batch.task import read_result
from rigbench.scenarios.errors import EXIT_FAILED_CRITERIA, EXIT_PASSED, EXIT_RUN_ERROR

EXIT_INTERRUPTED = 130
ENGINES = ("local", "ray")


@dataclass(frozen=True, slots=True)
class BatchOutcome:
    out_dir: Path
    planned: int
    executed: int  # runs this invocation ran (the others were resumed or never started)
    skipped: int  # runs that already had a result (--resume)
    passed: int
    failed: int
    errors: int
    interrupted: bool
    wall_s: float

    @property
    def exit_code(self) -> int:
        if self.interrupted:
            return EXIT_INTERRUPTED
        if self.errors:
            return EXIT_RUN_ERROR
        return EXIT_FAILED_CRITERIA if self.failed else EXIT_PASSED


def make_engine(engine: str, *, workers: int, timeout_s: float | None, address: str | None) -> Engine:
    if engine == "local":
        if address is not None:
            raise ValueError("--address is for --engine ray")
        return LocalEngine(workers=workers, timeout_s=timeout_s)
    if engine == "ray":
        from rigbench.scenarios.batch.ray_engine import RayEngine

        return RayEngine(workers=workers, timeout_s=timeout_s, address=address)
    raise ValueError(f"unknown engine {engine!r}; known: {', '.join(ENGINES)}")


def run_batch(plan: Plan, out_dir: Path, *, engine: str = "local", workers: int = 2, timeout_s: float | None = None,
              address: str | None = None, resume: bool = False, progress: bool = True,
              console: Console | None = None) -> BatchOutcome:
    """Run every planned run (those without a result only, with resume) and write the batch's files.

    Ctrl-C stops launching, stops the running workers, and still writes the table and summary of what finished.
    """
    t0 = time.perf_counter()
    out_dir = Path(out_dir)
    runner = make_engine(engine, workers=workers, timeout_s=timeout_s, address=address)
    out_dir.mkdir(parents=True, exist_ok=True)
    plan.write(out_dir)
    results: dict[str, tuple[PlannedRun, dict[str, Any]]] = {}
    if resume:
        for run in plan.runs:
            doc = read_result(run_dir(out_dir, run))
            if doc is not None:
                results[run.run_id] = (run, doc)
    skipped = len(results)
    todo = [run for run in plan.runs if run.run_id not in results]
    interrupted = False
    with BatchProgress(len(plan.runs), skipped=skipped, console=console, enabled=progress) as bar:
        bar.done = skipped

        def on_result(run: PlannedRun, doc: dict[str, Any]) -> None:
            results[run.run_id] = (run, doc)
            bar.update(run.run_id, doc)

        try:
            runner.execute(todo, out_dir, on_result)
        except KeyboardInterrupt:
            interrupted = True
    finished = [results[r.run_id] for r in plan.runs if r.run_id in results]
    write_table(out_dir, finished)
    write_summary(out_dir, plan, finished)
    write_junit(out_dir, plan.suite, finished)
    statuses = [doc["status"] for _, doc in finished]
    return BatchOutcome(out_dir, len(plan.runs), len(finished) - skipped, skipped, statuses.count("passed"),
                        statuses.count("failed"), statuses.count("error"), interrupted, time.perf_counter() - t0)

"""The local engine: a small scheduler of spawned worker processes, one run at a time per worker.

Why not multiprocessing.Pool or ProcessPoolExecutor: a run past its timeout must be killed, and neither can kill
one task without breaking the pool. Here each worker is a spawn Process with its own pipe and its own GL context
(never fork after GL: a forked child of a process that made a GL context hangs); a worker that overruns is killed
and replaced, a worker that dies is recorded and replaced, and the others go on. Workers live for many runs, so the ~1 s of importing
mujoco, dm_control and OpenCV is paid once per worker, not once per run.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import time
import traceback
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any, Protocol

from rigbench.scenarios.atomic import write_json
from rigbench.scenarios.batch.plan import PlannedRun
from rigbench.scenarios.batch.contract import METRICS_FILE
from rigbench.scenarios.batch.task import error_document, execute_run, prepare_worker

OnResult = Callable[[PlannedRun, dict[str, Any]], None]
_STOP_GRACE_S = 2.0


class Engine(Protocol):
    def execute(self, runs: Sequence[PlannedRun], out_dir: Path, on_result: OnResult) -> None:
        """Run every run into out_dir/runs/<run_id>/ and call on_result once per run with its metrics.json."""


def run_dir(out_dir: Path, run: PlannedRun) -> Path:
    return Path(out_dir) / "runs" / run.run_id


def record_error(out_dir: Path, run: PlannedRun, error: str, tb: str | None, *, wall_s: float) -> dict[str, Any]:
    doc = error_document(run, error, tb, wall_s=wall_s)
    write_json(run_dir(out_dir, run) / METRICS_FILE, doc)
    return doc


def _worker_main(conn: Connection, render_threads: int) -> None:
    # Ctrl-C reaches the whole process group; the parent decides what stops (and keeps what finished).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    prepare_worker(render_threads)
    conn.send(("ready", None))
    while True:
        message = conn.recv()
        if message is None:
            return
        run, directory = message
        try:
            doc = execute_run(run, directory)
        except BaseException as exc:  # noqa: BLE001 - execute_run never raises; this is a last resort
            doc = error_document(run, f"{type(exc).__name__}: {exc}", traceback.format_exc())
            write_json(Path(directory) / METRICS_FILE, doc)
        conn.send(("done", doc))


@dataclass
class _Worker:
    process: Any  # multiprocessing.context.SpawnProcess
    conn: Connection
    ready: bool = False
    run: PlannedRun | None = None
    started_s: float = 0.0


class LocalEngine:
    """Runs on this machine with `workers` spawned processes; a run past `timeout_s` is killed and recorded."""

    def __init__(self, *, workers: int, timeout_s: float | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self.timeout_s = timeout_s
        # The cores shared out among the workers, for software rendering (prepare_worker says why).
        self.render_threads = max(1, (os.cpu_count() or 1) // workers)
        self._ctx = mp.get_context("spawn")

    def _spawn(self) -> _Worker:
        parent, child = self._ctx.Pipe(duplex=True)
        process = self._ctx.Process(target=_worker_main, args=(child, self.render_threads), daemon=True, name="rigbench-worker")
        process.start()
        child.close()
        return _Worker(process, parent)

    def execute(self, runs: Sequence[PlannedRun], out_dir: Path, on_result: OnResult) -> None:
        pending = deque(runs)
        pool = [self._spawn() for _ in range(min(self.workers, len(pending)))]
        start_failures = 0
        try:
            while pending or any(w.run is not None for w in pool):
                for w in pool:
                    if w.ready and w.run is None and pending:
                        w.run, w.started_s = pending.popleft(), time.monotonic()
                        directory = run_dir(out_dir, w.run)
                        directory.mkdir(parents=True, exist_ok=True)
                        w.conn.send((w.run, directory))
                wait([w.conn for w in pool] + [w.process.sentinel for w in pool],
                     timeout=self._next_deadline_s(pool))
                survivors = []
                for w in pool:
                    if self._poll(w, out_dir, on_result):
                        survivors.append(w)
                        continue
                    if not w.ready:
                        start_failures += 1
                    if pending and start_failures <= self.workers:
                        survivors.append(self._spawn())
                pool = survivors
                if pending and not pool:
                    # Workers die before they can import the simulator: nothing will run; say so for every run.
                    while pending:
                        run = pending.popleft()
                        on_result(run, record_error(out_dir, run, "worker process failed to start (it exited "
                                                    "while importing the simulator)", None, wall_s=0.0))
        finally:
            _stop(pool)

    def _poll(self, w: _Worker, out_dir: Path, on_result: OnResult) -> bool:
        """Handle what one worker has to say. False when the worker is gone (and its run recorded)."""
        now = time.monotonic()
        if w.conn.poll():
            try:
                kind, doc = w.conn.recv()
            except (EOFError, OSError):
                kind, doc = "died", None
            if kind == "ready":
                w.ready = True
                return True
            if kind == "done":
                run, w.run = w.run, None
                on_result(run, doc)
                return True
        elif w.process.is_alive():
            if w.run is None or self.timeout_s is None or now - w.started_s <= self.timeout_s:
                return True
            _kill(w)
            on_result(w.run, record_error(out_dir, w.run, f"timeout after {self.timeout_s:g} s", None,
                                          wall_s=now - w.started_s))
            return False
        _kill(w)
        if w.run is not None:  # the process died under a run: a crash in GL or physics
            on_result(w.run, record_error(out_dir, w.run, f"worker process died (exit code {w.process.exitcode}) "
                                          "during the run", None, wall_s=now - w.started_s))
        return False

    def _next_deadline_s(self, pool: list[_Worker]) -> float | None:
        if self.timeout_s is None:
            return None
        starts = [w.started_s for w in pool if w.run is not None]
        if not starts:
            return None
        return max(0.0, min(starts) + self.timeout_s - time.monotonic()) + 0.01


def _kill(w: _Worker) -> None:
    if w.process.is_alive():
        w.process.kill()
    w.process.join(timeout=5)
    w.conn.close()


def _stop(pool: list[_Worker]) -> None:
    """Ask idle workers to exit; terminate busy ones (Ctrl-C, or an error in the parent)."""
    for w in pool:
        if w.conn.closed:
            continue
        try:
            if w.run is None:
                w.conn.send(None)
            else:
                w.process.terminate()
        except (BrokenPipeError, OSError):
            pass
    deadline = time.monotonic() + _STOP_GRACE_S
    for w in pool:
        w.process.join(timeout=max(0.0, deadline - time.monotonic()))
        if w.process.is_alive():
            w.process.kill()
            w.process.join(timeout=5)
        if not w.conn.closed:
            w.conn.close()

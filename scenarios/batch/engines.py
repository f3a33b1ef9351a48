"""The local engine: a small scheduler of spawned worker processes, one run at a time per worker.

Why not multiprocessing.Pool or ProcessPoolExecutor: a run past its timeout must be killed, and neither can kill
one task without breaking the pool. Here each worker is a spawn Process with its own pipe and its own GL context
(never fork after GL: a forked child of a process that made a GL context hangs); a worker that overruns is killed
and replaced, a worker that dies is recorded and replaced, and the others go on. Workers live for many runs, so
the ~1 s of importing mujoco, dm_control and OpenCV is paid once per worker, not once per run.

Workers die with the batch: each asks Linux for SIGKILL when its parent dies (prctl PR_SET_PDEATHSIG), and a
thread in it polls os.getppid() as well (other systems, and the moment before the prctl), so a batch killed by
SIGKILL leaves no worker rendering on under PID 1. Workers ignore SIGINT and SIGTERM: a terminal's Ctrl-C or a
`kill` of the whole process group reaches the parent, which stops them and keeps what finished.
"""

from __future__ import annotations

import ctypes
import multiprocessing as mp
import os
import signal
import sys
import threading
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
from rigbench.scenarios.batch.task import error_document, execute_run, prepare_worker, scenario_hash

OnResult = Callable[[PlannedRun, dict[str, Any]], None]
_STOP_GRACE_S = 2.0
_PARENT_POLL_S = 0.5
_PR_SET_PDEATHSIG = 1  # linux/prctl.h


class Engine(Protocol):
    def execute(self, runs: Sequence[PlannedRun], out_dir: Path, on_result: OnResult) -> None:
        """Run every run into out_dir/runs/<run_id>/ and call on_result once per run with its metrics.json."""


def run_dir(out_dir: Path, run: PlannedRun) -> Path:
    return Path(out_dir) / "runs" / run.run_id


def record_error(out_dir: Path, run: PlannedRun, error: str, tb: str | None, *, wall_s: float,
                 of_the_run: bool = True) -> dict[str, Any]:
    """Write and return the error metrics.json of a run that never reported (timeout, a worker that died).

    of_the_run: the error is the run's own (a timeout, a crash while it ran): the document carries the scenario's
      hash, so `--resume` keeps it while the scenario is unchanged. False for errors of the machine (no worker could
      start): `--resume` runs those again.
    """
    digest = (scenario_hash(run) or "") if of_the_run else ""
    doc = error_document(run, error, tb, wall_s=wall_s, scenario_hash=digest)
    write_json(run_dir(out_dir, run) / METRICS_FILE, doc)
    return doc


def die_with_parent(parent_pid: int) -> None:
    """Make this process die when `parent_pid` (its parent) does: PR_SET_PDEATHSIG on Linux, and a polling thread.

    The kernel sends the signal when the *thread* that started this process exits: LocalEngine.execute starts
    and stops its workers within one call, so that thread outlives them. The getppid() poll covers the rest:
    systems without prctl, and a parent that died before the prctl took effect.
    """
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):
            pass  # no prctl: the poll alone
    if os.getppid() != parent_pid:  # the parent died before the prctl took effect
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(_PARENT_POLL_S)
            if os.getppid() != parent_pid:
                os._exit(1)  # no cleanup: the parent that would have kept the result is gone

    threading.Thread(target=watch, name="rigbench-parent-watch", daemon=True).start()


def _worker_main(conn: Connection, render_threads: int, parent_pid: int) -> None:
    die_with_parent(parent_pid)  # first: a worker must never outlive its batch
    # Ctrl-C reaches the whole process group, and so does a `kill` of the group (systemd, a CI runner): the parent
    # decides what stops (and keeps what finished). A worker that died of the signal would be a recorded error.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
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
        process = self._ctx.Process(target=_worker_main, args=(child, self.render_threads, os.getpid()), daemon=True,
                                    name="rigbench-worker")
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
                                                    "while importing the simulator)", None, wall_s=0.0,
                                                    of_the_run=False))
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
    """Ask idle workers to exit; kill busy ones (Ctrl-C, SIGTERM, or an error in the parent): their runs are
    abandoned and leave no result, and workers ignore SIGTERM."""
    for w in pool:
        if w.conn.closed:
            continue
        try:
            if w.run is None:
                w.conn.send(None)
            else:
                w.process.kill()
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

"""`rigbench batch`: run a plan on an engine, keep every finished result, write the table, summary and JUnit XML.

Layout under DIR (the shared contract): plan.json, runs/<run_id>/metrics.json (+ what the scorer writes),
results.parquet, results.csv, summary.json, junit.xml, and DIR/.batch.lock while a batch runs. Each run's
metrics.json is written atomically by whoever finishes it, so a killed batch loses only the runs in flight, and
`resume` skips every run whose result is still current: the same scenario (the hash of the resolved scenario with
its overrides) and the same rigbench version. A result from another version of either is run again, and said so.

Ctrl-C and SIGTERM take the same path: stop launching, stop the workers, write what finished; exit 130 after
Ctrl-C (SIGINT), 143 after SIGTERM (128 + the signal, as a shell reports it).
"""

from __future__ import annotations

import errno
import fcntl
import os
import signal
import socket
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

from rich.console import Console

from rigbench.scenarios import __version__
from rigbench.scenarios.batch.contract import METRICS_FILE
from rigbench.scenarios.batch.engines import Engine, LocalEngine, run_dir
from rigbench.scenarios.batch.junit import write_junit
from rigbench.scenarios.batch.plan import Plan, PlanError, PlannedRun
from rigbench.scenarios.batch.progress import BatchProgress
from rigbench.scenarios.batch.table import write_summary, write_table
from rigbench.scenarios.batch.task import read_result, scenario_hash
from rigbench.scenarios.errors import EXIT_FAILED_CRITERIA, EXIT_PASSED, EXIT_RUN_ERROR

EXIT_INTERRUPTED = 130  # Ctrl-C (128 + SIGINT)
EXIT_TERMINATED = 143  # SIGTERM (128 + SIGTERM)
ENGINES = ("local", "ray")
LOCK_FILE = ".batch.lock"


class BatchLockedError(PlanError):
    """Another batch is writing into the same --out (its lock file is held). Exit code 2, like bad input."""


@dataclass(frozen=True, slots=True)
class BatchOutcome:
    out_dir: Path
    planned: int
    executed: int  # runs this invocation ran (the others were resumed or never started)
    skipped: int  # runs that already had a current result (--resume)
    passed: int
    failed: int
    errors: int
    interrupted: bool  # Ctrl-C or SIGTERM: not every planned run has a result
    wall_s: float
    stale: int = 0  # results found by --resume but run again: another scenario or rigbench version, or malformed
    terminated: bool = False  # the interruption was SIGTERM (exit 143), not Ctrl-C (130)

    @property
    def exit_code(self) -> int:
        if self.interrupted:
            return EXIT_TERMINATED if self.terminated else EXIT_INTERRUPTED
        if self.errors:
            return EXIT_RUN_ERROR
        return EXIT_FAILED_CRITERIA if self.failed else EXIT_PASSED


def make_engine(engine: str, *, workers: int, timeout_s: float | None, address: str | None,
                trusted_cluster: bool = False) -> Engine:
    """The engine by name. trusted_cluster: allow a Ray `address` that is not on this machine (ray_engine says why
    that needs saying); refused otherwise with RayUnavailableError, which the CLI maps to exit 2."""
    if engine == "local":
        if address is not None:
            raise ValueError("--address is for --engine ray")
        return LocalEngine(workers=workers, timeout_s=timeout_s)
    if engine == "ray":
        from rigbench.scenarios.batch.ray_engine import RayEngine

        return RayEngine(workers=workers, timeout_s=timeout_s, address=address, trusted_cluster=trusted_cluster)
    raise ValueError(f"unknown engine {engine!r}; known: {', '.join(ENGINES)}")


# ------------------------------------------------------------------------------------------------- the lock

def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # alive, someone else's
    return True


def _holder(path: Path) -> tuple[int | None, str]:
    """(pid, host) written in a lock file; (None, "") when unreadable."""
    try:
        fields = path.read_text().split()
        return int(fields[0]), (fields[1] if len(fields) > 1 else "")
    except (OSError, ValueError, IndexError):
        return None, ""


@contextmanager
def batch_lock(out_dir: Path | str, *, say: Callable[[str], None] | None = None) -> Iterator[Path]:
    """Hold DIR/.batch.lock for the duration: one batch per output folder.

    The lock file is created with O_EXCL and holds "<pid> <host>"; while its batch runs the batch also holds an
    flock on it, which the kernel drops when the process dies, however it dies. A lock file that nobody holds
    (its batch was SIGKILLed, or the machine went down) is stale: it is taken over, with a message. Where the file
    system has no flock, a lock whose pid is not alive on this host is stale. Removed at the end.

    Raises:
      BatchLockedError: another live batch holds the lock (its pid is in the message).
    """
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    path = Path(out_dir) / LOCK_FILE
    host = socket.gethostname()
    say = say or (lambda message: None)
    for _ in range(5):  # a lock released or replaced under us: look again
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_EXCL, 0o644)
            created = True
        except FileExistsError:
            try:
                fd = os.open(path, os.O_RDWR)
            except FileNotFoundError:
                continue  # removed between the two opens
            created = False
        try:
            locked = _try_flock(fd)
            if locked is False:
                pid, holder_host = _holder(path)
                raise BatchLockedError(f"{path}: another batch (pid {pid} on {holder_host or 'an unknown host'}) "
                                       f"is writing into {Path(out_dir)}; wait for it, or use another --out")
            if not _same_file(fd, path):
                os.close(fd)
                continue  # its holder removed it before we got the flock: start again
            if not created:
                pid, holder_host = _holder(path)
                if locked is None and pid is not None and holder_host in ("", host) and _pid_alive(pid):
                    raise BatchLockedError(f"{path}: another batch (pid {pid}) is writing into {Path(out_dir)}; "
                                           f"wait for it, or use another --out")
                say(f"taking over the stale lock {path} of process {pid if pid is not None else '?'}"
                    f"{f' on {holder_host}' if holder_host and holder_host != host else ''} (no longer running)")
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()} {host}\n".encode(), 0)
        except BaseException:
            os.close(fd)
            raise
        try:
            yield path
        finally:
            try:
                if _same_file(fd, path):
                    path.unlink()
            finally:
                os.close(fd)  # drops the flock
        return
    raise BatchLockedError(f"{path}: the lock keeps changing hands; is another batch starting on {Path(out_dir)}?")


def _try_flock(fd: int) -> bool | None:
    """True: locked; False: someone holds it; None: this file system has no flock."""
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except BlockingIOError:
        return False
    except OSError as exc:
        if exc.errno in (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS, errno.EINVAL):
            return None
        raise


def _same_file(fd: int, path: Path) -> bool:
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return False
    own = os.fstat(fd)
    return (st.st_dev, st.st_ino) == (own.st_dev, own.st_ino)


# ------------------------------------------------------------------------------------------------- SIGTERM

class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised where Ctrl-C would raise KeyboardInterrupt: the engines stop the same way."""


class _SigtermAsInterrupt:
    """While installed, SIGTERM is Ctrl-C: raised (once) while `raising`, only noted otherwise (writing results)."""

    def __init__(self) -> None:
        self.received = False
        self.raising = False

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        first = not self.received
        self.received = True
        if first and self.raising:
            raise _Terminated()


@contextmanager
def _sigterm_as_interrupt() -> Iterator[_SigtermAsInterrupt]:
    handler = _SigtermAsInterrupt()
    if threading.current_thread() is not threading.main_thread():
        yield handler  # signals go to the main thread: whoever runs the batch from a thread handles them
        return
    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield handler
    finally:
        signal.signal(signal.SIGTERM, previous)


# ------------------------------------------------------------------------------------------------- resume

def _resumable(plan: Plan, out_dir: Path) -> tuple[dict[str, tuple[PlannedRun, dict[str, Any]]],
                                                   list[tuple[str, str]]]:
    """(results still current, [(run_id, why it is run again)]) of the runs that have a metrics.json.

    Current: the result's scenario_hash is the hash of the scenario as it loads now, with the run's overrides, and
    it was made by this rigbench version. A scenario that no longer loads is run again (and errors) rather than
    kept. Each distinct scenario file and overrides is loaded once (no simulator is imported).
    """
    results: dict[str, tuple[PlannedRun, dict[str, Any]]] = {}
    stale: list[tuple[str, str]] = []
    hashes: dict[tuple[str, tuple[str, ...]], str | None] = {}
    for run in plan.runs:
        directory = run_dir(out_dir, run)
        doc = read_result(directory)
        if doc is None:
            if (directory / METRICS_FILE).exists():
                stale.append((run.run_id, "unreadable or malformed metrics.json"))
            continue
        key = (run.source, run.overrides)
        if key not in hashes:
            hashes[key] = scenario_hash(run)
        expected = hashes[key]
        if expected is None:
            stale.append((run.run_id, "its scenario no longer loads"))
        elif doc.get("scenario_hash") != expected:
            stale.append((run.run_id, "scenario changed" if doc.get("scenario_hash") else
                          "the result records no scenario hash"))
        elif doc.get("rigbench") != __version__:
            stale.append((run.run_id, f"made by rigbench {doc.get('rigbench')}, this is {__version__}"))
        else:
            results[run.run_id] = (run, doc)
    return results, stale


# ------------------------------------------------------------------------------------------------- the batch

def run_batch(plan: Plan, out_dir: Path, *, engine: str = "local", workers: int = 2, timeout_s: float | None = None,
              address: str | None = None, trusted_cluster: bool = False, resume: bool = False,
              progress: bool = True, console: Console | None = None) -> BatchOutcome:
    """Run every planned run (with resume: those without a current result) and write the batch's files.

    Ctrl-C and SIGTERM stop launching, stop the running workers, and still write the table and summary of what
    finished (exit_code 130 and 143). One batch at a time per out_dir (DIR/.batch.lock).

    Raises:
      BatchLockedError: another batch is writing into out_dir.
      RayUnavailableError: engine "ray" without Ray, or an address off this machine without trusted_cluster.
    """
    t0 = time.perf_counter()
    out_dir = Path(out_dir)
    runner = make_engine(engine, workers=workers, timeout_s=timeout_s, address=address,
                         trusted_cluster=trusted_cluster)
    console = console or Console(stderr=True)
    say = (lambda message: console.print(message, highlight=False, markup=False, soft_wrap=True)) if progress \
        else (lambda message: None)
    out_dir.mkdir(parents=True, exist_ok=True)
    with batch_lock(out_dir, say=say), _sigterm_as_interrupt() as sigterm:
        plan.write(out_dir)
        results: dict[str, tuple[PlannedRun, dict[str, Any]]] = {}
        stale: list[tuple[str, str]] = []
        if resume:
            results, stale = _resumable(plan, out_dir)
        skipped = len(results)
        todo = [run for run in plan.runs if run.run_id not in results]
        interrupted = sigterm.received
        with BatchProgress(len(plan.runs), skipped=skipped, stale=stale, console=console, enabled=progress) as bar:
            bar.done = skipped

            def on_result(run: PlannedRun, doc: dict[str, Any]) -> None:
                results[run.run_id] = (run, doc)
                bar.update(run.run_id, doc)

            if not interrupted:
                try:
                    sigterm.raising = True
                    runner.execute(todo, out_dir, on_result)
                except KeyboardInterrupt:  # Ctrl-C, or SIGTERM (_Terminated)
                    interrupted = True
                finally:
                    sigterm.raising = False
        finished = [results[r.run_id] for r in plan.runs if r.run_id in results]
        write_table(out_dir, finished)
        write_summary(out_dir, plan, finished)
        write_junit(out_dir, plan.suite, finished)
        terminated = sigterm.received
    interrupted = interrupted or terminated
    statuses = [doc["status"] for _, doc in finished]
    return BatchOutcome(out_dir, len(plan.runs), len(finished) - skipped, skipped, statuses.count("passed"),
                        statuses.count("failed"), statuses.count("error"), interrupted, time.perf_counter() - t0,
                        stale=len(stale), terminated=terminated)

"""rigbench batch killed from outside: workers die with their parent, SIGTERM is handled like
Ctrl-C, and a second batch on the same --out is refused while the first runs. Both tests failed before the fix:
the workers of a SIGKILLed batch went on under PID 1, and SIGTERM killed the parent with nothing written."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from rigbench.scenarios.batch.plan import Plan
from tests.scenarios.test_batch import _live_processes_in_group, write_scenario

RIGBENCH = [sys.executable, "-m", "rigbench", "batch"]


def _wait_for(predicate, proc: subprocess.Popen, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if proc.poll() is not None:
            raise AssertionError(f"the batch ended early: {proc.communicate()[0]}")
        if time.monotonic() > deadline:
            raise AssertionError("the batch did not get going in time")
        time.sleep(0.1)


def _still_running(processes: list[psutil.Process], timeout_s: float = 8.0) -> list[psutil.Process]:
    """Those of `processes` still running after up to timeout_s (a zombie waiting to be reaped is not running)."""
    deadline = time.monotonic() + timeout_s
    while True:
        alive = []
        for p in processes:
            try:
                if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                    alive.append(p)
            except psutil.NoSuchProcess:
                pass
        if not alive or time.monotonic() > deadline:
            return alive
        time.sleep(0.1)


def _kill_all(processes: list[psutil.Process]) -> None:
    """Clean up after a failed test: these are processes this test started (the batch and its workers)."""
    for p in processes:
        try:
            p.kill()
        except psutil.Error:
            pass


def test_workers_die_with_a_sigkilled_parent_and_resume_completes(tmp_path: Path) -> None:
    # Two runs that would take minutes: both workers are busy when the parent is killed.
    one = write_scenario(tmp_path, "one.yaml", "k/one", duration_s=600)
    two = write_scenario(tmp_path, "two.yaml", "k/two", duration_s=600)
    out = tmp_path / "out"
    proc = subprocess.Popen([*RIGBENCH, str(one), str(two), "--workers", "2", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    children: list[psutil.Process] = []
    try:
        run_dirs = [out / "runs" / "k__one" / "seed_0", out / "runs" / "k__two" / "seed_0"]
        _wait_for(lambda: all(d.is_dir() for d in run_dirs), proc)  # each run was handed to a ready worker
        time.sleep(1.0)  # ... and is under way
        children = psutil.Process(proc.pid).children(recursive=True)
        workers = [c for c in children if c.cmdline()[-1:] == ["--multiprocessing-fork"]]
        assert len(workers) == 2, [c.cmdline() for c in children]
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        alive = _still_running(children)
        assert alive == [], f"left running after the parent was killed: {[(p.pid, p.cmdline()) for p in alive]}"
    finally:
        _kill_all(children)
        if proc.poll() is None:
            proc.kill()
        proc.communicate()
    assert not list((out / "runs").rglob("metrics.json"))  # the killed runs left no result
    assert (out / ".batch.lock").exists()  # a SIGKILLed batch cannot clean up: its lock is stale

    # The same --out, resumed (with the runs shortened): the stale lock is taken over and every run completes.
    write_scenario(tmp_path, "one.yaml", "k/one", duration_s=0.3)
    write_scenario(tmp_path, "two.yaml", "k/two", duration_s=0.3)
    again = subprocess.run([*RIGBENCH, str(one), str(two), "--workers", "2", "--out", str(out), "--resume"],
                           capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stdout + again.stderr
    assert "stale lock" in again.stderr and str(proc.pid) in again.stderr, again.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["planned"], summary["runs"], summary["passed"]) == (2, 2, 2)
    assert not (out / ".batch.lock").exists()


def test_sigterm_is_handled_like_ctrl_c_and_a_second_batch_is_refused(tmp_path: Path) -> None:
    from rigbench.scenarios.batch import run_batch
    from rigbench.scenarios.batch.execute import BatchLockedError

    write_scenario(tmp_path, "short.yaml", "a/short", duration_s=0.3)
    write_scenario(tmp_path, "long.yaml", "z/long", duration_s=600)
    out = tmp_path / "out"
    proc = subprocess.Popen([*RIGBENCH, str(tmp_path / "short.yaml"), str(tmp_path / "long.yaml"), "--seeds", "0-1",
                             "--workers", "2", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    children: list[psutil.Process] = []
    try:
        short = [out / "runs" / "a__short" / f"seed_{s}" / "metrics.json" for s in (0, 1)]
        long_dirs = [out / "runs" / "z__long" / f"seed_{s}" for s in (0, 1)]
        _wait_for(lambda: all(p.exists() for p in short) and all(d.is_dir() for d in long_dirs), proc)
        time.sleep(1.0)  # the long runs are under way
        children = psutil.Process(proc.pid).children(recursive=True)
        assert (out / ".batch.lock").read_text().split()[0] == str(proc.pid)
        with pytest.raises(BatchLockedError, match=str(proc.pid)):
            run_batch(Plan(None, ()), out, workers=1, progress=False)
        proc.send_signal(signal.SIGTERM)  # the parent only, as `kill PID`, systemd or a CI runner sends it
        output = proc.communicate(timeout=30)[0]
        assert proc.returncode == 143, output
        alive = _still_running(children)
        assert alive == [], [(p.pid, p.cmdline()) for p in alive]
    finally:
        _kill_all(children)
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    s = json.loads((out / "summary.json").read_text())
    assert (s["planned"], s["runs"], s["passed"]) == (4, 2, 2), output
    assert not list((out / "runs" / "z__long").rglob("metrics.json"))  # interrupted runs leave no result
    assert not (out / ".batch.lock").exists()
    assert _live_processes_in_group(proc.pid) == []

"""rigbench batch, reliability review : ids and seeds validated up front and bounded, plans bounded,
`--resume` that re-runs stale or malformed results, the `--out` lock, and the Ray address check.

Every test here was written against the code before the fix and failed there. The tiny scenarios are those of
test_batch.py (about a second a run)."""

from __future__ import annotations

import io
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rich.console import Console

from rigbench.scenarios.batch import PlanError, expand, parse_seeds, run_batch
from rigbench.scenarios.batch.plan import Plan
from rigbench.scenarios.batch.task import read_result
from tests.scenarios.test_batch import TINY, write_scenario, write_suite


def _capture() -> tuple[Console, io.StringIO]:
    buf = io.StringIO()
    return Console(file=buf, width=400, force_terminal=False), buf


# --- 5: names, ids and seeds ------------------------------------------------------------------------------------

def test_a_long_scenario_name_gets_a_bounded_id_and_the_batch_runs(tmp_path: Path) -> None:
    long_name = "t/" + "n" * 300  # was: OSError "File name too long" in the parent, and no batch at all
    longish = "t/" + "l" * 110  # valid for the spec (at most 128), too long for a readable id: hashed
    write_scenario(tmp_path, "long.yaml", long_name, duration_s=0.3)
    write_scenario(tmp_path, "longish.yaml", longish, duration_s=0.3)
    write_scenario(tmp_path, "ok.yaml", "t/ok", duration_s=0.3)
    plan = expand([str(tmp_path / f) for f in ("long.yaml", "longish.yaml", "ok.yaml")])
    for run in plan.runs:
        assert all(len(part) <= 128 for part in run.run_id.split("/")), run.run_id
    assert {r.scenario for r in plan.runs} == {long_name, longish, "t/ok"}  # the names themselves are kept whole
    assert "t__ok/seed_0" in {r.run_id for r in plan.runs}  # plain names keep their plain ids
    outcome = run_batch(plan, tmp_path / "out", workers=2, progress=False)
    docs = {r.scenario: read_result(tmp_path / "out" / "runs" / r.run_id) for r in plan.runs}
    assert docs["t/ok"]["status"] == docs[longish]["status"] == "passed"
    # The spec may refuse so long a name: then that one run is an error, recorded; the others ran.
    long_doc = docs[long_name]
    assert long_doc["status"] == "passed" or "name" in long_doc["error"], long_doc
    assert outcome.executed == 3 and outcome.passed >= 2
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert set(summary["scenarios"]) == {long_name, longish, "t/ok"}


def test_names_that_sanitise_alike_get_different_ids(tmp_path: Path) -> None:
    names = ["t/a b", "t/a-b", "t/a:b", "a/b", "a__b", "x/y_", "x_/y", "t/Ä"]
    files = [str(write_scenario(tmp_path, f"s{i}.yaml", name)) for i, name in enumerate(names)]
    plan = expand(files)
    ids = [r.run_id for r in plan.runs]
    assert len(set(ids)) == len(names), ids
    for rid in ids:
        assert all(c.isalnum() and c.isascii() or c in "._-~" for c in rid.replace("/", "")), rid
    # Genuinely the same run twice is still an error, and says so.
    with pytest.raises(PlanError, match="same scenario, seed and overrides"):
        expand([files[0], files[0]])
    # Two files that claim one scenario name: an error naming both files.
    other = tmp_path / "sub"
    other.mkdir()
    dup = write_scenario(other, "s0.yaml", "t/a b")
    with pytest.raises(PlanError, match="s0.yaml") as info:
        expand([files[0], str(dup)])
    assert str(dup) in str(info.value)


def test_a_name_cannot_leave_the_runs_folder_or_break_the_files(tmp_path: Path) -> None:
    for i, name in enumerate(["..", ".", "../escape", "./x", ".hidden"]):
        write_scenario(tmp_path, f"n{i}.yaml", json.dumps(name))
        plan = expand([str(tmp_path / f"n{i}.yaml")])
        runs = (tmp_path / "runs").resolve()
        target = (runs / plan.runs[0].run_id).resolve()
        assert target.is_relative_to(runs) and target.parent != runs, (name, plan.runs[0].run_id)
        assert not any(part.startswith(".") for part in plan.runs[0].run_id.split("/")), plan.runs[0].run_id
    # Control characters would make junit.xml invalid XML: refused up front, naming the file.
    write_scenario(tmp_path, "ctl.yaml", json.dumps("t/bad\u0001name"))
    with pytest.raises(PlanError, match="ctl.yaml"):
        expand([str(tmp_path / "ctl.yaml")])


def test_seeds_are_validated_up_front(tmp_path: Path) -> None:
    assert parse_seeds("4294967295") == (4294967295,)
    for bad in ("4294967296", "9223372036854775808", "0-4294967296", "9" * 5000):
        with pytest.raises(PlanError, match="seed"):
            parse_seeds(bad)
    write_scenario(tmp_path, "a.yaml", "t/a")
    for seeds in ([2**63], [2**32], [-1], [True]):
        with pytest.raises(PlanError, match="seed"):
            expand([str(tmp_path / "a.yaml")], seeds=seeds)
    for text in ("[-1]", "[4294967296]", "[9223372036854775808]", "[true]"):
        suite = write_suite(tmp_path, "s", ["  - scenario: a.yaml\n"], seeds=text)
        with pytest.raises(PlanError, match="seeds"):
            expand([str(suite)])
        suite.write_text(f"name: s\nruns:\n  - scenario: a.yaml\n    seeds: {text}\n")
        with pytest.raises(PlanError, match="seeds"):
            expand([str(suite)])


def test_huge_seed_ranges_and_plans_are_refused_before_anything_is_allocated(tmp_path: Path) -> None:
    write_scenario(tmp_path, "a.yaml", "t/a")
    write_scenario(tmp_path, "b.yaml", "t/b")
    assert len(parse_seeds("0-99999")) == 100_000
    assert len(parse_seeds("0-99999,0-99999,5")) == 100_000  # overlapping ranges count once
    with pytest.raises(PlanError, match="100000"):
        parse_seeds("0-100000")
    # Counted, not built: 2 x 100,000 runs is refused by arithmetic.
    with pytest.raises(PlanError, match="200000 runs"):
        expand([str(tmp_path / "a.yaml"), str(tmp_path / "b.yaml")], seeds=parse_seeds("0-99999"))
    # The review's command, under a 1 GiB address-space limit: exit 2 with a message, not out of memory.
    out = tmp_path / "out"
    limit = 1024**3
    proc = subprocess.run([sys.executable, "-m", "rigbench", "batch", str(tmp_path / "a.yaml"),
                           "--seeds", "0-1000000000", "--out", str(out)], capture_output=True, text=True,
                          timeout=120, preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_AS, (limit, limit)))
    assert proc.returncode == 2, proc.stdout + proc.stderr[-2000:]
    assert "at most 100000" in proc.stderr and not out.exists()


# --- 7 and 10: --resume re-runs what no longer matches, and survives malformed files ---------------------------

def test_resume_reruns_stale_and_malformed_results_and_says_so(tmp_path: Path) -> None:
    a = write_scenario(tmp_path, "a.yaml", "t/a", duration_s=0.3)
    write_scenario(tmp_path, "b.yaml", "t/b", duration_s=0.3)
    files = [str(tmp_path / "a.yaml"), str(tmp_path / "b.yaml")]
    out = tmp_path / "out"
    plan_a = expand(files[:1], seeds=[0, 1])
    plan = Plan(None, tuple(sorted(plan_a.runs + expand(files[1:], seeds=[0, 1, 2]).runs, key=lambda r: r.run_id)))
    first = run_batch(plan, out, workers=2, progress=False)
    assert (first.exit_code, first.executed) == (0, 5)
    metrics = {r.run_id: out / "runs" / r.run_id / "metrics.json" for r in plan.runs}
    doc = json.loads(metrics["t__b/seed_0"].read_text())
    assert doc["scenario_hash"] and doc["rigbench"]
    mtime_b0 = metrics["t__b/seed_0"].stat().st_mtime_ns

    # The scenario's duration and criteria change (the review's case); the ids stay the same.
    write_scenario(tmp_path, "a.yaml", "t/a", duration_s=0.35, path_bound=">= 0.01")
    # A result made by another rigbench version, and a valid-JSON but malformed one that has the right hash.
    old = json.loads(metrics["t__b/seed_1"].read_text())
    old["rigbench"] = "0.0.1"
    metrics["t__b/seed_1"].write_text(json.dumps(old))
    bad = json.loads(metrics["t__b/seed_2"].read_text())
    bad["metrics"] = {"odom_ate_m": "not a number"}
    metrics["t__b/seed_2"].write_text(json.dumps(bad))
    (out / "plan.json").write_text(json.dumps([1, 2, {"runs": 3}]))  # valid JSON, not a plan

    console, buf = _capture()
    again = run_batch(plan, out, workers=2, resume=True, console=console)
    text = buf.getvalue()
    assert (again.exit_code, again.executed, again.skipped) == (0, 4, 1), text
    assert again.stale == 4
    assert metrics["t__b/seed_0"].stat().st_mtime_ns == mtime_b0  # still current: kept
    assert "re-running 4" in text and "t__a/seed_0" in text and "scenario changed" in text, text
    assert "rigbench 0.0.1" in text and "unreadable" in text, text
    assert json.loads(metrics["t__a/seed_0"].read_text())["sim_s"] == pytest.approx(0.35, abs=0.05)
    assert [r["run_id"] for r in json.loads((out / "plan.json").read_text())["runs"]] == [r.run_id for r in plan.runs]

    # A scenario file that no longer loads: its runs are re-run (and error), never kept.
    a.write_text(a.read_text() + "colour: red\n")
    third = run_batch(plan, out, workers=2, resume=True, progress=False)
    assert (third.exit_code, third.executed, third.errors, third.skipped) == (3, 2, 2, 3)
    assert "colour" in json.loads(metrics["t__a/seed_1"].read_text())["error"]


def test_malformed_metrics_json_is_not_a_result(tmp_path: Path) -> None:
    good = {"scenario": "t/a", "seed": 0, "rigbench": "0.1.0", "scenario_hash": "ab", "status": "passed",
            "passed": True, "metrics": {"m": 1.0}, "criteria": [], "wall_s": 0.5, "error": None}
    cases = [{**good, "status": 5}, {**good, "status": "weird"}, {**good, "metrics": "oops"},
             {**good, "metrics": {"m": "x"}}, {**good, "metrics": {"m": True}}, {**good, "passed": "yes"},
             {**good, "wall_s": "1"}, {**good, "error": ["x"]}, {**good, "criteria": "none"},
             {**good, "criteria": [1]}, {**good, "scenario_hash": 3}, [good], "passed", None, 3]
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "metrics.json").write_text(json.dumps(good))
    assert read_result(folder) == good
    for case in cases:
        (folder / "metrics.json").write_text(json.dumps(case))
        assert read_result(folder) is None, case


# --- 6: one batch per --out --------------------------------------------------------------------------------------

def test_a_stale_lock_is_taken_over_and_removed_at_the_end(tmp_path: Path) -> None:
    from rigbench.scenarios.batch.execute import LOCK_FILE

    out = tmp_path / "out"
    out.mkdir()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (out / LOCK_FILE).write_text(f"{dead.pid}\n")
    console, buf = _capture()
    outcome = run_batch(Plan(None, ()), out, workers=1, console=console)
    assert outcome.exit_code == 0
    assert "stale" in buf.getvalue() and str(dead.pid) in buf.getvalue(), buf.getvalue()
    assert not (out / LOCK_FILE).exists()
    run_batch(Plan(None, ()), out, workers=1, progress=False)  # and again: nothing left behind
    assert not (out / LOCK_FILE).exists()


def test_a_second_batch_on_the_same_out_is_refused(tmp_path: Path) -> None:
    from rigbench.scenarios.batch.execute import LOCK_FILE, BatchLockedError

    out = tmp_path / "out"
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time\nfrom rigbench.scenarios.batch.execute import batch_lock\n"
         f"with batch_lock({str(out)!r}):\n    print('locked', flush=True)\n    time.sleep(60)\n"],
        stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        assert (out / LOCK_FILE).read_text().split()[0] == str(holder.pid)
        before = sorted(p.name for p in out.iterdir())
        with pytest.raises(BatchLockedError, match=str(holder.pid)):
            run_batch(Plan(None, ()), out, workers=1, progress=False)
        assert issubclass(BatchLockedError, PlanError)  # bad input: exit 2
        assert sorted(p.name for p in out.iterdir()) == before  # nothing written by the refused batch
    finally:
        holder.kill()
        holder.wait()
    # The holder was killed without cleaning up: its lock is stale now.
    run_batch(Plan(None, ()), out, workers=1, progress=False)
    assert not (out / LOCK_FILE).exists()


# --- 11: Ray only on loopback unless the cluster is trusted -----------------------------------------------------

REMOTE = ["10.0.0.5:6379", "head.example.org:6379", "ray://10.0.0.5:10001", "0.0.0.0:6379", "auto",
          "[2001:db8::1]:6379", "127.0.0.1.example.org:6379", ""]
LOCAL = ["127.0.0.1:6379", "localhost:6379", "ray://127.0.0.1:10001", "[::1]:6379", "127.0.1.1:6379",
         "LOCALHOST:6379", "ray://localhost:10001"]


@pytest.mark.parametrize("address", REMOTE)
def test_a_non_loopback_ray_address_is_refused_unless_trusted(tmp_path: Path, address: str) -> None:
    from rigbench.scenarios.batch import make_engine
    from rigbench.scenarios.batch.ray_engine import RayEngine, RayUnavailableError

    with pytest.raises(RayUnavailableError, match="--trusted-cluster"):
        make_engine("ray", workers=1, timeout_s=None, address=address)
    with pytest.raises(RayUnavailableError, match="--trusted-cluster"):
        RayEngine(workers=1, address=address)
    with pytest.raises(RayUnavailableError):
        run_batch(Plan(None, ()), tmp_path / "out", engine="ray", address=address, progress=False)
    assert not (tmp_path / "out").exists()  # refused before anything is written
    engine = make_engine("ray", workers=1, timeout_s=None, address=address, trusted_cluster=True)
    assert engine.address == address


@pytest.mark.parametrize("address", LOCAL)
def test_a_loopback_ray_address_needs_no_trust(address: str) -> None:
    from rigbench.scenarios.batch import make_engine

    assert make_engine("ray", workers=1, timeout_s=None, address=address).address == address
    assert make_engine("ray", workers=1, timeout_s=None, address=None).address is None

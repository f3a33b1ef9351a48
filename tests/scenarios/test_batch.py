"""rigbench batch: planning, results table and summary, determinism, failures that do not stop a batch, resume,
Ctrl-C. Tiny scenarios (64x48 rig, under a second of sim time) written into tmp_path keep each run about a second."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.csv as pacsv
import pyarrow.parquet as pq
import pytest
from scipy import stats

from rigbench.scenarios.batch import TIMING_COLUMNS, PlanError, expand, metric_stats, parse_seeds, run_batch
from rigbench.scenarios.batch.plan import run_id, variant_slug
from rigbench.scenarios.loader import scenario_names

TINY = """\
name: {name}
duration_s: {duration_s}
world: {{scene: lab, robot: patrolbot}}
rig: {{units: [front], width_px: 64, height_px: 48, focal_px: 49.4, depth_units: [front], ultrasonic: false}}
{extra}
motion: {{kind: velocity, v_m_s: 0.3, omega_rad_s: 0.2}}
odometry: {{scale_error_left: 0.01, scale_error_right: -0.01, slip_sigma: 0.02}}
scorer: drive
criteria:
  - {{metric: frames_ratio_min, success: ">= 1.0"}}
  - {{metric: path_length_m, success: "{path_bound}"}}
"""


def write_scenario(folder: Path, file: str, name: str, *, duration_s: float = 0.6, extra: str = "",
                   path_bound: str = ">= 0.0") -> Path:
    path = folder / file
    path.write_text(TINY.format(name=name, duration_s=duration_s, extra=extra, path_bound=path_bound))
    return path


def write_suite(folder: Path, name: str, entries: list[str], seeds: str = "[0, 1]") -> Path:
    path = folder / f"{name}.suite.yaml"
    path.write_text(f"name: {name}\nseeds: {seeds}\nruns:\n" + "".join(entries))
    return path


def read_table(out_dir: Path):
    table = pq.read_table(out_dir / "results.parquet")
    return table.drop_columns([c for c in TIMING_COLUMNS if c in table.column_names])


# --- planning (no simulator) ---------------------------------------------------------------------------------

def test_seed_syntax() -> None:
    assert parse_seeds("0-3") == (0, 1, 2, 3)
    assert parse_seeds("5") == (5,)
    assert parse_seeds("0-2,7, 1") == (0, 1, 2, 7)
    for bad in ("", "a", "3-1", "1-", "0..9", "-1"):
        with pytest.raises(PlanError):
            parse_seeds(bad)


def test_variant_slugs_and_run_ids_are_stable_and_filesystem_safe() -> None:
    assert variant_slug([]) == ""
    assert variant_slug(["rig.rate_hz=10"]) == "rig.rate_hz-10"
    # Sorted: the order overrides are given in does not change the name.
    assert variant_slug(["b=1", "a=2"]) == variant_slug(["a=2", "b=1"]) == "a-2_b-1"
    # A structured value keeps only its key, plus a hash of the exact text: different values, different names.
    one, two = variant_slug(["cameras=[]"]), variant_slug(["cameras=[{name: floor}]"])
    assert one.startswith("cameras-") and two.startswith("cameras-") and one != two
    assert all(c.isalnum() or c in "._-" for c in one + two)
    assert len(variant_slug([f"k{i}=value{i}" for i in range(40)])) <= 96
    assert run_id("drive/office_loop", 3, "") == "drive__office_loop/seed_3"
    assert run_id("drive/office_loop", 3, "rig.rate_hz-10") == "drive__office_loop/seed_3__rig.rate_hz-10"


def test_suite_expansion_seeds_and_overrides(tmp_path: Path) -> None:
    write_scenario(tmp_path, "a.yaml", "t/a")
    write_scenario(tmp_path, "b.yaml", "t/b")
    suite = write_suite(tmp_path, "mine", ["  - scenario: a.yaml\n",
                                           "  - scenario: b.yaml\n    seeds: [4]\n    set: [duration_s=0.4]\n"])
    plan = expand([str(suite)])
    assert plan.suite == "mine"
    assert [r.run_id for r in plan.runs] == ["t__a/seed_0", "t__a/seed_1", "t__b/seed_4__duration_s-0.4"]
    # --seeds replaces every entry's seeds; --set applies to every run, after (and over) the entry's own.
    plan = expand([str(suite)], seeds=[7], overrides=["duration_s=0.5"])
    assert [(r.scenario, r.seed, r.overrides) for r in plan.runs] == [
        ("t/a", 7, ("duration_s=0.5",)), ("t/b", 7, ("duration_s=0.5",))]
    assert plan.runs[0].variant == plan.runs[1].variant == "duration_s-0.5"
    with pytest.raises(PlanError, match="neither a suite"):
        expand(["no_such_suite_or_scenario"])
    with pytest.raises(PlanError, match="share the id"):
        expand([str(tmp_path / "a.yaml"), str(tmp_path / "a.yaml")])


def test_project_suites_expand_and_every_run_loads() -> None:
    from rigbench.scenarios.loader import load

    assert not any(n.endswith(".suite") for n in scenario_names())  # suites are not scenarios
    smoke, full = expand(["smoke"]), expand(["full"])
    assert {r.scenario.split("/")[0] for r in full.runs} <= {r.scenario.split("/")[0] for r in smoke.runs}
    assert {r.seed for r in full.runs} == {0, 1, 2, 3, 4}
    for run in smoke.runs + full.runs:
        load(run.source, run.overrides)  # raises ScenarioError naming file and field


def test_metric_statistics() -> None:
    s = metric_stats([1.0, 2.0, 3.0])
    half = stats.t.ppf(0.975, 2) * 1.0 / math.sqrt(3)  # sample std of 1, 2, 3 is exactly 1
    assert (s["n"], s["mean"], s["std"], s["min"], s["max"]) == (3, 2.0, 1.0, 1.0, 3.0)
    assert s["ci95_low"] == pytest.approx(2.0 - half) and s["ci95_high"] == pytest.approx(2.0 + half)
    assert half == pytest.approx(2.484, abs=1e-3)
    one = metric_stats([0.5])
    assert one["std"] == 0.0 and one["ci95_low"] == one["ci95_high"] == 0.5
    # n counts every value; the statistics are over the finite ones (table.py, contract.MetricStats).
    with_nan = metric_stats([1.0, math.nan])
    assert (with_nan["n"], with_nan["n_finite"], with_nan["n_nonfinite"], with_nan["mean"]) == (2, 1, 1, 1.0)


# --- batches (spawned workers, real runs) ----------------------------------------------------------------------

def test_same_batch_twice_gives_identical_results(tmp_path: Path) -> None:
    write_scenario(tmp_path, "drive.yaml", "t/drive")
    write_scenario(tmp_path, "strict.yaml", "t/strict", path_bound=">= 50")  # runs, fails its criterion
    suite = write_suite(tmp_path, "twice", ["  - scenario: drive.yaml\n", "  - scenario: strict.yaml\n"
                                            "    seeds: [0]\n    set: [rig.rate_hz=10]\n"])
    plan = expand([str(suite)])
    first = run_batch(plan, tmp_path / "one", workers=2, progress=False)
    second = run_batch(plan, tmp_path / "two", workers=2, progress=False)
    assert first.exit_code == second.exit_code == 1  # a criterion failed, nothing errored
    assert (first.passed, first.failed, first.errors) == (2, 1, 0)

    a, b = read_table(tmp_path / "one"), read_table(tmp_path / "two")
    assert a.equals(b), (a.to_pylist(), b.to_pylist())
    assert a.column("run_id").to_pylist() == ["t__drive/seed_0", "t__drive/seed_1", "t__strict/seed_0__rig.rate_hz-10"]
    rows = a.to_pylist()
    assert rows[0]["odom_ate_m"] != rows[1]["odom_ate_m"]  # the seed drives the encoder noise: not trivially equal
    assert json.loads(rows[2]["parameters"]) == {"rig.rate_hz": "10"}
    csv_a = pacsv.read_csv(tmp_path / "one" / "results.csv").drop_columns(list(TIMING_COLUMNS))
    csv_b = pacsv.read_csv(tmp_path / "two" / "results.csv").drop_columns(list(TIMING_COLUMNS))
    assert csv_a.equals(csv_b)

    full = pq.read_table(tmp_path / "one" / "results.parquet")
    assert full.column_names[:9] == ["run_id", "scenario", "variant", "seed", "parameters", "status", "passed",
                                     "wall_s", "error"]
    assert full.column_names[9:] == sorted(full.column_names[9:])

    def summary(folder: str) -> dict:
        doc = json.loads((tmp_path / folder / "summary.json").read_text())
        for entry in doc["scenarios"].values():
            entry["metrics"].pop("rtf")
        return doc

    s = summary("one")
    assert s == summary("two")
    assert (s["suite"], s["runs"], s["passed"], s["failed"], s["errors"]) == ("twice", 3, 2, 1, 0)
    drive = s["scenarios"]["t/drive"]
    assert drive["runs"] == 2 and drive["pass_rate"] == 1.0 and drive["metrics"]["odom_ate_m"]["n"] == 2
    assert s["scenarios"]["t/strict[rig.rate_hz-10]"]["pass_rate"] == 0.0
    plan_doc = json.loads((tmp_path / "one" / "plan.json").read_text())
    assert plan_doc["suite"] == "twice" and [r["run_id"] for r in plan_doc["runs"]] == a.column("run_id").to_pylist()
    junit = (tmp_path / "one" / "junit.xml").read_text()
    assert junit.count("<testcase") == 3 and junit.count("<failure") == 1 and "path_length_m" in junit


def test_broken_runs_are_recorded_and_the_others_finish(tmp_path: Path) -> None:
    write_scenario(tmp_path, "good.yaml", "t/good")
    bad = tmp_path / "bad.yaml"
    bad.write_text(TINY.format(name="t/bad", duration_s=0.5, extra="colour: red", path_bound=">= 0"))
    write_scenario(tmp_path, "noscene.yaml", "t/noscene").write_text(
        (tmp_path / "noscene.yaml").read_text().replace("scene: lab", "scene: no_such_scene"))
    # Loads fine (a camera may be mounted on any named site) but fails when the world is built: a run that raises.
    write_scenario(tmp_path, "raises.yaml", "t/raises",
                   extra="cameras:\n  - {name: extra, mount: no_such_site, width_px: 32, height_px: 24}")
    write_scenario(tmp_path, "hangs.yaml", "t/hangs", duration_s=600)  # would take minutes: killed at the timeout
    files = [str(tmp_path / f) for f in ("good.yaml", "bad.yaml", "noscene.yaml", "raises.yaml", "hangs.yaml")]
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "rigbench", "batch", *files, "--workers", "2",
                           "--timeout", "8", "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 3, proc.stdout + proc.stderr
    docs = {p.parent.parent.name: json.loads(p.read_text()) for p in (out / "runs").rglob("metrics.json")}
    assert sorted(docs) == ["t__bad", "t__good", "t__hangs", "t__noscene", "t__raises"]
    assert docs["t__good"]["status"] == "passed"
    assert docs["t__bad"]["status"] == "error" and "colour: unknown key" in docs["t__bad"]["error"]
    assert str(bad) in docs["t__bad"]["error"]  # the ScenarioError text names the file
    assert "world.scene" in docs["t__noscene"]["error"]
    assert docs["t__raises"]["error"].startswith("WorldBuildError") and "no_such_site" in docs["t__raises"]["error"]
    assert "Traceback" in docs["t__raises"]["traceback"]
    assert docs["t__hangs"]["error"] == "timeout after 8 s"
    s = json.loads((out / "summary.json").read_text())
    assert (s["suite"], s["runs"], s["passed"], s["errors"]) == (None, 5, 1, 4)
    assert s["scenarios"]["t/bad"]["metrics"] == {}  # errored runs give no statistics
    junit = (out / "junit.xml").read_text()
    assert junit.count("<error") == 4 and "<failure" not in junit and "timeout after 8 s" in junit
    table = pq.read_table(out / "results.parquet").to_pylist()
    assert [r["status"] for r in table] == ["error", "passed", "error", "error", "error"]
    assert math.isnan(table[0]["odom_ate_m"]) and table[1]["odom_ate_m"] >= 0


def test_resume_runs_only_what_has_no_result(tmp_path: Path) -> None:
    write_scenario(tmp_path, "r.yaml", "t/r", duration_s=0.4)
    plan = expand([str(tmp_path / "r.yaml")], seeds=[0, 1, 2])
    out = tmp_path / "out"
    assert run_batch(plan, out, workers=2, progress=False).exit_code == 0
    files = {r.run_id: out / "runs" / r.run_id / "metrics.json" for r in plan.runs}
    before = {k: p.stat().st_mtime_ns for k, p in files.items()}
    files["t__r/seed_1"].unlink()
    again = run_batch(plan, out, workers=2, resume=True, progress=False)
    assert (again.executed, again.skipped, again.exit_code) == (1, 2, 0)
    after = {k: p.stat().st_mtime_ns for k, p in files.items()}
    assert after["t__r/seed_0"] == before["t__r/seed_0"] and after["t__r/seed_2"] == before["t__r/seed_2"]
    assert files["t__r/seed_1"].is_file()
    assert pq.read_table(out / "results.parquet").num_rows == 3
    # Nothing missing: a resumed batch runs nothing and still writes the full table.
    assert run_batch(plan, out, workers=2, resume=True, progress=False).executed == 0


def test_ctrl_c_stops_the_workers_and_keeps_what_finished(tmp_path: Path) -> None:
    write_scenario(tmp_path, "short.yaml", "a/short", duration_s=0.4)
    write_scenario(tmp_path, "long.yaml", "z/long", duration_s=600)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "rigbench", "batch", str(tmp_path / "short.yaml"),
                             str(tmp_path / "long.yaml"), "--seeds", "0-1", "--workers", "2", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True,
                            # A shell running this suite in the background hands its children SIGINT ignored, and
                            # Python keeps an ignored SIGINT: give the batch the terminal's default back.
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    short = [out / "runs" / "a__short" / f"seed_{s}" / "metrics.json" for s in (0, 1)]
    deadline = time.monotonic() + 60
    while not all(p.exists() for p in short) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.2)
    time.sleep(1.0)  # the long runs are under way
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal does: the whole process group
    output = proc.communicate(timeout=30)[0].decode()
    assert proc.returncode == 130, output
    s = json.loads((out / "summary.json").read_text())
    assert (s["planned"], s["runs"], s["passed"]) == (4, 2, 2), output
    assert pq.read_table(out / "results.parquet").num_rows == 2
    assert not list((out / "runs" / "z__long").rglob("metrics.json"))  # interrupted runs leave no result
    # No worker of the batch is left running (a killed child may take a moment to exit on a loaded machine).
    deadline = time.monotonic() + 10
    while _live_processes_in_group(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert _live_processes_in_group(proc.pid) == []


def _live_processes_in_group(pgid: int) -> list[int]:
    """Processes of a process group that are not zombies (an exited child waits a moment to be reaped)."""
    live = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        state, pgrp = fields[0], int(fields[2])
        if pgrp == pgid and state != "Z":
            live.append(int(stat.parent.name))
    return live

"""The regression gate: baselines from batches, `rigbench check` verdicts and exit codes.

Batches are written here by `write_batch`, a small stand-in for `rigbench batch` that follows the shared batch
contract (plan.json, runs/<run_id>/metrics.json, results.csv/.parquet, summary.json); one test feeds it the real
runner's metrics.json so the formats are the runner's own.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import typer
from scipy import stats
from typer.testing import CliRunner

from rigbench.scenarios import __version__
from rigbench.scenarios.cli_gate import register
from rigbench.scenarios.families import FAMILIES, FamilyRegistry
from rigbench.scenarios.families.base import Family, MetricDef
from rigbench.scenarios.gate import ABS_FLOOR, REL_FLOOR, check, load_baseline, load_summary, make_baseline, tolerance_for

FIXED_COLUMNS = ["run_id", "scenario", "variant", "seed", "parameters", "status", "passed", "wall_s", "error"]


# ------------------------------------------------------------------------------------------- fixture batches


def run_doc(scenario: str, seed: int, metrics: dict[str, float], *, status: str = "passed",
            criteria: Sequence[dict[str, Any]] = (), error: str | None = None,
            scorer: str | None = None) -> dict[str, Any]:
    """A metrics.json document in the runner's schema; the scorer defaults to the scenario's group name."""
    doc = {"scenario": scenario, "seed": seed, "rigbench": __version__, "scorer": scorer or scenario.split("/")[0],
           "passed": status == "passed",
           "status": status, "metrics": dict(metrics), "criteria": list(criteria), "sim_s": 1.0, "wall_s": 0.5,
           "frames": {}, "frames_expected": {}, "parameters": {}}
    if error is not None:
        doc["error"], doc["traceback"] = error, f"Traceback (most recent call last):\n  ...\n{error}\n"
    return doc


def _stats(values: list[float]) -> dict[str, Any]:
    """A metric's statistics as summary.json holds them: every value counted, the statistics over the finite ones
    (null where there is none: summary.json is strict JSON)."""
    finite = [v for v in values if math.isfinite(v)]
    n = len(finite)
    counts = {"n": len(values), "n_finite": n, "n_nonfinite": len(values) - n}
    if not finite:
        return {**counts, "mean": None, "std": None, "min": None, "max": None, "ci95_low": None, "ci95_high": None}
    with np.errstate(over="ignore", invalid="ignore"):
        mean = float(np.mean(finite))
        std = float(np.std(finite, ddof=1)) if n > 1 else 0.0
    half = float(stats.t.ppf(0.975, n - 1) * std / math.sqrt(n)) if n > 1 and std > 0 else 0.0
    out = {"mean": mean, "std": std, "min": float(np.min(finite)), "max": float(np.max(finite)),
           "ci95_low": mean - half, "ci95_high": mean + half}
    return {**counts, **{k: (v if math.isfinite(v) else None) for k, v in out.items()}}


def write_batch(batch_dir: Path, docs: Sequence[dict[str, Any]], *, suite: str | None = "smoke",
                variants: Sequence[str] | None = None) -> Path:
    """Write a batch directory per the shared contract from run documents (one per run)."""
    variants = list(variants) if variants is not None else [""] * len(docs)
    plan, rows, groups = [], [], {}
    for doc, variant in zip(docs, variants, strict=True):
        rid = f"{doc['scenario'].replace('/', '__')}/seed_{doc['seed']}" + (f"__{variant}" if variant else "")
        run_dir = batch_dir / "runs" / rid
        run_dir.mkdir(parents=True, exist_ok=True)
        if not (run_dir / "metrics.json").exists():  # the real runner may have written it already
            (run_dir / "metrics.json").write_text(json.dumps(doc, indent=2))
        plan.append({"run_id": rid, "scenario": doc["scenario"], "seed": doc["seed"], "variant": variant,
                     "overrides": []})
        rows.append({"run_id": rid, "scenario": doc["scenario"], "variant": variant, "seed": doc["seed"],
                     "parameters": json.dumps(doc.get("parameters", {})), "status": doc["status"],
                     "passed": doc["passed"], "wall_s": doc["wall_s"], "error": doc.get("error") or "",
                     **doc["metrics"]})
        groups.setdefault(doc["scenario"] + (f"[{variant}]" if variant else ""), []).append((doc, variant))
    metric_names = sorted({m for d in docs for m in d["metrics"]})
    columns = FIXED_COLUMNS + metric_names
    table = {c: [r.get(c, math.nan) for r in rows] for c in columns}
    pq.write_table(pa.table(table), batch_dir / "results.parquet")
    with (batch_dir / "results.csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, columns, restval=math.nan)
        writer.writeheader()
        writer.writerows(rows)
    scenarios = {}
    for key, members in groups.items():
        scored = [d for d, _ in members if d["status"] != "error"]
        names = sorted({m for d in scored for m in d["metrics"]})
        passed = sum(d["passed"] for d, _ in members)
        scenarios[key] = {
            "scenario": members[0][0]["scenario"], "variant": members[0][1], "scorer": members[0][0].get("scorer"),
            "runs": len(members), "passed": passed,
            "errors": sum(d["status"] == "error" for d, _ in members), "pass_rate": passed / len(members),
            "metrics": {m: _stats([d["metrics"][m] for d in scored if m in d["metrics"]]) for m in names}}
    summary = {"suite": suite, "rigbench": __version__, "runs": len(docs),
               "passed": sum(d["passed"] for d in docs), "failed": sum(d["status"] == "failed" for d in docs),
               "errors": sum(d["status"] == "error" for d in docs), "scenarios": scenarios}
    (batch_dir / "plan.json").write_text(json.dumps({"suite": suite, "runs": plan}, indent=2))
    (batch_dir / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False))
    return batch_dir


def drive_docs(*, ate_m: Sequence[float] = (0.10, 0.12, 0.14), seeds: Sequence[int] = (0, 1, 2),
               status: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Three office_loop runs: a spread metric, an exact one, an undeclared one, a timing one."""
    out = []
    for i, seed in enumerate(seeds):
        st = status[i] if status else "passed"
        metrics = {} if st == "error" else {
            "odom_ate_m": ate_m[i], "frames_ratio_min": 1.0, "odom_ate_aligned_m": 0.05, "mystery_count": 3.0,
            "path_length_m": 0.0, "rtf": 2.0 + i}
        criteria = [] if st == "error" else [
            {"name": "odom_ate_m", "metric": "odom_ate_m", "success": "<= 0.6", "acceptable": "<= 1.0",
             "actual": ate_m[i], "level": "success", "passed": True}]
        out.append(run_doc("drive/office_loop", seed, metrics, status=st, criteria=criteria,
                           error="RuntimeError: renderer fell over" if st == "error" else None))
    return out


def switch_docs() -> list[dict[str, Any]]:
    """A scenario no suite file defines, with a criterion that points the other way than the metric's MetricDef."""
    crit = [{"name": "switch_latency_s", "metric": "switch_latency_s", "success": ">= 9", "acceptable": None,
             "actual": 1.0, "level": "failed", "passed": False}]
    return [run_doc("camera_switch/fixture_only", s, {"switch_latency_s": 1.0 + 0.1 * s, "false_switches": 0.0},
                    status="failed", criteria=crit) for s in (0, 1)]


def invoke(*args: str):
    app = typer.Typer()
    register(app)
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.fixture
def batch(tmp_path: Path) -> Path:
    return write_batch(tmp_path / "batch", drive_docs() + switch_docs())


def _baseline_of(batch_dir: Path, tmp_path: Path) -> Path:
    out = tmp_path / "baseline.json"
    result = invoke("baseline", batch_dir, "--out", out)
    assert result.exit_code == 0, result.output
    return out


def _edit_expected(path: Path, key: str, metric: str, expected: float) -> None:
    doc = json.loads(path.read_text())
    doc["scenarios"][key][metric]["expected"] = expected
    path.write_text(json.dumps(doc))


# -------------------------------------------------------------------------------------------------- baseline


def test_tolerance_is_three_sigma_or_the_floor() -> None:
    assert tolerance_for(expected=0.12, std=0.02) == pytest.approx(0.06)
    assert tolerance_for(expected=1.0, std=0.0) == pytest.approx(REL_FLOOR)
    assert tolerance_for(expected=0.0, std=0.0) == ABS_FLOOR
    assert tolerance_for(expected=10.0, std=0.01) == pytest.approx(REL_FLOOR * 10.0)
    assert tolerance_for(expected=2.0, std=math.nan) == pytest.approx(REL_FLOOR * 2.0)


def test_baseline_holds_means_spread_tolerances_and_directions(batch: Path, tmp_path: Path) -> None:
    doc = json.loads(_baseline_of(batch, tmp_path).read_text())
    assert doc["suite"] == "smoke" and doc["created_from"] == str(batch) and doc["rigbench"] == __version__
    drive = doc["scenarios"]["drive/office_loop"]
    assert "rtf" not in drive  # timing depends on the machine
    # odom_ate_m over seeds 0.10, 0.12, 0.14: mean 0.12, std 0.02 -> tolerance 3 * 0.02 = 0.06.
    assert drive["odom_ate_m"]["expected"] == pytest.approx(0.12)
    assert drive["odom_ate_m"]["tolerance"] == pytest.approx(0.06)
    assert drive["odom_ate_m"]["worse"] == "higher"  # the drive family's MetricDef
    assert drive["path_length_m"]["worse"] == "lower"  # the robot did not drive its route
    assert drive["frames_ratio_min"] == {"expected": 1.0, "tolerance": pytest.approx(REL_FLOOR), "worse": "lower"}
    assert drive["path_length_m"]["tolerance"] == ABS_FLOOR  # identical over seeds and zero: the absolute floor
    assert drive["odom_ate_aligned_m"]["worse"] == "higher"
    assert drive["mystery_count"]["worse"] == "both"  # no family declares it
    assert drive["pass_rate"] == {"expected": 1.0, "tolerance": ABS_FLOOR, "worse": "lower"}  # any lost pass fails
    switch = doc["scenarios"]["camera_switch/fixture_only"]
    # The MetricDef is the one source of directions: a criterion written the other way (">= 9") does not flip it.
    assert switch["switch_latency_s"]["worse"] == "higher"
    assert switch["false_switches"]["worse"] == "higher"
    assert switch["pass_rate"]["expected"] == 0.0


def test_baseline_directions_come_from_the_registry_it_is_given(batch: Path) -> None:
    toy = Family("toy", scorers={"drive": (MetricDef("odom_ate_m", "lower", "m", "toy: reversed on purpose"),)},
                 make_scorer=lambda ctx: None)
    draft = make_baseline(batch, families=FamilyRegistry([toy]))
    assert draft.doc["scenarios"]["drive/office_loop"]["odom_ate_m"]["worse"] == "lower"


def test_every_committed_baseline_direction_is_its_metric_definition() -> None:
    """The committed smoke baseline and the families' MetricDefs say the same thing about every metric."""
    doc = json.loads((Path(__file__).resolve().parents[2] / "scenarios" / "baselines" / "smoke.json").read_text())
    for key, metrics in doc["scenarios"].items():
        scorer = key.split("/", 1)[0]  # the smoke scenarios' groups are named after their scorers
        for metric, entry in metrics.items():
            if metric == "pass_rate":
                continue
            definition = FAMILIES.metric(scorer, metric)
            assert definition is not None, f"{key}: {metric} has no MetricDef"
            assert definition.worse == entry["worse"], f"{key}: {metric}: MetricDef {definition.worse}, " \
                f"baseline {entry['worse']}"


def test_a_metric_that_is_nan_for_every_seed_is_left_out_and_said(tmp_path: Path) -> None:
    docs = drive_docs()
    for d in docs:
        d["metrics"]["odom_ate_m"] = math.nan
    batch_dir = write_batch(tmp_path / "b", docs)
    draft = make_baseline(batch_dir)
    assert "odom_ate_m" not in draft.doc["scenarios"]["drive/office_loop"]
    assert any("odom_ate_m" in s for s in draft.skipped)
    json.dumps(draft.doc, allow_nan=False)  # the baseline stays strict JSON


# ----------------------------------------------------------------------------------------------------- check


def test_a_batch_checked_against_its_own_baseline_passes(batch: Path, tmp_path: Path) -> None:
    result = invoke("check", batch, "--baseline", _baseline_of(batch, tmp_path))
    assert result.exit_code == 0, result.output
    assert "REGRESSED" not in result.output and "check passed" in result.output


def test_a_metric_moved_past_its_tolerance_fails_and_is_named(batch: Path, tmp_path: Path) -> None:
    baseline = _baseline_of(batch, tmp_path)
    # Now 0.12; a baseline of 0.05 with tolerance 0.06 puts it 0.07 above: worse (higher) by more than tolerance.
    _edit_expected(baseline, "drive/office_loop", "odom_ate_m", 0.05)
    result = invoke("check", batch, "--baseline", baseline)
    assert result.exit_code == 1, result.output
    assert "REGRESSED" in result.output
    assert "failing: drive/office_loop:odom_ate_m" in result.output
    # Within tolerance (0.05 below now with tolerance 0.06) is still ok.
    _edit_expected(baseline, "drive/office_loop", "odom_ate_m", 0.07)
    assert invoke("check", batch, "--baseline", baseline).exit_code == 0


def test_better_by_more_than_tolerance_is_improved_and_passes(batch: Path, tmp_path: Path) -> None:
    baseline = _baseline_of(batch, tmp_path)
    _edit_expected(baseline, "drive/office_loop", "odom_ate_m", 0.5)  # now 0.12: much lower, and higher is worse
    verdicts = check(load_summary(batch), load_baseline(baseline))
    row = next(v for v in verdicts if v.metric == "odom_ate_m")
    assert row.verdict == "improved" and row.delta == pytest.approx(-0.38)
    assert invoke("check", batch, "--baseline", baseline).exit_code == 0


def test_an_unknown_direction_fails_either_way(batch: Path, tmp_path: Path) -> None:
    baseline = _baseline_of(batch, tmp_path)
    for expected in (2.0, 4.0):  # mystery_count is 3 now, worse "both", tolerance 5 % of expected
        _edit_expected(baseline, "drive/office_loop", "mystery_count", expected)
        result = invoke("check", batch, "--baseline", baseline)
        assert result.exit_code == 1 and "drive/office_loop:mystery_count" in result.output


def test_missing_metrics_and_scenarios_fail_and_new_ones_fail_unless_lenient(batch: Path, tmp_path: Path) -> None:
    baseline = _baseline_of(batch, tmp_path)
    doc = json.loads(baseline.read_text())
    doc["scenarios"]["drive/office_loop"]["gone_metric_m"] = {"expected": 1.0, "tolerance": 0.1, "worse": "higher"}
    doc["scenarios"]["drive/removed_scenario"] = {
        "pass_rate": {"expected": 1.0, "tolerance": ABS_FLOOR, "worse": "lower"},
        "odom_ate_m": {"expected": 1.0, "tolerance": 0.1, "worse": "higher"}}
    baseline.write_text(json.dumps(doc))
    verdicts = {(v.scenario, v.metric): v.verdict for v in check(load_summary(batch), load_baseline(baseline))}
    assert verdicts[("drive/office_loop", "gone_metric_m")] == "missing now"
    assert verdicts[("drive/removed_scenario", "odom_ate_m")] == "missing scenario"
    for extra in ((), ("--lenient",)):  # what is missing fails lenient too
        result = invoke("check", batch, "--baseline", baseline, *extra)
        assert result.exit_code == 1
        assert "missing now" in result.output and "missing scenario" in result.output

    doc = json.loads(_baseline_of(batch, tmp_path).read_text())
    del doc["scenarios"]["camera_switch/fixture_only"]
    del doc["scenarios"]["drive/office_loop"]["mystery_count"]
    baseline.write_text(json.dumps(doc))
    verdicts = {(v.scenario, v.metric): v.verdict for v in check(load_summary(batch), load_baseline(baseline))}
    assert verdicts[("drive/office_loop", "mystery_count")] == "not in baseline"
    assert verdicts[("camera_switch/fixture_only", "switch_latency_s")] == "not in baseline"
    result = invoke("check", batch, "--baseline", baseline)
    assert result.exit_code == 1 and "not in baseline" in result.output
    assert "drive/office_loop:mystery_count" in result.output
    result = invoke("check", batch, "--baseline", baseline, "--lenient")
    assert result.exit_code == 0 and "not in baseline" in result.output


def test_nan_now_where_the_baseline_has_a_number_is_a_regression(batch: Path, tmp_path: Path) -> None:
    baseline = _baseline_of(batch, tmp_path)
    docs = drive_docs()
    for d in docs:
        d["metrics"]["odom_ate_m"] = math.nan
    now = write_batch(tmp_path / "now", docs + switch_docs())
    verdicts = {v.metric: v for v in check(load_summary(now), load_baseline(baseline))
                if v.scenario == "drive/office_loop"}
    assert verdicts["odom_ate_m"].verdict == "REGRESSED"
    result = invoke("check", now, "--baseline", baseline, "--json")
    assert result.exit_code == 1
    rows = json.loads(result.stdout)
    row = next(r for r in rows if r["metric"] == "odom_ate_m" and r["scenario"] == "drive/office_loop")
    assert row["verdict"] == "REGRESSED" and row["now"] is None and row["expected"] == pytest.approx(0.12)


def test_errored_runs_lower_the_pass_rate_and_are_noted(batch: Path, tmp_path: Path) -> None:
    baseline = _baseline_of(batch, tmp_path)
    now = write_batch(tmp_path / "now", drive_docs(status=["passed", "passed", "error"]) + switch_docs())
    result = invoke("check", now, "--baseline", baseline, "--json")
    assert result.exit_code == 1
    assert "1 of 5 runs errored" in result.stderr
    rows = {(r["scenario"], r["metric"]): r for r in json.loads(result.stdout)}
    assert rows[("drive/office_loop", "pass_rate")]["verdict"] == "REGRESSED"
    assert rows[("drive/office_loop", "pass_rate")]["now"] == pytest.approx(2 / 3)


def test_a_baseline_is_not_made_from_errored_runs_unless_asked(tmp_path: Path) -> None:
    errored = write_batch(tmp_path / "b", drive_docs(status=["passed", "passed", "error"]))
    result = invoke("baseline", errored, "--out", tmp_path / "base.json")
    assert result.exit_code == 2 and "1 runs errored" in result.output and "--allow-errors" in result.output
    assert not (tmp_path / "base.json").exists()
    assert invoke("baseline", errored, "--out", tmp_path / "base.json", "--allow-errors").exit_code == 0
    doc = json.loads((tmp_path / "base.json").read_text())
    assert doc["scenarios"]["drive/office_loop"]["pass_rate"]["expected"] == pytest.approx(2 / 3)


def test_an_interrupted_batch_fails_the_check(batch: Path, tmp_path: Path) -> None:
    baseline = _baseline_of(batch, tmp_path)
    summary = json.loads((batch / "summary.json").read_text())
    summary["planned"] = summary["runs"] + 2  # the batch writer records how many runs it planned
    (batch / "summary.json").write_text(json.dumps(summary))
    result = invoke("check", batch, "--baseline", baseline)
    assert result.exit_code == 1 and "failing: (batch):runs" in result.output


def test_json_lists_every_verdict_and_timing_is_ignored(batch: Path, tmp_path: Path) -> None:
    result = invoke("check", batch, "--baseline", _baseline_of(batch, tmp_path), "--json")
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)
    assert {r["verdict"] for r in rows} == {"ok"}
    assert {r["metric"] for r in rows if r["scenario"] == "drive/office_loop"} == {
        "odom_ate_m", "frames_ratio_min", "odom_ate_aligned_m", "mystery_count", "path_length_m", "pass_rate"}
    assert set(rows[0]) == {"scenario", "metric", "verdict", "expected", "tolerance", "worse", "now", "delta",
                            "note"}


def test_bad_input_exits_2_and_names_the_file(batch: Path, tmp_path: Path) -> None:
    empty = tmp_path / "empty"
    empty.mkdir()
    baseline = _baseline_of(batch, tmp_path)
    result = invoke("check", empty, "--baseline", baseline)
    assert result.exit_code == 2 and "summary.json" in result.output
    assert invoke("baseline", empty, "--out", tmp_path / "x.json").exit_code == 2
    assert invoke("report", empty).exit_code == 2

    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    result = invoke("check", batch, "--baseline", broken)
    assert result.exit_code == 2 and "broken.json" in result.output
    result = invoke("check", batch, "--baseline", tmp_path / "absent.json")
    assert result.exit_code == 2 and "absent.json" in result.output

    doc = json.loads(baseline.read_text())
    doc["scenarios"]["drive/office_loop"]["odom_ate_m"]["worse"] = "sideways"
    baseline.write_text(json.dumps(doc))
    result = invoke("check", batch, "--baseline", baseline)
    assert result.exit_code == 2 and "odom_ate_m" in result.output and "sideways" in result.output


def test_variants_are_gated_as_their_own_scenario_keys(tmp_path: Path) -> None:
    docs = drive_docs() + drive_docs(ate_m=(0.3, 0.3, 0.3))
    batch_dir = write_batch(tmp_path / "b", docs, variants=[""] * 3 + ["rig.rate_hz-10"] * 3)
    draft = make_baseline(batch_dir)
    assert set(draft.doc["scenarios"]) == {"drive/office_loop", "drive/office_loop[rig.rate_hz-10]"}
    assert draft.doc["scenarios"]["drive/office_loop[rig.rate_hz-10]"]["odom_ate_m"]["expected"] == pytest.approx(0.3)


# ------------------------------------------------------------------------------------- with the real runner

TINY = ["duration_s=1", "rig.width_px=64", "rig.height_px=48", "rig.focal_px=49.4", "cameras=[]"]


@pytest.fixture(scope="module")
def real_batch(tmp_path_factory) -> Path:
    """Two seeds of a 1 s, 64x48 office_loop through the real runner, assembled into a batch."""
    from rigbench.scenarios.loader import load
    from rigbench.scenarios.runner import run

    spec = load("drive/office_loop", TINY)
    batch_dir = tmp_path_factory.mktemp("real") / "batch"
    docs = []
    for seed in (0, 1):
        run_dir = batch_dir / "runs" / "drive__office_loop" / f"seed_{seed}"
        result = run(spec, seed=seed, out_dir=run_dir, parameters=dict(s.split("=", 1) for s in TINY))
        assert result.error is None, result.traceback
        docs.append(json.loads((run_dir / "metrics.json").read_text()))
    return write_batch(batch_dir, docs)


def test_the_runners_own_results_pass_their_baseline_and_a_moved_metric_fails(real_batch: Path,
                                                                               tmp_path: Path) -> None:
    baseline = _baseline_of(real_batch, tmp_path)
    doc = json.loads(baseline.read_text())
    metrics = doc["scenarios"]["drive/office_loop"]
    assert "rtf" not in metrics and metrics["odom_ate_m"]["worse"] == "higher"
    assert metrics["frames_ratio_min"]["worse"] == "lower" and metrics["pass_rate"]["worse"] == "lower"
    assert invoke("check", real_batch, "--baseline", baseline).exit_code == 0
    # The 1 s route cannot pass office_loop's 20 m criterion: the route's pass rate is 0, and the gate keeps it there.
    odom = metrics["odom_ate_m"]
    _edit_expected(baseline, "drive/office_loop", "odom_ate_m", odom["expected"] - 2 * odom["tolerance"])
    result = invoke("check", real_batch, "--baseline", baseline)
    assert result.exit_code == 1 and "drive/office_loop:odom_ate_m" in result.output


# ------------------------------------------------------------------------------------------------- provenance


def _with_libraries(path: Path, libraries: dict[str, str]) -> None:
    doc = json.loads(path.read_text())
    doc["provenance"] = {"libraries": dict(libraries), "machine": {"cpu_count": 2},
                         "libraries_seen": {k: [v] for k, v in libraries.items()}}
    path.write_text(json.dumps(doc))


def test_a_baseline_records_the_batchs_provenance(batch: Path, tmp_path: Path) -> None:
    _with_libraries(batch / "summary.json", {"numpy": "2.4.6", "mujoco": "4.0.1"})
    doc = json.loads(_baseline_of(batch, tmp_path).read_text())
    assert doc["provenance"]["libraries"] == {"numpy": "2.4.6", "mujoco": "4.0.1"}
    assert doc["provenance"]["libraries_seen"] == {"numpy": ["2.4.6"], "mujoco": ["4.0.1"]}
    assert load_baseline(tmp_path / "baseline.json")  # still a valid baseline


def test_other_library_versions_warn_but_do_not_fail(batch: Path, tmp_path: Path) -> None:
    _with_libraries(batch / "summary.json", {"numpy": "2.4.6", "mujoco": "4.0.1"})
    baseline = _baseline_of(batch, tmp_path)
    same = invoke("check", batch, "--baseline", baseline)
    assert same.exit_code == 0 and "different library versions" not in same.output
    _with_libraries(batch / "summary.json", {"numpy": "2.5.0", "mujoco": "4.0.1"})
    moved = invoke("check", batch, "--baseline", baseline)
    assert moved.exit_code == 0, moved.output
    assert "warning" in moved.output and "numpy: baseline 2.4.6, batch 2.5.0" in moved.output
    assert "mujoco" not in moved.output.split("warning", 1)[1].split("\n")[0]


def test_a_baseline_without_provenance_gives_no_warning(batch: Path, tmp_path: Path) -> None:
    baseline = _baseline_of(batch, tmp_path)  # the fixture summary has no provenance: neither has the baseline
    assert "provenance" not in json.loads(baseline.read_text())
    _with_libraries(batch / "summary.json", {"numpy": "2.5.0"})
    result = invoke("check", batch, "--baseline", baseline)
    assert result.exit_code == 0 and "different library versions" not in result.output

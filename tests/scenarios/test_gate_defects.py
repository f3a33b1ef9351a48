"""The regression gate's reliability defects (review defect 2, and defect 10 for the report): one test per defect.

Each test here failed on the gate before the fix: the gate passed what it should have failed, or a malformed
contract file gave a traceback instead of exit 2 with the file named.

Batches come from `write_batch` (tests/scenarios/test_gate.py); where the summary's counting of NaN matters the
summary.json is rewritten by the batch's own writer (scenarios/batch/table.py).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from rigbench.scenarios.batch import table
from rigbench.scenarios.batch.contract import GateInputError, load_runs, load_summary
from rigbench.scenarios.batch.plan import Plan, PlannedRun
from rigbench.scenarios.gate import MetricBaseline, check, judge, load_baseline
from tests.scenarios.test_gate import drive_docs, invoke, run_doc, switch_docs, write_batch

SMOKE_BASELINE = Path(__file__).resolve().parents[2] / "scenarios" / "baselines" / "smoke.json"


def _no_constants(name: str) -> Any:
    raise AssertionError(f"{name} literal in a file that must be strict JSON")


def strict_json(path: Path) -> Any:
    """A file read as strict JSON: NaN / Infinity literals fail the test."""
    return json.loads(path.read_text(), parse_constant=_no_constants)


def real_summary(batch_dir: Path, docs: list[dict[str, Any]], *, suite: str | None = "smoke") -> dict[str, Any]:
    """Rewrite batch_dir/summary.json with the batch's own writer (table.write_summary) and return it."""
    plan_doc = json.loads((batch_dir / "plan.json").read_text())
    runs = [PlannedRun(r["run_id"], r["scenario"], r["seed"], r["variant"], (), r["scenario"])
            for r in plan_doc["runs"]]
    by_id = {r.run_id: r for r in runs}
    results = [(by_id[r["run_id"]], doc) for r, doc in zip(plan_doc["runs"], docs, strict=True)]
    return table.write_summary(batch_dir, Plan(suite, tuple(runs)), results)


def passing_baseline(tmp_path: Path) -> Path:
    """The baseline of a clean drive + switch batch (every metric finite)."""
    clean = write_batch(tmp_path / "clean", drive_docs() + switch_docs())
    out = tmp_path / "baseline.json"
    assert invoke("baseline", clean, "--out", out).exit_code == 0
    return out


def four_failing_runs(tmp_path: Path) -> Path:
    docs = drive_docs(seeds=(0, 1, 2), status=["failed"] * 3) + drive_docs(seeds=(3,), ate_m=(0.1,),
                                                                           status=["failed"])
    return write_batch(tmp_path / "failing", docs)


def _baseline_text(path: Path, key: str, metric: str, field: str, literal: str) -> None:
    """Put a raw JSON literal (NaN, Infinity, true, ...) into one field of a baseline file."""
    doc = json.loads(path.read_text())
    doc["scenarios"][key][metric][field] = "@@LITERAL@@"
    path.write_text(json.dumps(doc, indent=2).replace('"@@LITERAL@@"', literal))


# ------------------------------------------------------------------------- defect: NaN / inf in a baseline


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1e999"])
def test_a_non_finite_baseline_value_is_refused(tmp_path: Path, literal: str) -> None:
    """Before: expected = NaN made any pass rate "improved", and a batch with 0 of 4 runs passing exited 0."""
    failing = four_failing_runs(tmp_path)
    baseline = tmp_path / "nan.json"
    good = write_batch(tmp_path / "good", drive_docs())
    assert invoke("baseline", good, "--out", baseline).exit_code == 0
    _baseline_text(baseline, "drive/office_loop", "pass_rate", "expected", literal)
    result = invoke("check", failing, "--baseline", baseline)
    assert result.exit_code == 2, result.output
    assert "nan.json" in result.output and "drive/office_loop" in result.output and "pass_rate" in result.output


@pytest.mark.parametrize("literal", ["Infinity", "1e999", "NaN", "-0.1", "null", "true", '"0.1"'])
def test_a_tolerance_that_is_not_a_finite_non_negative_number_is_refused(tmp_path: Path, literal: str) -> None:
    """Before: a tolerance of Infinity was accepted, and let every move of the metric through."""
    baseline = passing_baseline(tmp_path)
    _baseline_text(baseline, "drive/office_loop", "odom_ate_m", "tolerance", literal)
    with pytest.raises(GateInputError) as info:
        load_baseline(baseline)
    assert info.value.file == str(baseline)
    assert info.value.field == "scenarios.drive/office_loop.odom_ate_m.tolerance"
    moved = write_batch(tmp_path / "moved", drive_docs(ate_m=(9.0, 9.0, 9.0)) + switch_docs())
    assert invoke("check", moved, "--baseline", baseline).exit_code == 2


@pytest.mark.parametrize("literal", ["true", '"0.12"', "null"])
def test_an_expected_value_that_is_not_a_number_is_refused(tmp_path: Path, literal: str) -> None:
    baseline = passing_baseline(tmp_path)
    _baseline_text(baseline, "drive/office_loop", "odom_ate_m", "expected", literal)
    with pytest.raises(GateInputError) as info:
        load_baseline(baseline)
    assert info.value.field == "scenarios.drive/office_loop.odom_ate_m.expected"


def test_a_nan_literal_anywhere_in_a_baseline_is_refused(tmp_path: Path) -> None:
    baseline = passing_baseline(tmp_path)
    doc = json.loads(baseline.read_text())
    doc["note"] = "@@"
    baseline.write_text(json.dumps(doc).replace('"@@"', "NaN"))
    with pytest.raises(GateInputError, match="NaN"):
        load_baseline(baseline)


@pytest.mark.parametrize("expected,tolerance", [(math.nan, 0.1), (math.inf, 0.1), (-math.inf, 0.1),
                                                (0.5, math.nan), (0.5, math.inf)])
@pytest.mark.parametrize("worse", ["lower", "higher", "both"])
def test_judge_never_calls_a_non_finite_baseline_improved(expected: float, tolerance: float, worse: str) -> None:
    """Before: delta = now - NaN is NaN, no comparison with it holds, and the verdict fell through to "improved"."""
    for now in (0.0, 0.5, 1.0, -1e9, 1e9):
        assert judge(MetricBaseline(expected, tolerance, worse), now) == "REGRESSED"


# --------------------------------------------------------------- defect: NaN / inf results dropped from summary


def test_a_metric_non_finite_in_some_seeds_is_counted_and_is_a_regression(tmp_path: Path) -> None:
    """Before: table.metric_stats dropped the NaN seed, n shrank from 3 to 2 and the check said "ok"."""
    baseline = passing_baseline(tmp_path)
    for bad in (math.nan, math.inf, -math.inf):
        docs = drive_docs(ate_m=(0.10, bad, 0.14)) + switch_docs()
        now = write_batch(tmp_path / f"now_{bad}", docs)
        doc = real_summary(now, docs)
        stats = doc["scenarios"]["drive/office_loop"]["metrics"]["odom_ate_m"]
        assert (stats["n"], stats["n_finite"], stats["n_nonfinite"]) == (3, 2, 1)
        assert stats["mean"] == pytest.approx(0.12)  # the statistics are over the finite values
        strict_json(now / "summary.json")
        verdicts = {(v.scenario, v.metric): v for v in check(load_summary(now), load_baseline(baseline))}
        row = verdicts[("drive/office_loop", "odom_ate_m")]
        assert row.verdict == "REGRESSED" and math.isnan(row.now)
        result = invoke("check", now, "--baseline", baseline, "--json")
        assert result.exit_code == 1, result.output
        assert "drive/office_loop:odom_ate_m" in result.stderr and "1 of 3" in result.stderr
        rows = {(r["scenario"], r["metric"]): r for r in json.loads(result.stdout)}
        assert rows[("drive/office_loop", "odom_ate_m")]["now"] is None


def test_a_metric_non_finite_in_every_seed_has_a_null_mean_and_regresses(tmp_path: Path) -> None:
    baseline = passing_baseline(tmp_path)
    docs = drive_docs(ate_m=(math.nan, math.nan, math.inf)) + switch_docs()
    now = write_batch(tmp_path / "now", docs)
    doc = real_summary(now, docs)
    stats = strict_json(now / "summary.json")["scenarios"]["drive/office_loop"]["metrics"]["odom_ate_m"]
    assert stats == doc["scenarios"]["drive/office_loop"]["metrics"]["odom_ate_m"]
    assert (stats["n"], stats["n_finite"], stats["n_nonfinite"], stats["mean"]) == (3, 0, 3, None)
    result = invoke("check", now, "--baseline", baseline)
    assert result.exit_code == 1 and "drive/office_loop:odom_ate_m" in result.output


def test_a_non_finite_metric_fails_even_when_the_baseline_lacks_it_and_even_lenient(tmp_path: Path) -> None:
    baseline = passing_baseline(tmp_path)
    docs = drive_docs() + switch_docs()
    docs[1]["metrics"]["brand_new_m"] = math.nan
    for d in (docs[0], docs[2]):
        d["metrics"]["brand_new_m"] = 1.0
    now = write_batch(tmp_path / "now", docs)
    real_summary(now, docs)
    for extra in ((), ("--lenient",)):
        result = invoke("check", now, "--baseline", baseline, *extra)
        assert result.exit_code == 1, result.output
        assert "drive/office_loop:brand_new_m" in result.output


def test_the_summary_writer_keeps_strict_json_when_statistics_overflow(tmp_path: Path) -> None:
    docs = drive_docs(ate_m=(1e308, 1e308, 1e308))
    now = write_batch(tmp_path / "now", docs)
    real_summary(now, docs)
    stats = strict_json(now / "summary.json")["scenarios"]["drive/office_loop"]["metrics"]["odom_ate_m"]
    assert stats["n"] == 3 and stats["n_nonfinite"] == 0


def test_a_summary_of_the_old_writer_without_nonfinite_counts_still_checks(tmp_path: Path) -> None:
    batch_dir = write_batch(tmp_path / "b", drive_docs() + switch_docs())
    baseline = passing_baseline(tmp_path)
    doc = json.loads((batch_dir / "summary.json").read_text())
    for entry in doc["scenarios"].values():
        for stats in entry["metrics"].values():
            stats.pop("n_finite", None)
            stats.pop("n_nonfinite", None)
    (batch_dir / "summary.json").write_text(json.dumps(doc))
    result = invoke("check", batch_dir, "--baseline", baseline)
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("edit", ["mean_string", "pass_rate_bool", "runs_string", "nan_literal", "metrics_list"])
def test_a_summary_of_the_wrong_shape_exits_2_naming_the_file(tmp_path: Path, edit: str) -> None:
    """Before: a string mean or pass rate became NaN (or was passed over) instead of being called bad input."""
    batch_dir = write_batch(tmp_path / "b", drive_docs())
    baseline = passing_baseline(tmp_path)
    path = batch_dir / "summary.json"
    doc = json.loads(path.read_text())
    entry = doc["scenarios"]["drive/office_loop"]
    if edit == "mean_string":
        entry["metrics"]["odom_ate_m"]["mean"] = "0.12"
    elif edit == "pass_rate_bool":
        entry["pass_rate"] = True
    elif edit == "runs_string":
        entry["runs"] = "3"
    elif edit == "nan_literal":
        entry["metrics"]["odom_ate_m"]["mean"] = "@@"
    elif edit == "metrics_list":
        entry["metrics"]["odom_ate_m"] = [0.12]
    path.write_text(json.dumps(doc).replace('"@@"', "NaN"))
    for cmd in (("check", batch_dir, "--baseline", baseline), ("report", batch_dir),
                ("baseline", batch_dir, "--out", tmp_path / "x.json")):
        result = invoke(*cmd)
        assert result.exit_code == 2, (cmd, result.output)
        assert "summary.json" in result.output and "drive/office_loop" in result.output


# ------------------------------------------------------------------- defect: not strict unless --strict


def test_an_empty_baseline_is_refused(tmp_path: Path) -> None:
    """Before: `{"scenarios": {}}` passed a batch with 0 of 4 runs passing (everything "not in baseline")."""
    empty = tmp_path / "empty.json"
    empty.write_text(json.dumps({"suite": "smoke", "scenarios": {}}))
    result = invoke("check", four_failing_runs(tmp_path), "--baseline", empty)
    assert result.exit_code == 2 and "empty.json" in result.output and "scenarios" in result.output


def test_a_baseline_scenario_without_pass_rate_is_refused(tmp_path: Path) -> None:
    """Before: a baseline without pass_rate passed a batch whose runs all failed."""
    failing = four_failing_runs(tmp_path)
    good = write_batch(tmp_path / "good", drive_docs())
    baseline = tmp_path / "no_pass_rate.json"
    assert invoke("baseline", good, "--out", baseline).exit_code == 0
    doc = json.loads(baseline.read_text())
    del doc["scenarios"]["drive/office_loop"]["pass_rate"]
    baseline.write_text(json.dumps(doc))
    result = invoke("check", failing, "--baseline", baseline)
    assert result.exit_code == 2, result.output
    assert "no_pass_rate.json" in result.output and "drive/office_loop" in result.output
    assert "pass_rate" in result.output
    doc["scenarios"]["drive/office_loop"] = {}
    baseline.write_text(json.dumps(doc))
    assert invoke("check", failing, "--baseline", baseline).exit_code == 2


def test_a_pass_rate_whose_worse_direction_is_not_lower_is_refused(tmp_path: Path) -> None:
    baseline = passing_baseline(tmp_path)
    doc = json.loads(baseline.read_text())
    doc["scenarios"]["drive/office_loop"]["pass_rate"]["worse"] = "higher"  # a lost pass would be "improved"
    baseline.write_text(json.dumps(doc))
    with pytest.raises(GateInputError) as info:
        load_baseline(baseline)
    assert info.value.field.startswith("scenarios.drive/office_loop.pass_rate")


def test_new_scenarios_and_metrics_fail_by_default_and_pass_only_lenient(tmp_path: Path) -> None:
    """Before: a scenario or metric of the batch missing from the baseline passed unless --strict."""
    batch_dir = write_batch(tmp_path / "b", drive_docs() + switch_docs())
    full = json.loads(passing_baseline(tmp_path).read_text())
    for drop in ("scenario", "metric"):
        doc = json.loads(json.dumps(full))
        if drop == "scenario":
            del doc["scenarios"]["camera_switch/fixture_only"]
            name = "camera_switch/fixture_only:switch_latency_s"
        else:
            del doc["scenarios"]["drive/office_loop"]["mystery_count"]
            name = "drive/office_loop:mystery_count"
        baseline = tmp_path / f"without_{drop}.json"
        baseline.write_text(json.dumps(doc))
        result = invoke("check", batch_dir, "--baseline", baseline)
        assert result.exit_code == 1, result.output
        assert "not in baseline" in result.output and name in result.output
        lenient = invoke("check", batch_dir, "--baseline", baseline, "--lenient")
        assert lenient.exit_code == 0, lenient.output
        assert "not in baseline" in lenient.output and "lenient" in lenient.output
        # --strict is kept as a deprecated no-op (it is the default); with --lenient it is a contradiction.
        assert invoke("check", batch_dir, "--baseline", baseline, "--strict").exit_code == 1
        assert invoke("check", batch_dir, "--baseline", baseline, "--strict", "--lenient").exit_code == 2


def test_the_check_help_says_strict_is_the_default_and_lenient_is_for_local_use() -> None:
    text = " ".join(invoke("check", "--help").output.split())
    assert "--lenient" in text and "local" in text and "deprecated" in text


def test_make_test_runs_the_gate_strict() -> None:
    makefile = (Path(__file__).resolve().parents[2] / "Makefile").read_text()
    checks = [line for line in makefile.splitlines() if "rigbench check" in line]
    assert checks and not any("--lenient" in line for line in checks)


# --------------------------------------------------------------------------------------- published schemas


def test_the_schemas_are_printed_and_the_committed_baseline_validates() -> None:
    jsonschema = pytest.importorskip("jsonschema")
    result = invoke("schema", "baseline")
    assert result.exit_code == 0, result.output
    schema = json.loads(result.stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    committed = strict_json(SMOKE_BASELINE)
    jsonschema.validate(committed, schema)
    load_baseline(SMOKE_BASELINE)  # and the gate's own model reads it
    without = json.loads(json.dumps(committed))
    del without["scenarios"][next(iter(without["scenarios"]))]["pass_rate"]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(without, schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"scenarios": {}}, schema)


def test_the_summary_schema_validates_what_the_batch_writes(tmp_path: Path) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    result = invoke("schema", "summary")
    assert result.exit_code == 0, result.output
    schema = json.loads(result.stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    docs = drive_docs(ate_m=(0.1, math.nan, 0.2)) + switch_docs()
    now = write_batch(tmp_path / "now", docs)
    real_summary(now, docs)
    jsonschema.validate(strict_json(now / "summary.json"), schema)
    assert invoke("schema", "plan").exit_code == 2


# ---------------------------------------------------------- defect 10: malformed metrics.json and plan.json


RUN_ID = "drive__office_loop/seed_1"


def _report_batch(tmp_path: Path) -> Path:
    return write_batch(tmp_path / "b", drive_docs())


@pytest.mark.parametrize("doc", [
    [], "a string", {"status": 3, "metrics": {}}, {"status": "passed", "metrics": "odom_ate_m"},
    {"status": "passed", "metrics": [1.0]}, {"status": "passed", "metrics": {"odom_ate_m": "0.1"}},
    {"status": "passed", "metrics": {"odom_ate_m": True}}, {"status": "passed", "metrics": {}, "criteria": "x"},
    {"status": "passed", "metrics": {}, "criteria": [3]}, {"status": "passed", "metrics": {}, "figures": "a.png"},
    {"status": "passed", "metrics": {}, "criteria": [{"metric": "m", "success": 0.5}]},
    {"status": "passed", "metrics": {}, "error": ["x"]}, {"metrics": {}},
], ids=lambda d: json.dumps(d)[:40])
def test_a_run_document_of_the_wrong_shape_exits_2_naming_the_file(tmp_path: Path, doc: Any) -> None:
    """Before: a list was silently "missing"; a string metrics or criteria gave a traceback from the report."""
    batch_dir = _report_batch(tmp_path)
    path = batch_dir / "runs" / RUN_ID / "metrics.json"
    path.write_text(json.dumps(doc))
    result = invoke("report", batch_dir)
    assert result.exit_code == 2, (result.output, result.exception)
    assert str(path) in "".join(result.output.split())
    with pytest.raises(GateInputError) as info:
        load_runs(batch_dir)
    assert info.value.file == str(path)


def test_an_unreadable_run_document_is_still_a_missing_run(tmp_path: Path) -> None:
    batch_dir = _report_batch(tmp_path)
    (batch_dir / "runs" / RUN_ID / "metrics.json").write_text("{half a document")
    result = invoke("report", batch_dir)
    assert result.exit_code == 0, result.output
    assert f"{RUN_ID}: missing" in (batch_dir / "report.html").read_text()


def test_a_run_document_with_nan_metrics_is_a_run_document(tmp_path: Path) -> None:
    """The runner writes a NaN metric as the NaN literal: metrics.json is read as Python's json reads it."""
    batch_dir = _report_batch(tmp_path)
    doc = run_doc("drive/office_loop", 1, {"odom_ate_m": math.nan, "path_length_m": math.inf})
    (batch_dir / "runs" / RUN_ID / "metrics.json").write_text(json.dumps(doc))
    records = {r.run_id: r for r in load_runs(batch_dir)}
    assert records[RUN_ID].status == "passed" and math.isnan(records[RUN_ID].doc["metrics"]["odom_ate_m"])
    assert invoke("report", batch_dir).exit_code == 0


@pytest.mark.parametrize("plan", [
    [], {"runs": "x"}, {"runs": [3]}, {"runs": [{"scenario": "drive/office_loop", "seed": 0}]},
    {"runs": [{"run_id": 7, "scenario": "drive/office_loop"}]},
    {"runs": [{"run_id": "a/seed_0", "scenario": ["drive"]}]}, {"runs": [{"run_id": "a/seed_0", "seed": "0"}]},
    {"runs": [{"run_id": "../../etc/seed_0"}]},
], ids=lambda d: json.dumps(d)[:40])
def test_a_plan_of_the_wrong_shape_exits_2_naming_the_file(tmp_path: Path, plan: Any) -> None:
    """Before: a run entry without run_id (or not a mapping) gave a KeyError / TypeError traceback."""
    batch_dir = _report_batch(tmp_path)
    (batch_dir / "plan.json").write_text(json.dumps(plan))
    result = invoke("report", batch_dir)
    assert result.exit_code == 2, (result.output, result.exception)
    assert "plan.json" in result.output
    with pytest.raises(GateInputError) as info:
        load_runs(batch_dir)
    assert info.value.file == str(batch_dir / "plan.json")


# ------------------------------------------------------------------------------------------ found on the way


def test_variant_scenario_keys_are_printed_whole(tmp_path: Path) -> None:
    """Before: rich took the "[variant]" of a scenario key for markup and dropped it from the table, the failing
    list and error messages, so two variants of a scenario could not be told apart in the check's output."""
    variant = "rig.rate_hz-10"
    docs = drive_docs() + drive_docs(ate_m=(0.3, 0.3, 0.3))
    batch_dir = write_batch(tmp_path / "b", docs, variants=[""] * 3 + [variant] * 3)
    baseline = tmp_path / "baseline.json"
    assert invoke("baseline", batch_dir, "--out", baseline).exit_code == 0
    doc = json.loads(baseline.read_text())
    doc["scenarios"][f"drive/office_loop[{variant}]"]["odom_ate_m"]["expected"] = 0.01
    baseline.write_text(json.dumps(doc))
    result = invoke("check", batch_dir, "--baseline", baseline)
    assert result.exit_code == 1
    assert f"failing: drive/office_loop[{variant}]:odom_ate_m" in result.output
    assert f"drive/office_loop[{variant}]" in result.output.split("failing:")[0]  # the table row
    del doc["scenarios"][f"drive/office_loop[{variant}]"]["pass_rate"]
    baseline.write_text(json.dumps(doc))
    result = invoke("check", batch_dir, "--baseline", baseline)
    assert result.exit_code == 2 and f"drive/office_loop[{variant}].pass_rate" in result.output

"""The results of a batch: one row per run (Parquet and CSV) and summary.json with per-scenario statistics.

Rows are sorted by run_id and built only from what the runs wrote (metrics.json), so the same batch twice gives
the same table apart from the timing columns (wall_s, and the `rtf` metric).

summary.json follows contract.BatchSummary and is strict JSON: a metric value that is NaN, inf or not a number is
counted (`n_nonfinite`), never dropped, and the statistics are over the finite values (null when there is none),
so the gate sees it (and fails it) instead of a mean over fewer seeds.
"""

from __future__ import annotations

import io
import json
import math
import numbers
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rigbench.scenarios import __version__
from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.batch.contract import SUMMARY_FILE, scenario_key
from rigbench.scenarios.batch.plan import Plan, PlannedRun
from rigbench.scenarios.provenance import batch_provenance

FIXED_COLUMNS = ("run_id", "scenario", "variant", "seed", "parameters", "status", "passed", "wall_s", "error")
TIMING_COLUMNS = ("wall_s", "rtf")  # excluded from determinism comparisons and from baselines


def rows(results: Sequence[tuple[PlannedRun, dict[str, Any]]]) -> tuple[list[str], list[dict[str, Any]]]:
    """(metric names sorted, one row per run sorted by run_id) from (planned run, metrics.json) pairs."""
    metric_names = sorted({m for _, doc in results for m in doc.get("metrics", {})})
    out = []
    for run, doc in sorted(results, key=lambda pair: pair[0].run_id):
        row: dict[str, Any] = {
            "run_id": run.run_id, "scenario": run.scenario, "variant": run.variant, "seed": run.seed,
            "parameters": json.dumps(run.parameters, sort_keys=True), "status": doc["status"],
            "passed": bool(doc.get("passed", False)), "wall_s": float(doc.get("wall_s", 0.0)),
            "error": doc.get("error")}
        metrics = doc.get("metrics", {})
        for name in metric_names:
            row[name] = _number(metrics[name]) if name in metrics else math.nan
        out.append(row)
    return metric_names, out


def write_table(out_dir: Path, results: Sequence[tuple[PlannedRun, dict[str, Any]]]) -> Path:
    """DIR/results.parquet and DIR/results.csv (fixed columns, then one float column per metric)."""
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    metric_names, table_rows = rows(results)
    schema = pa.schema([("run_id", pa.string()), ("scenario", pa.string()), ("variant", pa.string()),
                        ("seed", pa.int64()), ("parameters", pa.string()), ("status", pa.string()),
                        ("passed", pa.bool_()), ("wall_s", pa.float64()), ("error", pa.string())]
                       + [(m, pa.float64()) for m in metric_names])
    table = pa.Table.from_pylist(table_rows, schema=schema)
    buf = io.BytesIO()
    pq.write_table(table, buf)
    write_bytes(Path(out_dir) / "results.parquet", buf.getvalue())
    buf = io.BytesIO()
    pacsv.write_csv(table, buf)
    write_bytes(Path(out_dir) / "results.csv", buf.getvalue())
    return Path(out_dir) / "results.parquet"


def _number(value: Any) -> float:
    """A metric value as a float; anything that is not a number (null, a string) is NaN."""
    if isinstance(value, numbers.Real):  # numpy scalars too
        return float(value)
    return math.nan


STAT_FIELDS = ("mean", "std", "min", "max", "ci95_low", "ci95_high")


def metric_stats(values: Sequence[float]) -> dict[str, Any]:
    """n (every value), n_finite, n_nonfinite (NaN or inf), and over the finite values: mean, sample std (ddof=1;
    0 for one value), min, max and the Student-t 95 % interval of the mean. A statistic with no finite value (none
    of the values is finite, or it overflows a float) is None: summary.json stays strict JSON."""
    import numpy as np
    from scipy import stats

    values = [_number(v) for v in values]
    x = np.asarray([v for v in values if math.isfinite(v)], dtype=np.float64)
    n_finite = int(x.size)
    out: dict[str, Any] = {"n": len(values), "n_finite": n_finite, "n_nonfinite": len(values) - n_finite}
    if n_finite == 0:
        return {**out, **dict.fromkeys(STAT_FIELDS)}
    with np.errstate(over="ignore", invalid="ignore"):
        mean = float(x.mean())
        std = float(x.std(ddof=1)) if n_finite > 1 else 0.0
    if n_finite > 1 and std > 0:
        half = float(stats.t.ppf(0.975, df=n_finite - 1)) * std / math.sqrt(n_finite)
    else:
        half = 0.0  # one run, or every run agreed: the interval is the point
    computed = {"mean": mean, "std": std, "min": float(x.min()), "max": float(x.max()),
                "ci95_low": mean - half, "ci95_high": mean + half}
    return {**out, **{k: (v if math.isfinite(v) else None) for k, v in computed.items()}}


def summary(plan: Plan, results: Sequence[tuple[PlannedRun, dict[str, Any]]]) -> dict[str, Any]:
    statuses = [doc["status"] for _, doc in results]
    groups: dict[str, list[tuple[PlannedRun, dict[str, Any]]]] = {}
    for run, doc in sorted(results, key=lambda pair: pair[0].run_id):
        groups.setdefault(scenario_key(run.scenario, run.variant), []).append((run, doc))
    scenarios: dict[str, Any] = {}
    for key in sorted(groups):
        group = groups[key]
        scored = [doc for _, doc in group if doc["status"] != "error"]
        names = sorted({m for doc in scored for m in doc.get("metrics", {})})
        n_passed = sum(doc["status"] == "passed" for _, doc in group)
        # The scorer names the family, whose MetricDefs give the gate its directions (absent for errored runs).
        scorer = next((doc["scorer"] for _, doc in group if doc.get("scorer")), None)
        scenarios[key] = {
            "scenario": group[0][0].scenario, "variant": group[0][0].variant, "scorer": scorer, "runs": len(group),
            "passed": n_passed, "errors": sum(doc["status"] == "error" for _, doc in group),
            "pass_rate": n_passed / len(group),
            "metrics": {m: metric_stats([_number(d["metrics"][m]) for d in scored if m in d.get("metrics", {})])
                        for m in names}}
    # provenance: the libraries and machine of the first run (by run_id) that recorded them, and every distinct
    # library version over the runs (`libraries_seen`), which the gate compares with its baseline's.
    provenance = batch_provenance(doc for _, doc in sorted(results, key=lambda pair: pair[0].run_id))
    return {"suite": plan.suite, "rigbench": __version__, "planned": len(plan.runs), "runs": len(results),
            "passed": statuses.count("passed"), "failed": statuses.count("failed"),
            "errors": statuses.count("error"), "provenance": provenance, "scenarios": scenarios}


def write_summary(out_dir: Path, plan: Plan, results: Sequence[tuple[PlannedRun, dict[str, Any]]]) -> dict[str, Any]:
    """DIR/summary.json (contract.BatchSummary), as strict JSON: a NaN in it would be a writer bug, and raises."""
    doc = summary(plan, results)
    write_bytes(Path(out_dir) / SUMMARY_FILE, (json.dumps(doc, indent=2, allow_nan=False) + "\n").encode())
    return doc

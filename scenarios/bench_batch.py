"""`rigbench bench batch`: the smoke suite (or another) with 1 and 2 local workers and once on Ray.

Reports the wall time of each batch (worker start-up included), the speed-up of 2 workers over 1, the local
pool's per-run overhead (batch wall time minus the runs' own wall time, per run) and the Ray engine's per-run
overhead against the local pool: (ray wall - local wall) / runs at the same worker count. It also checks that
every engine produced the same metrics (timing metrics aside), since a fast batch that differs is worthless.
"""

from __future__ import annotations

import importlib.util
import json
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rigbench.scenarios.batch.execute import run_batch
from rigbench.scenarios.batch.plan import Plan, expand
from rigbench.scenarios.batch.table import TIMING_COLUMNS
from rigbench.scenarios.gate import is_timing_metric


def _metrics_by_run(out_dir: Path) -> dict[str, dict[str, float]]:
    """Each run's metrics without those that depend on the wall clock (the gate's `is_timing_metric`: `rtf`, and a
    family's timings such as recognition's `segmentation_ms`), which differ between any two runs."""
    out = {}
    for path in sorted((out_dir / "runs").rglob("metrics.json")):
        doc = json.loads(path.read_text())
        out[path.parent.relative_to(out_dir / "runs").as_posix()] = {
            k: v for k, v in doc["metrics"].items()
            if k not in TIMING_COLUMNS and not is_timing_metric(k, doc.get("scorer"))} | {"status": doc["status"]}
    return out


def _one(plan: Plan, root: Path, name: str, *, engine: str, workers: int) -> tuple[dict[str, Any], dict]:
    out_dir = root / name
    outcome = run_batch(plan, out_dir, engine=engine, workers=workers, progress=False)
    docs = [json.loads(p.read_text()) for p in (out_dir / "runs").rglob("metrics.json")]
    run_wall_s = sum(float(d.get("wall_s", 0.0)) for d in docs)
    return ({"wall_s": outcome.wall_s, "runs_wall_s": run_wall_s, "errors": outcome.errors,
             "overhead_per_run_s": (outcome.wall_s * workers - run_wall_s) / max(1, len(plan.runs))},
            _metrics_by_run(out_dir))


def bench_batch(*, suite: str = "smoke", seeds: Sequence[int] | None = None, ray: bool = True,
                out_root: Path | None = None) -> dict[str, Any]:
    """Time one suite on the local pool (1 and 2 workers) and on Ray (2 workers). Returns a flat dict.

    `overhead_per_run_s` of an engine is (batch wall time x workers - the runs' own wall time) / runs: the worker
    seconds each run costs beyond itself (start-up, imports, scheduling, idle workers at the tail).
    """
    plan = expand([suite], seeds=seeds)
    with tempfile.TemporaryDirectory(prefix="rigbench-bench-batch-") as scratch:
        root = Path(out_root) if out_root is not None else Path(scratch)
        local1, m1 = _one(plan, root, "local_1", engine="local", workers=1)
        local2, m2 = _one(plan, root, "local_2", engine="local", workers=2)
        result: dict[str, Any] = {
            "suite": suite, "runs": len(plan.runs),
            "local_1_wall_s": local1["wall_s"], "local_2_wall_s": local2["wall_s"],
            "speedup_2_vs_1": local1["wall_s"] / local2["wall_s"],
            "local_1_overhead_per_run_s": local1["overhead_per_run_s"],
            "local_2_overhead_per_run_s": local2["overhead_per_run_s"],
            "errors": local1["errors"] + local2["errors"], "same_metrics": m1 == m2,
        }
        if ray:
            # find_spec, not import: Ray must first be imported by the engine, which keeps it on loopback.
            if importlib.util.find_spec("ray") is None:
                result["ray"] = "not installed: pip install 'rigbench[ray]'"
            else:
                ray2, mr = _one(plan, root, "ray_2", engine="ray", workers=2)
                result.update({"ray_2_wall_s": ray2["wall_s"],
                               "ray_overhead_per_run_s": (ray2["wall_s"] - local2["wall_s"]) / len(plan.runs),
                               "errors": result["errors"] + ray2["errors"],
                               "same_metrics": result["same_metrics"] and mr == m1})
    return result

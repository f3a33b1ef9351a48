"""`rigbench bench batch` compares the metrics of its batches: never the ones that depend on the wall clock."""

from __future__ import annotations

import json
from pathlib import Path

from rigbench.scenarios.bench_batch import _metrics_by_run


def test_a_familys_timing_metrics_are_left_out_of_the_comparison(tmp_path: Path) -> None:
    run = tmp_path / "runs" / "recognition__room5" / "seed_0"
    run.mkdir(parents=True)
    metrics = {"gain_object_at_25": 0.8, "segmentation_ms": 5.1, "descriptor_ms": 0.5, "rtf": 12.0}
    (run / "metrics.json").write_text(json.dumps({"scorer": "recognition", "status": "passed", "metrics": metrics}))
    assert _metrics_by_run(tmp_path) == {"recognition__room5/seed_0": {"gain_object_at_25": 0.8, "status": "passed"}}

"""The DWA benchmark compares like with like: the bounded check takes the decisions exact clearance takes."""

from __future__ import annotations

from rigbench.scenarios.families.slam.bench_dwa import bench_dwa


def test_the_fast_and_the_naive_way_decide_alike() -> None:
    result = bench_dwa(decisions=8)
    assert result["dwa_decisions_that_differ"] == 0
    assert result["decisions"] == 8 and result["obstacle_points"] > 1000
    assert result["dwa_decision_ms"] > 0 and result["dwa_exact_every_sample_ms"] > 0

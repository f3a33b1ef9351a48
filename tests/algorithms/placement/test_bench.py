"""The placement benchmark (rigbench.algorithms.placement.bench) on its smallest sizes: its keys, the exact
evaluation counts of the iterative and the joint search, and the joint search's optimum bounding the iterative."""

from __future__ import annotations

from rigbench.algorithms.placement.bench import bench_placement


def test_bench_reports_linear_iterative_and_exponential_joint_costs():
    result = bench_placement(cameras=(1, 2), paths=(5,), naive_cameras=(1, 2), repeats=1)
    k = result["naive_grid_poses"]
    assert result["naive_evaluations_n1"] == result["naive_iterative_evaluations_n1"] == k * 5
    assert result["naive_evaluations_n2"] == 2 * k ** 2 * 5 and result["naive_iterative_evaluations_n2"] == 2 * k * 5
    assert result["naive_objective_n2"] >= result["naive_iterative_objective_n2"]
    assert result["iterative_evaluations_n2_m5"] > result["iterative_evaluations_n1_m5"] >= result["grid_poses"] * 5
    assert all(result[key] > 0 for key in ("iterative_ms_n1_m5", "iterative_ms_n2_m5", "naive_ms_n2"))

"""Batches of scenario runs: plan (suite x seeds x overrides), engines (local process pool, Ray), results table,
summary and JUnit XML. Nothing here imports mujoco at import time (workers set MUJOCO_GL first)."""

from rigbench.scenarios.batch.execute import ENGINES, EXIT_INTERRUPTED, BatchOutcome, make_engine, run_batch
from rigbench.scenarios.batch.plan import Plan, PlanError, PlannedRun, expand, load_suite, parse_seeds, suite_names, suite_path
from rigbench.scenarios.batch.contract import scenario_key
from rigbench.scenarios.batch.table import FIXED_COLUMNS, TIMING_COLUMNS, metric_stats

__all__ = ["ENGINES", "EXIT_INTERRUPTED", "FIXED_COLUMNS", "TIMING_COLUMNS", "BatchOutcome", "Plan", "PlanError",
           "PlannedRun", "expand", "load_suite", "make_engine", "metric_stats", "parse_seeds", "run_batch",
           "scenario_key", "suite_names", "suite_path"]

"""The regression gate: a baseline from a batch, and a batch checked against a baseline (the CI gate).

A batch directory holds `summary.json` (the shared batch contract: per scenario key the run counts, the pass rate
and per-metric statistics over seeds). A baseline (`scenarios/baselines/<suite>.json`) holds, per scenario key and
metric, the expected value, a tolerance and which direction is worse. This module owns both directions of that
comparison; it prints nothing and never exits (the command line in `scenarios/cli_gate.py` does).

Decisions:

- Which direction is worse comes from the metric's `MetricDef` (scenarios/families/base.py), the one source of
  metric names and directions: the family of the scorer that summary.json records for the scenario key declares
  it. A metric no family declares (or a summary without a scorer whose name families disagree on) gets "both": a
  move of either sign past the tolerance is a regression, so nothing unknown passes silently.
- Tolerance = max(3 * std over seeds (ddof=1, from summary.json), ABS_FLOOR, REL_FLOOR * |expected|). A metric
  identical over seeds (or measured once) gets the floor. The floors live here and nowhere else.
- `pass_rate` of every scenario is gated too, as a metric with "lower" worse. Its tolerance is ABS_FLOOR: runs are
  deterministic given (scenario, seed), so a spread of pass/fail over seeds says nothing about how much a rerun of
  the same seeds may move, and REL_FLOOR would let one lost pass in 20 runs through; any lost pass is a regression.
- Timing metrics (MetricDef.timing, such as `rtf`, and anything named `*wall_s`) are excluded from baselines and
  ignored by the check: they depend on the machine, not on the code.
- A baseline is not made from a batch with errored runs unless asked (`allow_errors`): it would expect the error.
- A summary that says more runs were planned than finished (`planned` > `runs`, an interrupted batch) fails the
  check with a "(batch)" row: the missing seeds would otherwise shift the statistics silently.
- A metric whose baseline mean is not finite (every run produced NaN) is left out of the baseline and reported by
  `make_baseline`; the check then shows it as "not in baseline" if it reappears.
- Verdicts: "ok"; "improved" (better by more than the tolerance: passes, but is said, so the baseline gets
  refreshed); "REGRESSED" (worse by more than the tolerance, or NaN now where the baseline has a number);
  "missing now" (in the baseline, absent from the batch); "missing scenario" (the whole scenario key is absent);
  "not in baseline" (new metric or scenario: fails only in strict mode).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rigbench.scenarios import __version__
from rigbench.scenarios.batch.contract import GateInputError, load_summary, read_json
from rigbench.scenarios.families import FAMILIES, FamilyRegistry
from rigbench.scenarios.families.base import Worse

# Tolerance floors, the one place they are set. ABS_FLOOR lets exact metrics (counts, flags, metrics identical over
# seeds) through float round-off but nothing more; REL_FLOOR keeps a metric that happened to agree closely over two
# seeds from failing on a legitimate few-percent move.
ABS_FLOOR = 1e-6
REL_FLOOR = 0.05
STD_FACTOR = 3.0

PASS_RATE = "pass_rate"
BATCH_ROW = "(batch)"  # the scenario column of a row about the batch as a whole

VERDICT_OK = "ok"
VERDICT_IMPROVED = "improved"
VERDICT_REGRESSED = "REGRESSED"
VERDICT_MISSING_NOW = "missing now"
VERDICT_MISSING_SCENARIO = "missing scenario"
VERDICT_NEW = "not in baseline"
FAILING_VERDICTS = frozenset({VERDICT_REGRESSED, VERDICT_MISSING_NOW, VERDICT_MISSING_SCENARIO})


@dataclass(frozen=True, slots=True)
class MetricBaseline:
    """What a metric of one scenario is expected to be."""

    expected: float
    tolerance: float
    worse: Worse


@dataclass(frozen=True, slots=True)
class Verdict:
    """One row of the check: a scenario key and metric, both sides, and what the gate says about it."""

    scenario: str
    metric: str
    verdict: str
    expected: float | None = None
    tolerance: float | None = None
    worse: Worse | None = None
    now: float | None = None

    @property
    def delta(self) -> float | None:
        if self.expected is None or self.now is None:
            return None
        return self.now - self.expected

    @property
    def failing(self) -> bool:
        return self.verdict in FAILING_VERDICTS

    def to_json(self) -> dict[str, Any]:
        delta = self.delta
        return {"scenario": self.scenario, "metric": self.metric, "verdict": self.verdict,
                "expected": _json_number(self.expected), "tolerance": _json_number(self.tolerance),
                "worse": self.worse, "now": _json_number(self.now), "delta": _json_number(delta)}


# ---------------------------------------------------------------------------------------------------- reading


def load_baseline(path: Path) -> dict[str, dict[str, MetricBaseline]]:
    """A baseline file as {scenario key: {metric: MetricBaseline}}.

    Raises:
      GateInputError: the file is absent, not JSON, or an entry lacks expected/tolerance/worse of the right type.
    """
    path = Path(path)
    doc = read_json(path, what="a baseline (write one with `rigbench baseline DIR --out FILE`)")
    scenarios = doc.get("scenarios")
    if not isinstance(scenarios, dict):
        raise GateInputError(str(path), "scenarios", "expected a mapping of scenario key -> {metric: {...}}")
    out: dict[str, dict[str, MetricBaseline]] = {}
    for key, metrics in scenarios.items():
        if not isinstance(metrics, dict):
            raise GateInputError(str(path), f"scenarios.{key}", "expected a mapping of metric -> {expected, ...}")
        out[key] = {}
        for metric, entry in metrics.items():
            field = f"scenarios.{key}.{metric}"
            if not isinstance(entry, dict):
                raise GateInputError(str(path), field, "expected {expected, tolerance, worse}")
            expected, tolerance, worse = entry.get("expected"), entry.get("tolerance"), entry.get("worse")
            if not _is_number(expected) or not _is_number(tolerance) or tolerance < 0:
                raise GateInputError(str(path), field, f"expected and tolerance (>= 0) must be numbers, got "
                                     f"expected={expected!r} tolerance={tolerance!r}")
            if worse not in ("higher", "lower", "both"):
                raise GateInputError(str(path), f"{field}.worse",
                                     f"expected 'higher', 'lower' or 'both', got {worse!r}")
            out[key][metric] = MetricBaseline(float(expected), float(tolerance), worse)
    return out


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _as_float(value: Any) -> float:
    """A summary number; null (how some writers spell NaN) becomes NaN."""
    return float(value) if _is_number(value) else math.nan


def _json_number(value: float | None) -> float | None:
    # Strict JSON has no NaN; null says "no number" to any reader.
    return None if value is None or not math.isfinite(value) else value


def is_timing_metric(metric: str, scorer: str | None = None, *, families: FamilyRegistry = FAMILIES) -> bool:
    """Wall-clock dependent: declared `timing` by its MetricDef, or a wall-time column."""
    if metric.endswith("wall_s"):
        return True
    definition = families.metric(scorer, metric)
    return definition is not None and definition.timing


def worse_direction(metric: str, scorer: str | None, *, families: FamilyRegistry = FAMILIES) -> Worse:
    """Which direction of change is a regression, from the metric's MetricDef ("both" for an undeclared one)."""
    if metric == PASS_RATE:
        return "lower"
    definition = families.metric(scorer, metric)
    return definition.worse if definition is not None else "both"


# ------------------------------------------------------------------------------------------------ baseline


def tolerance_for(*, expected: float, std: float) -> float:
    spread = STD_FACTOR * std if math.isfinite(std) else 0.0
    return max(spread, ABS_FLOOR, REL_FLOOR * abs(expected))


@dataclass(frozen=True, slots=True)
class BaselineDraft:
    """A baseline document ready to write, and what was left out of it (and why)."""

    doc: dict[str, Any]
    skipped: tuple[str, ...]


def make_baseline(batch_dir: Path, *, families: FamilyRegistry = FAMILIES,
                  allow_errors: bool = False) -> BaselineDraft:
    """A baseline from a batch: expected = the mean over seeds, tolerance from their spread.

    Args:
      batch_dir: a batch directory with summary.json.
      families: where the metrics' directions come from (their MetricDefs).
      allow_errors: make a baseline even though some runs errored (their pass rate is then what is expected).

    Raises:
      GateInputError: no readable summary.json in batch_dir, or errored runs and not allow_errors.
    """
    summary = load_summary(batch_dir)
    errors = int(summary.get("errors") or 0)
    if errors and not allow_errors:
        raise GateInputError(str(Path(batch_dir) / "summary.json"), "errors",
                             f"{errors} runs errored (see runs/*/metrics.json); a baseline would expect that. Fix "
                             "them and rerun the batch, or pass --allow-errors")
    scenarios: dict[str, dict[str, Any]] = {}
    skipped: list[str] = []
    for key in sorted(summary["scenarios"]):
        entry = summary["scenarios"][key]
        scorer = entry.get("scorer") if isinstance(entry.get("scorer"), str) else None
        metrics: dict[str, Any] = {}
        pass_rate = _as_float(entry.get(PASS_RATE))
        if math.isfinite(pass_rate):
            metrics[PASS_RATE] = {"expected": pass_rate, "tolerance": ABS_FLOOR, "worse": "lower"}
        else:
            skipped.append(f"{key}: {PASS_RATE} (no number in summary.json)")
        for metric in sorted(entry.get("metrics", {})):
            if is_timing_metric(metric, scorer, families=families) or metric == PASS_RATE:
                continue
            stats = entry["metrics"][metric]
            mean = _as_float(stats.get("mean")) if isinstance(stats, dict) else math.nan
            if not math.isfinite(mean):
                skipped.append(f"{key}: {metric} (mean is not a finite number)")
                continue
            std = _as_float(stats.get("std"))
            metrics[metric] = {"expected": mean, "tolerance": tolerance_for(expected=mean, std=std),
                               "worse": worse_direction(metric, scorer, families=families)}
        scenarios[key] = metrics
    doc = {"suite": summary.get("suite"), "created_from": str(batch_dir), "rigbench": __version__,
           "scenarios": scenarios}
    return BaselineDraft(doc, tuple(skipped))


def default_baseline_path(suite: str | None) -> Path | None:
    """scenarios/baselines/<suite>.json for a named suite."""
    if not suite:
        return None
    return Path(__file__).resolve().parent / "baselines" / f"{suite}.json"


# --------------------------------------------------------------------------------------------------- check


def judge(metric_baseline: MetricBaseline, now: float) -> str:
    """The verdict for one number against its baseline."""
    if not math.isfinite(now):
        return VERDICT_REGRESSED  # a metric that stopped being a number is broken, whichever way is worse
    delta = now - metric_baseline.expected
    tol = metric_baseline.tolerance
    if abs(delta) <= tol:
        return VERDICT_OK
    worse = metric_baseline.worse
    if worse == "both" or (worse == "higher" and delta > 0) or (worse == "lower" and delta < 0):
        return VERDICT_REGRESSED
    return VERDICT_IMPROVED


def _current_metrics(entry: Mapping[str, Any]) -> dict[str, float]:
    scorer = entry.get("scorer") if isinstance(entry.get("scorer"), str) else None
    out = {metric: _as_float(stats.get("mean") if isinstance(stats, dict) else None)
           for metric, stats in entry.get("metrics", {}).items() if not is_timing_metric(metric, scorer)}
    if PASS_RATE in entry:
        out[PASS_RATE] = _as_float(entry[PASS_RATE])
    return out


def check(summary: Mapping[str, Any], baseline: Mapping[str, Mapping[str, MetricBaseline]]) -> list[Verdict]:
    """Every metric of every scenario on either side, with its verdict. Sorted by scenario key, then metric."""
    verdicts: list[Verdict] = []
    planned, finished = summary.get("planned"), summary.get("runs")
    if _is_number(planned) and _is_number(finished) and planned > finished:
        verdicts.append(Verdict(BATCH_ROW, "runs", VERDICT_MISSING_NOW, float(planned), 0.0, "lower",
                                float(finished)))
    now_scenarios: Mapping[str, Any] = summary["scenarios"]
    for key in sorted(set(baseline) | set(now_scenarios)):
        expected = baseline.get(key)
        current = _current_metrics(now_scenarios[key]) if key in now_scenarios else None
        if current is None:
            verdicts += [Verdict(key, m, VERDICT_MISSING_SCENARIO, b.expected, b.tolerance, b.worse)
                         for m, b in sorted(expected.items())]
            if not expected:  # an empty baseline entry still names a scenario that must exist
                verdicts.append(Verdict(key, "*", VERDICT_MISSING_SCENARIO))
            continue
        if expected is None:
            verdicts += [Verdict(key, m, VERDICT_NEW, now=v) for m, v in sorted(current.items())]
            continue
        for metric in sorted(set(expected) | set(current)):
            b = expected.get(metric)
            if b is None:
                verdicts.append(Verdict(key, metric, VERDICT_NEW, now=current[metric]))
            elif metric not in current:
                verdicts.append(Verdict(key, metric, VERDICT_MISSING_NOW, b.expected, b.tolerance, b.worse))
            else:
                now = current[metric]
                verdicts.append(Verdict(key, metric, judge(b, now), b.expected, b.tolerance, b.worse, now))
    return verdicts


def gate_fails(verdicts: Iterable[Verdict], *, strict: bool = False) -> bool:
    """True when the check must exit 1: a regression, something missing, or (strict) something new."""
    return any(v.failing or (strict and v.verdict == VERDICT_NEW) for v in verdicts)


__all__ = [
    "ABS_FLOOR", "REL_FLOOR", "STD_FACTOR", "PASS_RATE", "BATCH_ROW", "FAILING_VERDICTS",
    "GateInputError", "MetricBaseline", "Verdict", "BaselineDraft", "load_summary", "load_baseline",
    "make_baseline", "check", "judge", "gate_fails", "tolerance_for", "worse_direction", "is_timing_metric",
    "default_baseline_path",
]

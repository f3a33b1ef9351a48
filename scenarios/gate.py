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
- A baseline (contract.BaselineFile) holds finite numbers only and every scenario key has its pass_rate; one with
  NaN / Infinity (a literal, or a number too large for a float), a tolerance that is not finite and >= 0, a bool or
  string for a number, no scenarios, or a scenario without pass_rate is bad input (exit 2), file and field named.
- A result that is NaN or inf is a regression: summary.json counts such values (`n_nonfinite`), and a metric with
  any of them is "REGRESSED" (now = NaN, and a note says in how many runs), whether or not the baseline has it and
  in lenient mode too. A metric that is not finite in some run is left out of a new baseline, and said.
- Strict by default: a scenario key or metric of the batch that the baseline lacks fails ("not in baseline"), as
  does one of the baseline that the batch lacks. `lenient` (`rigbench check --lenient`, for local exploration)
  reports the new ones without failing; what is missing or not finite fails either way.
- Provenance: a baseline records the batch's `provenance` (library versions, machine: scenarios/provenance.py).
  `library_warnings` names each library whose versions differ between a batch and its baseline: a warning, never a
  failure (numbers may legitimately move with a library; the verdicts say whether they did). A baseline or summary
  without provenance (older rigbench) gives no warning.
- Verdicts: "ok"; "improved" (better by more than the tolerance: passes, but is said, so the baseline gets
  refreshed); "REGRESSED" (worse by more than the tolerance, or not a finite number now); "missing now" (in the
  baseline, absent from the batch); "missing scenario" (the whole scenario key is absent); "not in baseline" (new
  metric or scenario: fails unless lenient). `judge` never calls anything "improved" unless the baseline's expected
  value and tolerance are finite numbers (a NaN expected value once made every pass rate "improved").
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rigbench.scenarios import __version__
from rigbench.scenarios.batch.contract import BaselineFile, BatchSummary, GateInputError, MetricStats, \
    ScenarioSummary, load_summary, read_model, read_summary
from rigbench.scenarios.families import FAMILIES, FamilyRegistry
from rigbench.scenarios.families.base import Worse
from rigbench.scenarios.provenance import library_differences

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
    note: str | None = None  # why, where the verdict alone does not say it (NaN or inf in k of n runs)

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
                "worse": self.worse, "now": _json_number(self.now), "delta": _json_number(delta), "note": self.note}


# ---------------------------------------------------------------------------------------------------- reading


def load_baseline(path: Path) -> dict[str, dict[str, MetricBaseline]]:
    """A baseline file as {scenario key: {metric: MetricBaseline}}, validated against contract.BaselineFile.

    Raises:
      GateInputError: the file is absent, not strict JSON (NaN / Infinity), or of the wrong shape: no scenarios, a
        scenario without pass_rate, an expected value or tolerance that is not a finite number (tolerance >= 0), a
        `worse` other than higher / lower / both. The file and the field are named.
    """
    model: BaselineFile = read_model(Path(path), BaselineFile,
                                     what="a baseline (write one with `rigbench baseline DIR --out FILE`)")[1]
    return {key: {metric: MetricBaseline(entry.expected, entry.tolerance, entry.worse)
                  for metric, entry in scenario.metrics().items()}
            for key, scenario in model.scenarios.items()}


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


def _nonfinite_note(stats: MetricStats) -> str | None:
    """Why a metric has no number to compare, or None when it has one."""
    if stats.n_nonfinite:
        return f"NaN or inf in {stats.n_nonfinite} of {stats.n} runs"
    if stats.mean is None:
        return f"no finite mean over {stats.n} runs"
    return None


def make_baseline(batch_dir: Path, *, families: FamilyRegistry = FAMILIES,
                  allow_errors: bool = False) -> BaselineDraft:
    """A baseline from a batch: expected = the mean over seeds, tolerance from their spread.

    A metric that was NaN or inf in any run is left out (and listed in `skipped`): a baseline cannot expect a
    non-number, and the check fails on it until it is a number in every run.

    Args:
      batch_dir: a batch directory with summary.json.
      families: where the metrics' directions come from (their MetricDefs).
      allow_errors: make a baseline even though some runs errored (their pass rate is then what is expected).

    Raises:
      GateInputError: no readable summary.json in batch_dir, no scenarios in it, or errored runs and not
        allow_errors.
    """
    summary_path = str(Path(batch_dir) / "summary.json")
    summary = read_summary(batch_dir)
    if summary.errors and not allow_errors:
        raise GateInputError(summary_path, "errors",
                             f"{summary.errors} runs errored (see runs/*/metrics.json); a baseline would expect that. "
                             "Fix them and rerun the batch, or pass --allow-errors")
    if not summary.scenarios:
        raise GateInputError(summary_path, "scenarios", "no scenario finished: a baseline would expect nothing")
    scenarios: dict[str, dict[str, Any]] = {}
    skipped: list[str] = []
    for key in sorted(summary.scenarios):
        entry = summary.scenarios[key]
        metrics: dict[str, Any] = {PASS_RATE: {"expected": entry.pass_rate, "tolerance": ABS_FLOOR, "worse": "lower"}}
        for metric in sorted(entry.metrics):
            if is_timing_metric(metric, entry.scorer, families=families) or metric == PASS_RATE:
                continue
            stats = entry.metrics[metric]
            note = _nonfinite_note(stats)
            if note is not None:
                skipped.append(f"{key}: {metric} ({note}; the check fails on it until it is a number)")
                continue
            tolerance = tolerance_for(expected=stats.value, std=stats.std if stats.std is not None else math.nan)
            if not math.isfinite(tolerance):
                skipped.append(f"{key}: {metric} (its spread over seeds gives no finite tolerance)")
                continue
            metrics[metric] = {"expected": stats.value, "tolerance": tolerance,
                               "worse": worse_direction(metric, entry.scorer, families=families)}
        scenarios[key] = metrics
    doc = {"suite": summary.suite, "created_from": str(batch_dir), "rigbench": __version__,
           "scenarios": scenarios}
    provenance = (summary.model_extra or {}).get("provenance")
    if isinstance(provenance, Mapping):
        # What the baseline was made with: the gate warns when a batch's library versions differ from these.
        doc["provenance"] = {k: provenance[k] for k in ("rigbench", "libraries", "machine", "libraries_seen")
                             if k in provenance}
    BaselineFile.model_validate(doc)  # what load_baseline will read back (a failure here is a bug of this module)
    return BaselineDraft(doc, tuple(skipped))


def default_baseline_path(suite: str | None) -> Path | None:
    """scenarios/baselines/<suite>.json for a named suite; None for a name that is not one plain word (a summary's
    suite is data: it must not pick a path outside baselines/)."""
    if not suite or not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", suite) or len(suite) > 64:
        return None
    return Path(__file__).resolve().parent / "baselines" / f"{suite}.json"


# --------------------------------------------------------------------------------------------------- check


def provenance_of(doc: BaselineFile | BatchSummary | Mapping[str, Any]) -> Mapping[str, Any] | None:
    """The top-level `provenance` of a baseline or summary (a model, which keeps it as an extra field, or a
    document), or None when it has none."""
    value = (doc.get("provenance") if isinstance(doc, Mapping)
             else (doc.model_extra or {}).get("provenance"))
    return value if isinstance(value, Mapping) else None


def library_warnings(summary: BatchSummary | Mapping[str, Any], baseline_path: Path) -> list[str]:
    """One line per library whose versions differ between the batch and the baseline file (empty when they agree,
    or when either records none). A warning, not a verdict: the check's result does not depend on it."""
    try:
        baseline = read_model(Path(baseline_path), BaselineFile, what="a baseline")[1]
    except GateInputError:
        return []
    return library_differences(provenance_of(summary), provenance_of(baseline))



def judge(metric_baseline: MetricBaseline, now: float) -> str:
    """The verdict for one number against its baseline.

    Anything not finite is a regression: the number now, and (defensively: load_baseline refuses them) the
    baseline's expected value or tolerance, against which no comparison holds, so nothing would be "ok" and
    everything past the first test would have fallen through to "improved".
    """
    expected, tol, worse = metric_baseline.expected, metric_baseline.tolerance, metric_baseline.worse
    if not (math.isfinite(now) and math.isfinite(expected) and math.isfinite(tol) and tol >= 0):
        return VERDICT_REGRESSED
    if worse not in ("higher", "lower", "both"):
        return VERDICT_REGRESSED
    delta = now - expected
    if abs(delta) <= tol:
        return VERDICT_OK
    if worse == "both" or (worse == "higher" and delta > 0) or (worse == "lower" and delta < 0):
        return VERDICT_REGRESSED
    if (worse == "higher" and delta < 0) or (worse == "lower" and delta > 0):
        return VERDICT_IMPROVED
    return VERDICT_REGRESSED  # unreachable for finite numbers; never "improved" by falling through


def _current_metrics(entry: ScenarioSummary) -> dict[str, tuple[float, str | None]]:
    """{metric: (the number now (NaN when not finite in some run), why it is NaN)} of a summary scenario entry."""
    out = {metric: (stats.value, _nonfinite_note(stats))
           for metric, stats in entry.metrics.items() if not is_timing_metric(metric, entry.scorer)}
    out[PASS_RATE] = (entry.pass_rate, None)
    return out


def _as_summary(summary: Mapping[str, Any] | BatchSummary) -> BatchSummary:
    return summary if isinstance(summary, BatchSummary) else BatchSummary.model_validate(summary)


def check(summary: Mapping[str, Any] | BatchSummary,
          baseline: Mapping[str, Mapping[str, MetricBaseline]]) -> list[Verdict]:
    """Every metric of every scenario on either side, with its verdict. Sorted by scenario key, then metric.

    `summary` is load_summary's document (or the BatchSummary model); a metric not finite now is "REGRESSED"
    whether or not the baseline has it.
    """
    summary = _as_summary(summary)
    verdicts: list[Verdict] = []
    if summary.planned is not None and summary.planned > summary.runs:
        verdicts.append(Verdict(BATCH_ROW, "runs", VERDICT_MISSING_NOW, float(summary.planned), 0.0, "lower",
                                float(summary.runs), note=f"{summary.planned - summary.runs} planned runs did not "
                                "finish"))
    for key in sorted(set(baseline) | set(summary.scenarios)):
        expected = baseline.get(key)
        current = _current_metrics(summary.scenarios[key]) if key in summary.scenarios else None
        if current is None:
            verdicts += [Verdict(key, m, VERDICT_MISSING_SCENARIO, b.expected, b.tolerance, b.worse)
                         for m, b in sorted(expected.items())]
            if not expected:  # an empty baseline entry still names a scenario that must exist
                verdicts.append(Verdict(key, "*", VERDICT_MISSING_SCENARIO))
            continue
        expected = expected or {}
        for metric in sorted(set(expected) | set(current)):
            b = expected.get(metric)
            if metric not in current:
                verdicts.append(Verdict(key, metric, VERDICT_MISSING_NOW, b.expected, b.tolerance, b.worse))
                continue
            now, note = current[metric]
            if b is None:
                verdict = VERDICT_REGRESSED if not math.isfinite(now) else VERDICT_NEW
                verdicts.append(Verdict(key, metric, verdict, now=now, note=note))
            else:
                verdicts.append(Verdict(key, metric, judge(b, now), b.expected, b.tolerance, b.worse, now, note))
    return verdicts


def gate_fails(verdicts: Iterable[Verdict], *, strict: bool = True) -> bool:
    """True when the check must exit 1: a regression, something missing, or (unless lenient: strict=False)
    something new."""
    return any(v.failing or (strict and v.verdict == VERDICT_NEW) for v in verdicts)


def failing_names(verdicts: Iterable[Verdict], *, strict: bool = True) -> list[str]:
    """"scenario:metric" of every verdict that fails the check, sorted."""
    return sorted({f"{v.scenario}:{v.metric}" for v in verdicts
                   if v.failing or (strict and v.verdict == VERDICT_NEW)})


__all__ = [
    "ABS_FLOOR", "REL_FLOOR", "STD_FACTOR", "PASS_RATE", "BATCH_ROW", "FAILING_VERDICTS",
    "GateInputError", "MetricBaseline", "Verdict", "BaselineDraft", "load_summary", "load_baseline",
    "make_baseline", "check", "judge", "gate_fails", "failing_names", "read_summary", "tolerance_for",
    "worse_direction", "is_timing_metric", "default_baseline_path", "library_warnings", "provenance_of",
]

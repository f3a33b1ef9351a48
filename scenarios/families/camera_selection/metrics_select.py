"""Camera-selection metrics of the manufacturing cell (paper 001): a method's per-segment rankings against the
oracle's (oracle_segments.py), for tracking and for identification."""

from __future__ import annotations

from collections.abc import Sequence

from rigbench.scenarios.families.base import MetricDef

# Per-segment agreement of a ranking with the oracle's (segment_agreement below).
_AGREEMENT = (
    ("top1_agreement", "lower", "segments whose first camera is the oracle's first"),
    ("top2_agreement", "lower", "segments whose first camera is among the oracle's first two"),
    ("second_best_fraction", "both", "segments whose first camera is the oracle's second"),
    ("top1_count", "both", "count of top1 segments"),
    ("second_best_count", "both", "count of second-best segments"),
)
# camera_select (paper 001): tracking and identification, per 2 s segment.
SELECT_METRICS: tuple[MetricDef, ...] = (
    MetricDef("segments", "lower", "1", "complete segments of the run"),
    MetricDef("segments_scored", "both", "1", "segments where the tracking oracle saw something of interest"),
    MetricDef("identification_segments_scored", "lower", "1", "segments where some camera saw the template object"),
    *(MetricDef(name, worse, "1", f"tracking: {doc}") for name, worse, doc in _AGREEMENT),
    *(MetricDef(f"identification_{name}", worse, "1", f"identification: {doc}") for name, worse, doc in _AGREEMENT),
)


def segment_agreement(method_rankings: Sequence[tuple[str, ...]],
                      oracle_rankings: Sequence[tuple[str, ...]]) -> dict[str, float]:
    """Paper 001's comparison with a reference selection, segment by segment (the paper: 18 and 14 of 50).

    Args:
      method_rankings: per segment, the method's cameras best first (only its first is used).
      oracle_rankings: per segment, the oracle's cameras best first.
    Returns:
      top1_agreement (method's first == oracle's first), top2_agreement (method's first in the oracle's first
      two), second_best_fraction (method's first == oracle's second), as fractions of the segments, plus
      segments, top1_count and second_best_count. Fractions are 0 when there are no segments.
    """
    if len(method_rankings) != len(oracle_rankings):
        raise ValueError(f"{len(method_rankings)} method segments but {len(oracle_rankings)} oracle segments")
    n = len(method_rankings)
    top1 = second = 0
    for method, oracle in zip(method_rankings, oracle_rankings):
        if not method or not oracle:
            raise ValueError("every segment needs a non-empty ranking from both the method and the oracle")
        top1 += method[0] == oracle[0]
        second += len(oracle) > 1 and method[0] == oracle[1]
    return {
        "top1_agreement": top1 / n if n else 0.0,
        "top2_agreement": (top1 + second) / n if n else 0.0,
        "second_best_fraction": second / n if n else 0.0,
        "segments": float(n),
        "top1_count": float(top1),
        "second_best_count": float(second),
    }

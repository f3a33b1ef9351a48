"""Camera-selection metrics of the manufacturing cell (paper 001): a method's per-segment rankings against the
oracle's (oracle_segments.py), for tracking and for identification."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from rigbench.scenarios.families.base import MetricDef

# A camera shows the template object in a segment when the oracle's identification score there (the mean fraction of
# its image covered by the object, oracle_segments.identification_score) is above this: any part of the object seen
# in any frame of the segment. Paper 001 claims display ("the video does not fail to display the green box"), not
# a size, and a fraction is the same at every resolution, so no larger minimum is taken; the chance level below
# says how much a pass means when the object is in most views anyway.
SHOWS_TARGET_MIN_FRACTION = 0.0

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
    # Paper 001's identification claim, over the segments where some camera shows the template object (shows_target)
    MetricDef("identification_shows_target", "lower", "1",
              "identification: segments whose first camera shows the template object, of those where some camera does"),
    MetricDef("identification_shows_target_count", "both", "1", "count of identification_shows_target segments"),
    MetricDef("identification_shows_target_chance", "both", "1",
              "identification: mean fraction of the cameras showing the template object (a random pick's expectation)"),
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


def shows_target(method_firsts: Sequence[str], oracle_scores: Sequence[Mapping[str, float]],
                 min_fraction: float = SHOWS_TARGET_MIN_FRACTION) -> dict[str, float]:
    """Paper 001's identification claim, segment by segment: does the chosen view show the template object?

    Args:
      method_firsts: per segment, the method's first camera for identification.
      oracle_scores: per segment, camera -> the oracle's identification score (mean fraction of the image showing
        the template object over the segment's frames).
      min_fraction: a camera shows the object when its score is above this (SHOWS_TARGET_MIN_FRACTION).
    Returns:
      identification_shows_target: of the segments where some camera shows the object (no choice can show it in
        the others), the fraction whose chosen camera shows it; identification_shows_target_count: their number;
        identification_shows_target_chance: the mean over those segments of the fraction of cameras that show it,
        what a camera picked uniformly at random scores in expectation. All 0 without such segments.
    """
    if len(method_firsts) != len(oracle_scores):
        raise ValueError(f"{len(method_firsts)} method segments but {len(oracle_scores)} oracle segments")
    shown = chance = 0.0
    n = 0
    for first, scores in zip(method_firsts, oracle_scores):
        if first not in scores:
            raise ValueError(f"the method chose {first!r}, which the oracle does not score ({sorted(scores)})")
        showing = [name for name, score in scores.items() if score > min_fraction]
        if not showing:
            continue
        n += 1
        shown += first in showing
        chance += len(showing) / len(scores)
    return {
        "identification_shows_target": shown / n if n else 0.0,
        "identification_shows_target_count": shown,
        "identification_shows_target_chance": chance / n if n else 0.0,
    }

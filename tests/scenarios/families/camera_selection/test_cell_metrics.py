"""Paper 001's identification claim as a metric: the selected view shows the template object (metrics_select)."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.algorithms.camera_selection import SegmentSelection
from rigbench.scenarios.families.camera_selection.metrics_select import (
    SELECT_METRICS,
    SHOWS_TARGET_MIN_FRACTION,
    shows_target,
)
from rigbench.scenarios.families.camera_selection.oracle_segments import SegmentOracle
from rigbench.scenarios.families.camera_selection.scorer_select import CameraSelectScorer

CAMS = ("cam_1", "cam_2", "cam_3", "cam_4")


def test_a_segment_counts_when_the_chosen_camera_shows_any_of_the_target() -> None:
    scores = [
        {"cam_1": 0.02, "cam_2": 0.0, "cam_3": 0.0, "cam_4": 0.0},  # only cam_1 shows it, cam_1 chosen: shown
        {"cam_1": 0.0, "cam_2": 1e-5, "cam_3": 0.03, "cam_4": 0.0},  # cam_2 shows a sliver: shown
        {"cam_1": 0.0, "cam_2": 0.0, "cam_3": 0.03, "cam_4": 0.01},  # cam_1 chosen, hidden there: not shown
        {"cam_1": 0.0, "cam_2": 0.0, "cam_3": 0.0, "cam_4": 0.0},  # hidden everywhere: no choice can show it
    ]
    got = shows_target(["cam_1", "cam_2", "cam_1", "cam_4"], scores)
    assert SHOWS_TARGET_MIN_FRACTION == 0.0
    assert got["identification_shows_target_count"] == 2
    assert got["identification_shows_target"] == pytest.approx(2 / 3)
    # cameras showing it: 1, 2 and 2 of 4 in the three segments that count
    assert got["identification_shows_target_chance"] == pytest.approx((1 / 4 + 2 / 4 + 2 / 4) / 3)


def test_a_minimum_fraction_raises_what_showing_takes() -> None:
    scores = [{"cam_1": 0.001, "cam_2": 0.02}, {"cam_1": 0.03, "cam_2": 0.0}]
    assert shows_target(["cam_1", "cam_1"], scores)["identification_shows_target"] == 1.0
    strict = shows_target(["cam_1", "cam_1"], scores, min_fraction=0.005)
    assert strict["identification_shows_target"] == 0.5 and strict["identification_shows_target_chance"] == 0.5


def test_no_segment_with_the_target_in_view_scores_zero_and_bad_input_is_refused() -> None:
    assert shows_target(["cam_1"], [{"cam_1": 0.0, "cam_2": 0.0}]) == {
        "identification_shows_target": 0.0, "identification_shows_target_count": 0.0,
        "identification_shows_target_chance": 0.0}
    with pytest.raises(ValueError, match="segments"):
        shows_target(["cam_1", "cam_2"], [{"cam_1": 0.1}])
    with pytest.raises(ValueError, match="cam_9"):
        shows_target(["cam_9"], [{"cam_1": 0.1}])


def test_the_new_metrics_are_declared() -> None:
    names = {m.name for m in SELECT_METRICS}
    assert {"identification_shows_target", "identification_shows_target_count",
            "identification_shows_target_chance"} <= names
    assert next(m for m in SELECT_METRICS if m.name == "identification_shows_target").worse == "lower"


def _scorer_with(oracle_ident: list[dict[str, float]], method_ident_first: list[str]) -> CameraSelectScorer:
    """A CameraSelectScorer holding finished segments, without a world: what finish() reads."""
    scorer = CameraSelectScorer.__new__(CameraSelectScorer)
    scorer.cameras = CAMS
    scorer.frames_per_segment = 1
    scorer.tracking, scorer.identification = SegmentOracle(CAMS, 1), SegmentOracle(CAMS, 1)
    scorer.template_geoms = np.array([7])
    scorer.fallback_segments = []
    scorer.method_segments = []
    for k, (ident, first) in enumerate(zip(oracle_ident, method_ident_first, strict=True)):
        scorer.tracking.push(float(k), {"cam_1": 0.1, "cam_2": 0.0, "cam_3": 0.0, "cam_4": 0.0})
        scorer.identification.push(float(k), ident)
        others = tuple(c for c in CAMS if c != first)
        scorer.method_segments.append(SegmentSelection(k, float(k), float(k), CAMS, (first, *others),
                                                       dict.fromkeys(CAMS, 0.0), dict.fromkeys(CAMS, 0.0)))
    return scorer


def test_the_scorer_reports_the_claim_beside_the_agreement() -> None:
    oracle = [{"cam_1": 0.0, "cam_2": 0.02, "cam_3": 0.01, "cam_4": 0.0},
              {"cam_1": 0.0, "cam_2": 0.0, "cam_3": 0.0, "cam_4": 0.0},
              {"cam_1": 0.02, "cam_2": 0.0, "cam_3": 0.01, "cam_4": 0.0}]
    metrics = _scorer_with(oracle, ["cam_3", "cam_1", "cam_4"]).finish(None)
    assert metrics["identification_segments_scored"] == 2
    # segment 0: cam_3 shows it (second best); segment 2: cam_4 does not; segment 1 is left out
    assert metrics["identification_shows_target"] == 0.5 and metrics["identification_shows_target_count"] == 1
    assert metrics["identification_top1_agreement"] == 0.0 and metrics["identification_top2_agreement"] == 0.5
    assert metrics["identification_shows_target_chance"] == pytest.approx(0.5)

"""Switching metrics on hand-made timelines whose answers are known by construction."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.scenarios.families.camera_selection.metrics import (
    SWITCH_METRIC_NAMES,
    SwitchParams,
    SwitchTimeline,
    deficient,
    oracle_follow,
    switch_metrics,
)
from rigbench.scenarios.families.camera_selection.metrics_select import segment_agreement

CAMERAS = ("front", "right", "back", "left")
RATE_HZ = 10.0
N = 100  # 10 s: stamps 0.0, 0.1, ..., 9.9
STAMPS = np.arange(N) / RATE_HZ
# A standing robot's views: back is the richest, then front and left, then right.
SCORES = {"front": 0.2, "right": 0.1, "back": 0.3, "left": 0.2}


def frame_at(t_s: float) -> int:
    return int(round(t_s * RATE_HZ))


def timeline(*, switches: dict[float, str] | None = None, blocks: dict[str, tuple[float, float]] | None = None,
             scores: dict[str, float] | None = None) -> SwitchTimeline:
    """Front is the initial main camera; `switches` maps a stamp to the camera chosen from that frame on; `blocks`
    maps a camera to the [from, until) interval where its oracle score is 0."""
    main = ["front"] * N
    for t_s, camera in sorted((switches or {}).items()):
        main[frame_at(t_s):] = [camera] * (N - frame_at(t_s))
    series = {name: np.full(N, value) for name, value in (scores or SCORES).items()}
    for name, (start_s, end_s) in (blocks or {}).items():
        series[name][frame_at(start_s):frame_at(end_s)] = 0.0
    return SwitchTimeline(stamps_s=STAMPS, main_camera=tuple(main), blocked=np.zeros(N, bool), oracle_score=series,
                          initial_main="front", cameras=CAMERAS)


def test_a_switch_to_the_oracles_best_after_the_onset() -> None:
    metrics = switch_metrics(timeline(blocks={"front": (3.0, 10.0)}, switches={4.5: "back"}))
    assert set(metrics) == SWITCH_METRIC_NAMES
    assert metrics["occluded"] == 1.0 and metrics["occlusion_onset_s"] == pytest.approx(3.0)
    assert metrics["switched"] == 1.0 and metrics["switch_latency_s"] == pytest.approx(1.5, abs=1e-9)
    assert metrics["chose_oracle_best"] == metrics["chose_oracle_best_strict"] == metrics["chose_oracle_top2"] == 1.0
    assert metrics["oracle_regret"] == 0.0
    assert metrics["switched_to_index"] == metrics["oracle_best_index"] == 2.0  # back, in rig order
    assert metrics["switches"] == 1.0 and metrics["false_switches"] == 0.0
    assert metrics["handovers_owed"] == metrics["handovers_made"] == 1.0 and metrics["second_switch_latency_s"] == 0
    # lost from the onset until the switch: 15 frames of 1.5 s, of the 70 frames of the occlusion
    assert metrics["lost_fraction"] == pytest.approx(15 / N)
    assert metrics["lost_s"] == pytest.approx(1.5) and metrics["lost_per_occluded"] == pytest.approx(15 / 70)


def test_a_near_tie_counts_as_the_best_but_not_strictly() -> None:
    # The case of the turned lab: left scores 0.234 against back's 0.243, 4 % apart.
    scores = {"front": 0.2, "right": 0.1, "back": 0.243, "left": 0.234}
    metrics = switch_metrics(timeline(blocks={"front": (3.0, 10.0)}, switches={4.5: "left"}, scores=scores))
    assert metrics["chose_oracle_best"] == 1.0 and metrics["chose_oracle_best_strict"] == 0.0
    assert metrics["chose_oracle_top2"] == 1.0
    assert metrics["oracle_regret"] == pytest.approx((0.243 - 0.234) / 0.243)
    assert metrics["oracle_best_index"] == 2.0 and metrics["switched_to_index"] == 3.0
    strict = switch_metrics(timeline(blocks={"front": (3.0, 10.0)}, switches={4.5: "left"}, scores=scores),
                            SwitchParams(best_margin=0.0))
    assert strict["chose_oracle_best"] == 0.0


def test_a_switch_to_a_poor_view_is_neither_best_nor_top2_and_regrets() -> None:
    metrics = switch_metrics(timeline(blocks={"front": (3.0, 10.0)}, switches={4.0: "right"}))
    assert metrics["chose_oracle_best"] == metrics["chose_oracle_top2"] == 0.0
    assert metrics["oracle_regret"] == pytest.approx((0.3 - 0.1) / 0.3)
    second = switch_metrics(timeline(blocks={"front": (3.0, 10.0)}, switches={4.0: "left"}))
    assert second["chose_oracle_best"] == 0.0 and second["chose_oracle_top2"] == 1.0


def test_the_best_excludes_the_view_left_and_regret_looks_forward() -> None:
    # Back is blocked too from 5 s: at the switch (4 s) back was the best; in the 2 s after it loses.
    metrics = switch_metrics(timeline(blocks={"front": (3.0, 10.0), "back": (5.0, 10.0)}, switches={4.0: "back"}))
    assert metrics["chose_oracle_best_strict"] == 1.0
    # forward window [4, 6): 20 frames, back scores 0.3 on 10 of them, left 0.2 on all
    assert metrics["oracle_regret"] == pytest.approx((0.2 - 0.3 * 10 / 20) / 0.2)


def test_a_switch_without_any_occlusion_is_false() -> None:
    metrics = switch_metrics(timeline(switches={2.0: "back"}))
    assert metrics["occluded"] == 0.0 and metrics["occlusion_onset_s"] == -1.0 and metrics["handovers_owed"] == 0
    assert metrics["switched"] == 0.0 and metrics["switch_latency_s"] == 0.0 and metrics["switched_to_index"] == -1
    assert metrics["false_switches"] == 1.0 and metrics["switches"] == 1.0
    assert metrics["oracle_regret"] == 0.0  # back is the best of all: the false switch lost nothing
    worse = switch_metrics(timeline(switches={2.0: "right"}))
    assert worse["oracle_regret"] == pytest.approx((0.3 - 0.1) / 0.3)


def test_a_transient_deficiency_owes_nothing_and_a_switch_during_it_is_false() -> None:
    metrics = switch_metrics(timeline(blocks={"front": (3.0, 3.8)}, switches={3.4: "back"}))
    assert metrics["occluded"] == 0.0 and metrics["handovers_owed"] == 0.0
    assert metrics["false_switches"] == 1.0
    kept = switch_metrics(timeline(blocks={"front": (3.0, 3.8)}))
    assert kept["occluded"] == 0.0 and kept["false_switches"] == 0.0 and kept["switches"] == 0.0
    # a shorter persistence makes the same crossing an occlusion
    assert switch_metrics(timeline(blocks={"front": (3.0, 3.8)}), SwitchParams(min_occlusion_s=0.5))["occluded"] == 1


def test_the_false_switch_window_looks_back_false_window_s() -> None:
    # Front was occluded from 3.0 s until 4.5 s; the switch away from it comes at 6.5 s.
    tl = timeline(blocks={"front": (3.0, 4.5)}, switches={6.5: "back"})
    assert switch_metrics(tl, SwitchParams(false_window_s=1.5))["false_switches"] == 1.0  # [5.0, 6.5]: clear
    assert switch_metrics(tl, SwitchParams(false_window_s=2.2))["false_switches"] == 0.0  # reaches 4.4


def test_no_switch_after_an_occlusion_charges_the_remaining_time_and_full_regret() -> None:
    metrics = switch_metrics(timeline(blocks={"front": (3.0, 10.0)}))
    assert metrics["switched"] == 0.0 and metrics["switches"] == 0.0 and metrics["handovers_made"] == 0.0
    assert metrics["switch_latency_s"] == pytest.approx(STAMPS[-1] - 3.0, abs=1e-9)
    assert metrics["oracle_regret"] == 1.0 and metrics["oracle_best_index"] == 2.0
    assert metrics["lost_fraction"] == pytest.approx(0.7) and metrics["lost_per_occluded"] == pytest.approx(1.0)
    assert metrics["oracle_agreement"] == 0.0  # the oracle always preferred back


def test_a_second_occlusion_of_the_new_main_view_owes_a_second_handover() -> None:
    tl = timeline(blocks={"front": (2.0, 10.0), "back": (6.0, 10.0)}, switches={4.0: "back", 7.0: "left"})
    metrics = switch_metrics(tl)
    assert metrics["handovers_owed"] == metrics["handovers_made"] == 2.0
    assert metrics["switch_latency_s"] == pytest.approx(2.0) and metrics["second_switch_latency_s"] == pytest.approx(1.0)
    assert metrics["false_switches"] == 0.0
    stuck = switch_metrics(timeline(blocks={"front": (2.0, 10.0), "back": (6.0, 10.0)}, switches={4.0: "back"}))
    assert stuck["handovers_owed"] == 2.0 and stuck["handovers_made"] == 1.0
    assert stuck["second_switch_latency_s"] == pytest.approx(STAMPS[-1] - 6.0)


def test_a_switch_long_after_the_occlusion_ended_is_no_handover() -> None:
    # Front occluded from 3 s to 5 s; a change at 8 s, 3 s after the end (false_window_s 2): false, not made.
    metrics = switch_metrics(timeline(blocks={"front": (3.0, 5.0)}, switches={8.0: "back"}))
    assert metrics["handovers_owed"] == 1.0 and metrics["handovers_made"] == 0.0 and metrics["switched"] == 0.0
    assert metrics["false_switches"] == 1.0
    assert metrics["lost_per_occluded"] == 1.0  # stayed on front all through the occlusion
    in_time = switch_metrics(timeline(blocks={"front": (3.0, 5.0)}, switches={6.5: "back"}))
    assert in_time["handovers_made"] == 1.0 and in_time["false_switches"] == 0.0


def test_a_late_change_answers_the_next_occlusion_and_a_false_switch_is_followed() -> None:
    # Front occluded 3-5 s and again 8-10 s; the change at 8.5 s is late for the first, a hand-over of the second.
    twice = timeline(blocks={"front": (3.0, 5.0)}, switches={8.5: "back"})
    scores = {c: np.array(v) for c, v in twice.oracle_score.items()}
    scores["front"][frame_at(8.0):frame_at(10.0)] = 0.0
    tl = SwitchTimeline(STAMPS, twice.main_camera, twice.blocked, scores, "front", CAMERAS)
    m = switch_metrics(tl)
    assert m["handovers_owed"] == 2.0 and m["handovers_made"] == 1.0 and m["false_switches"] == 0.0
    assert m["second_switch_latency_s"] == pytest.approx(0.5)
    # A false switch to back before anything happened, then back is occluded: that occlusion is owed and answered.
    follow = switch_metrics(timeline(blocks={"back": (4.0, 10.0)}, switches={2.0: "back", 5.0: "left"}))
    assert follow["false_switches"] == 1.0 and follow["handovers_owed"] == follow["handovers_made"] == 1.0
    assert follow["switch_latency_s"] == pytest.approx(1.0)


def test_views_that_all_lose_together_owe_nothing() -> None:
    # Turning in place: every view's score collapses at once; none is worse than another by the margin.
    tl = timeline(blocks={name: (3.0, 10.0) for name in CAMERAS})
    assert not deficient(tl)[:, frame_at(3.0):].any()
    metrics = switch_metrics(tl)
    assert metrics["occluded"] == 0.0 and metrics["lost_fraction"] == 0.0 and metrics["lost_per_occluded"] == 0.0


def test_a_view_that_is_poorer_but_within_the_margins_is_not_deficient() -> None:
    # front (0.2) against back (0.3): above half the best other; right (0.1) is not above half of 0.3.
    flags = deficient(timeline())
    assert not flags[CAMERAS.index("front")].any() and flags[CAMERAS.index("right")].all()
    # with scores this small, the absolute margin decides: 0.01 against 0.025 is deficient by ratio, not by 0.02
    tiny = deficient(timeline(scores={"front": 0.01, "right": 0.0, "back": 0.025, "left": 0.0}))
    assert not tiny[CAMERAS.index("front")].any()


def test_the_oracle_follower_leaves_a_deficient_view_at_once() -> None:
    tl = timeline(blocks={"front": (3.0, 10.0), "back": (6.0, 10.0)})
    follow = oracle_follow(tl.oracle_score, CAMERAS, "front")
    assert follow[:frame_at(3.0)] == ["front"] * frame_at(3.0)
    assert follow[frame_at(3.0):frame_at(6.0)] == ["back"] * (frame_at(6.0) - frame_at(3.0))
    assert follow[frame_at(6.0)] == "left"  # the best other once back is blocked (left 0.2 over front 0)


def test_inconsistent_series_are_rejected() -> None:
    tl = timeline()
    with pytest.raises(ValueError, match="entries"):
        SwitchTimeline(STAMPS, tl.main_camera[:-1], tl.blocked, tl.oracle_score, "front", CAMERAS)
    with pytest.raises(ValueError, match="among"):
        SwitchTimeline(STAMPS, tl.main_camera, tl.blocked, tl.oracle_score, "down", CAMERAS)
    with pytest.raises(ValueError, match="increasing"):
        SwitchTimeline(STAMPS[::-1], tl.main_camera, tl.blocked, tl.oracle_score, "front", CAMERAS)
    with pytest.raises(ValueError, match="lacks"):
        SwitchTimeline(STAMPS, tl.main_camera, tl.blocked, {"front": tl.oracle_score["front"]}, "front", CAMERAS)


def test_segment_agreement_reproduces_the_papers_counts() -> None:
    # 50 segments: 18 where the method's first is the reference's first, 14 its second, 18 neither.
    oracle = [("a", "b", "c", "d")] * 50
    method = [("a", "b")] * 18 + [("b", "a")] * 14 + [("c", "a")] * 9 + [("d", "c")] * 9
    result = segment_agreement(method, oracle)
    assert result == pytest.approx({"top1_agreement": 0.36, "top2_agreement": 0.64, "second_best_fraction": 0.28,
                                    "segments": 50, "top1_count": 18, "second_best_count": 14})
    assert segment_agreement([], [])["segments"] == 0 and segment_agreement([], [])["top1_agreement"] == 0.0
    with pytest.raises(ValueError, match="segments"):
        segment_agreement(method[:3], oracle)

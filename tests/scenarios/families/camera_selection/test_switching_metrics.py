"""Switching metrics on hand-made timelines whose answers are known by construction."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.scenarios.families.camera_selection.metrics import SWITCH_METRIC_NAMES, SwitchTimeline, switch_metrics
from rigbench.scenarios.families.camera_selection.metrics_select import segment_agreement

CAMERAS = ("front", "right", "back", "left")
RATE_HZ = 10.0
N = 100  # 10 s: stamps 0.0, 0.1, ..., 9.9
STAMPS = np.arange(N) / RATE_HZ


def frame_at(t_s: float) -> int:
    return int(round(t_s * RATE_HZ))


def timeline(*, switches: dict[float, str] | None = None, occluded_from_s: float | None = None,
             occluded_until_s: float = 1e9, excl_at_switch: tuple[str, ...] = ("back", "left", "right"),
             static: dict[str, np.ndarray] | None = None) -> SwitchTimeline:
    """Front is the initial main camera; `switches` maps a stamp to the camera chosen from that frame on."""
    main = ["front"] * N
    for t_s, camera in sorted((switches or {}).items()):
        main[frame_at(t_s):] = [camera] * (N - frame_at(t_s))
    dynamic = {name: np.zeros(N) for name in CAMERAS}
    if occluded_from_s is not None:
        covered = (STAMPS >= occluded_from_s - 1e-9) & (STAMPS < occluded_until_s - 1e-9)
        dynamic["front"][covered] = 0.8
    previous = ["front", *main[:-1]]
    oracle = [("back", "left", "front", "right")] * N
    excl = [tuple(c for c in oracle[k] if c != previous[k]) for k in range(N)]
    for t_s in (switches or {}):
        excl[frame_at(t_s)] = excl_at_switch
    if static is None:
        static = {name: np.full(N, 0.6) for name in CAMERAS}
    return SwitchTimeline(
        stamps_s=STAMPS, main_camera=tuple(main), blocked=np.zeros(N, bool), oracle_ranking=tuple(oracle),
        oracle_ranking_excl_main=tuple(excl), static_fraction=static, dynamic_fraction=dynamic,
        initial_main="front", cameras=CAMERAS,
    )


def test_a_switch_to_the_oracles_best_after_the_onset() -> None:
    metrics = switch_metrics(timeline(occluded_from_s=3.0, switches={4.5: "back"}))
    assert set(metrics) == SWITCH_METRIC_NAMES
    assert metrics["occluded"] == 1.0 and metrics["occlusion_onset_s"] == pytest.approx(3.0)
    assert metrics["switched"] == 1.0
    assert metrics["switch_latency_s"] == pytest.approx(1.5, abs=1e-9)
    assert metrics["chose_oracle_best"] == 1.0 and metrics["chose_oracle_top2"] == 1.0
    assert metrics["switched_to_index"] == 2.0  # back, in rig order
    assert metrics["switches"] == 1.0 and metrics["false_switches"] == 0.0
    # oracle's unexcluded best is back: agree from 4.5 s on
    assert metrics["oracle_agreement"] == pytest.approx((N - frame_at(4.5)) / N)


def test_a_switch_to_the_oracles_second_best_is_top2_only() -> None:
    metrics = switch_metrics(timeline(occluded_from_s=3.0, switches={4.0: "left"}))
    assert metrics["chose_oracle_best"] == 0.0 and metrics["chose_oracle_top2"] == 1.0
    assert metrics["switched_to_index"] == 3.0
    third = switch_metrics(timeline(occluded_from_s=3.0, switches={4.0: "right"}))
    assert third["chose_oracle_best"] == 0.0 and third["chose_oracle_top2"] == 0.0


def test_a_switch_before_any_occlusion_is_a_false_switch() -> None:
    metrics = switch_metrics(timeline(switches={2.0: "back"}))
    assert metrics["occluded"] == 0.0 and metrics["occlusion_onset_s"] == -1.0
    assert metrics["switched"] == 0.0 and metrics["switch_latency_s"] == 0.0 and metrics["switched_to_index"] == -1.0
    assert metrics["false_switches"] == 1.0 and metrics["switches"] == 1.0


def test_an_early_switch_is_false_and_the_switch_is_the_first_change_after_onset() -> None:
    # front -> back at 1 s (nothing covers front: false), back -> front at 2 s (back never covered: false),
    # front -> left at 5 s, 2 s after front was covered: the switch, and not false.
    metrics = switch_metrics(timeline(occluded_from_s=3.0, switches={1.0: "back", 2.0: "front", 5.0: "left"}))
    assert metrics["switches"] == 3.0 and metrics["false_switches"] == 2.0
    assert metrics["switch_latency_s"] == pytest.approx(2.0, abs=1e-9) and metrics["switched_to_index"] == 3.0


def test_the_false_switch_window_looks_back_false_window_s() -> None:
    # Front was covered from 3.0 s until 3.5 s; the switch away from it comes at 6.0 s.
    tl = timeline(occluded_from_s=3.0, occluded_until_s=3.5, switches={6.0: "back"})
    assert switch_metrics(tl, false_window_s=2.0)["false_switches"] == 1.0  # [4.0, 6.0]: clear all along
    assert switch_metrics(tl, false_window_s=2.6)["false_switches"] == 0.0  # [3.4, 6.0]: covered at 3.4
    assert switch_metrics(tl)["switch_latency_s"] == pytest.approx(3.0, abs=1e-9)  # still the first change


def test_no_switch_after_an_occlusion_charges_the_remaining_time() -> None:
    metrics = switch_metrics(timeline(occluded_from_s=3.0))
    assert metrics["switched"] == 0.0 and metrics["switches"] == 0.0
    assert metrics["switch_latency_s"] == pytest.approx(STAMPS[-1] - 3.0, abs=1e-9)  # 6.9 s
    assert metrics["chose_oracle_best"] == 0.0 and metrics["chose_oracle_top2"] == 0.0
    assert metrics["oracle_agreement"] == 0.0  # the oracle always preferred back


def test_lost_fraction_counts_frames_without_the_usable_view_that_existed() -> None:
    static = {name: np.full(N, 0.6) for name in CAMERAS}
    static["front"][10:30] = 0.1  # 20 frames lost on the main view while others see 0.6
    static["front"][50:60] = 0.1
    for name in ("right", "back", "left"):
        static[name][50:60] = 0.2  # 10 frames where no view is usable: not lost by the method's fault
    metrics = switch_metrics(timeline(static=static))
    assert metrics["lost_fraction"] == pytest.approx(20 / N)
    assert switch_metrics(timeline(static=static), lost_static_fraction=0.05)["lost_fraction"] == 0.0


def test_inconsistent_series_are_rejected() -> None:
    tl = timeline()
    with pytest.raises(ValueError, match="entries"):
        SwitchTimeline(STAMPS, tl.main_camera[:-1], tl.blocked, tl.oracle_ranking, tl.oracle_ranking_excl_main,
                       tl.static_fraction, tl.dynamic_fraction, "front", CAMERAS)
    with pytest.raises(ValueError, match="among"):
        SwitchTimeline(STAMPS, tl.main_camera, tl.blocked, tl.oracle_ranking, tl.oracle_ranking_excl_main,
                       tl.static_fraction, tl.dynamic_fraction, "down", CAMERAS)
    with pytest.raises(ValueError, match="increasing"):
        SwitchTimeline(STAMPS[::-1], tl.main_camera, tl.blocked, tl.oracle_ranking, tl.oracle_ranking_excl_main,
                       tl.static_fraction, tl.dynamic_fraction, "front", CAMERAS)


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

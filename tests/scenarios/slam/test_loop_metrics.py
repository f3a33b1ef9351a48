"""Loop-closure precision and recall on planted revisits, and Table I's checkpoint errors on a known offset."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.slam.types import LoopClosure, SlamInputError
from rigbench.algorithms.types import Pose2D
from rigbench.scenarios.families.slam.loop_metrics import (checkpoint_errors, checkpoint_indices,
                                                           checkpoint_metric_values, closures_correct,
                                                           loop_closure_scores, loop_metric_values, revisit_events,
                                                           revisiting_vertices)
from rigbench.scenarios.families.slam.scorer import _BackendTrack

STEP_M = 0.15  # keyframe spacing of the planted passes


def _line(x0_m: float, x1_m: float, y_m: float, theta_rad: float, n: int) -> np.ndarray:
    return np.column_stack([np.linspace(x0_m, x1_m, n), np.full(n, y_m), np.full(n, theta_rad)])


# Pass A: y = 0 eastwards, vertices 0-40. Away B1 (41-60). Pass C: y = 0 westwards over A, 61-101 (180 deg).
# Away B2 (102-121). Pass D: y = 0.3 eastwards, heading 0.2 rad, 122-162 (0 deg over A, 180 deg over C).
PASSES = np.vstack([
    _line(0.0, 6.0, 0.0, 0.0, 41),
    _line(0.0, 20 * STEP_M, 5.0, 0.0, 20),
    _line(6.0, 0.0, 0.0, math.pi, 41),
    _line(0.0, 20 * STEP_M, 10.0, 0.0, 20),
    _line(0.0, 6.0, 0.3, 0.2, 41),
])
C0, D0 = 61, 122


def test_the_planted_revisits_are_found_as_two_events() -> None:
    revisiting = revisiting_vertices(PASSES)
    expected = np.zeros(len(PASSES), bool)
    expected[C0:C0 + 41] = expected[D0:D0 + 41] = True
    np.testing.assert_array_equal(revisiting, expected)
    assert revisit_events(revisiting) == [(C0, C0 + 40), (D0, D0 + 40)]


def test_a_right_angle_crossing_is_no_revisit_but_a_45_degree_one_is_a_limit() -> None:
    crossing = np.vstack([_line(0.0, 6.0, 0.0, 0.0, 41), _line(3.0, 3.0, -1.0, math.pi / 2, 1),
                          np.array([[3.0, 0.0, math.pi / 2]]), np.array([[3.0, 0.0, math.radians(44.0)]])])
    # Vertex 41 is far, 42 crosses at 90 deg, 43 passes at 44 deg: only the last is a revisit.
    np.testing.assert_array_equal(np.flatnonzero(revisiting_vertices(crossing)), [43])


def test_min_gap_decides_how_far_back_a_revisit_looks() -> None:
    parked = np.zeros((12, 3))  # a robot standing still: every vertex at one pose
    np.testing.assert_array_equal(np.flatnonzero(revisiting_vertices(parked, min_gap=7)), np.arange(7, 12))
    assert not revisiting_vertices(parked, min_gap=12).any()


def test_a_closure_is_correct_when_place_and_diagonal_agree() -> None:
    k = 20
    closures = [(C0 + k, 40 - k, 180),  # the same point of A passed the other way
                (C0 + k, 40 - k, 0),  # right place, wrong diagonal
                (C0 + k, 5, 180),  # right diagonal, 5.25 m away
                (D0 + k, k, 0)]  # 0.3 m off the line, 0.2 rad: within both tolerances
    np.testing.assert_array_equal(closures_correct(PASSES, closures), [True, False, False, True])
    assert not closures_correct(PASSES, [(D0 + k, k, 0)], radius_m=0.25).any()


def test_precision_and_recall_count_vertices_within_three_and_events() -> None:
    closures = [(C0 + 20, 20, 180), (C0 + 20, 20, 0), (C0, 5, 180)]
    scores = loop_closure_scores(PASSES, closures)
    assert (scores.closures_accepted, scores.closures_correct) == (3, 1)
    assert scores.precision == pytest.approx(1 / 3, rel=1e-12)
    # The correct closure at C0 + 20 covers C0 + 17 ... C0 + 23: 7 of the 82 revisiting vertices; event C only.
    assert scores.revisit_vertices == 82
    assert scores.vertex_recall == pytest.approx(7 / 82, rel=1e-12)
    assert (scores.revisit_events, scores.events_detected, scores.event_recall) == (2, 1, 0.5)
    # At the start of pass C the window reaches back into B1, which does not revisit: 4 vertices, not 7.
    edge = loop_closure_scores(PASSES, [(C0, 40, 180)])
    assert edge.vertex_recall == pytest.approx(4 / 82, rel=1e-12)


def test_no_closure_leaves_precision_undefined_and_recall_zero() -> None:
    scores = loop_closure_scores(PASSES, [])
    assert math.isnan(scores.precision) and scores.closures_accepted == 0
    assert (scores.vertex_recall, scores.event_recall) == (0.0, 0.0)
    straight = loop_closure_scores(_line(0.0, 6.0, 0.0, 0.0, 41), [])
    assert math.isnan(straight.vertex_recall) and math.isnan(straight.event_recall)
    assert math.isnan(loop_metric_values(scores)["lc_precision"])
    assert loop_metric_values(scores, "front")["loop_closures_front"] == 0.0


def test_the_flat_metrics_name_the_back_end() -> None:
    scores = loop_closure_scores(PASSES, [(C0 + 20, 20, 180)])
    assert loop_metric_values(scores) == {"loop_closures": 1.0, "lc_precision": 1.0, "lc_recall": 0.5,
                                          "lc_vertex_recall": 7 / 82, "true_revisit_events": 2.0}
    assert set(loop_metric_values(scores, "front_back")) == {
        "loop_closures_front_back", "lc_precision_front_back", "lc_recall_front_back", "lc_vertex_recall_front_back",
        "true_revisit_events_front_back"}


@pytest.mark.parametrize("closure", [(5, 5, 0), (3, 9, 0), (200, 3, 0), (9, 3, 90), (9, -1, 0)])
def test_a_malformed_closure_says_what_a_closure_is(closure: tuple[int, int, int]) -> None:
    with pytest.raises(SlamInputError, match="0 <= previous < current"):
        loop_closure_scores(PASSES, [closure])


def _clusters() -> np.ndarray:
    """8 clusters of 10 vertices, 5 m apart, each within 0.2 m: farthest-point sampling takes one from each."""
    rng = np.random.default_rng(1)
    centres = np.array([[x, y] for x in (0.0, 5.0, 10.0, 15.0) for y in (0.0, 5.0)])
    xy = np.repeat(centres, 10, axis=0) + rng.uniform(-0.1, 0.1, (80, 2))
    return np.column_stack([xy, rng.uniform(-math.pi, math.pi, 80)])


def test_checkpoints_spread_over_the_room_and_repeat_with_the_seed() -> None:
    truth = _clusters()
    picked = checkpoint_indices(truth[:, :2], rng=np.random.default_rng(7))
    assert sorted(i // 10 for i in picked) == list(range(8))  # one vertex in every cluster
    assert picked == checkpoint_indices(truth[:, :2], rng=np.random.default_rng(7))
    assert picked != checkpoint_indices(truth[:, :2], rng=np.random.default_rng(8))


def test_checkpoint_errors_are_the_planted_offset_in_the_world_frame() -> None:
    truth = _clusters()
    T_world_map = Pose2D(2.0, -1.0, 0.7)
    c, s = math.cos(0.7), math.sin(0.7)
    # The estimate is 3 cm east and 4 cm north of the truth in the world, stated in the map frame.
    est_world = truth[:, :2] + [0.03, 0.04]
    est_map_xy = (est_world - [2.0, -1.0]) @ np.array([[c, -s], [s, c]])
    est_map = np.column_stack([est_map_xy, truth[:, 2] - 0.7])
    errors = checkpoint_errors(truth, est_map, T_world_map, rng=np.random.default_rng(0))
    np.testing.assert_allclose(errors.errors_cm, 5.0, atol=1e-9)
    assert errors.mean_cm == pytest.approx(5.0, abs=1e-9) and errors.max_cm == pytest.approx(5.0, abs=1e-9)
    assert checkpoint_metric_values(errors) == {"checkpoint_mean_cm": errors.mean_cm,
                                                "checkpoint_max_cm": errors.max_cm}
    # The map frame taken as the world (T_world_map forgotten) is metres off.
    assert checkpoint_errors(truth, est_map, np.eye(3), rng=np.random.default_rng(0)).mean_cm > 100.0


def test_checkpoint_errors_reject_mismatched_or_too_few_vertices() -> None:
    truth = _clusters()
    with pytest.raises(SlamInputError, match="one pose per vertex"):
        checkpoint_errors(truth, truth[:-1], np.eye(3), rng=np.random.default_rng(0))
    with pytest.raises(SlamInputError, match="N >= 8"):
        checkpoint_errors(truth[:5], truth[:5], np.eye(3), rng=np.random.default_rng(0))
    with pytest.raises(SlamInputError, match=r"\(N, 3\)"):
        loop_closure_scores(truth[:, :2], [])


def test_the_scorer_counts_which_refused_closures_were_true_revisits() -> None:
    # Three vertices: 2 revisits 0 (same place, same heading); 2 against 1 is 3 m away. The back end refused both:
    # the scorer says one of the two was a true revisit (what the verification cost).
    track = _BackendTrack()
    track.stamps_s = [0.0, 1.0, 2.0]
    track.true_xytheta = [(0.0, 0.0, 0.0), (3.0, 0.0, 0.0), (0.1, 0.0, 0.05)]
    track.poses = np.zeros((3, 3))
    same, elsewhere = (LoopClosure(2, k, Pose2D(0.0, 0.0, 0.0), 0, 1.0, "appearance") for k in (0, 1))
    track.rejected = [same, elsewhere]
    assert track.rejected_true() == 1
    track.rejected = []
    assert track.rejected_true() == 0

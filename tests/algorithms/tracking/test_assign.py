"""Gating, optimal assignment, the crossing test and the life cycle in frames."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.algorithms.tracking.assign import (AssociationError, AssociationParams, Lifecycle, Outcome,
                                                 TrackCounts, advance, associate, crossing_blobs, gated_distances)

PARAMS = AssociationParams()


def test_gate_chi2_is_the_two_dof_quantile() -> None:
    # chi2_2 quantile p has the closed form -2 ln(1 - p)
    assert PARAMS.gate_chi2 == pytest.approx(-2.0 * np.log(1.0 - 0.99))


def test_mahalanobis_distances_and_the_gate() -> None:
    track_xy = np.array([[0.0, 10.0]])
    P = np.array([[[0.04, 0.0], [0.0, 0.16]]])  # 0.2 m across, 0.4 m in depth
    blobs = np.array([[0.6, 10.0], [0.0, 11.2], [0.0, 10.3], [1.0, 12.0]])
    R = np.zeros((4, 2, 2))  # exact blobs: S = P
    d2, inside = gated_distances(track_xy, P, blobs, R, PARAMS)
    np.testing.assert_allclose(d2[0], [0.36 / 0.04, 1.44 / 0.16, 0.09 / 0.16, 1.0 / 0.04 + 4.0 / 0.16])
    # 9 and 9 are inside chi2 = 9.21; 0.56 inside; the last is 2.2 m away and 50 sigma: outside
    assert inside[0].tolist() == [True, True, True, False]


def test_the_metric_floor_opens_a_tight_gate() -> None:
    tight = np.array([[[1e-4, 0.0], [0.0, 1e-4]]])  # 1 cm: any jump of a limb would fall outside
    d2, inside = gated_distances([[0.0, 10.0]], tight, [[0.4, 10.0], [0.6, 10.0]], np.zeros((2, 2, 2)), PARAMS)
    assert d2[0, 0] > PARAMS.gate_chi2
    assert inside[0].tolist() == [True, False]  # 0.4 m is within min_gate_m = 0.5 m, 0.6 m is not


def test_assignment_is_optimal_not_greedy() -> None:
    # greedy would take (0, 0) at cost 1 and leave track 1 with blob 1 at 10: total 11; the optimum is 2 + 2
    d2 = np.array([[1.0, 2.0], [2.0, 10.0]])
    result = associate(d2, np.ones_like(d2, bool))
    assert sorted(result.matches) == [(0, 1), (1, 0)]
    assert result.unmatched_tracks == () and result.unmatched_blobs == ()


def test_pairs_outside_the_gate_are_never_matched() -> None:
    d2 = np.array([[1.0, 50.0], [50.0, 60.0]])
    inside = np.array([[True, False], [False, False]])
    result = associate(d2, inside)
    assert result.matches == ((0, 0),)
    assert result.unmatched_tracks == (1,) and result.unmatched_blobs == (1,)
    empty = associate(np.zeros((0, 3)), np.zeros((0, 3), bool))
    assert empty.matches == () and empty.unmatched_blobs == (0, 1, 2)


def test_a_blob_holding_two_predicted_boxes_is_a_crossing() -> None:
    tracks = np.array([[100.0, 50.0, 20.0, 60.0], [112.0, 45.0, 18.0, 55.0], [300.0, 50.0, 20.0, 60.0]])
    blobs = np.array([[98.0, 44.0, 34.0, 68.0], [295.0, 48.0, 25.0, 62.0]])
    assert crossing_blobs(tracks, blobs, PARAMS.crossing_cover) == {0: (0, 1)}
    # half of track 1's box outside the merged blob: not inside by more than half, no crossing
    shifted = tracks.copy()
    shifted[1, 0] = 123.0
    assert crossing_blobs(shifted, blobs, PARAMS.crossing_cover) == {}


def test_life_cycle_in_frames_at_30_fps() -> None:
    lifecycle = Lifecycle.at_rate(PARAMS, 30.0)
    assert (lifecycle.birth_hits, lifecycle.death_misses) == (6, 30)
    counts: TrackCounts | None = TrackCounts()
    for _ in range(4):
        counts = advance(counts, Outcome.MATCHED, lifecycle)
        assert counts is not None and not counts.confirmed
    counts = advance(counts, Outcome.MATCHED, lifecycle)  # the sixth hit
    assert counts is not None and counts.confirmed
    for _ in range(100):  # a crossing, however long, ends no confirmed track
        counts = advance(counts, Outcome.OCCLUDED, lifecycle)
    assert counts is not None and counts.misses == 0
    for _ in range(29):
        counts = advance(counts, Outcome.MISSED, lifecycle)
        assert counts is not None
    assert advance(counts, Outcome.MISSED, lifecycle) is None  # the 30th miss


def test_a_tentative_track_ends_at_its_first_miss() -> None:
    lifecycle = Lifecycle.at_rate(PARAMS, 30.0)
    assert advance(TrackCounts(hits=3), Outcome.MISSED, lifecycle) is None
    assert advance(TrackCounts(hits=3), Outcome.OCCLUDED, lifecycle) is None


def test_bad_inputs_and_parameters_are_refused() -> None:
    with pytest.raises(AssociationError, match=r"track_xy_m must be \(N, 2\)"):
        gated_distances(np.zeros((2, 3)), np.zeros((2, 2, 2)), np.zeros((1, 2)), np.zeros((1, 2, 2)), PARAMS)
    with pytest.raises(AssociationError, match="2 track positions with 1 covariances"):
        gated_distances(np.zeros((2, 2)), np.zeros((1, 2, 2)), np.zeros((1, 2)), np.zeros((1, 2, 2)), PARAMS)
    with pytest.raises(AssociationError, match="gate_probability"):
        AssociationParams(gate_probability=1.0)
    with pytest.raises(AssociationError, match="death_s"):
        AssociationParams(death_s=0.0)

"""Eq. 1 and 2 of paper 003 (rigbench.algorithms.recognition.knn): hand-computed distances, planted neighbours, and
the likelihoods' order and normalisation."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.algorithms.recognition.knn import DEFAULT_FLOOR, chi2_distances, d_max_of, knn, view_likelihoods
from rigbench.algorithms.recognition.types import VFH_BINS


def histograms(seed: int, m: int, empty_share: float = 0.5) -> np.ndarray:
    """m VFH-sized histograms with about empty_share of their bins empty, as a VFH's are."""
    rng = np.random.default_rng(seed)
    h = rng.gamma(0.7, 2.0, size=(m, VFH_BINS))
    h[rng.random((m, VFH_BINS)) < empty_share] = 0.0
    return h


def loop_distance(obs: np.ndarray, view: np.ndarray) -> float:
    """Eq. 1 bin by bin, with the documented guard for empty observation bins."""
    total = 0.0
    for o, s in zip(obs, view):
        total += (o - s) ** 2 / o if o > 0 else s
    return total


def test_distance_worked_by_hand():
    obs = np.array([2.0, 0.0, 1.0, 4.0])
    views = np.array([[1.0, 3.0, 1.0, 4.0],   # (2-1)^2/2 + 3 (empty bin) + 0 + 0
                      [2.0, 0.0, 1.0, 4.0],   # itself
                      [0.0, 0.0, 0.0, 0.0]])  # 2 + 0 + 1 + 4: every filled bin costs H_O
    np.testing.assert_allclose(chi2_distances(obs, views), [3.5, 0.0, 7.0])


def test_distance_to_itself_is_zero_and_the_rest_match_the_loop():
    database = histograms(seed=0, m=40)
    for i in (0, 17, 39):
        distances = chi2_distances(database[i], database)
        assert distances[i] == 0.0
        assert (np.delete(distances, i) > 0).all()
        np.testing.assert_allclose(distances, [loop_distance(database[i], s) for s in database], rtol=1e-12)


def test_empty_bins_give_finite_distances():
    obs = np.zeros(VFH_BINS)
    obs[5] = 100.0  # an observation with all its mass in one bin
    database = histograms(seed=1, m=10, empty_share=0.0)  # views with mass everywhere
    with np.errstate(all="raise"):  # no division by zero anywhere
        distances = chi2_distances(obs, database)
    assert np.isfinite(distances).all()
    expected = (database[:, 5] - 100.0) ** 2 / 100.0 + np.delete(database, 5, axis=1).sum(axis=1)
    np.testing.assert_allclose(distances, expected, rtol=1e-12)
    assert chi2_distances(np.zeros(VFH_BINS), np.zeros((1, VFH_BINS)))[0] == 0.0  # both empty everywhere


def test_knn_returns_the_planted_nearest_sorted():
    database = histograms(seed=2, m=200)
    planted = 137
    obs = database[planted] * np.random.default_rng(3).uniform(0.97, 1.03, VFH_BINS)  # a noisy re-observation
    indices, distances = knn(obs, database, k=5)
    assert indices[0] == planted
    assert np.all(np.diff(distances) >= 0)
    all_distances = chi2_distances(obs, database)
    np.testing.assert_array_equal(distances, all_distances[indices])
    assert distances[-1] <= np.sort(all_distances)[4]  # nothing nearer was left out
    assert knn(obs, database, k=1).indices.tolist() == [planted]


def test_ties_keep_the_database_order():
    database = histograms(seed=4, m=6)
    database[[1, 4]] = database[3]  # rows 1, 3, 4 equal: equally distant from anything
    obs = database[3] + 0.5
    indices, distances = knn(obs, database, k=3)
    assert indices.tolist() == [1, 3, 4]
    assert distances[0] == distances[1] == distances[2]


@pytest.mark.parametrize("k", [0, -1, 7])
def test_knn_rejects_k_outside_the_database(k):
    with pytest.raises(ValueError, match="k must"):
        knn(np.ones(VFH_BINS), np.ones((6, VFH_BINS)), k)


def test_bad_histograms_raise():
    with pytest.raises(ValueError, match=r"\(M, B\)"):
        chi2_distances(np.ones(308), np.ones((3, 307)))
    with pytest.raises(ValueError, match="non-negative"):
        chi2_distances(-np.ones(308), np.ones((3, 308)))
    with pytest.raises(ValueError, match="finite"):
        chi2_distances(np.ones(308), np.full((3, 308), np.nan))


def test_likelihoods_worked_by_hand():
    d_max = 10.0
    weights = np.array([1.0, 0.5, DEFAULT_FLOOR, DEFAULT_FLOOR])  # d = 0, d_max / 2, d_max, beyond d_max
    np.testing.assert_allclose(view_likelihoods([0.0, 5.0, 10.0, 25.0], d_max), weights / weights.sum())
    np.testing.assert_allclose(view_likelihoods([5.0, 5.0], d_max, floor=0.2), [0.5, 0.5])


def test_a_closer_histogram_gets_a_higher_likelihood_and_they_sum_to_one():
    database = histograms(seed=5, m=60)
    obs = database[10] * np.random.default_rng(6).uniform(0.9, 1.1, VFH_BINS)
    d_max = d_max_of(database)
    indices, distances = knn(obs, database, k=8)
    probabilities = view_likelihoods(distances, d_max)
    assert probabilities.sum() == pytest.approx(1.0, abs=1e-12)
    assert (probabilities > 0).all()
    assert np.all(np.diff(probabilities) <= 0)  # nearest first, so likelihoods fall
    assert probabilities[0] > probabilities[-1]
    assert indices[0] == 10


def test_likelihood_arguments_are_checked():
    for bad in ([], [-1.0, 2.0], [np.nan]):
        with pytest.raises(ValueError, match="distances"):
            view_likelihoods(bad, 1.0)
    for d_max in (0.0, -1.0, np.inf):
        with pytest.raises(ValueError, match="d_max"):
            view_likelihoods([1.0], d_max)
    for floor in (0.0, 1.5):
        with pytest.raises(ValueError, match="floor"):
            view_likelihoods([1.0], 2.0, floor=floor)


def test_d_max_takes_the_larger_of_the_two_orders():
    """Eq. 1 is not symmetric: d(a, b) = (1-3)^2/1 + (1-0)^2/1 = 5, d(b, a) = (3-1)^2/3 + 1 = 7/3."""
    a, b = [1.0, 1.0], [3.0, 0.0]
    assert chi2_distances(a, [b])[0] == pytest.approx(5.0)
    assert chi2_distances(b, [a])[0] == pytest.approx(7 / 3)
    assert d_max_of([a, b]) == pytest.approx(5.0)
    assert d_max_of([b, a]) == pytest.approx(5.0)


def test_d_max_equals_the_brute_force_maximum():
    database = histograms(seed=7, m=120)
    brute = max(np.delete(chi2_distances(database[i], database), i).max() for i in range(len(database)))
    assert d_max_of(database) == pytest.approx(brute, rel=1e-9)
    assert d_max_of(np.repeat(database[:1], 3, axis=0)) == pytest.approx(0.0, abs=1e-9)  # identical views


def test_d_max_needs_two_views():
    with pytest.raises(ValueError, match="2 views"):
        d_max_of(np.ones((1, VFH_BINS)))

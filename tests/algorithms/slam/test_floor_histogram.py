"""The histogram floor model (algorithms/slam/floor_histogram.py): it starts as the first frame's Gaussians exactly,
learns a colour it is trained on, forgets one it no longer sees (the start-up Gaussians too, and then drops them),
and classifies a floor frame like the mixture does."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from rigbench.algorithms.slam.floor_histogram import (
    MIN_LLR,
    UNIFORM_LOG_DENSITY,
    HistogramFloorModel,
    colour_bins,
    histogram_starting_at,
    update_histogram,
)
from rigbench.algorithms.slam.free_space import FloorModel, FreeSpaceClassifier, FreeSpaceParams
from rigbench.algorithms.slam.types import SlamInputError
from tests.algorithms.slam.test_free_space import NEAR_OBSTACLE_XY, PLAIN, floor_image, homography, obstacle_masks
from tests.algorithms.slam.test_floor_calibration import intrinsics

TILE = np.array([[196.0, 188.0, 172.0]])


def _gaussian(sigma: float = 6.0) -> FloorModel:
    return FloorModel(TILE.copy(), (sigma**2 * np.eye(3))[None], np.array([9.0]))


def test_it_starts_as_the_gaussians() -> None:
    gaussian = _gaussian()
    hist = histogram_starting_at(gaussian, 9.0)
    assert hist.masses[0] == pytest.approx(9.0)
    colours = TILE + np.array([[0.0, 0.0, 0.0], [3.0, -2.0, 1.0], [7.0, 4.0, -5.0]])
    np.testing.assert_allclose(hist.log_likelihood(colours), gaussian.log_likelihood(colours), atol=1e-5)
    assert gaussian.peak_log_density == pytest.approx(float(gaussian.log_likelihood(TILE)[0]), abs=1e-5)
    assert float(hist.log_likelihood(np.array([[45, 45, 50]]))[0]) == pytest.approx(UNIFORM_LOG_DENSITY - MIN_LLR)


def test_it_learns_a_colour_and_forgets_one() -> None:
    rug = np.array([[150, 105, 85]] * 500)
    hist = histogram_starting_at(_gaussian(), 99.0)
    assert hist.log_likelihood(rug[:1])[0] < UNIFORM_LOG_DENSITY  # obstacle at first
    for _ in range(50):
        hist = update_histogram(hist, rug, decay=0.99, min_training_cells=100)
    assert hist.log_likelihood(rug[:1])[0] > UNIFORM_LOG_DENSITY + 3.0
    assert hist.log_likelihood(TILE)[0] > UNIFORM_LOG_DENSITY + 3.0  # the start-up Gaussians, decayed
    assert hist.masses[0] == pytest.approx(99.0 * 0.99**50 + sum(0.99**k for k in range(50)))
    # The Gaussians go once their share times their peak density is under the uniform density, not before
    updates = 50
    while hist.start is not None:
        share = hist.start_mass / hist.masses[0]
        assert math.log(share) + _gaussian().peak_log_density > UNIFORM_LOG_DENSITY - math.log(1 / 0.99) - 1e-9
        hist = update_histogram(hist, rug, decay=0.99, min_training_cells=100)
        updates += 1
    assert hist.start_mass == 0.0 and 500 < updates < 2000
    assert hist.log_likelihood(TILE)[0] == pytest.approx(UNIFORM_LOG_DENSITY - MIN_LLR)  # the tile, never trained
    tile = np.repeat(TILE, 500, axis=0)
    for _ in range(1500):  # the rug's mass of about 100 must decay below a bin's share of the uniform density
        hist = update_histogram(hist, tile, decay=0.99, min_training_cells=100)
    assert hist.log_likelihood(rug[:1])[0] < UNIFORM_LOG_DENSITY  # obstacle again
    assert update_histogram(hist, tile[:99], 0.99, 100) is hist  # too few colours: no update


def test_bins_and_bad_counts() -> None:
    assert colour_bins(np.array([[0, 0, 0], [255, 255, 255], [8, 0, 0]])).tolist() == [0, 32**3 - 1, 32**2]
    with pytest.raises(SlamInputError):
        HistogramFloorModel(np.zeros(32**3))
    with pytest.raises(SlamInputError, match="start-up"):
        HistogramFloorModel(np.ones(32**3), None, 5.0)
    with pytest.raises(SlamInputError, match="floor_model"):
        replace(FreeSpaceParams(), floor_model="kde")


def test_a_floor_frame_with_the_histogram_model() -> None:
    """The first frame (the model is the learning region's Gaussians): the planted blue patch is obstacle,
    the floor around it floor, as with the mixture (test_free_space.py)."""
    params = replace(FreeSpaceParams.for_preset("near"), **PLAIN, floor_model="histogram")
    classifier = FreeSpaceClassifier(homography("near"), intrinsics(), params)
    llr = classifier.classify(floor_image("near", obstacle=NEAR_OBSTACLE_XY)).llr
    inside, outside = obstacle_masks(classifier.geometry, NEAR_OBSTACLE_XY)
    seen = np.isfinite(llr)
    assert isinstance(classifier.model, HistogramFloorModel)
    assert np.mean(llr[inside & seen] < 0) >= 0.95
    assert np.mean(llr[outside & seen] > 0) >= 0.95
    assert math.isfinite(float(np.nanmin(llr)))

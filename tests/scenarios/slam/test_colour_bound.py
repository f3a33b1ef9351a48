"""The colour oracles (scenarios/families/slam/colour_bound.py): colours that do not overlap are told apart, colours
that are the same are not, and a run with segmentation reports both oracles for every floor camera."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.scenarios.families.slam.colour_bound import ColourSamples, colour_bound
from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run


def _samples(obstacle_mean: tuple[int, int, int], n: int = 4000) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(0)
    floor = rng.normal((190, 180, 160), 6.0, (n, 3))
    obstacle = rng.normal(obstacle_mean, 6.0, (n // 4, 3))
    rgb = np.clip(np.round(np.vstack([floor, obstacle])), 0, 255).astype(np.uint8)
    is_obstacle = np.r_[np.zeros(n, bool), np.ones(n // 4, bool)]
    return rgb, is_obstacle, np.arange(len(rgb)) % 2 == 1


def test_distinct_colours_are_told_apart() -> None:
    bound = colour_bound(*_samples((45, 45, 50)), n_gaussians=3, min_variance=4.0, random_state=0)
    assert bound.gmm_obstacle_as_floor == 0.0 and bound.hist_obstacle_as_floor == 0.0
    assert bound.gmm_floor_as_obstacle < 0.01 and bound.hist_floor_as_obstacle < 0.05


def test_the_floors_own_colour_is_floor() -> None:
    bound = colour_bound(*_samples((190, 180, 160)), n_gaussians=3, min_variance=4.0, random_state=0)
    assert bound.gmm_obstacle_as_floor > 0.95 and bound.hist_obstacle_as_floor > 0.9


def test_too_few_obstacle_pixels_give_no_bound() -> None:
    rgb, is_obstacle, test = _samples((45, 45, 50))
    assert colour_bound(rgb, np.zeros_like(is_obstacle), test, 3, 4.0, 0) is None


def test_a_method_that_returns_the_truth_scores_perfectly() -> None:
    """ColourSamples on frames of 200 pixels (geom 0 the floor, 1 an obstacle, -1 nothing): a local map whose llr
    is the truth scores no error, and one that calls everything floor calls every obstacle pixel floor."""
    rng = np.random.default_rng(1)
    pixels = np.arange(200)
    for llr_of, expected in ((lambda seg: np.where(seg == 0, 5.0, -5.0), 0.0), (lambda seg: np.full(200, 5.0), 1.0)):
        samples = ColourSamples(pixels, pixels, np.array([True, False]), np.array([False, True]))
        for _ in range(40):
            seg = rng.choice([0, 0, 0, 1, -1], 200).astype(np.int32)
            image = np.where((seg == 1)[:, None], (45, 45, 50), (190, 180, 160)) + rng.normal(0, 4, (200, 3))
            samples.add(np.clip(image, 0, 255).astype(np.uint8).reshape(10, 20, 3), seg.reshape(10, 20),
                        llr_of(seg).astype(np.float32))
        bound = samples.bound(3, 4.0, 0)
        assert bound.method_obstacle_as_floor == expected and bound.method_floor_as_obstacle == 0.0
        assert bound.gmm_obstacle_as_floor == 0.0


@pytest.mark.slow
def test_a_run_with_segmentation_reports_the_oracles_per_floor_camera() -> None:
    """The first 8 s of the drive: the far camera sees the desks ahead; the near one sees floor only (0.2 - 1.1 m
    ahead, 1.3 m from most obstacles), so it has no obstacle pixels and no bound."""
    result = run(load("slam/floor_angles", ["duration_s=8", "sensors.segmentation=true"]))
    assert result.error is None, result.traceback
    for model in ("gmm", "hist", "method"):
        for rate in ("obstacle_as_floor", "floor_as_obstacle"):
            assert 0.0 <= result.metrics[f"colour_{model}_{rate}_far"] <= 1.0
    assert not any(k.startswith("colour_") and k.endswith("_near") for k in result.metrics)
    plain = run(load("slam/floor_angles", ["duration_s=8"]))
    assert not any(k.startswith("colour_") for k in plain.metrics)

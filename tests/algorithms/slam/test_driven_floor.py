"""Driven-over floor samples (algorithms/slam/driven_floor.py): a colour is released once the whole body has passed
over its floor point along a swept chord, and within MAX_AGE_S of its capture, never otherwise; and a classifier trained on them learns a floor colour
that the paper's confident-cell update never learns."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from rigbench.algorithms.slam.driven_floor import COVER_MARGIN_M, MAX_AGE_S, BodyRect, DrivenFloorSamples
from rigbench.algorithms.slam.free_space import FreeSpaceClassifier, FreeSpaceParams
from rigbench.algorithms.slam.types import SlamInputError
from rigbench.algorithms.types import Pose2D
from tests.algorithms.slam.test_free_space import PLAIN, floor_image, homography, obstacle_masks
from tests.algorithms.slam.test_floor_calibration import analytic_homography, draw_floor, intrinsics

BODY = BodyRect(front_m=0.1975, rear_m=0.2875, half_width_m=0.1905)  # the Pioneer 3-DX's (sim/robot_spec.py)
COLOUR = np.array([[11, 22, 33]], np.uint8)
STEP_S = 0.02  # the stamps between the poses of drive(): 1 cm steps at 0.5 m/s


def drive(samples: DrivenFloorSamples, poses, start_s: float = 0.0) -> list[np.ndarray]:
    return [samples.release(p, start_s + (k + 1) * STEP_S) for k, p in enumerate(poses)]


def test_a_colour_is_released_once_the_body_has_passed_over_its_point() -> None:
    samples = DrivenFloorSamples(BODY)
    samples.release((0.0, 0.0, 0.0), 0.0)
    samples.add((0.0, 0.0, 0.0), 0.0, np.array([[0.5, 0.05]]), COLOUR)
    xs = np.arange(0.01, 1.2, 0.01)
    released = drive(samples, [(x, 0.0, 0.0) for x in xs])
    first = next(i for i, r in enumerate(released) if len(r))
    # behind the rear edge (less the margin) from robot x = 0.5 + 0.2875 - 0.02 on
    assert xs[first] == pytest.approx(0.5 + BODY.rear_m - COVER_MARGIN_M, abs=0.011)
    assert np.array_equal(released[first], COLOUR)
    assert sum(len(r) for r in released) == 1 and len(samples) == 0


def test_a_point_reached_around_its_chord_is_dropped() -> None:
    """Odometry that puts the body past the point without sweeping the floor between (a detour): nothing is
    released, and the sample is gone."""
    samples = DrivenFloorSamples(BODY)
    samples.release((0.0, 0.0, 0.0), 0.0)
    samples.add((0.0, 0.0, 0.0), 0.0, np.array([[0.5, 0.0]]), COLOUR)
    detour = [(0.0, y, 0.0) for y in np.arange(0.01, 0.5, 0.01)] + [(x, 0.5, 0.0) for x in np.arange(0.0, 1.0, 0.01)]
    detour += [(1.0, y, 0.0) for y in np.arange(0.5, -0.01, -0.01)]
    assert sum(len(r) for r in drive(samples, detour)) == 0
    assert len(samples) == 0


def test_a_standing_robot_stores_one_record() -> None:
    samples = DrivenFloorSamples(BODY)
    for k in range(5):
        samples.release((1.0, 2.0, 0.3), 0.1 * k)
        samples.add((1.0, 2.0, 0.3), 0.1 * k, np.array([[0.5, 0.0], [0.6, 0.1]]), np.repeat(COLOUR, 2, axis=0))
    assert len(samples) == 2


@pytest.mark.parametrize("wait_s", [0.9 * MAX_AGE_S - 2.0, MAX_AGE_S + 0.5])
def test_a_sample_held_past_the_age_limit_is_dropped(wait_s: float) -> None:
    """The robot stands, then drives straight over a sample 0.5 m ahead (2 s at 0.5 m/s from the wait's end, the
    sample reaching the rear after about 1.6 s): released after a wait within the limit, dropped after a longer one
    (a robot pushing against an obstacle stands so, while its odometry may skid on)."""
    samples = DrivenFloorSamples(BODY)
    samples.release((0.0, 0.0, 0.0), 0.0)
    samples.add((0.0, 0.0, 0.0), 0.0, np.array([[0.5, 0.0]]), COLOUR)
    samples.release((0.0, 0.0, 0.0), wait_s)
    released = drive(samples, [(x, 0.0, 0.0) for x in np.arange(0.01, 1.0, 0.01)], start_s=wait_s)
    assert sum(len(r) for r in released) == (1 if wait_s < MAX_AGE_S else 0)
    assert len(samples) == 0


def test_driven_training_needs_a_body_and_odometry() -> None:
    params = replace(FreeSpaceParams.for_preset("near"), train_on="driven")
    with pytest.raises(SlamInputError, match="driven_body_m"):
        FreeSpaceClassifier(homography("near"), intrinsics(), params)
    classifier = FreeSpaceClassifier(homography("near"), intrinsics(), replace(params, driven_body_m=(0.2, 0.3, 0.2)))
    with pytest.raises(SlamInputError, match="odometry pose and the stamp"):
        classifier.classify(_frame(None))
    with pytest.raises(SlamInputError, match="odometry pose and the stamp"):
        classifier.classify(_frame(None), odom=Pose2D(0.0, 0.0, 0.0))
    with pytest.raises(SlamInputError, match="train_on"):
        replace(params, train_on="laser")


RUG_RGB = (150, 105, 85)  # a floor colour the first model has not seen: a rug, not an obstacle
RUG_XY = (0.35, 0.55, -0.08, 0.08)  # x_min, x_max, y_min, y_max in the odometry frame: within the body's width


def _frame(rug_base: tuple[float, float, float, float] | None, seed: int = 0) -> np.ndarray:
    image = floor_image("near", seed=seed)
    if rug_base is not None:
        x0, x1, y0, y1 = rug_base
        draw_floor(image, analytic_homography("near"), np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]), RUG_RGB)
    return image


@pytest.mark.parametrize("train_on", ["confident", "driven"])
def test_driving_over_a_rug_teaches_the_model_its_colour(train_on: str) -> None:
    """A robot drives straight over a rug of a new colour. On the same frame afterwards (the rug 0.35 - 0.55 m ahead
    again), the rug is floor for the driven-over training, and stays obstacle for the paper's confident cells (which
    the rug never is)."""
    params = replace(FreeSpaceParams.for_preset("near"), **PLAIN, train_on=train_on, driven_body_m=(0.1975, 0.2875,
                                                                                                     0.1905))
    classifier = FreeSpaceClassifier(homography("near"), intrinsics(), params)
    x0, x1, y0, y1 = RUG_XY
    for k, x in enumerate(np.arange(0.0, 1.3, 0.02)):
        classifier.classify(_frame((x0 - x, x1 - x, y0, y1), seed=k), odom=Pose2D(float(x), 0.0, 0.0),
                            stamp_s=0.1 * k)
    llr = classifier.classify(_frame(RUG_XY, seed=999), update=False).llr
    inside, _ = obstacle_masks(classifier.geometry, RUG_XY)
    assert np.mean(np.isfinite(llr[inside])) >= 0.9  # in view
    floor_fraction = float(np.mean(llr[inside] > 0))
    if train_on == "driven":
        assert floor_fraction >= 0.9
    else:
        assert floor_fraction <= 0.1

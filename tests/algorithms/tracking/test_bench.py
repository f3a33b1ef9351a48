"""The benchmark's figures, its synthetic camera and renderer (which the other tests of this package rely on), and
its naive background model."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.algorithms.tracking.bench import (GOAL_MS_PER_FRAME, RunningGaussianForeground, SyntheticCamera,
                                                bench_tracker, person_box_px, render, textured_background, walker)

CAMERA = SyntheticCamera(320, 240)


def test_bench_reports_both_ways_from_one_run() -> None:
    figures = bench_tracker(160, 120, 20, np.random.default_rng(0))
    assert {"pipeline_ms", "naive_ms", "naive_over_pipeline", "segmentation_ms", "goal_ms", "pipeline_tracks",
            "naive_tracks"} <= set(figures)
    assert figures["pipeline_ms"] > 0 and figures["naive_ms"] > 0
    assert figures["naive_over_pipeline"] == pytest.approx(figures["naive_ms"] / figures["pipeline_ms"])
    assert figures["goal_ms"] == GOAL_MS_PER_FRAME
    assert figures["pipeline_p90_ms"] >= figures["pipeline_ms"]


def test_bench_refuses_a_degenerate_run() -> None:
    with pytest.raises(ValueError, match="at least 64 x 48 pixels and 2 frames"):
        bench_tracker(32, 24, 10, np.random.default_rng(0))


def test_camera_homography_is_its_projection_of_the_ground() -> None:
    xy = np.array([[0.0, 10.0], [-3.0, 20.0], [4.0, 14.0]])
    uv, depth = CAMERA.project(np.column_stack([xy, np.zeros(3)]))
    h = np.column_stack([xy, np.ones(3)]) @ CAMERA.H_image_ground.T
    np.testing.assert_allclose(h[:, :2] / h[:, 2:], uv, atol=1e-9)
    assert (depth > 0).all()
    # the optical axis meets the ground at h / tan(tilt) = 8 / tan(30 deg) and the image centre
    centre, _ = CAMERA.project([[0.0, 8.0 / np.tan(np.radians(30.0)), 0.0]])
    np.testing.assert_allclose(centre[0], [160.0, 120.0], atol=1e-9)


def test_rendered_box_stands_on_the_projected_foot_point() -> None:
    background = np.full((240, 320, 3), 100, np.uint8)
    person = walker((1.3, 14.2), (0.0, 0.0), 0.0, 1.0, (250, 250, 250))
    image = render(CAMERA, background, [person], 0.5)
    rows, cols = np.nonzero(image[..., 0] != 100)
    u0, v0, w, h = person_box_px(CAMERA, person, 0.5)
    foot, _ = CAMERA.project([[1.3, 14.2, 0.0]])
    # whole pixels whose centres lie in the box: each edge within half a pixel of the continuous one
    assert (cols.min() + cols.max() + 1) / 2 == pytest.approx(foot[0, 0], abs=0.5)
    assert rows.max() + 1 == pytest.approx(foot[0, 1], abs=0.5)
    assert rows.min() == pytest.approx(v0, abs=0.5) and cols.max() + 1 - cols.min() == pytest.approx(w, abs=1.0)


def test_naive_model_flags_a_change_and_not_the_static_scene() -> None:
    background = textured_background(80, 60, np.random.default_rng(0))
    model = RunningGaussianForeground(learning_rate=0.01, bootstrap_frames=10)
    for _ in range(20):
        assert model.apply(background).max() == 0
    frame = background.copy()
    frame[10:30, 20:30] = (250, 10, 10)
    mask = model.apply(frame)
    assert (mask[10:30, 20:30] == 255).all() and mask.sum() == 255 * 200

"""Free-space classification (paper 004 III-D, eq. 2-3) on floor frames synthesised with a known homography.

A tiled floor (30 cm tiles of jittered beige, 6 mm grey grout, per-pixel noise) is drawn in floor coordinates and
warped into the floor camera's image with the analytic H_image_floor of test_floor_calibration.py; an obstacle is
the projection of a floor rectangle of another colour. Truth per cell is then geometric: inside the rectangle or
not, in view or not.
"""

from __future__ import annotations

from dataclasses import replace

import dataclasses
import functools
import math

import cv2
import numpy as np
import pytest
from scipy.stats import multivariate_normal

from rigbench.algorithms.slam.floor_calibration import FloorHomography
from rigbench.algorithms.slam.free_space import (
    OBSTACLE_LOG_LIKELIHOOD,
    FloorModel,
    FreeSpaceClassifier,
    FreeSpaceParams,
    _merge,
    floor_llr,
    update_floor_model,
)
from rigbench.algorithms.slam.types import SlamInputError
from tests.algorithms.slam.test_floor_calibration import (
    HEIGHT_PX,
    WIDTH_PX,
    analytic_homography,
    draw_floor,
    intrinsics,
)

TILE_M, GROUT_M = 0.30, 0.006
TEXTURE_RES_M = 0.002  # finer than the near camera's smallest pixel footprint (about 1.5 mm)
# Bluish-grey grout, not a darker beige: otherwise a dimmed tile is grout-coloured and no model could tell.
TILE_RGB, GROUT_RGB, WALL_RGB = (200, 190, 172), (120, 130, 142), (230, 230, 225)
OBSTACLE_RGB = (60, 70, 140)  # a blue chair seat's colour, far from the floor's
NEAR_OBSTACLE_XY = (0.40, 0.50, -0.05, 0.10)  # x_min, x_max, y_min, y_max in the base frame, metres
EDGE_MARGIN_M = 0.015  # cells this close to the obstacle's outline are not scored (nearest-pixel sampling)


def homography(preset: str) -> FloorHomography:
    H = analytic_homography(preset)
    return FloorHomography(H, np.linalg.inv(H), ("analytic",), 0.0)


@functools.lru_cache(maxsize=None)
def _floor_view(preset: str) -> np.ndarray:
    """(H, W, 3) float32 view of the tiled floor (the texture is fixed; camera noise is added per frame)."""
    rng = np.random.default_rng(100)
    x0, x1, y0, y1 = (0.0, 1.3, -0.9, 0.9) if preset == "near" else (0.0, 6.0, -4.0, 4.0)
    res = TEXTURE_RES_M if preset == "near" else 0.005
    cols, rows = int((x1 - x0) / res), int((y1 - y0) / res)
    xs, ys = x0 + (np.arange(cols) + 0.5) * res, y0 + (np.arange(rows) + 0.5) * res
    tile_ix, tile_iy = np.floor(xs / TILE_M).astype(int), np.floor(ys / TILE_M).astype(int)
    jitter = rng.normal(0.0, 4.0, (tile_iy.max() - tile_iy.min() + 1, tile_ix.max() - tile_ix.min() + 1, 3))
    texture = np.asarray(TILE_RGB, float) + jitter[(tile_iy - tile_iy.min())[:, None], (tile_ix - tile_ix.min())]
    grout = (np.mod(xs, TILE_M) < GROUT_M)[None, :] | (np.mod(ys, TILE_M) < GROUT_M)[:, None]
    texture[grout] = GROUT_RGB
    texture += rng.normal(0.0, 3.0, texture.shape)
    # texture pixel index (c, r) -> floor (x, y); image continuous coordinates -> cv2 pixel index (-0.5)
    A = np.array([[res, 0.0, x0 + 0.5 * res], [0.0, res, y0 + 0.5 * res], [0.0, 0.0, 1.0]])
    S = np.array([[1.0, 0.0, -0.5], [0.0, 1.0, -0.5], [0.0, 0.0, 1.0]])
    H = analytic_homography(preset)
    image = cv2.warpPerspective(np.clip(texture, 0, 255).astype(np.float32), S @ H @ A, (WIDTH_PX, HEIGHT_PX),
                                flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=WALL_RGB)
    # Rows at and above the horizon see no floor (cv2 would fold points behind the camera back in).
    u, v = np.meshgrid(np.arange(WIDTH_PX) + 0.5, np.arange(HEIGHT_PX) + 0.5)
    w = np.linalg.inv(H)[2] @ np.stack([u.ravel(), v.ravel(), np.ones(u.size)])
    image[(w <= 0).reshape(HEIGHT_PX, WIDTH_PX)] = WALL_RGB
    image.setflags(write=False)
    return image


def floor_image(preset: str = "near", seed: int = 0, obstacle: tuple[float, float, float, float] | None = None,
                gain: float = 1.0) -> np.ndarray:
    """A floor-camera frame: the tiled floor, an obstacle's footprint if given, light scaled by gain, camera noise."""
    image = _floor_view(preset).copy()
    if obstacle is not None:
        ox0, ox1, oy0, oy1 = obstacle
        polygon = np.array([[ox0, oy0], [ox1, oy0], [ox1, oy1], [ox0, oy1]])
        draw_floor(image, analytic_homography(preset), polygon, OBSTACLE_RGB)
    image = gain * image + np.random.default_rng(seed).normal(0.0, 2.0, image.shape)
    return np.clip(np.round(image), 0, 255).astype(np.uint8)


def obstacle_masks(geometry, obstacle):
    centres = geometry.cell_centres_m()
    x, y = centres[..., 0], centres[..., 1]
    x0, x1, y0, y1 = obstacle
    m = EDGE_MARGIN_M
    inside = (x > x0 + m) & (x < x1 - m) & (y > y0 + m) & (y < y1 - m)
    outside = (x < x0 - m) | (x > x1 + m) | (y < y0 - m) | (y > y1 + m)
    return inside, outside


# The planted obstacle is a flat patch, so these tests classify without the occlusion pass (which would, rightly, take
# everything above the patch's lowest pixels for the side of an obstacle): test_obstacles_occlude_the_floor_behind.
PLAIN = {"occlusion_tolerance_px": None}


def test_floor_positive_obstacle_negative_near() -> None:
    classifier = FreeSpaceClassifier(homography("near"), intrinsics(),
                                     replace(FreeSpaceParams.for_preset("near"), **PLAIN))
    local = classifier.classify(floor_image("near", obstacle=NEAR_OBSTACLE_XY))
    inside, outside = obstacle_masks(local.geometry, NEAR_OBSTACLE_XY)
    seen = np.isfinite(local.llr)
    assert (inside & seen).sum() > 50  # the obstacle is in view: the test is about its cells
    assert np.mean(local.llr[inside & seen] < 0) >= 0.90
    assert np.mean(local.llr[outside & seen] > 0) >= 0.95


def test_floor_positive_obstacle_negative_far() -> None:
    obstacle = (1.5, 1.9, -0.3, 0.2)
    classifier = FreeSpaceClassifier(homography("far"), intrinsics(), replace(FreeSpaceParams.for_preset("far"), **PLAIN))
    local = classifier.classify(floor_image("far", obstacle=obstacle))
    inside, outside = obstacle_masks(local.geometry, obstacle)
    seen = np.isfinite(local.llr)
    assert (inside & seen).sum() > 500
    assert np.mean(local.llr[inside & seen] < 0) >= 0.90
    assert np.mean(local.llr[outside & seen] > 0) >= 0.95


def test_obstacles_occlude_the_floor_behind() -> None:
    """With the occlusion pass, an obstacle tall in the image (a patch reaching 3.5 m ahead fills about 25 rows of
    each column, as a standing obstacle would) is kept where it meets the floor (its nearest cells, negative), the
    cells above its foot in the image get no evidence, and the floor beside and before it stays free. A patch of a
    few rows (a floor mark) blanks nothing."""
    obstacle = (1.5, 3.5, -0.3, 0.2)
    classifier = FreeSpaceClassifier(homography("far"), intrinsics(), FreeSpaceParams.for_preset("far"))
    local = classifier.classify(floor_image("far", obstacle=obstacle))
    centres = local.geometry.cell_centres_m()
    x, y = centres[..., 0], centres[..., 1]
    lane = (y > -0.2) & (y < 0.1)  # rays through the patch, clear of its side edges
    seen = np.isfinite(local.llr)
    nearest = lane & (x > 1.5) & (x < 1.55)
    behind = lane & (x > 1.7) & (x < 3.4)
    before = lane & (x > 0.8) & (x < 1.4)
    plain = FreeSpaceClassifier(homography("far"), intrinsics(), replace(FreeSpaceParams.for_preset("far"), **PLAIN))
    in_view = np.isfinite(plain.classify(floor_image("far", obstacle=obstacle)).llr)
    beside = (np.abs(y) > 0.6) & (x > 1.7) & (x < 3.0) & in_view
    assert np.mean(local.llr[nearest & seen] < 0) >= 0.9 and (nearest & seen).sum() > 20
    assert np.mean(seen[behind]) <= 0.05
    assert np.mean(local.llr[before] > 0) >= 0.95
    assert np.mean(seen[beside]) >= 0.9
    mark = FreeSpaceClassifier(homography("far"), intrinsics(), FreeSpaceParams.for_preset("far"))
    flat = (1.5, 1.6, -0.3, 0.2)  # 10 cm deep: a few rows
    assert np.mean(np.isfinite(mark.classify(floor_image("far", obstacle=flat)).llr)[behind]) >= 0.9


def test_a_thin_line_across_the_view_is_dropped_as_a_mark() -> None:
    """A 2 cm line across the far camera's view (a tile's grout line) 1.0 or 1.5 m ahead, where a pixel row spans
    2 - 5 cm of floor, touches a few rows that the grid repeats into a band wider than min_obstacle_m, so the metric
    opening keeps it; drop_mark_runs (off by default) drops it, as no run of it fills more rows than a 4 cm mark
    could. A patch 30 cm deep, or one tall in the image as a standing obstacle is, keeps every obstacle cell."""
    def obstacle_cells(patch, drop):
        params = replace(FreeSpaceParams.for_preset("far"), drop_mark_runs=drop)
        return int((FreeSpaceClassifier(homography("far"), intrinsics(), params).classify(
            floor_image("far", obstacle=patch)).llr < 0).sum())
    for line in ((1.0, 1.02, -0.5, 0.5), (1.5, 1.52, -0.5, 0.5)):
        assert obstacle_cells(line, False) > 100  # what the metric opening misses
        assert obstacle_cells(line, True) == 0
    for patch in ((1.5, 1.8, -0.3, 0.2), (1.5, 3.5, -0.3, 0.2)):
        assert obstacle_cells(patch, True) == obstacle_cells(patch, False) > 1000


def _weak_floor_colour(model, params) -> np.ndarray:
    """A colour between the tile's and a grey that the model calls floor, but not strongly (llr 1 - 4)."""
    for t in np.linspace(0.0, 1.0, 201):
        rgb = np.round((1 - t) * np.asarray(TILE_RGB) + t * np.array([110.0, 110.0, 110.0]))
        if 1.0 < floor_llr(model, rgb[None], params)[0] < 4.0:
            return rgb.astype(np.uint8)
    raise AssertionError("no weak floor colour on the line")


def test_a_run_of_the_floors_rarer_colour_up_to_the_top_of_the_image_stands() -> None:
    """standing_llr (off by default): a patch of a colour the model calls floor, weakly, reaching from a foot 1.5 m
    ahead to the top of the image (as a pillar taller than the camera does) is an obstacle at its foot; the same
    colour as a flat mark on the floor (floor above it in its columns) stays floor, and so does the floor before it.
    Without the setting the pillar is floor."""
    params = replace(FreeSpaceParams.for_preset("far"), standing_llr=6.0)
    classifier = FreeSpaceClassifier(homography("far"), intrinsics(), params)
    classifier.classify(floor_image("far"), update=False)  # learns the model
    weak = _weak_floor_colour(classifier.model, params)
    (u_c, v_foot), = homography("far").project(np.array([[1.5, 0.0]]))[0]
    pillar = floor_image("far").copy()
    pillar[:int(v_foot), int(u_c) - 15:int(u_c) + 15] = weak
    mark = floor_image("far").copy()
    draw_floor(mark, analytic_homography("far"), np.array([[1.5, -0.1], [1.8, -0.1], [1.8, 0.1], [1.5, 0.1]]),
               tuple(int(c) for c in weak))
    centres = classifier.geometry.cell_centres_m()
    x, y = centres[..., 0], centres[..., 1]
    lane = (np.abs(y) < 0.05) & (np.abs(y) > 0.01)  # clear of the grout line along y = 0 (and x = 1.5: a tile edge)
    foot, before, on_mark = lane & (x > 1.53) & (x < 1.58), lane & (x > 0.8) & (x < 1.4), lane & (x > 1.55) & (x < 1.75)
    llr = classifier.classify(pillar, update=False).llr
    assert foot.sum() > 10 and np.mean(llr[foot] < 0) >= 0.9
    assert np.mean(llr[before] > 0) >= 0.95
    assert np.mean(classifier.classify(mark, update=False).llr[on_mark] > 0) >= 0.95
    off = FreeSpaceClassifier(homography("far"), intrinsics(), FreeSpaceParams.for_preset("far"))
    off.classify(floor_image("far"), update=False)
    assert np.mean(off.classify(pillar, update=False).llr[foot] > 0) >= 0.9
    with pytest.raises(SlamInputError, match="standing_llr"):
        replace(params, standing_llr=-1.0)


def test_a_low_obstacle_is_kept_at_its_foot_only() -> None:
    """A patch 1.5 - 1.8 m ahead fills fewer rows than the column rule needs (occlusion_min_pixels), as a chair's
    6 cm base does: the per-run rule (occlusion_per_run, off by default) keeps its foot (occlusion_band_m) and blanks
    the rest, which the column rule alone projects onto the floor as a streak; the floor beyond it stays free."""
    obstacle = (1.5, 1.8, -0.3, 0.2)
    image = floor_image("far", obstacle=obstacle)
    per_run = FreeSpaceClassifier(homography("far"), intrinsics(),
                                  replace(FreeSpaceParams.for_preset("far"), occlusion_per_run=True)).classify(image)
    column_only = FreeSpaceClassifier(homography("far"), intrinsics(), FreeSpaceParams.for_preset("far")).classify(image)
    centres = per_run.geometry.cell_centres_m()
    x, y = centres[..., 0], centres[..., 1]
    lane = (y > -0.2) & (y < 0.1)
    nearest, upper, beyond = lane & (x > 1.5) & (x < 1.53), lane & (x > 1.62) & (x < 1.78), lane & (x > 1.9) & (x < 3.0)
    assert np.mean(column_only.llr[upper] < 0) >= 0.9  # the column rule leaves the patch's upper rows (the streak)
    seen = np.isfinite(per_run.llr)
    assert (nearest & seen).sum() > 10 and np.mean(per_run.llr[nearest & seen] < 0) >= 0.9
    assert np.mean(seen[upper]) <= 0.05
    assert np.mean(per_run.llr[beyond] > 0) >= 0.95


def test_the_floor_hidden_just_behind_a_foot_is_its_shadow() -> None:
    """shadow_m (off by default): the cells the occlusion passes leave without evidence and that lie within shadow_m
    of a cell kept as obstacle are the local map's shadow, floor the obstacle may stand on unseen. Behind a low patch
    (the per-run rule) that is the patch's upper part; behind a tall one (the column rule) the part of it within
    shadow_m of its foot, not the rest; a cell with evidence is never shadow. Feet narrower than shadow_min_foot_m
    cast none (here 5 cm, which both patches exceed)."""
    # (patch, per-run rule, shadow_m, hidden cells expected in shadow, cells beyond it): the foot that casts the
    # shadow (after the shadow_min_foot_m opening) reaches about 1.56 m on the lane for the low patch, 1.62 m for the
    # tall one (the column rule's occlusion_tolerance_px rows); the lane lies 0.2 m from the side edges, which the
    # column rule keeps along the tall patch's whole length: farther than its shadow_m
    cases = (((1.5, 1.8, -0.3, 0.2), True, 0.3, (1.68, 1.78), 2.0),
             ((1.5, 3.5, -0.3, 0.2), False, 0.15, (1.62, 1.72), 2.0))
    for obstacle, per_run, shadow_m, (near_m, far_m), beyond_m in cases:
        params = replace(FreeSpaceParams.for_preset("far"), occlusion_per_run=per_run, shadow_m=shadow_m,
                         shadow_min_foot_m=0.05)
        local = FreeSpaceClassifier(homography("far"), intrinsics(), params).classify(
            floor_image("far", obstacle=obstacle))
        centres = local.geometry.cell_centres_m()
        x, y = centres[..., 0], centres[..., 1]
        lane = (y > -0.1) & (y < 0.0)  # rays through the patch
        assert local.shadow is not None
        hidden = lane & (x > near_m) & (x < far_m) & ~np.isfinite(local.llr)
        assert hidden.sum() > 20 and np.mean(local.shadow[hidden]) >= 0.95
        assert not local.shadow[lane & (x > beyond_m)].any()
        assert not (local.shadow & np.isfinite(local.llr)).any()
    off = FreeSpaceClassifier(homography("far"), intrinsics(), FreeSpaceParams.for_preset("far"))
    assert off.classify(floor_image("far", obstacle=(1.5, 3.5, -0.3, 0.2))).shadow is None


def test_an_obstacle_cut_by_the_bottom_of_the_view_gives_no_evidence() -> None:
    """A patch from under the view's near edge (0.6 m) to 1.0 m: its foot is not seen (it stands nearer than the
    lowest pixel), so none of its cells is an obstacle, where the column rule alone maps its lowest rows at 0.6 m. The
    model is learned on a clear frame first, as the learning region lies under the patch."""
    obstacle = (0.4, 1.0, -0.3, 0.2)
    scores = {}
    for per_run in (True, False):
        classifier = FreeSpaceClassifier(homography("far"), intrinsics(),
                                         replace(FreeSpaceParams.for_preset("far"), occlusion_per_run=per_run))
        classifier.classify(floor_image("far"))
        local = classifier.classify(floor_image("far", seed=1, obstacle=obstacle), update=False)
        centres = local.geometry.cell_centres_m()
        x, y = centres[..., 0], centres[..., 1]
        scores[per_run] = np.count_nonzero(local.llr[(y > -0.2) & (y < 0.1) & (x < 0.98)] < 0)
    assert scores[True] == 0
    assert scores[False] > 50


@pytest.mark.parametrize("preset", ["near", "far"])
def test_cells_outside_the_view_are_nan(preset: str) -> None:
    params = replace(FreeSpaceParams.for_preset(preset), **PLAIN)
    classifier = FreeSpaceClassifier(homography(preset), intrinsics(), params)
    local = classifier.classify(floor_image(preset))
    H = analytic_homography(preset)
    q = np.column_stack([local.geometry.cell_centres_m().reshape(-1, 2), np.ones(local.llr.size)]) @ H.T
    uv = q[:, :2] / np.where(q[:, 2:] > 0, q[:, 2:], 1.0)
    in_view = ((q[:, 2] > 0) & (uv[:, 0] >= 0) & (uv[:, 0] < WIDTH_PX) & (uv[:, 1] >= 0) & (uv[:, 1] < HEIGHT_PX))
    np.testing.assert_array_equal(np.isfinite(local.llr).ravel(), in_view)
    assert 0 < in_view.sum() < in_view.size
    if preset == "near":
        # The near camera (55 deg down, half VFOV atan(tan 40 deg x 3/4) = 32.2 deg) sees the floor up to
        # 0.19 + 0.19 / tan(55 - 32.2 deg) = 0.64 m ahead of the base: the rest of the 1.1 m grid is NaN.
        half_vfov_rad = math.atan(math.tan(math.radians(40.0)) * HEIGHT_PX / WIDTH_PX)
        far_edge_m = 0.19 + 0.19 / math.tan(math.radians(55.0) - half_vfov_rad)
        cols_x = local.geometry.cell_centres_m()[0, :, 0]
        assert np.all(np.isnan(local.llr[:, cols_x > far_edge_m + 0.01]))
        assert np.any(np.isfinite(local.llr[:, cols_x < far_edge_m - 0.01]))


def test_the_update_follows_a_slow_brightness_change() -> None:
    # Light dims by 0.8 % a frame over 50 frames (to 61 %): the adapted model keeps the floor free and its
    # heaviest Gaussian follows the tiles down (from about 187 levels); the model frozen after the first frame
    # loses the floor.
    params = FreeSpaceParams.for_preset("near")
    adapting = FreeSpaceClassifier(homography("near"), intrinsics(), params)
    frozen = FreeSpaceClassifier(homography("near"), intrinsics(), params)
    for k in range(50):
        image = floor_image("near", seed=k, gain=1.0 - 0.008 * k)
        a = adapting.classify(image)
        f = frozen.classify(image, update=False)
    seen = np.isfinite(a.llr)
    assert np.mean(a.llr[seen] > 0) >= 0.95
    assert np.mean(f.llr[seen] > 0) < 0.2
    assert adapting.model.means[np.argmax(adapting.model.masses)].mean() < 0.75 * 190


def test_classification_is_deterministic() -> None:
    frames = [floor_image("near", seed=k, obstacle=NEAR_OBSTACLE_XY) for k in range(3)]
    runs = []
    for _ in range(2):
        classifier = FreeSpaceClassifier(homography("near"), intrinsics(), FreeSpaceParams())
        runs.append([classifier.classify(f).llr for f in frames])
    for a, b in zip(*runs):
        np.testing.assert_array_equal(a, b)


def test_reset_forgets_the_model() -> None:
    classifier = FreeSpaceClassifier(homography("near"), intrinsics(), FreeSpaceParams())
    first = classifier.classify(floor_image("near"))
    classifier.classify(floor_image("near", seed=1, gain=0.8))
    classifier.reset()
    assert classifier.model is None
    np.testing.assert_array_equal(classifier.classify(floor_image("near")).llr, first.llr)


def test_llr_is_eq_2_with_eq_3() -> None:
    # Against scipy's densities: ln(sum_j w_j N(x; mu_j, S_j) / sum w) - ln(256^-3) + ln(P(F) / P(O)).
    rng = np.random.default_rng(0)
    means = rng.uniform(60, 200, (3, 3))
    a = rng.normal(0, 1, (3, 3, 3))
    covariances = a @ a.transpose(0, 2, 1) * 30 + 4 * np.eye(3)
    masses = np.array([2.0, 1.0, 0.5])
    params = FreeSpaceParams(prior_free=0.7)
    x = rng.uniform(0, 255, (50, 3))
    x[:3] = means  # at the means too, where the llr is large
    density = sum(w * multivariate_normal(m, c).pdf(x) for w, m, c in zip(masses, means, covariances)) / masses.sum()
    expected = np.log(density) + 3 * math.log(256) + math.log(0.7 / 0.3)
    got = floor_llr(FloorModel(means, covariances, masses), x, params)
    finite = np.isfinite(expected)
    np.testing.assert_allclose(got[finite], expected[finite], rtol=1e-4, atol=1e-3)
    assert OBSTACLE_LOG_LIKELIHOOD == pytest.approx(-16.6355, abs=1e-4)


def test_merge_is_moment_matching() -> None:
    rng = np.random.default_rng(1)
    a, b = rng.normal([100, 110, 120], 5, (300, 3)), rng.normal([120, 100, 110], 8, (100, 3))
    m, mu, s = _merge(300.0, a.mean(0), np.cov(a.T, bias=True), 100.0, b.mean(0), np.cov(b.T, bias=True))
    both = np.vstack([a, b])
    assert m == 400.0
    np.testing.assert_allclose(mu, both.mean(0), atol=1e-9)
    np.testing.assert_allclose(s, np.cov(both.T, bias=True), atol=1e-9)


def _single_gaussian_model(mean: float, sigma: float = 5.0) -> FloorModel:
    return FloorModel(np.full((2, 3), mean) + [[0, 0, 0], [60, 60, 60]], np.stack([sigma**2 * np.eye(3)] * 2),
                      np.array([9.0, 0.1]))


def test_update_merges_a_near_colour_and_replaces_the_lightest_for_a_new_one() -> None:
    params = FreeSpaceParams(n_gaussians=2, mass_decay=0.9)
    rng = np.random.default_rng(2)
    model = _single_gaussian_model(150.0)
    # Colours 3 levels brighter: merged into the heavy Gaussian, whose mean moves by 1 / (9 + 1) of the shift.
    near = update_floor_model(model, rng.normal(153.0, 5.0, (3000, 3)), params)
    assert abs(near.means[0].mean() - 150.3) < 0.15
    np.testing.assert_allclose(near.masses.sum(), 0.9 * (9.1 + 1.0), rtol=1e-9)
    # A carpet of another colour: no Gaussian within the merge gate, so it replaces the light one.
    carpet = update_floor_model(model, rng.normal(60.0, 4.0, (3000, 3)), params)
    np.testing.assert_allclose(carpet.means[0], model.means[0])
    assert abs(carpet.means[1].mean() - 60.0) < 1.0
    # Too few confident cells: no update at all.
    assert update_floor_model(model, rng.normal(150.0, 5.0, (10, 3)), params) is model


def test_bad_input_is_refused() -> None:
    classifier = FreeSpaceClassifier(homography("near"), intrinsics(), FreeSpaceParams())
    with pytest.raises(SlamInputError, match=r"\(240, 320, 3\) uint8"):
        classifier.classify(np.zeros((120, 160, 3), np.uint8))
    with pytest.raises(SlamInputError, match="prior_free"):
        FreeSpaceParams(prior_free=1.0)
    with pytest.raises(SlamInputError, match="unknown floor camera preset"):
        FreeSpaceParams.for_preset("sideways")
    with pytest.raises(SlamInputError, match="positive definite"):
        FloorModel(np.zeros((1, 3)), np.zeros((1, 3, 3)), np.ones(1))


def test_grid_geometry_of_the_presets() -> None:
    near, far = FreeSpaceParams.for_preset("near").geometry(), FreeSpaceParams.for_preset("far").geometry()
    assert near.shape == (120, 90) and near.origin_xy_m == (0.2, -0.6)
    assert far.shape == (500, 390) and far.origin_xy_m == (0.6, -2.5)
    assert dataclasses.replace(FreeSpaceParams(), resolution_m=0.02).geometry().shape == (60, 45)

"""MOG2's hold time against its derivation, the paper's lighting failure, mask cleaning and blob attributes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.tracking.background import (FOREGROUND, BackgroundSegmenter, Mog2Foreground,
                                                     SegmentationError, SegmentationParams, clean_mask,
                                                     extract_blobs, mog2_hold_frames, mog2_learning_rate)
from rigbench.algorithms.tracking.bench import textured_background

RATE_HZ = 30.0
DEFAULTS = {"background_ratio": 0.9, "complexity_reduction": 0.05}


def _learned(params: SegmentationParams, background: np.ndarray, frames: int = 40) -> Mog2Foreground:
    model = Mog2Foreground(params, rate_hz=RATE_HZ)
    for _ in range(frames):
        model.apply(background)
    return model


def test_learning_rate_inverts_the_hold_time() -> None:
    rate = mog2_learning_rate(900.0, **DEFAULTS)
    assert mog2_hold_frames(rate, **DEFAULTS) == pytest.approx(900.0, rel=1e-9)
    # small-rate limit: k - 1 ~ -ln((T_B + c) / (1 + c)) / (alpha (1 - 2 c_T)), with c = c_T / (1 - 2 c_T)
    c = 0.05 / 0.9
    assert rate == pytest.approx(-math.log((0.9 + c) / (1 + c)) / (0.9 * 899.0), rel=1e-2)


# 1.0167 s at 30 fps: k = 30.5 frames, halfway between integers, so the frame count below cannot round either way
HOLD = SegmentationParams(stationary_hold_s=30.5 / RATE_HZ, bootstrap_s=0.5)


def test_a_still_patch_is_absorbed_after_the_hold_time() -> None:
    # the derivation in background.py against cv2 itself: a person-sized patch appears and stays
    background = textured_background(80, 60, np.random.default_rng(0))
    model = _learned(HOLD, background)
    frame = background.copy()
    frame[20:40, 30:40] = (200, 30, 30)
    patch = [(model.apply(frame)[20:40, 30:40] == FOREGROUND).mean() for _ in range(40)]
    k = mog2_hold_frames(model.learning_rate, **DEFAULTS)
    assert k == pytest.approx(30.5)
    # foreground in frames 1 .. floor(k), background from floor(k) + 1 on
    assert patch[:30] == [1.0] * 30
    assert patch[30:] == [0.0] * 10


def test_a_brightness_step_is_foreground_until_mog2_readapts() -> None:
    # the paper's failure case (section 3.3.1.1): a sudden global lighting change. The whole frame turns
    # foreground and stays so for the hold time: the same floor(k) frames that a still person stays visible.
    background = textured_background(80, 60, np.random.default_rng(1))
    segmenter = BackgroundSegmenter(HOLD, rate_hz=RATE_HZ)
    for _ in range(40):
        segmenter.step(background)
    brighter = np.clip(background.astype(np.int16) + 40, 0, 255).astype(np.uint8)
    steps = [segmenter.step(brighter) for _ in range(40)]
    fractions = np.array([f for _, f in steps])
    assert fractions[:30].min() > 0.95
    assert fractions[30:].max() < 0.01
    # the frame-sized blob is beyond max_area_fraction: no blob, so no spurious track is started on it
    assert all(blobs == () for blobs, _ in steps)


def test_a_darkening_within_the_shadow_range_is_not_foreground() -> None:
    # multiplying by 0.7 keeps the chromaticity and stays within MOG2's shadow range [0.5, 1]: all shadow, dropped
    background = textured_background(80, 60, np.random.default_rng(2))
    model = _learned(HOLD, background)
    darker = (background * 0.7).astype(np.uint8)
    assert (model.apply(darker) == FOREGROUND).mean() == 0.0


def test_grey_frames_are_accepted() -> None:
    background = textured_background(80, 60, np.random.default_rng(3))[..., 1]
    model = _learned(SegmentationParams(bootstrap_s=0.5), background)
    frame = background.copy()
    frame[10:30, 10:20] = 250
    mask = model.apply(frame)
    assert mask[10:30, 10:20].mean() == FOREGROUND
    assert mask[40:, 40:].max() == 0


def test_a_frame_of_another_shape_is_refused() -> None:
    model = Mog2Foreground(SegmentationParams(), rate_hz=RATE_HZ)
    model.apply(np.zeros((60, 80, 3), np.uint8))
    with pytest.raises(SegmentationError, match="differs from the first frame"):
        model.apply(np.zeros((60, 80), np.uint8))


@pytest.mark.parametrize("image", [np.zeros((60, 80, 3), np.float32), np.zeros((60, 80, 4), np.uint8), [[0]]])
def test_images_that_are_not_uint8_grey_or_rgb_are_refused(image: object) -> None:
    with pytest.raises(SegmentationError, match=r"image must be \(H, W, 3\) RGB or \(H, W\) grey uint8"):
        BackgroundSegmenter(SegmentationParams(), rate_hz=RATE_HZ).step(image)  # type: ignore[arg-type]


def test_opening_drops_specks_and_closing_fills_holes() -> None:
    mask = np.zeros((60, 80), np.uint8)
    mask[10:40, 20:30] = FOREGROUND
    mask[25, 25] = 0  # a one-pixel hole in the person
    mask[50, 60] = FOREGROUND  # a one-pixel speck of noise
    cleaned = clean_mask(mask, SegmentationParams())
    assert cleaned[25, 25] == FOREGROUND
    assert cleaned[50, 60] == 0
    assert (cleaned[12:38, 22:28] == FOREGROUND).all()


def test_blob_attributes_of_a_planted_rectangle() -> None:
    mask = np.zeros((120, 160), np.uint8)
    mask[30:70, 50:60] = FOREGROUND  # rows 30..69, columns 50..59: 10 wide, 40 tall
    (blob,) = extract_blobs(mask, SegmentationParams())
    assert blob.box_xywh_px == (50, 30, 10, 40)
    assert (blob.width_px, blob.height_px, blob.area_px) == (10, 40, 400)
    assert blob.aspect_ratio == 4.0
    assert blob.centroid_px == pytest.approx((55.0, 50.0))  # pixel centres 50.5..59.5 and 30.5..69.5
    assert blob.foot_px == (55.0, 70.0)


def test_fragments_within_the_gap_are_one_blob() -> None:
    params = SegmentationParams(merge_gap_px=6)
    mask = np.zeros((120, 160), np.uint8)
    mask[20:40, 50:60] = FOREGROUND  # torso
    mask[45:70, 50:60] = FOREGROUND  # legs, 5 rows below: the same person
    mask[20:70, 100:110] = FOREGROUND  # another person 40 columns away
    blobs = extract_blobs(mask, params)
    assert [b.box_xywh_px for b in blobs] == [(50, 20, 10, 50), (100, 20, 10, 50)]
    assert blobs[0].area_px == 450
    assert blobs[0].centroid_px[1] == pytest.approx((200 * 30.0 + 250 * 57.5) / 450)


def test_size_bounds_drop_small_and_frame_sized_blobs() -> None:
    params = SegmentationParams(min_area_fraction=0.01, max_area_fraction=0.25)  # 192 and 4800 px of 160 x 120
    mask = np.zeros((120, 160), np.uint8)
    mask[5:15, 5:15] = FOREGROUND  # 100 px: too small
    mask[30:50, 60:75] = FOREGROUND  # 300 px: kept
    assert [b.area_px for b in extract_blobs(mask, params)] == [300]
    assert extract_blobs(np.full((120, 160), FOREGROUND, np.uint8), params) == ()


@pytest.mark.parametrize(("field", "value"), [("stationary_hold_s", 0.0), ("background_ratio", 1.0),
                                              ("open_px", 0), ("min_area_fraction", 0.5)])
def test_bad_parameters_are_refused(field: str, value: float) -> None:
    with pytest.raises(SegmentationError, match=field):
        SegmentationParams(**{field: value})

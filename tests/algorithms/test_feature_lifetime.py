"""Paper 001's feature lifetime and identification scores on synthetic frames with known motion."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from rigbench.algorithms.camera_selection import feature_lifetime as fl
from rigbench.algorithms.types import CameraIntrinsics, Frame

H, W = 240, 320
INTRINSICS = CameraIntrinsics(W, H, 247.0, 247.0, W / 2, H / 2)
SHIFT_XY_PX = (3, 2)  # per frame; |shift| = 3.61 px/frame, above the 2 px/frame speed threshold


def texture(rng: np.random.Generator, height: int, width: int, sigma_px: float = 2.5) -> np.ndarray:
    """Blurred uniform noise stretched to 0..255 (sigma 2.5 keeps SIFT at a few hundred features)."""
    blurred = cv2.GaussianBlur(rng.random((height, width), dtype=np.float32), (0, 0), sigma_px)
    return cv2.normalize(blurred, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


def view(canvas: np.ndarray, x0_px: int, y0_px: int = 0) -> np.ndarray:
    return np.ascontiguousarray(canvas[y0_px : y0_px + H, x0_px : x0_px + W])


def frame(camera: str, index: int, image: np.ndarray, rate_hz: float) -> Frame:
    return Frame(index=index, stamp_s=index / rate_hz, camera=camera, intrinsics=INTRINSICS, image=image)


def _track(images: list[np.ndarray], params: fl.Params) -> list[fl.Features]:
    sift = fl.make_sift(params)
    prev, next_label, out = None, 0, []
    for image in images:
        keypoints_px, descriptors = fl.detect(image, sift)
        prev, next_label = fl.propagate_labels(prev, keypoints_px, descriptors, next_label, params)
        out.append(prev)
    return out


@pytest.fixture(scope="module")
def translating() -> list[fl.Features]:
    """A texture translating by SHIFT_XY_PX per frame over 5 frames."""
    dx, dy = SHIFT_XY_PX
    canvas = texture(np.random.default_rng(0), H + 5 * dy, W + 5 * dx)
    # the window moves by (-dx, -dy) so the content moves by (+dx, +dy) in the image
    images = [view(canvas, (4 - k) * dx, (4 - k) * dy) for k in range(5)]
    return _track(images, fl.Params())


def test_lifetime_grows_by_one_per_matched_frame(translating):
    for k, features in enumerate(translating):
        assert len(features.ages_frames) > 100
        assert features.ages_frames.max() == k
        # most features are seen from the first frame on: their age is the frame index
        assert np.mean(features.ages_frames == k) > 0.6
    # a feature followed through all 5 frames kept its label and aged 0, 1, 2, 3, 4
    last = translating[-1]
    label = int(last.labels[np.argmax(last.ages_frames)])
    ages = [int(f.ages_frames[f.labels == label][0]) for f in translating]
    assert ages == [0, 1, 2, 3, 4]


def test_speed_equals_the_known_shift(translating):
    expected = float(np.hypot(*SHIFT_XY_PX))
    for features in translating[1:]:
        matched = features.ages_frames > 0
        speeds = features.speeds_px[matched]
        assert abs(np.median(speeds) - expected) < 0.5
        assert np.mean(np.abs(speeds - expected) < 0.5) > 0.9
        assert np.all(np.isnan(features.speeds_px[~matched]))  # new features have no speed


def test_stable_needs_lifetime_above_two_and_speed_above_two(translating):
    params = fl.Params()
    counts = [int(f.stable(params).sum()) for f in translating]
    assert counts[:3] == [0, 0, 0]  # ages 0, 1, 2 are not > 2
    assert counts[3] > 100 and counts[4] > 100
    # the same texture standing still: long-lived but slow, so never stable
    still = texture(np.random.default_rng(0), H, W)
    assert [int(f.stable(params).sum()) for f in _track([still] * 5, params)] == [0] * 5


def test_identification_is_high_with_the_template_in_view_and_near_zero_without():
    rng = np.random.default_rng(1)
    scene = texture(rng, H, W)
    template = scene[60:180, 80:240].copy()  # the object of interest, as a separate template image
    other = texture(rng, H, W)
    for ransac in (False, True):
        params = fl.Params(template=template, ransac=ransac)
        sift = fl.make_sift(params)
        tmpl = fl.make_template(template, sift)
        in_view = fl.identification_count(*fl.detect(scene, sift), tmpl, params)
        out_of_view = fl.identification_count(*fl.detect(other, sift), tmpl, params)
        assert in_view > 0.5 * len(tmpl.descriptors)
        assert out_of_view <= 3


def _segment_run(mode: str, n_ticks: int) -> tuple[list, fl.FeatureLifetimeSelector]:
    """cam_2 moves in segment 0 and stands still after; cam_3 stands still in segment 0 and moves after."""
    rate_hz, segment_s = 5.0, 1.0  # 5 ticks per segment
    rng = np.random.default_rng(2)
    dx = 4
    # sigma 4 px: a few hundred SIFT features per frame, to keep the test fast
    canvas_2, canvas_3 = texture(rng, H, W + dx * n_ticks, 4.0), texture(rng, H, W + dx * n_ticks, 4.0)
    still_1 = texture(rng, H, W, 4.0)
    template = canvas_3[40:200, 20:180].copy()  # only cam_3 ever sees the object
    images = {
        "cam_1": [still_1] * n_ticks,
        "cam_2": [view(canvas_2, dx * min(k, 4)) for k in range(n_ticks)],
        "cam_3": [view(canvas_3, dx * max(k - 4, 0)) for k in range(n_ticks)],
    }
    policy = fl.FeatureLifetimeSelector(segment_s=segment_s, template=template, mode=mode)
    policy.reset(tuple(images), "cam_1", rate_hz)
    selections = [policy.step({c: frame(c, k, images[c][k], rate_hz) for c in images}) for k in range(n_ticks)]
    return selections, policy


@pytest.fixture(scope="module")
def tracking_run() -> tuple[list, fl.FeatureLifetimeSelector]:
    return _segment_run("tracking", n_ticks=15)  # 3 segments


def test_camera_changes_only_at_segment_ends(tracking_run):
    selections, policy = tracking_run
    ends = [k for k, s in enumerate(selections) if s.segment is not None]
    assert ends == [4, 9, 14]
    changes = [k for k in range(1, len(selections)) if selections[k].main_camera != selections[k - 1].main_camera]
    assert set(changes) <= set(ends)
    assert [s.main_camera for s in selections] == ["cam_1"] * 4 + ["cam_2"] * 5 + ["cam_3"] * 6
    segments = policy.segments
    assert [seg.index for seg in segments] == [0, 1, 2]
    assert [seg.tracking_ranking[0] for seg in segments] == ["cam_2", "cam_3", "cam_3"]
    assert segments[0].tracking_scores["cam_1"] == 0.0  # a still view is clutter, never tracked
    assert (segments[0].start_stamp_s, segments[0].end_stamp_s) == (0.0, 0.8)
    assert selections[4].scores == segments[0].tracking_scores


def test_identification_ranking_puts_the_view_with_the_template_first(tracking_run):
    _, policy = tracking_run
    for seg in policy.segments:
        assert seg.identification_ranking[0] == "cam_3"
        assert seg.identification_scores["cam_3"] > 50
        assert seg.identification_scores["cam_1"] <= 3 and seg.identification_scores["cam_2"] <= 3


def test_identification_mode_switches_to_the_view_with_the_template():
    selections, policy = _segment_run("identification", n_ticks=5)
    assert [s.main_camera for s in selections] == ["cam_1"] * 4 + ["cam_3"]
    assert selections[-1].scores == policy.segments[0].identification_scores


def test_flann_matching_is_repeatable():
    params = fl.Params()
    sift = fl.make_sift(params)
    canvas = texture(np.random.default_rng(3), H + 4, W + 4)
    _, query = fl.detect(view(canvas, 0, 0), sift)
    _, train = fl.detect(view(canvas, 3, 4), sift)
    runs = [fl.ratio_matches(query, train, params) for _ in range(3)]
    assert len(runs[0][0]) > 100
    for q, t in runs[1:]:
        np.testing.assert_array_equal(q, runs[0][0])
        np.testing.assert_array_equal(t, runs[0][1])


def test_identification_mode_needs_a_template():
    with pytest.raises(ValueError, match="template"):
        fl.Params(mode="identification")


def test_kmeans_tree_as_in_the_paper_gives_the_same_tracks():
    dx, dy = SHIFT_XY_PX
    canvas = texture(np.random.default_rng(0), H + 3 * dy, W + 3 * dx)
    images = [view(canvas, (2 - k) * dx, (2 - k) * dy) for k in range(3)]
    features = _track(images, fl.Params(flann_index="kmeans"))
    assert features[-1].ages_frames.max() == 2 and np.mean(features[-1].ages_frames == 2) > 0.6
    speeds = features[-1].speeds_px[features[-1].ages_frames > 0]
    assert abs(np.median(speeds) - np.hypot(dx, dy)) < 0.5

"""The ground-truth oracles against closed-form image motion on synthetic planes (no rendering)."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from rigbench.algorithms.types import CameraIntrinsics
from rigbench.algorithms.timing import frames_per_window as window_frames
from rigbench.scenarios.families.camera_selection.oracle_localisation import (
    LocalisationParams,
    WindowedOracle,
    grid_pixels,
    localisation_score,
    relative_motion,
    texture_mask,
    true_image_motion_px,
)
from rigbench.scenarios.families.camera_selection.oracle_segments import (
    SegmentOracle,
    identification_score,
    object_image_speed_px,
    tracking_score,
)

H, W = 48, 64
F_PX = 50.0
INTRINSICS = CameraIntrinsics(W, H, F_PX, F_PX, W / 2, H / 2)
K = INTRINSICS.K
PARAMS = LocalisationParams()


def noise_image(seed: int = 0) -> np.ndarray:
    # Strong white noise (sigma 60 grey levels): every 7 x 7 block has 2-D structure far above the threshold.
    rng = np.random.default_rng(seed)
    return rng.normal(128.0, 60.0, (H, W)).clip(0, 255).astype(np.uint8)


def pose(R: np.ndarray | None = None, t: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> np.ndarray:
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    T[:3, 3] = t
    return T


def grid_count(mask: np.ndarray) -> int:
    rows, cols = grid_pixels(H, W, PARAMS.stride_px)
    return int(np.count_nonzero(mask[rows, cols]))


def test_threshold_is_the_eigenvalue_of_a_ramp_of_g_min_grey_levels_per_pixel() -> None:
    g = PARAMS.min_gradient_grey_per_px
    ramp = np.clip(40.0 + g * np.arange(W)[None, :].repeat(H, 0), 0, 255).astype(np.uint8)
    eigen = cv2.cornerEigenValsAndVecs(ramp, 7, 3)[..., 0]  # the larger eigenvalue, along the ramp
    np.testing.assert_allclose(eigen[H // 2, 10:50], PARAMS.min_eigenvalue, rtol=1e-5)


@pytest.mark.parametrize("image", [
    np.full((H, W), 128, np.uint8),  # uniform
    np.clip(60 + 1.0 * np.arange(W)[None, :] + 0.5 * np.arange(H)[:, None], 0, 255).astype(np.uint8),  # shading
    np.where((np.arange(W) // 4) % 2 == 0, 40, 200).astype(np.uint8)[None, :].repeat(H, 0),  # stripes: 1-D only
], ids=["uniform", "shading", "stripes"])
def test_untextured_images_score_zero(image: np.ndarray) -> None:
    score = localisation_score(np.full((H, W), 2.0), np.ones((H, W), bool), image, K, pose(), pose(), 1.0)
    assert score.fraction == 0.0 and score.textured_static_fraction == 0.0
    assert math.isnan(score.mean_motion_px)


def test_a_still_camera_has_zero_motion_and_scores_its_textured_static_fraction() -> None:
    depth = np.full((H, W), 2.0)
    depth[:, :16] = 0.0  # no return on the left quarter
    depth[:8, :] = np.inf  # nor at the top
    static = np.zeros((H, W), bool)
    static[:, :40] = True  # a person covers the right part
    image = noise_image()
    assert grid_count(texture_mask(image, PARAMS)) == grid_count(np.ones((H, W), bool))  # all textured
    T = pose(t=(1.0, 2.0, 0.5))
    score = localisation_score(depth, static, image, K, T, T.copy(), v_min_px=1e-9)
    expected = grid_count(static & (depth > 0) & np.isfinite(depth)) / grid_count(np.ones((H, W), bool))
    assert expected > 0.2
    assert score.textured_static_fraction == pytest.approx(expected, abs=0)
    assert score.fraction == score.textured_static_fraction
    assert score.mean_motion_px == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("depth_m", [1.0, 2.5])
def test_sideways_translation_moves_a_fronto_parallel_plane_by_f_t_over_z(depth_m: float) -> None:
    t_m = 0.03
    motion_px = F_PX * t_m / depth_m  # every pixel of a plane at constant z moves by the same amount
    T_now = pose(t=(0.4, -0.2, 1.0))
    T_next = T_now @ pose(t=(t_m, 0.0, 0.0))  # along the camera's own x axis
    depth = np.full((H, W), depth_m)
    image, static = noise_image(1), np.ones((H, W), bool)
    below = localisation_score(depth, static, image, K, T_now, T_next, v_min_px=motion_px * 0.99)
    above = localisation_score(depth, static, image, K, T_now, T_next, v_min_px=motion_px * 1.01)
    np.testing.assert_allclose(below.mean_motion_px, motion_px, rtol=1e-9)
    assert below.fraction == 0.0
    assert above.fraction == above.textured_static_fraction == 1.0


def test_forward_motion_is_zero_at_the_principal_point_and_grows_with_the_radius() -> None:
    z_m, t_m = 2.0, 0.1
    T_next_now = relative_motion(pose(), pose(t=(0.0, 0.0, t_m)))
    u = np.array([K[0, 2], K[0, 2] + 10.0, K[0, 2], K[0, 2] - 30.0])
    v = np.array([K[1, 2], K[1, 2], K[1, 2] - 20.0, K[1, 2] + 40.0])
    motion = true_image_motion_px(u, v, np.full(4, z_m), K, T_next_now)
    radius = np.hypot(u - K[0, 2], v - K[1, 2])
    np.testing.assert_allclose(motion, radius * t_m / (z_m - t_m), atol=1e-12)  # (u - cx) z / (z - t) - (u - cx)
    assert motion[0] == 0.0


def test_forward_drive_keeps_the_centre_and_a_lateral_view_loses_everything() -> None:
    # The robot drives 0.1 m along world x. The front camera looks along +x, the right camera along -y.
    # Columns are the camera's x, y, z axes in the world (OpenCV: x right, y down, z forward; world z up).
    R_front = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])  # z = +x, x = -y, y = -z
    R_right = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]])  # z = -y, x = -x, y = -z
    for R in (R_front, R_right):
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
    depth, image, static = np.full((H, W), 3.0), noise_image(2), np.ones((H, W), bool)
    step = pose(t=(0.1, 0.0, 0.0))
    front = localisation_score(depth, static, image, K, pose(R_front), step @ pose(R_front), v_min_px=1.0)
    side = localisation_score(depth, static, image, K, pose(R_right), step @ pose(R_right), v_min_px=1.0)
    # Front: motion r t / (z - t) < 1 px for r < 1 * 2.9 / 0.1 = 29 px: most of the 64 x 48 image.
    rows, cols = grid_pixels(H, W, PARAMS.stride_px)
    inside = np.hypot(cols + 0.5 - K[0, 2], rows + 0.5 - K[1, 2]) < (3.0 - 0.1) / 0.1
    assert front.fraction == pytest.approx(np.mean(inside), abs=0)
    # Side: every pixel moves f t / z = 50 * 0.1 / 3 = 1.67 px.
    assert side.fraction == 0.0
    np.testing.assert_allclose(side.mean_motion_px, F_PX * 0.1 / 3.0, rtol=1e-9)


def test_a_pure_rotation_is_discounted_and_its_parallax_free_motion_is_zero() -> None:
    # A yaw of 0.02 rad about the camera's own y axis moves every pixel by about f * 0.02 = 1 px, at any depth.
    c, s_ = math.cos(0.02), math.sin(0.02)
    R_yaw = np.array([[c, 0.0, s_], [0.0, 1.0, 0.0], [-s_, 0.0, c]])
    depth = np.random.default_rng(3).uniform(1.0, 5.0, (H, W))
    image, static = noise_image(4), np.ones((H, W), bool)
    plain = localisation_score(depth, static, image, K, pose(), pose(R_yaw), v_min_px=0.9)
    discounted = localisation_score(depth, static, image, K, pose(), pose(R_yaw), v_min_px=0.9,
                                    params=LocalisationParams(discount_rotation=True))
    assert plain.fraction == 0.0 and plain.mean_motion_px > 0.9
    assert discounted.fraction == discounted.textured_static_fraction == 1.0
    assert discounted.mean_motion_px == pytest.approx(0.0, abs=1e-9)


def test_the_discount_keeps_the_translations_parallax() -> None:
    # The same sideways step as above plus a rotation: with the discount, the motion is the translation's f t / z.
    c, s_ = math.cos(0.05), math.sin(0.05)
    R_yaw = np.array([[c, 0.0, s_], [0.0, 1.0, 0.0], [-s_, 0.0, c]])
    T_next_now = pose(R_yaw, (0.03, 0.0, 0.0))  # rotate, then step 3 cm along x in the next camera's frame
    u, v = np.array([W / 2 + 0.5]), np.array([H / 2 + 0.5])
    for z in (1.0, 2.5):
        motion = true_image_motion_px(u, v, [z], K, T_next_now, discount_rotation=True)
        rotated = R_yaw @ np.array([(u[0] - K[0, 2]) / F_PX * z, (v[0] - K[1, 2]) / F_PX * z, z])
        np.testing.assert_allclose(motion, F_PX * 0.03 / rotated[2], rtol=1e-9)


def test_points_that_end_behind_the_next_camera_never_count() -> None:
    motion = true_image_motion_px([W / 2], [H / 2], [0.5], K, relative_motion(pose(), pose(t=(0.0, 0.0, 1.0))))
    assert motion[0] == np.inf
    score = localisation_score(np.full((H, W), 0.5), np.ones((H, W), bool), noise_image(), K, pose(),
                               pose(t=(0.0, 0.0, 1.0)), v_min_px=1e6)
    assert score.fraction == 0.0 and score.textured_static_fraction == 1.0 and score.mean_motion_px == np.inf


def test_shape_mismatch_is_an_error() -> None:
    with pytest.raises(ValueError, match="share"):
        localisation_score(np.ones((H, W)), np.ones((H, W + 1), bool), noise_image(), K, pose(), pose(), 1.0)


def test_windowed_oracle_means_over_the_window_with_absent_cameras_as_zero() -> None:
    oracle = WindowedOracle(["front", "right", "back", "left"], window_frames=2)
    assert oracle.mean() == {"front": 0.0, "right": 0.0, "back": 0.0, "left": 0.0}
    oracle.push(0.0, {"front": 0.9, "right": 0.9, "back": 0.9, "left": 0.9})  # falls out of the window
    oracle.push(0.1, {"front": 0.2, "right": 0.6, "back": 0.4})
    oracle.push(0.2, {"front": 0.4, "right": 0.2, "back": 0.4, "left": 0.8})
    assert oracle.mean() == pytest.approx({"front": 0.3, "right": 0.4, "back": 0.4, "left": 0.4})
    # right, back and left tie at 0.4: rig order breaks the tie
    assert oracle.ranking() == ("right", "back", "left", "front")
    assert oracle.ranking(exclude={"right"}) == ("back", "left", "front")
    assert oracle.best() == "right" and oracle.best(exclude=("right", "back")) == "left"
    assert oracle.best(exclude=("front", "right", "back", "left")) is None
    with pytest.raises(ValueError, match="unknown cameras"):
        oracle.push(0.3, {"down": 1.0})


def test_window_matches_the_methods_queue_length() -> None:
    assert window_frames(18.0, 2.0) == 36  # paper 000's NF
    assert window_frames(20.0, 2.0) == 40 and window_frames(1.0, 0.1) == 1


def test_object_image_speed_is_f_dx_over_z_for_sideways_object_motion() -> None:
    T_cam = pose(t=(0.0, 0.0, -4.0))  # camera 4 m behind the object along its optical axis (world = camera axes)
    point_object = np.array([0.05, -0.02, 0.0])
    speed = object_image_speed_px(pose(), pose(t=(0.08, 0.0, 0.0)), point_object, T_cam, T_cam, INTRINSICS)
    assert speed == pytest.approx(F_PX * 0.08 / 4.0, rel=1e-12)
    # The same relative motion by moving the camera instead: same speed.
    moved = object_image_speed_px(pose(), pose(), point_object, T_cam, T_cam @ pose(t=(-0.08, 0.0, 0.0)), INTRINSICS)
    assert moved == pytest.approx(speed, rel=1e-12)
    # A turning object: the point rotates about the body origin.
    c, s = math.cos(0.1), math.sin(0.1)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    turned = object_image_speed_px(pose(), pose(R), point_object, T_cam, T_cam, INTRINSICS)
    assert turned == pytest.approx(F_PX / 4.0 * np.linalg.norm(R[:2, :2] @ point_object[:2] - point_object[:2]))
    assert math.isnan(object_image_speed_px(pose(), pose(), point_object, pose(t=(0, 0, 1.0)), T_cam, INTRINSICS))


def test_tracking_score_counts_only_fast_objects_of_interest() -> None:
    seg = np.full((10, 10), -1, np.int32)
    seg[:2, :] = 4  # object of interest, moving fast: 20 px
    seg[2:5, :] = 5  # object of interest, too slow: 30 px
    seg[5:6, :] = 6  # moving fast but not of interest: 10 px
    seg[6:7, :] = 7  # of interest, no speed given: 10 px
    speeds = {4: 3.0, 5: 2.0, 6: 9.0}
    assert tracking_score(seg, {4, 5, 7}, speeds, min_speed_px=2.0) == pytest.approx(0.2)
    assert tracking_score(seg, {4, 5, 7}, speeds, min_speed_px=1.5) == pytest.approx(0.5)
    assert tracking_score(seg, set(), speeds, min_speed_px=0.0) == 0.0
    assert identification_score(seg, [5, 7]) == pytest.approx(0.4)
    assert identification_score(seg, [99]) == 0.0


def test_segment_oracle_means_and_ranks_complete_segments_only() -> None:
    oracle = SegmentOracle(["a", "b", "c"], frames_per_segment=3)
    ticks = [
        (0.0, {"a": 1.0, "b": 2.0, "c": 0.0}),
        (0.5, {"a": 1.0, "b": 2.0, "c": 0.0}),
        (1.0, {"a": 4.0, "b": 2.0}),  # c missing: its mean is over the 2 frames it delivered
        (1.5, {"a": 0.0, "b": 1.0, "c": 1.0}),
        (2.0, {"a": 0.0, "b": 1.0, "c": 1.0}),
        (2.5, {"a": 0.0, "b": 1.0, "c": 1.0}),
        (3.0, {"a": 9.0, "b": 9.0, "c": 9.0}),  # incomplete third segment: not reported
    ]
    closed = [oracle.push(stamp, scores) for stamp, scores in ticks]
    assert [c is not None for c in closed] == [False, False, True, False, False, True, False]
    first, second = oracle.segments
    assert (first.index, first.start_stamp_s, first.end_stamp_s) == (0, 0.0, 1.0)
    assert dict(first.scores) == pytest.approx({"a": 2.0, "b": 2.0, "c": 0.0})
    assert first.ranking == ("a", "b", "c")  # a and b tie: rig order
    assert (second.start_stamp_s, second.end_stamp_s) == (1.5, 2.5)
    assert second.ranking == ("b", "c", "a")
    assert oracle.rankings() == [("a", "b", "c"), ("b", "c", "a")]

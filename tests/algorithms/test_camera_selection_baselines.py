"""The baselines on synthetic frames: the motion-energy cue and the feature counter's sensor scaling."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from rigbench.algorithms.camera_selection import MostFeatures, MotionEnergy, MotionEnergyParams
from rigbench.algorithms.camera_selection.baselines import motion_energy, noise_energy_grey
from rigbench.algorithms.types import CameraIntrinsics, Frame

H, W = 120, 160  # small: the energy is a per-pixel mean, nothing in it depends on the size
INTRINSICS = CameraIntrinsics(W, H, 123.5, 123.5, W / 2, H / 2)
RATE_HZ = 10.0
NOISE_SIGMA_GREY = 2.0


def texture(rng: np.random.Generator, height: int, width: int, sigma_px: float = 1.0) -> np.ndarray:
    blurred = cv2.GaussianBlur(rng.random((height, width), dtype=np.float32), (0, 0), sigma_px)
    return cv2.normalize(blurred, None, 0, 255, cv2.NORM_MINMAX)  # float32, 0..255


def noisy(image: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """The sensor: additive Gaussian noise of NOISE_SIGMA_GREY, rounded and clipped to uint8."""
    return np.clip(np.rint(image + rng.normal(0.0, NOISE_SIGMA_GREY, image.shape)), 0, 255).astype(np.uint8)


def frames_at(k: int, images: dict[str, np.ndarray], intrinsics: CameraIntrinsics = INTRINSICS):
    return {c: Frame(k, k / RATE_HZ, c, intrinsics, img) for c, img in images.items()}


def test_the_threshold_is_a_factor_over_what_noise_alone_gives():
    # E|N1 - N2| for two independent N(0, s): s * sqrt(2) * sqrt(2 / pi)
    assert noise_energy_grey(2.0) == pytest.approx(2.0 * math.sqrt(2.0) * math.sqrt(2.0 / math.pi))
    assert MotionEnergyParams().threshold_grey == pytest.approx(3.0 * 2.0 * 2.0 / math.sqrt(math.pi))
    # and a still view under that noise measures it (mid-grey texture: no clipping)
    rng = np.random.default_rng(0)
    scene = 40.0 + 0.7 * texture(rng, 240, 320)
    energies = [motion_energy(noisy(scene, rng), noisy(scene, rng)) for _ in range(5)]
    assert energies == pytest.approx([noise_energy_grey(NOISE_SIGMA_GREY)] * 5, rel=0.03)


def _still_rig(rng, cameras=("front", "back", "left")):
    return {c: 40.0 + 0.7 * texture(rng, H, W) for c in cameras}


def test_a_still_scene_never_switches():
    rng = np.random.default_rng(1)
    scenes = _still_rig(rng)
    policy = MotionEnergy(window_s=0.5)
    policy.reset(tuple(scenes), "front", RATE_HZ)
    selections = [policy.step(frames_at(k, {c: noisy(s, rng) for c, s in scenes.items()})) for k in range(20)]
    assert not any(s.blocked for s in selections)
    assert all(s.main_camera == "front" for s in selections)
    means = selections[-1].debug["window_mean_grey"]
    assert all(v < MotionEnergyParams().threshold_grey / 2 for v in means.values())


def _occluded_run(occluder_px_per_frame: float, n_frames: int, window_s: float, still_twins: bool = False):
    """front: a textured occluder over 3/4 of the view sliding right; back: a small patch moving (some energy);
    left: still. With `still_twins`, back is as still as left (identical frames), for the tie-break."""
    rng = np.random.default_rng(2)
    scenes = _still_rig(rng)
    occluder = texture(rng, H, 2 * W, 2.0)
    patch = texture(rng, 30, 200, 1.0)
    policy = MotionEnergy(window_s=window_s)
    policy.reset(tuple(scenes), "front", RATE_HZ)
    selections = []
    for k in range(n_frames):
        front = scenes["front"].copy()
        x0 = int(occluder_px_per_frame * k)
        front[:, : 3 * W // 4] = occluder[:, x0 : x0 + 3 * W // 4]  # the view, 3/4 covered, texture sliding
        back = scenes["back"].copy()
        back[:30, :40] = patch[:, 3 * k : 3 * k + 40]
        left = noisy(scenes["left"], rng)
        images = {"front": noisy(front, rng), "back": left.copy() if still_twins else noisy(back, rng), "left": left}
        selections.append(policy.step(frames_at(k, images)))
    return selections


def test_a_large_moving_occluder_switches_to_the_stillest_camera_once_the_window_is_full():
    window_s = 0.5
    nf = round(RATE_HZ * window_s)
    selections = _occluded_run(6.0, n_frames=nf + 4, window_s=window_s)
    # the first pair is (0, 1), queued at tick 1: the window holds nf pairs from tick nf on
    assert not any(s.blocked for s in selections[:nf])
    assert all(s.main_camera == "front" for s in selections[:nf])
    assert selections[nf].blocked and selections[nf].main_camera == "left"
    assert selections[nf].debug["switched_from"] == "front"
    means = selections[nf].debug["window_mean_grey"]
    assert means["front"] > MotionEnergyParams().threshold_grey > means["back"] > means["left"]
    assert all(s.main_camera == "left" and not s.blocked for s in selections[nf + 1 :])  # the new view is kept


def test_ties_go_to_camera_order():
    selections = _occluded_run(6.0, n_frames=7, window_s=0.5, still_twins=True)
    assert selections[5].debug["window_mean_grey"]["back"] == selections[5].debug["window_mean_grey"]["left"]
    assert selections[5].main_camera == "back"


def test_a_missing_frame_breaks_the_pair():
    rng = np.random.default_rng(3)
    scenes = _still_rig(rng, ("a", "b"))
    policy = MotionEnergy(window_s=1.0)
    policy.reset(("a", "b"), "a", RATE_HZ)
    policy.step(frames_at(0, {c: noisy(s, rng) for c, s in scenes.items()}))
    policy.step(frames_at(1, {"a": noisy(scenes["a"], rng)}))
    third = policy.step(frames_at(2, {c: noisy(s, rng) for c, s in scenes.items()}))
    assert set(third.debug["energy_grey"]) == {"a"}  # b's frames 0 and 2 are not a pair
    assert "b" not in third.scores


# -- MostFeatures scales its counts with the image (as velocity_map does) -------------------------------------------
@pytest.mark.parametrize(
    ("width", "height", "scale", "expected"),
    [(320, 240, True, (500, 100)), (160, 120, True, (125, 25)), (640, 480, True, (2000, 400)),
     (160, 120, False, (500, 100))],
)
def test_most_features_cap_and_threshold_follow_the_image_area(width, height, scale, expected):
    intrinsics = CameraIntrinsics(width, height, 247.0 * width / 320, 247.0 * width / 320, width / 2, height / 2)
    policy = MostFeatures(scale_to_sensor=scale)
    policy.reset(("a",), "a", RATE_HZ)
    image = texture(np.random.default_rng(4), height, width, 1.5 * width / 320).astype(np.uint8)
    selection = policy.step(frames_at(0, {"a": image}, intrinsics))
    assert (selection.debug["orb_cap"]["a"], selection.debug["min_features"]["a"]) == expected
    assert selection.scores["a"] <= expected[0]


def _free_view_margin(width: int, height: int, scale: bool) -> float:
    """Keypoints of a free textured view over the blocking threshold, and a check that a flat view switches."""
    intrinsics = CameraIntrinsics(width, height, 247.0 * width / 320, 247.0 * width / 320, width / 2, height / 2)
    free = texture(np.random.default_rng(5), height, width, 1.5 * width / 320).astype(np.uint8)
    policy = MostFeatures(scale_to_sensor=scale)
    policy.reset(("a", "b"), "a", RATE_HZ)
    first = policy.step(frames_at(0, {"a": free, "b": free}, intrinsics))
    assert not first.blocked
    second = policy.step(frames_at(1, {"a": np.full_like(free, 128), "b": free}, intrinsics))
    assert second.blocked and second.main_camera == "b"
    return first.scores["a"] / first.debug["min_features"]["a"]


def test_most_features_keeps_a_small_free_view_as_far_from_its_threshold_as_at_the_reference():
    # the same kind of scene at 320 x 240 and at 160 x 120 (blur in proportion): scaled, the free view is as many
    # times over its threshold as at the reference; unscaled, ORB finds too few corners on the small image
    reference = _free_view_margin(320, 240, scale=True)
    assert _free_view_margin(160, 120, scale=True) == pytest.approx(reference, rel=0.25)
    assert _free_view_margin(160, 120, scale=False) < 0.75 * reference

"""The SelectionPolicy contract: every policy of the package follows it, and users can plug their own by path."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from rigbench.algorithms.camera_selection import check_params, policy_factory
from rigbench.algorithms.camera_selection import (
    FeatureLifetimeSelector,
    KeepMain,
    MostFeatures,
    MotionEnergy,
    PolicyLoadError,
    SegmentSelection,
    Selection,
    SelectionPolicy,
    UsesCalibration,
    UsesOdometry,
    VelocityMapSelector,
    load_policy,
)
from rigbench.algorithms.types import (
    CameraCalibration,
    CameraIntrinsics,
    EncoderReading,
    Frame,
    OdometryReading,
    Pose2D,
)

H, W = 240, 320
INTRINSICS = CameraIntrinsics(W, H, 247.0, 247.0, W / 2, H / 2)
RATE_HZ = 10.0


def texture(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    blurred = cv2.GaussianBlur(rng.random((H, W), dtype=np.float32), (0, 0), 3.0)
    return cv2.normalize(blurred, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


def frames_at(index: int, images: dict[str, np.ndarray]) -> dict[str, Frame]:
    return {c: Frame(index, index / RATE_HZ, c, INTRINSICS, img) for c, img in images.items()}


class PreferFront:
    """The example of base.py's docstring, verbatim in behaviour."""

    def __init__(self, preferred: str = "front/left") -> None:
        self.preferred = preferred

    def reset(self, cameras, main_camera, rate_hz):
        self._main = self.preferred if self.preferred in cameras else main_camera

    def step(self, frames):
        stamp_s = max(f.stamp_s for f in frames.values())
        return Selection(stamp_s, self._main, blocked=False, scores={self._main: 1.0}, debug={})


POLICIES = {
    "rigbench.algorithms.camera_selection:VelocityMapSelector": {"window_s": 0.3},
    "rigbench.algorithms.camera_selection:FeatureLifetimeSelector": {"segment_s": 0.3},
    "rigbench.algorithms.camera_selection:KeepMain": {},
    "rigbench.algorithms.camera_selection:MostFeatures": {"min_features": 50},
    "rigbench.algorithms.camera_selection:MotionEnergy": {"window_s": 0.2},
    "rigbench.algorithms.camera_selection:VelocityMapSelector#ego": {"window_s": 0.3, "ego_compensation": True},
    f"{__name__}:PreferFront": {"preferred": "b"},
}


@pytest.mark.parametrize("path", sorted(POLICIES))
def test_every_policy_follows_the_contract_with_any_camera_names(path):
    policy = load_policy(path.partition("#")[0], POLICIES[path])
    assert isinstance(policy, SelectionPolicy)
    cameras = ("a", "b", "c")  # neither paper's names: the code must not assume them
    images = {"a": texture(0), "b": texture(1), "c": texture(2)}
    policy.reset(cameras, "a", RATE_HZ)
    _feed_the_hooks(policy, cameras)
    for k in range(4):
        selection = policy.step(frames_at(k, images))
        assert isinstance(selection, Selection)
        assert selection.main_camera in cameras
        assert selection.stamp_s == pytest.approx(k / RATE_HZ)
        assert isinstance(selection.blocked, bool)
        assert set(selection.scores) <= set(cameras)
        assert all(isinstance(v, float) for v in selection.scores.values())


def _feed_the_hooks(policy, cameras) -> None:
    """What the camera-selection host does for a policy with the optional hooks (a still robot)."""
    if isinstance(policy, UsesCalibration):
        policy.set_calibration({c: CameraCalibration(c, INTRINSICS, np.eye(4), RATE_HZ) for c in cameras})
    if isinstance(policy, UsesOdometry):
        policy.observe_odometry(OdometryReading(0.0, Pose2D(0.0, 0.0, 0.0), EncoderReading(0.0, 0, 0)))


def test_the_hooks_are_optional():
    # the docstring's plugin has neither hook and is still a policy; the velocity map has both
    plugin = PreferFront()
    assert isinstance(plugin, SelectionPolicy)
    assert not isinstance(plugin, UsesCalibration) and not isinstance(plugin, UsesOdometry)
    assert isinstance(VelocityMapSelector(), UsesCalibration) and isinstance(VelocityMapSelector(), UsesOdometry)
    for policy in (KeepMain(), MostFeatures(), MotionEnergy(), FeatureLifetimeSelector()):
        assert not isinstance(policy, UsesCalibration) and not isinstance(policy, UsesOdometry)


def test_selection_is_frozen():
    selection = Selection(0.0, "a", False, {"a": 1.0}, {})
    with pytest.raises(dataclasses.FrozenInstanceError):
        selection.main_camera = "b"  # type: ignore[misc]
    segment = SegmentSelection(0, 0.0, 1.9, ("a",), (), {"a": 1.0}, {})
    with pytest.raises(dataclasses.FrozenInstanceError):
        segment.index = 1  # type: ignore[misc]


@pytest.mark.parametrize(
    ("path", "params", "match"),
    [
        ("rigbench.algorithms.camera_selection.VelocityMapSelector", {}, "package.module:Class"),
        ("rigbench.algorithms.no_such_module:X", {}, "cannot import"),
        ("rigbench.algorithms.camera_selection:NoSuchPolicy", {}, "no attribute"),
        ("rigbench.algorithms.camera_selection:__all__", {}, "not a policy class"),
        ("rigbench.algorithms.camera_selection:VelocityMapSelector", {"no_such_param": 1}, "rejected params"),
        ("rigbench.algorithms.camera_selection.base:stamp_of", {}, "not a policy class"),
        (f"{__name__}:texture", {"seed": 0}, "not a policy class"),
        ("os:system", {"command": "touch /tmp/rigbench-never"}, "not a policy class"),
        ("subprocess:Popen", {"args": ["true"]}, "has no reset"),
    ],
)
def test_bad_policy_paths_and_params_are_named(path, params, match):
    with pytest.raises(PolicyLoadError, match=match):
        load_policy(path, params)


class _Recorder:
    built = 0

    def __init__(self, gain: float = 1.0) -> None:
        _Recorder.built += 1

    def reset(self, cameras, main_camera, rate_hz): ...

    def step(self, frames): ...


def test_checking_params_calls_nothing_and_factories_must_be_marked():
    check_params(f"{__name__}:_Recorder", {"gain": 2.0})
    assert _Recorder.built == 0  # the signature was checked, the class never called
    with pytest.raises(PolicyLoadError, match="does not take params"):
        check_params(f"{__name__}:_Recorder", {"gian": 2.0})

    def build(**params):
        return _Recorder(**params)

    globals()["_build"] = build
    with pytest.raises(PolicyLoadError, match="not a policy class"):
        check_params(f"{__name__}:_build", {})
    globals()["_built_marked"] = policy_factory(build)
    check_params(f"{__name__}:_built_marked", {"gain": 1.0})
    assert _Recorder.built == 0


@pytest.mark.parametrize("policy", [VelocityMapSelector(), FeatureLifetimeSelector(), KeepMain(), MostFeatures(),
                                    MotionEnergy()])
def test_reset_and_step_check_their_inputs(policy):
    with pytest.raises(ValueError, match="main camera"):
        policy.reset(("a", "b"), "z", RATE_HZ)
    with pytest.raises(ValueError, match="unique"):
        policy.reset(("a", "a"), "a", RATE_HZ)
    with pytest.raises(ValueError, match="rate_hz"):
        policy.reset(("a", "b"), "a", 0.0)
    policy.reset(("a", "b"), "a", RATE_HZ)
    with pytest.raises(ValueError, match="unknown cameras"):
        policy.step(frames_at(0, {"a": texture(0), "x": texture(1)}))
    with pytest.raises(ValueError, match="under the name"):
        policy.step({"a": Frame(0, 0.0, "b", INTRINSICS, texture(0))})


def test_keep_main_never_switches():
    policy = KeepMain()
    policy.reset(("front", "back"), "back", RATE_HZ)
    flat = np.zeros((H, W), np.uint8)
    selections = [policy.step(frames_at(k, {"front": texture(0), "back": flat})) for k in range(3)]
    assert [s.main_camera for s in selections] == ["back"] * 3


def test_most_features_switches_to_the_richest_view_when_the_main_is_poor():
    policy = MostFeatures(min_features=100)
    policy.reset(("front", "back", "left"), "front", RATE_HZ)
    flat = np.full((H, W), 128, np.uint8)
    half = texture(4)
    half[:, : W * 3 // 4] = 128  # texture on a quarter of the image only: fewer keypoints
    first = policy.step(frames_at(0, {"front": texture(3), "back": half, "left": flat}))
    assert first.main_camera == "front" and not first.blocked
    second = policy.step(frames_at(1, {"front": flat, "back": half, "left": texture(5)}))
    assert second.blocked and second.main_camera == "left"
    assert second.scores["left"] > second.scores["back"] > second.scores["front"] == 0.0


def test_policies_accept_rgb_frames():
    rgb = np.repeat(texture(6)[:, :, None], 3, axis=2)
    for policy in (VelocityMapSelector(), FeatureLifetimeSelector(), MostFeatures(), MotionEnergy()):
        policy.reset(("a",), "a", RATE_HZ)
        policy.step(frames_at(0, {"a": rgb}))
        assert policy.step(frames_at(1, {"a": rgb})).main_camera == "a"

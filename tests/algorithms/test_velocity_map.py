"""Paper 000's velocity map on synthetic frames with known motion (random textures shifted by known pixels)."""

from __future__ import annotations

from types import MappingProxyType

import cv2
import numpy as np
import pytest

from rigbench.algorithms.camera_selection import velocity_map as vm
from rigbench.algorithms.types import CameraIntrinsics, Frame

H, W = 240, 320
INTRINSICS = CameraIntrinsics(W, H, 247.0, 247.0, W / 2, H / 2)
CAMERAS = ("front", "back", "left", "right")
SHIFT_PX = 6  # per frame: well above V_min = 1 px/frame


def texture(rng: np.random.Generator, height: int, width: int, sigma_px: float = 1.5) -> np.ndarray:
    """Blurred uniform noise stretched to 0..255: corners everywhere, smooth enough for LK."""
    blurred = cv2.GaussianBlur(rng.random((height, width), dtype=np.float32), (0, 0), sigma_px)
    return cv2.normalize(blurred, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


def view(canvas: np.ndarray, x0_px: int) -> np.ndarray:
    """The 320 x 240 window of `canvas` starting at column x0_px (so shifting x0 moves the texture left)."""
    return np.ascontiguousarray(canvas[:H, x0_px : x0_px + W])


def frame(camera: str, index: int, image: np.ndarray, rate_hz: float) -> Frame:
    return Frame(index=index, stamp_s=index / rate_hz, camera=camera, intrinsics=INTRINSICS, image=image)


def test_still_texture_gives_only_static_features():
    image = texture(np.random.default_rng(0), H, W)
    features = vm.static_features(image, image.copy(), vm.Params())
    assert len(features.keypoints_px) > 300
    assert features.count == len(features.keypoints_px)
    np.testing.assert_allclose(features.flow_px, 0.0, atol=0.05)


def test_shifted_texture_gives_no_static_features():
    canvas = texture(np.random.default_rng(1), H, W + 40)
    prev, nxt = view(canvas, 0), view(canvas, SHIFT_PX)  # content moves 6 px to the left
    features = vm.static_features(prev, nxt, vm.Params())
    assert len(features.keypoints_px) > 300
    assert features.count == 0
    tracked = ~np.isnan(features.flow_px[:, 0])
    # the flow it measured is the true shift, so "not static" is for the right reason
    np.testing.assert_allclose(np.median(features.flow_px[tracked], axis=0), [-SHIFT_PX, 0.0], atol=0.1)


def test_lost_tracks_are_not_static():
    keypoints = np.array([[50.0, 50.0], [100.0, 80.0]], np.float32)
    flow = np.array([[0.1, 0.0], [np.nan, np.nan]], np.float32)
    features = vm.classify_static(keypoints, flow, vm.Params())
    assert features.static.tolist() == [True, False]


def test_histogram_uses_the_fixed_range():
    params = vm.Params(bins=5, orb_features=500)
    # edges 0, 100, 200, 300, 400, 500; 500 (and anything clipped above) goes to the last bin
    assert vm.bin_indices([0, 99, 100, 399, 400, 500, 600], params).tolist() == [0, 0, 1, 3, 4, 4, 4]
    assert vm.histogram([0, 99, 150, 450, 500], params).tolist() == [2, 1, 0, 0, 2]
    assert vm.mode_bin(np.array([2, 1, 0, 0, 2])) == 0  # ties: the lower bin
    assert vm.is_blocked([0, 99, 5], 3, params)
    assert not vm.is_blocked([0, 99], 3, params)  # queue not full yet
    assert not vm.is_blocked([0, 100, 5], 3, params)


def _state_with_queues(queues: dict[str, tuple[int, ...]], main: str) -> vm.State:
    cams = {name: vm.CameraState(q, None, None, None) for name, q in queues.items()}
    return vm.State(tuple(queues), main, 4, MappingProxyType(cams), 0)


@pytest.mark.parametrize(
    ("queues", "expected"),
    [
        # highest mode bin wins even against a higher mean
        ({"front": (0,) * 4, "back": (250, 250, 250, 0), "left": (450, 450, 0, 0), "right": (0,) * 4}, "back"),
        # same mode bin (4): more frames in it wins
        ({"front": (0,) * 4, "back": (450, 450, 450, 0), "left": (499, 499, 0, 0), "right": (0,) * 4}, "back"),
        # same mode bin and count: higher mean wins
        ({"front": (0,) * 4, "back": (420, 420, 420, 420), "left": (480, 480, 480, 480), "right": (0,) * 4}, "left"),
        # all equal: camera order
        ({"front": (0,) * 4, "back": (0,) * 4, "left": (300,) * 4, "right": (300,) * 4}, "left"),
    ],
)
def test_next_main_has_the_highest_mode(queues, expected):
    assert vm.best_other_camera(_state_with_queues(queues, "front"), vm.Params()) == expected


def _run(policy: vm.VelocityMapSelector, images: dict[str, list[np.ndarray]], rate_hz: float):
    n = len(next(iter(images.values())))
    return [policy.step({c: frame(c, k, images[c][k], rate_hz) for c in images}) for k in range(n)]


def test_switch_happens_exactly_when_the_queue_is_all_in_the_first_bin():
    rate_hz, window_s = 10.0, 1.0
    nf = round(rate_hz * window_s)
    n_frames = 2 * nf + 3
    rng = np.random.default_rng(2)
    canvas = texture(rng, H, W + SHIFT_PX * n_frames)
    still = {c: texture(rng, H, W) for c in CAMERAS[1:]}
    # front: still for frames 0..nf-1, then the texture slides 6 px/frame; pair (nf-1, nf) is the first moving one
    front = [view(canvas, 0 if k < nf else SHIFT_PX * (k - nf + 1)) for k in range(n_frames)]
    images = {"front": front, **{c: [still[c]] * n_frames for c in CAMERAS[1:]}}
    policy = vm.VelocityMapSelector(window_s=window_s)
    policy.reset(CAMERAS, "front", rate_hz)
    selections = _run(policy, images, rate_hz)

    # Counts for frames 0..nf-2 are high, from frame nf-1 on they are 0. The count of frame j is queued at
    # tick j+1, so the queue (last nf counts) holds only zeros from tick (nf-1) + nf on.
    switch_tick = 2 * nf - 1
    assert [s.blocked for s in selections[:switch_tick]] == [False] * switch_tick
    assert all(s.main_camera == "front" for s in selections[:switch_tick])
    assert selections[switch_tick].blocked
    assert selections[switch_tick].main_camera != "front"
    assert selections[switch_tick].debug["switched_from"] == "front"
    assert selections[switch_tick].debug["queues"]["front"] == (0,) * nf
    # the new main is kept (it is not blocked), although front is still blocked
    new_main = selections[switch_tick].main_camera
    assert all(s.main_camera == new_main and not s.blocked for s in selections[switch_tick + 1 :])


def test_debug_has_histograms_queues_and_keypoints_one_frame_late():
    rate_hz = 10.0
    image = texture(np.random.default_rng(3), H, W)
    policy = vm.VelocityMapSelector(window_s=1.0)
    policy.reset(CAMERAS, "front", rate_hz)
    first = policy.step({c: frame(c, 0, image, rate_hz) for c in CAMERAS})
    assert first.debug["queues"] == {c: () for c in CAMERAS}
    assert first.debug["static_px"] == {}
    second = policy.step({c: frame(c, 1, image, rate_hz) for c in CAMERAS})
    for c in CAMERAS:
        (count,) = second.debug["queues"][c]
        assert count == len(second.debug["static_px"][c]) > 300
        assert len(second.debug["moving_px"][c]) == 0
        assert second.debug["histograms"][c].tolist() == [0, 0, 0, 0, 1]
        assert second.debug["count_stamp_s"][c] == 0.0
        assert second.scores[c] == count


def test_next_main_is_the_camera_with_the_most_static_features():
    rate_hz, window_s = 10.0, 0.5
    nf = round(rate_hz * window_s)
    n_frames = nf + 1  # nf counts: the queues are full at the last tick
    rng = np.random.default_rng(4)
    moving = texture(rng, H, W + SHIFT_PX * n_frames)

    def partly_static(still_fraction: float) -> list[np.ndarray]:
        """A still texture on the left `still_fraction` of the image, a moving one on the rest."""
        still = texture(rng, H, W)
        split = int(W * still_fraction)
        images = []
        for k in range(n_frames):
            image = view(moving, SHIFT_PX * k).copy()
            image[:, :split] = still[:, :split]
            images.append(image)
        return images

    images = {"front": [np.full((H, W), 128, np.uint8)] * n_frames,  # flat: no keypoints, blocked
              "back": partly_static(0.0), "left": partly_static(0.35), "right": partly_static(0.85)}
    policy = vm.VelocityMapSelector(window_s=window_s)
    policy.reset(CAMERAS, "front", rate_hz)
    last = _run(policy, images, rate_hz)[-1]
    modes = last.debug["mode_bins"]
    assert modes["front"] == 0 and modes["back"] == 0
    assert modes["right"] > modes["left"] > 0
    assert last.blocked and last.main_camera == "right"


def test_main_is_kept_when_every_other_view_is_blocked_too():
    rate_hz = 10.0
    flat = np.full((H, W), 90, np.uint8)
    policy = vm.VelocityMapSelector(window_s=0.3)
    policy.reset(CAMERAS, "back", rate_hz)
    selections = [policy.step({c: frame(c, k, flat, rate_hz) for c in CAMERAS}) for k in range(5)]
    assert selections[-1].blocked
    assert all(s.main_camera == "back" for s in selections)


def test_missing_camera_breaks_its_frame_pair():
    rate_hz = 10.0
    image = texture(np.random.default_rng(5), H, W)
    policy = vm.VelocityMapSelector()
    policy.reset(("a", "b"), "a", rate_hz)
    policy.step({"a": frame("a", 0, image, rate_hz), "b": frame("b", 0, image, rate_hz)})
    policy.step({"a": frame("a", 1, image, rate_hz)})
    third = policy.step({"a": frame("a", 2, image, rate_hz), "b": frame("b", 2, image, rate_hz)})
    assert len(third.debug["queues"]["a"]) == 2
    assert third.debug["queues"]["b"] == ()  # frames 0 and 2 are not a consecutive pair


def test_dense_farneback_flow_agrees_on_static_and_moving():
    canvas = texture(np.random.default_rng(6), H, W + 40)
    params = vm.Params(flow="farneback")
    still = vm.static_features(view(canvas, 0), view(canvas, 0), params)
    moved = vm.static_features(view(canvas, 0), view(canvas, SHIFT_PX), params)
    assert still.count == len(still.keypoints_px)
    assert moved.count < 0.05 * len(moved.keypoints_px)


def test_state_is_frozen():
    state = vm.init(vm.Params(), CAMERAS, "front", 18.0)
    assert state.queue_len == 36  # the paper's NF at 18 fps and 2 s
    with pytest.raises(AttributeError):
        state.main_camera = "back"  # type: ignore[misc]
    with pytest.raises(TypeError):
        state.per_camera["front"] = None  # type: ignore[index]


def test_motion_beyond_the_lk_range_is_still_not_static():
    # 40 px/frame is past what a 15 px window over 2 levels follows; the flow it returns is wrong, but seldom small
    canvas = texture(np.random.default_rng(7), H, W + 60)
    params = vm.Params()
    features = vm.static_features(view(canvas, 0), view(canvas, 40), params)
    assert features.count <= 0.05 * len(features.keypoints_px)
    assert vm.bin_indices([features.count], params)[0] == 0  # the view still reads as blocked


# The first 8 ticks of bench.synthetic_streams(16, seed=0) (scenarios/families/camera_selection/bench.py: front
# still, back 0.5, left 3, right 6 px/frame), main camera left, window_s 0.25 (NF = 4): per tick the main camera,
# `blocked` and the (front, back, left, right) counts queued, as the velocity map computed them before its
# bookkeeping was trimmed (OpenCV 5.1.0; ORB and LK may round differently in another build, which skips this).
RECORDED_BENCH_TICKS = [
    ("left", False, (None, None, None, None)),
    ("left", False, (474, 470, 0, 0)),
    ("left", False, (474, 466, 0, 0)),
    ("left", False, (474, 471, 0, 0)),
    ("front", True, (474, 466, 0, 0)),  # left is blocked; front wins over back on the queue mean
    ("front", False, (474, 470, 0, 0)),
    ("front", False, (474, 471, 0, 0)),
    ("front", False, (474, 472, 0, 0)),
]


def _debug_equal(a, b) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_debug_equal(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and np.array_equal(a, b)
    return a == b


@pytest.mark.skipif(cv2.__version__ != "5.1.0", reason="counts recorded with OpenCV 5.1.0")
def test_the_benchmark_streams_give_the_recorded_selections_with_and_without_threads():
    from rigbench.scenarios.families.camera_selection.bench import RATE_HZ, synthetic_streams

    ticks = synthetic_streams(16, seed=0)[: len(RECORDED_BENCH_TICKS)]
    runs = []
    for workers in (1, 2):
        policy = vm.VelocityMapSelector(window_s=0.25, workers=workers)
        policy.reset(CAMERAS, "left", RATE_HZ)
        runs.append([policy.step(frames) for frames in ticks])
    got = [(s.main_camera, s.blocked, tuple(s.debug["queues"][c][-1] if s.debug["queues"][c] else None
                                            for c in CAMERAS)) for s in runs[0]]
    assert got == RECORDED_BENCH_TICKS
    for sequential, threaded in zip(*runs, strict=True):
        assert (threaded.main_camera, threaded.blocked, threaded.scores) == (sequential.main_camera,
                                                                             sequential.blocked, sequential.scores)
        assert _debug_equal(dict(threaded.debug), dict(sequential.debug))

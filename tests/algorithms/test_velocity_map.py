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


# -- other sensors than the paper's (issue 13: 640 x 480 and 30 fps without retuning) --------------------------------
def _intrinsics(width: int, height: int, fx: float) -> CameraIntrinsics:
    return CameraIntrinsics(width, height, fx, fx, width / 2, height / 2)


def test_sensor_params_are_the_parameters_at_the_reference_sensor():
    params = vm.Params()
    at_reference = vm.sensor_params(params, INTRINSICS, 18.0)
    assert (at_reference.orb_features, at_reference.orb_levels, at_reference.v_min_px) == (500, 8, 1.0)
    # 640 x 480 with the same field of view (fx doubles) at 30 fps: 4x the area, 2x the px per radian, and the
    # same angular rate spread over 30 / 18 as many frames
    vga = vm.sensor_params(params, _intrinsics(640, 480, 494.0), 30.0)
    assert (vga.orb_features, vga.orb_levels) == (2000, 12)
    assert vga.v_min_px == pytest.approx(1.0 * 2 * 18 / 30)
    qqvga = vm.sensor_params(params, _intrinsics(160, 120, 123.5), 18.0)
    assert (qqvga.orb_features, qqvga.orb_levels, qqvga.v_min_px) == (125, 4, 0.5)
    unscaled = vm.Params(scale_to_sensor=False)
    assert vm.sensor_params(unscaled, _intrinsics(640, 480, 494.0), 30.0) is unscaled


def _recorded_run(ticks, **params):
    policy = vm.VelocityMapSelector(window_s=0.25, **params)
    policy.reset(CAMERAS, "left", 18.0)
    return policy, [policy.step(frames) for frames in ticks]


def _same_selections(a, b) -> bool:
    return all((x.main_camera, x.blocked, dict(x.scores)) == (y.main_camera, y.blocked, dict(y.scores))
               and _debug_equal(dict(x.debug), dict(y.debug)) for x, y in zip(a, b, strict=True))


def test_scaling_changes_nothing_at_the_reference_sensor():
    from rigbench.scenarios.families.camera_selection.bench import RATE_HZ, synthetic_streams

    assert RATE_HZ == 18.0  # the benchmark streams are the reference sensor: 320 x 240, f = 247 px
    ticks = synthetic_streams(12, seed=1)
    _, scaled = _recorded_run(ticks)
    _, unscaled = _recorded_run(ticks, scale_to_sensor=False)
    assert _same_selections(scaled, unscaled)


@pytest.mark.parametrize(("width", "height", "fx", "blur_px"), [(160, 120, 123.5, 0.75), (640, 480, 494.0, 3.0)])
def test_a_free_view_reads_in_the_last_bin_at_any_image_size(width, height, fx, blur_px):
    # the same kind of scene as the 320 x 240 tests (blur in proportion to the image), still
    image = texture(np.random.default_rng(8), height, width, blur_px)
    intrinsics = _intrinsics(width, height, fx)
    modes = {}
    for scale in (True, False):
        policy = vm.VelocityMapSelector(window_s=0.1, scale_to_sensor=scale)
        policy.reset(("a",), "a", 18.0)
        for k in range(3):
            last = policy.step({"a": Frame(k, k / 18.0, "a", intrinsics, image)})
        modes[scale] = last.debug["mode_bins"]["a"]
        assert last.debug["queues"]["a"][-1] == len(last.debug["static_px"]["a"])  # every keypoint static
    assert modes[True] == 4
    if width < 320:  # unscaled, ORB finds about half of a 500 cap on the small image: a free view reads bin 2
        assert modes[False] < 4


@pytest.mark.parametrize(
    ("width", "height", "fx", "rate_hz", "shift_px", "static_when_scaled"),
    [
        # fx = 494 px at 18 fps: 1.5 px/frame is 1.5 * 18 / 494 = 0.055 rad/s, at the reference
        # 0.055 * 247 / 18 = 0.75 px/frame, below V_min: static (V_min here 2 px/frame); unscaled it moves
        (640, 480, 494.0, 18.0, 1.5, True),
        # the reference camera at 9 fps: 1.5 px/frame is 0.75 px per 18 fps frame, static (V_min 2 px/frame)
        (320, 240, 247.0, 9.0, 1.5, True),
        # at 36 fps: 0.7 px/frame is 1.4 px per 18 fps frame, moving (V_min 0.5 px/frame); unscaled static
        (320, 240, 247.0, 36.0, 0.7, False),
    ],
)
def test_v_min_is_an_angular_rate_at_any_focal_length_and_rate(width, height, fx, rate_hz, shift_px,
                                                               static_when_scaled):
    canvas = texture(np.random.default_rng(9), height, width + 8, 1.5 * width / 320).astype(np.float32)
    images = [np.ascontiguousarray(cv2.warpAffine(canvas, np.float32([[1, 0, shift_px * k], [0, 1, 0]]),
                                                  (width, height)).astype(np.uint8)) for k in range(2)]
    intrinsics = _intrinsics(width, height, fx)
    static_share = {}
    for scale in (True, False):
        policy = vm.VelocityMapSelector(window_s=0.1, scale_to_sensor=scale)
        policy.reset(("a",), "a", rate_hz)
        last = [policy.step({"a": Frame(k, k / rate_hz, "a", intrinsics, images[k])}) for k in range(2)][-1]
        total = len(last.debug["static_px"]["a"]) + len(last.debug["moving_px"]["a"])
        static_share[scale] = last.debug["queues"]["a"][-1] / total
    expected = {True: static_when_scaled, False: not static_when_scaled}
    for scale, static in expected.items():
        assert static_share[scale] >= 0.95 if static else static_share[scale] <= 0.05


# -- ego-motion compensation (issue 13 item 5) ---------------------------------------------------------------------
def _R_base_camera(forward_in_base) -> np.ndarray:
    """Columns: the camera's x (right), y (down), z (optical axis) in the base frame (x forward, y left, z up)."""
    z = np.asarray(forward_in_base, float)
    y = np.array([0.0, 0.0, -1.0])
    return np.column_stack([np.cross(y, z), y, z])


RIG = {"front": (1, 0, 0), "back": (-1, 0, 0), "left": (0, 1, 0), "right": (0, -1, 0)}


def _calibrations():
    from rigbench.algorithms.types import CameraCalibration

    out = {}
    for name, forward in RIG.items():
        T = np.eye(4)
        T[:3, :3] = _R_base_camera(forward)
        T[:3, 3] = 0.1 * np.asarray(forward)  # mounted off the turning axis: a translation the method ignores
        out[name] = CameraCalibration(name, INTRINSICS, T, 18.0)
    return out


def _odometry(stamp_s: float, theta_rad: float):
    from rigbench.algorithms.types import EncoderReading, OdometryReading, Pose2D

    return OdometryReading(stamp_s, Pose2D(0.0, 0.0, theta_rad), EncoderReading(stamp_s, 0, 0))


def test_camera_rotation_moves_the_scene_right_when_the_robot_turns_left():
    R = vm.camera_rotation(_R_base_camera(RIG["front"]), 0.01)
    centre = np.array([[W / 2, H / 2]], np.float32)
    flow = vm.rotation_flow(INTRINSICS.K, R, centre)
    np.testing.assert_allclose(flow, [[247.0 * np.tan(0.01), 0.0]], atol=1e-4)
    # independently: the world turns by -yaw about the base z axis, which the front camera sees as -y
    axis_cam = _R_base_camera(RIG["front"]).T @ np.array([0.0, 0.0, 1.0])
    R_rodrigues, _ = cv2.Rodrigues(-0.01 * axis_cam)
    np.testing.assert_allclose(R, R_rodrigues, atol=1e-12)


def test_yaw_is_interpolated_unwrapped_and_extrapolated():
    track = vm.YawTrack()
    for k, theta in enumerate([3.10, -3.13, -3.08]):  # through +pi: +0.053 then +0.05 rad per 20 ms
        track.add(_odometry(0.02 * k, theta))
    assert track.yaw_at(0.01) == pytest.approx(3.10 + (2 * np.pi - 6.23) / 2)
    assert track.yaw_at(0.05) == pytest.approx(-3.08 + 2 * np.pi + 0.025)  # past the last: the last rate
    track.forget_before(0.035)
    assert track.stamps_s == [0.0, 0.02, 0.04]  # the two readings before 0.035 are kept
    track.forget_before(0.045)
    assert track.stamps_s == [0.02, 0.04]


def _turning_rig(omega_rad_s: float, n_frames: int, rate_hz: float = 18.0):
    """Four cameras on a base turning in place at omega (render-free): each frame is a wide planar texture seen
    from the camera's centre, warped by K R K^-1 with R from cv2.Rodrigues about the base z axis; and the odometry
    readings at 50 Hz (not in step with the frames, so the yaw must be interpolated)."""
    rng = np.random.default_rng(10)
    ticks: list[dict[str, Frame]] = [{} for _ in range(n_frames)]
    K = INTRINSICS.K
    K_wide = K.copy()
    K_wide[0, 2] += W / 2  # the source is twice as wide, from the same centre: no border enters the view
    for name, forward in RIG.items():
        source = texture(rng, H, 2 * W)
        axis_cam = _R_base_camera(forward).T @ np.array([0.0, 0.0, 1.0])
        for k in range(n_frames):
            R, _ = cv2.Rodrigues(-omega_rad_s * (k / rate_hz) * axis_cam)
            image = cv2.warpPerspective(source, K @ R @ np.linalg.inv(K_wide), (W, H), flags=cv2.INTER_LINEAR)
            ticks[k][name] = frame(name, k, image, rate_hz)
    odometry = [_odometry(t, omega_rad_s * t) for t in np.arange(0.0, n_frames / rate_hz + 0.02, 0.02)]
    return ticks, odometry


def _run_with_odometry(policy, ticks, odometry, rate_hz=18.0):
    policy.reset(tuple(RIG), "front", rate_hz)
    policy.set_calibration(_calibrations())
    selections, readings = [], list(odometry)
    for frames in ticks:
        stamp_s = max(f.stamp_s for f in frames.values())
        while readings and readings[0].stamp_s <= stamp_s:  # what the host does: readings first
            policy.observe_odometry(readings.pop(0))
        selections.append(policy.step(frames))
    return selections


def test_a_pure_rotation_is_static_with_compensation_and_moving_without():
    # 0.2 rad/s at 18 fps: 247 * 0.2 / 18 = 2.7 px/frame at the image centre, more towards the edges
    ticks, odometry = _turning_rig(0.2, n_frames=11)
    plain = _run_with_odometry(vm.VelocityMapSelector(window_s=0.5), ticks, odometry)
    compensated = _run_with_odometry(vm.VelocityMapSelector(window_s=0.5, ego_compensation=True), ticks, odometry)
    nf = plain[-1].debug["queue_len"]
    for name in RIG:
        assert len(plain[-1].debug["queues"][name]) == nf
        n_keypoints = len(plain[-1].debug["static_px"][name]) + len(plain[-1].debug["moving_px"][name])
        assert max(plain[-1].debug["queues"][name]) <= 0.05 * n_keypoints  # every view drains without
        assert min(compensated[-1].debug["queues"][name]) >= 0.9 * n_keypoints  # and stays full with
        assert compensated[-1].debug["ego_rotation_deg"][name] == pytest.approx(np.degrees(0.2 / 18), rel=1e-6)
    assert plain[-1].blocked
    assert not any(s.blocked for s in compensated)
    assert all(s.main_camera == "front" for s in compensated)


def test_compensation_off_ignores_the_hooks_to_the_bit():
    from rigbench.scenarios.families.camera_selection.bench import synthetic_streams

    ticks = synthetic_streams(10, seed=2)
    odometry = [_odometry(t, 0.3 * t) for t in np.arange(0.0, 0.6, 0.02)]
    with_hooks = _run_with_odometry(vm.VelocityMapSelector(window_s=0.25), ticks, odometry)
    policy = vm.VelocityMapSelector(window_s=0.25)
    policy.reset(tuple(RIG), "front", 18.0)
    without = [policy.step(frames) for frames in ticks]
    assert _same_selections(with_hooks, without)
    assert "ego_rotation_deg" not in with_hooks[-1].debug


def test_compensation_without_calibration_or_odometry_fails_at_the_first_frame_pair():
    image = texture(np.random.default_rng(11), H, W)
    frames = {c: frame(c, 0, image, 18.0) for c in RIG}
    policy = vm.VelocityMapSelector(ego_compensation=True)
    policy.reset(tuple(RIG), "front", 18.0)
    with pytest.raises(RuntimeError, match="calibration"):
        policy.step(frames)
    policy.set_calibration(_calibrations())
    policy.step(frames)  # the first frames pair with nothing: no rotation is needed yet, nor odometry
    with pytest.raises(RuntimeError, match="odometry"):
        policy.step({c: frame(c, 1, image, 18.0) for c in RIG})
    policy.reset(tuple(RIG), "front", 18.0)
    policy.set_calibration({"front": _calibrations()["front"]})
    policy.observe_odometry(_odometry(0.0, 0.0))
    with pytest.raises(RuntimeError, match="no calibration for cameras"):
        policy.step(frames)
    with pytest.raises(ValueError, match="rotation of cameras"):  # the pure step() names what it lacks
        state = vm.init(vm.Params(ego_compensation=True), tuple(RIG), "front", 18.0)
        state, _ = vm.step(state, frames, vm.Params(ego_compensation=True))
        vm.step(state, {c: frame(c, 1, image, 18.0) for c in RIG}, vm.Params(ego_compensation=True))

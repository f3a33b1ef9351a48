"""`rigbench bench algorithms`: milliseconds per 4-camera frame of the camera-selection methods.

Four synthetic 320 x 240 grey streams (blurred-noise textures, one per camera, with sensor noise) move by known
amounts: front still, back 0.5 px/frame, left 3 px/frame, right 6 px/frame, so both methods see static and
moving features. Every method runs on the same frames in the same process, the variants of a method taking turns
tick by tick (`ms_per_frame`), and a naive or other way sits beside the default one: the velocity map with dense
Farneback flow over the whole image instead of sparse LK at the ORB keypoints, and feature lifetime with the exact
search (`flann_index: linear`) beside the paper's FLANN K-means tree, which is built for every frame
(algorithms/camera_selection/feature_lifetime.py, "Nearest neighbours"). Both methods run once one camera after another (the default) and once with the cameras in
two threads (`workers`, one per core of the development machine). The first tick is not timed (no frame pair yet,
and OpenCV's lazy initialisation).

The `*_ms_per_image` entries split one camera's work into its parts, timed one after another on the first
`parts_ticks` ticks after the first: what bounds each method's time per 4-camera frame (4 images).

The localiser the switch serves (algorithms/localisation) is timed on one camera with depth (`depth_streams`), beside
Open3D's dense RGB-D odometry on the same frames.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence

import cv2
import numpy as np

from rigbench.algorithms.camera_selection import (
    FeatureLifetimeSelector,
    MostFeatures,
    MotionEnergy,
    SelectionPolicy,
    VelocityMapSelector,
)
from rigbench.algorithms.camera_selection import feature_lifetime as fl
from rigbench.algorithms.camera_selection import velocity_map as vm
from rigbench.algorithms.localisation import FrameToFrameVo
from rigbench.algorithms.types import CameraCalibration, CameraIntrinsics, Frame

WIDTH_PX, HEIGHT_PX = 320, 240
RATE_HZ = 18.0  # paper 000's Guidance rate
SHIFT_PX_PER_FRAME = {"front": 0.0, "back": 0.5, "left": 3.0, "right": 6.0}
NOISE_SIGMA_GREY = 2.0  # grey levels of additive sensor noise


def synthetic_streams(frames: int, seed: int) -> list[dict[str, Frame]]:
    """`frames` ticks of four cameras; camera c's texture slides left by SHIFT_PX_PER_FRAME[c] per tick."""
    rng = np.random.default_rng(seed)
    intrinsics = CameraIntrinsics(WIDTH_PX, HEIGHT_PX, 247.0, 247.0, WIDTH_PX / 2, HEIGHT_PX / 2)
    ticks: list[dict[str, Frame]] = [{} for _ in range(frames)]
    for camera, shift_px in SHIFT_PX_PER_FRAME.items():
        span_px = int(np.ceil(shift_px * frames)) + 2
        noise = rng.random((HEIGHT_PX, WIDTH_PX + span_px), dtype=np.float32)
        canvas = cv2.normalize(cv2.GaussianBlur(noise, (0, 0), 2.0), None, 0, 255, cv2.NORM_MINMAX)
        for k in range(frames):
            # sub-pixel shifts by an affine warp, so slow cameras move smoothly rather than in whole pixels
            warp = np.float32([[1, 0, shift_px * k], [0, 1, 0]])
            view = cv2.warpAffine(canvas, warp, (WIDTH_PX, HEIGHT_PX), flags=cv2.INTER_LINEAR)
            view += rng.normal(0.0, NOISE_SIGMA_GREY, view.shape).astype(np.float32)
            image = np.clip(view, 0, 255).astype(np.uint8)
            ticks[k][camera] = Frame(k, k / RATE_HZ, camera, intrinsics, image)
    return ticks


def ms_per_frame(
    policies: Mapping[str, SelectionPolicy], ticks: Sequence[Mapping[str, Frame]], cameras: Sequence[str]
) -> dict[str, float]:
    """Median wall milliseconds of each policy's step over all ticks but the first, the policies taking turns at
    every tick.

    Taking turns puts a slow spell of a shared machine on all of them alike, so the ratios of the rows hold where
    their absolute values wander (policies timed one after another drifted apart by up to 1.4x between two runs on
    the 2-core development machine). The median, not the mean: on a shared CI machine a few ticks stall behind
    other processes, and the median is what a tick costs when the method has the cores it needs.
    """
    for policy in policies.values():
        policy.reset(cameras, cameras[0], RATE_HZ)
        policy.step(ticks[0])
    times_ms: dict[str, list[float]] = {name: [] for name in policies}
    for frames in ticks[1:]:
        for name, policy in policies.items():
            start = time.perf_counter()
            policy.step(frames)
            times_ms[name].append((time.perf_counter() - start) * 1e3)
    return {name: float(np.median(times)) for name, times in times_ms.items()}


def _median_ms(seconds: Sequence[float]) -> float:
    return float(np.median(seconds) * 1e3)


def feature_lifetime_parts(
    ticks: Sequence[Mapping[str, Frame]], cameras: Sequence[str], template: np.ndarray
) -> dict[str, float]:
    """Median milliseconds per image of each part of feature_lifetime's per-camera work, and its feature count.

    The parts are those of feature_lifetime.measure_camera and step: SIFT (detection alone is timed once more to
    split it from the descriptors), the search of the previous frame's descriptors, the template's search of this
    frame's, and the labels, with the exact search (`exact_*`); then the same searches with the paper's K-means tree,
    the default (`kmeans_*`: the tree over the frame's descriptors, and the two searches of it). The first tick only primes
    the previous frames.
    """
    params = fl.Params(template=template, flann_index="linear")
    kmeans = fl.Params(template=template, flann_index="kmeans")
    sift = fl.make_sift(params)
    tmpl = fl.make_template(template, sift)
    names = ("sift_detect", "sift_detect_and_describe", "exact_match_previous", "exact_match_template", "labels",
             "kmeans_build", "kmeans_match_previous", "kmeans_match_template")
    times: dict[str, list[float]] = {name: [] for name in names}
    features: list[int] = []
    prev: dict[str, fl.Features | None] = {name: None for name in cameras}
    prev_tree: dict[str, fl.Index | None] = {name: None for name in cameras}
    next_label = 0
    for k, frames in enumerate(ticks):
        for name in cameras:
            grey = frames[name].image
            t0 = time.perf_counter()
            sift.detect(grey, None)
            t1 = time.perf_counter()
            keypoints_px, descriptors = fl.detect(grey, sift)
            t2 = time.perf_counter()
            matches = fl.match_previous(prev[name], descriptors, params)
            t3 = time.perf_counter()
            fl.identification_count(keypoints_px, descriptors, tmpl, params)
            t4 = time.perf_counter()
            labelled, next_label = fl.label_features(prev[name], keypoints_px, descriptors, matches, next_label)
            t5 = time.perf_counter()
            tree = fl.build_index(descriptors, kmeans)
            t6 = time.perf_counter()
            if prev[name] is not None:
                fl.ratio_matches(descriptors, prev[name].descriptors, kmeans, prev_tree[name])
            t7 = time.perf_counter()
            fl.identification_count(keypoints_px, descriptors, tmpl, kmeans, tree)
            t8 = time.perf_counter()
            prev[name], prev_tree[name] = labelled, tree
            if k > 0:
                for part, seconds in zip(names, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5, t7 - t6,
                                                 t8 - t7), strict=True):
                    times[part].append(seconds)
                features.append(len(descriptors))
    out = {f"feature_lifetime_{part}_ms_per_image": _median_ms(times[part]) for part in names}
    out["feature_lifetime_sift_features_per_image"] = float(np.median(features))
    return out


def velocity_map_parts(ticks: Sequence[Mapping[str, Frame]], cameras: Sequence[str]) -> dict[str, float]:
    """Median milliseconds per image of the velocity map's two OpenCV calls: ORB detection and sparse LK."""
    params = vm.Params()
    orb = vm.make_detector(params)
    detect_s: list[float] = []
    flow_s: list[float] = []
    for prev_frames, frames in zip(ticks[:-1], ticks[1:], strict=True):
        for name in cameras:
            t0 = time.perf_counter()
            keypoints_px = vm.detect_keypoints(prev_frames[name].image, orb)
            t1 = time.perf_counter()
            vm.measure_flow(prev_frames[name].image, frames[name].image, keypoints_px, params)
            t2 = time.perf_counter()
            detect_s.append(t1 - t0)
            flow_s.append(t2 - t1)
    return {"velocity_map_orb_ms_per_image": _median_ms(detect_s), "velocity_map_lk_ms_per_image": _median_ms(flow_s)}


def depth_streams(frames: int, seed: int, depth_m: float = 2.0) -> tuple[CameraCalibration, list[Frame]]:
    """A front camera facing a textured wall `depth_m` away while the base slides sideways 16 mm per frame
    (2 px/frame at f = 247 px): grey frames with depth, for the localiser's visual odometry."""
    rng = np.random.default_rng(seed)
    intrinsics = CameraIntrinsics(WIDTH_PX, HEIGHT_PX, 247.0, 247.0, WIDTH_PX / 2, HEIGHT_PX / 2)
    T_base_camera = np.array([[0.0, 0.0, 1.0, 0.2], [-1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.3], [0, 0, 0, 1]])
    calibration = CameraCalibration("front", intrinsics, T_base_camera, RATE_HZ)
    shift_px = 2.0
    noise = rng.random((HEIGHT_PX, WIDTH_PX + int(shift_px * frames) + 2), dtype=np.float32)
    canvas = cv2.normalize(cv2.GaussianBlur(noise, (0, 0), 2.0), None, 0, 255, cv2.NORM_MINMAX)
    depth = np.full((HEIGHT_PX, WIDTH_PX), depth_m, np.float32)
    out = []
    for k in range(frames):
        # dst(x) = canvas(x + shift k): the wall slides left across the image, as for a base moving right
        view = cv2.warpAffine(canvas, np.float32([[1, 0, shift_px * k], [0, 1, 0]]), (WIDTH_PX, HEIGHT_PX),
                              flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)
        view += rng.normal(0.0, NOISE_SIGMA_GREY, view.shape).astype(np.float32)
        out.append(Frame(k, k / RATE_HZ, "front", intrinsics, np.clip(view, 0, 255).astype(np.uint8), depth.copy()))
    return calibration, out


def localiser_parts(frames: int, seed: int) -> dict[str, float]:
    """Median milliseconds per frame of the localiser's visual odometry (sparse LK + PnP RANSAC), beside Open3D's
    dense RGB-D odometry (the library's own frame-to-frame method) on the same frames."""
    import open3d as o3d

    calibration, stream = depth_streams(frames, seed)
    vo = FrameToFrameVo()
    vo.reset(calibration)
    vo.step(stream[0])
    sparse_s = []
    for frame in stream[1:]:
        start = time.perf_counter()
        vo.step(frame)
        sparse_s.append(time.perf_counter() - start)
    k = calibration.intrinsics
    intr = o3d.camera.PinholeCameraIntrinsic(k.width_px, k.height_px, k.fx_px, k.fy_px, k.cx_px, k.cy_px)

    def rgbd(frame: Frame) -> o3d.geometry.RGBDImage:
        return o3d.geometry.RGBDImage.create_from_color_and_depth(
            o3d.geometry.Image(np.ascontiguousarray(frame.image)), o3d.geometry.Image(frame.depth_m.copy()),
            depth_scale=1.0, depth_trunc=8.0, convert_rgb_to_intensity=True)

    dense_s = []
    previous = rgbd(stream[0])
    jacobian, option = o3d.pipelines.odometry.RGBDOdometryJacobianFromHybridTerm(), o3d.pipelines.odometry.OdometryOption()
    for frame in stream[1:]:
        start = time.perf_counter()
        current = rgbd(frame)
        o3d.pipelines.odometry.compute_rgbd_odometry(previous, current, intr, np.eye(4), jacobian, option)
        dense_s.append(time.perf_counter() - start)
        previous = current
    sparse, dense = _median_ms(sparse_s), _median_ms(dense_s)
    return {"localiser_vo_ms_per_frame": sparse, "localiser_open3d_rgbd_odometry_ms_per_frame": dense,
            "localiser_open3d_over_vo": dense / sparse}


def bench_algorithms(frames: int = 60, seed: int = 0, parts_ticks: int = 10) -> dict[str, float]:
    """Milliseconds per 4-camera frame of each camera-selection method, side by side with the naive flow."""
    if frames < 2:
        raise ValueError(f"need at least 2 frames to time a frame pair, got {frames}")
    ticks = synthetic_streams(frames, seed)
    cameras = tuple(SHIFT_PX_PER_FRAME)
    template = np.ascontiguousarray(ticks[0]["front"].image[60:180, 80:240])  # an object the front camera sees
    velocity = ms_per_frame({"sparse": VelocityMapSelector(), "2_threads": VelocityMapSelector(workers=2),
                             "dense": VelocityMapSelector(flow="farneback")}, ticks, cameras)
    sparse, dense = velocity["sparse"], velocity["dense"]
    lifetime = ms_per_frame({"kmeans": FeatureLifetimeSelector(template=template),
                             "2_threads": FeatureLifetimeSelector(template=template, workers=2),
                             "exact": FeatureLifetimeSelector(template=template, flann_index="linear")},
                            ticks, cameras)
    baselines = ms_per_frame({"most_features": MostFeatures(), "motion_energy": MotionEnergy()}, ticks, cameras)
    parts = ticks[: max(2, min(frames, parts_ticks + 1))]
    frame_period_ms = 1e3 / RATE_HZ
    return {
        "frames": float(frames),
        "cameras": float(len(cameras)),
        "opencv_threads": float(cv2.getNumThreads()),
        "frame_period_ms_at_18fps": frame_period_ms,
        "velocity_map_ms_per_frame": sparse,
        "velocity_map_2_threads_ms_per_frame": velocity["2_threads"],
        "velocity_map_dense_flow_ms_per_frame": dense,
        "velocity_map_dense_over_sparse": dense / sparse,
        "velocity_map_fraction_of_frame_period": sparse / frame_period_ms,
        **velocity_map_parts(parts, cameras),
        "feature_lifetime_ms_per_frame": lifetime["kmeans"],
        "feature_lifetime_2_threads_ms_per_frame": lifetime["2_threads"],
        "feature_lifetime_exact_ms_per_frame": lifetime["exact"],
        "feature_lifetime_kmeans_tree_over_exact": lifetime["kmeans"] / lifetime["exact"],
        **feature_lifetime_parts(parts, cameras, template),
        "most_features_ms_per_frame": baselines["most_features"],
        "motion_energy_ms_per_frame": baselines["motion_energy"],
        **localiser_parts(min(frames, 30), seed),
    }


if __name__ == "__main__":
    import json

    print(json.dumps(bench_algorithms(), indent=2))

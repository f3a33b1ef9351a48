"""`rigbench bench algorithms`: milliseconds per 4-camera frame of the camera-selection methods.

Four synthetic 320 x 240 grey streams (blurred-noise textures, one per camera, with sensor noise) move by known
amounts: front still, back 0.5 px/frame, left 3 px/frame, right 6 px/frame, so both methods see static and
moving features. Every method runs on the same frames in the same process, and the naive way sits beside the
chosen one: the velocity map with dense Farneback flow over the whole image instead of sparse LK at the ORB
keypoints. The velocity map runs once one camera after another (the default) and once with a camera per
thread (`workers=2`). The first tick is not timed (no frame pair yet, and OpenCV's lazy initialisation).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence

import cv2
import numpy as np

from rigbench.algorithms.camera_selection import FeatureLifetimeSelector, MostFeatures, SelectionPolicy, VelocityMapSelector
from rigbench.algorithms.types import CameraIntrinsics, Frame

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


def ms_per_frame(policy: SelectionPolicy, ticks: Sequence[Mapping[str, Frame]], cameras: Sequence[str]) -> float:
    """Median wall milliseconds of policy.step over all ticks but the first.

    The median, not the mean: on a shared CI machine a few ticks stall behind other processes, and the median
    is what a tick costs when the method has the cores it needs.
    """
    policy.reset(cameras, cameras[0], RATE_HZ)
    policy.step(ticks[0])
    times_ms = []
    for frames in ticks[1:]:
        start = time.perf_counter()
        policy.step(frames)
        times_ms.append((time.perf_counter() - start) * 1e3)
    return float(np.median(times_ms))


def bench_algorithms(frames: int = 60, seed: int = 0) -> dict[str, float]:
    """Milliseconds per 4-camera frame of each camera-selection method, side by side with the naive flow."""
    if frames < 2:
        raise ValueError(f"need at least 2 frames to time a frame pair, got {frames}")
    ticks = synthetic_streams(frames, seed)
    cameras = tuple(SHIFT_PX_PER_FRAME)
    template = np.ascontiguousarray(ticks[0]["front"].image[60:180, 80:240])  # an object the front camera sees
    sparse = ms_per_frame(VelocityMapSelector(), ticks, cameras)
    sparse_2_threads = ms_per_frame(VelocityMapSelector(workers=2), ticks, cameras)
    dense = ms_per_frame(VelocityMapSelector(flow="farneback"), ticks, cameras)
    lifetime = ms_per_frame(FeatureLifetimeSelector(template=template), ticks, cameras)
    naive_count = ms_per_frame(MostFeatures(), ticks, cameras)
    frame_period_ms = 1e3 / RATE_HZ
    return {
        "frames": float(frames),
        "cameras": float(len(cameras)),
        "opencv_threads": float(cv2.getNumThreads()),
        "frame_period_ms_at_18fps": frame_period_ms,
        "velocity_map_ms_per_frame": sparse,
        "velocity_map_2_threads_ms_per_frame": sparse_2_threads,
        "velocity_map_dense_flow_ms_per_frame": dense,
        "velocity_map_dense_over_sparse": dense / sparse,
        "velocity_map_fraction_of_frame_period": sparse / frame_period_ms,
        "feature_lifetime_ms_per_frame": lifetime,
        "most_features_ms_per_frame": naive_count,
    }


if __name__ == "__main__":
    import json

    print(json.dumps(bench_algorithms(), indent=2))

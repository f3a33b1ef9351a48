"""`rigbench bench sensors`: milliseconds per frame of the noise models of sim/depth.py against the naive way.

Each model runs on a realistic depth image, a floor seen from an Xtion at 0.4 m pitched down 15 deg with a yawed box
and a low wall behind (so incidence angles run from near-normal to grazing, with depth steps and empty sky), at the
device's two modes, 640 x 480 and 320 x 240. The naive way is each model as it was before the speed-up, kept here
verbatim: `xtion_depth_reference` (one numpy temporary per operation, the normals from back-projected points and a
cross product, three `standard_normal` images, two remaps) has the same statistics as sim/depth.py's and another
random stream; `noisy_depth_reference` and `grey_image_noise_reference` give the very same numbers as theirs
(tests/sim/test_depth.py holds them to both).
"""

from __future__ import annotations

import math
import os
import platform
import time
from collections.abc import Callable

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import CameraIntrinsics
from rigbench.sim import depth
from rigbench.sim.conventions import intrinsics_from_fovy

FloatImage = npt.NDArray[np.float32]
SIZES_PX = ((640, 480), (320, 240))


def floor_scene_depth(width_px: int = 640, height_px: int = 480, *, camera_height_m: float = 0.4,
                      pitch_deg: float = -15.0) -> tuple[FloatImage, CameraIntrinsics]:
    """Z-depth (0 = no surface) of the benchmark scene through the Xtion preset's optics (fovy 45 deg).

    World x forward, z up; the camera at (0, 0, camera_height_m) looks along +x, pitched by `pitch_deg`. A floor at
    z = 0, a 0.3 x 0.4 x 0.3 m box yawed 30 deg at 1.3 m, a 0.6 m high wall at x = 3 m, nothing above it.
    """
    k = intrinsics_from_fovy(45.0, width_px=width_px, height_px=height_px)
    u = (np.arange(width_px) + 0.5 - k.cx_px) / k.fx_px
    v = (np.arange(height_px) + 0.5 - k.cy_px) / k.fy_px
    pitch = math.radians(-pitch_deg)
    # Camera axes (x right, y down, z forward) in the world.
    x_c = np.array([0.0, -1.0, 0.0])
    y_c = np.array([-math.sin(pitch), 0.0, -math.cos(pitch)])
    z_c = np.array([math.cos(pitch), 0.0, -math.sin(pitch)])
    # Rays with camera z = 1: the ray parameter of a hit is its z-depth.
    rays = u[None, :, None] * x_c + v[:, None, None] * y_c + z_c
    origin = np.array([0.0, 0.0, camera_height_m])
    t_m = np.full((height_px, width_px), np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_floor = -origin[2] / rays[..., 2]
        t_m = np.where(t_floor > 0, np.minimum(t_m, t_floor), t_m)
        t_wall = (3.0 - origin[0]) / rays[..., 0]
        z_wall = origin[2] + t_wall * rays[..., 2]
        t_m = np.where((t_wall > 0) & (z_wall > 0.0) & (z_wall < 0.6), np.minimum(t_m, t_wall), t_m)
        yaw = math.radians(30.0)
        box_in_world = np.array([[math.cos(yaw), -math.sin(yaw), 0.0], [math.sin(yaw), math.cos(yaw), 0.0],
                                 [0.0, 0.0, 1.0]])
        centre, half = np.array([1.3, 0.1, 0.15]), np.array([0.15, 0.2, 0.15])
        o_box, d_box = box_in_world.T @ (origin - centre), rays @ box_in_world
        t1, t2 = (-half - o_box) / d_box, (half - o_box) / d_box
        t_near, t_far = np.minimum(t1, t2).max(axis=-1), np.maximum(t1, t2).min(axis=-1)
        t_m = np.where((t_near <= t_far) & (t_near > 0), np.minimum(t_m, t_near), t_m)
    t_m[~np.isfinite(t_m)] = 0.0
    return t_m.astype(np.float32), k


# -- the naive way: sim/depth.py's Xtion model before the speed-up, kept verbatim -----------------------------------
def incidence_angle_rad_reference(depth_m: FloatImage, intrinsics: CameraIntrinsics) -> FloatImage:
    """Incidence angle from back-projected points, central differences and a cross product, then arccos."""
    z = np.ascontiguousarray(depth_m, dtype=np.float32)
    h, w = z.shape
    u = (np.arange(w, dtype=np.float32) + 0.5 - intrinsics.cx_px) / intrinsics.fx_px
    v = (np.arange(h, dtype=np.float32) + 0.5 - intrinsics.cy_px) / intrinsics.fy_px
    x = z * u[None, :]
    y = z * v[:, None]
    k_u = np.array([[-0.5, 0.0, 0.5]], np.float32)
    k_v = k_u.T.copy()

    def d(arr: FloatImage, kernel: np.ndarray) -> FloatImage:
        return cv2.filter2D(arr, cv2.CV_32F, kernel, borderType=cv2.BORDER_REPLICATE)

    xu, yu, zu = d(x, k_u), d(y, k_u), d(z, k_u)
    xv, yv, zv = d(x, k_v), d(y, k_v), d(z, k_v)
    nx = yu * zv - zu * yv
    ny = zu * xv - xu * zv
    nz = xu * yv - yu * xv
    ru, rv = u[None, :], v[:, None]
    dot = np.abs(nx * ru + ny * rv + nz)
    norm = np.sqrt(nx * nx + ny * ny + nz * nz) * np.sqrt(ru * ru + rv * rv + np.float32(1.0))
    cos = dot / (norm + np.float32(1e-12))
    theta = np.arccos(np.clip(cos, 0.0, 1.0)).astype(np.float32)
    invalid = cv2.erode((z > 0).astype(np.uint8), np.ones((3, 3), np.uint8), borderType=cv2.BORDER_REPLICATE) == 0
    theta[invalid] = np.float32(math.pi / 2)
    return theta


def xtion_depth_reference(depth_m: npt.ArrayLike, intrinsics: CameraIntrinsics, rng: np.random.Generator,
                          params: depth.XtionParams = depth.XtionParams()) -> FloatImage:
    """The Xtion model of sim/depth.py before the speed-up (random stream of XTION_NOISE_VERSION 1)."""
    z = np.array(depth_m, dtype=np.float32, copy=True)
    z[~np.isfinite(z)] = 0.0
    h, w = z.shape
    theta = incidence_angle_rad_reference(z, intrinsics)

    knee = math.radians(params.axial_knee_deg)
    theta_max = math.radians(params.max_incidence_deg)
    theta_c = np.minimum(theta, np.float32(theta_max))
    angle_ratio = theta_c / (np.float32(math.pi / 2) - theta_c)

    sigma_l = params.lateral_base_px + params.lateral_angle_px * angle_ratio
    u, v = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    map_u = u + sigma_l * rng.standard_normal((h, w), dtype=np.float32)
    map_v = v + sigma_l * rng.standard_normal((h, w), dtype=np.float32)
    z_j = cv2.remap(z, map_u, map_v, cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)
    theta_j = cv2.remap(theta, map_u, map_v, cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)

    theta_jc = np.minimum(theta_j, np.float32(theta_max))
    sigma_z = params.axial_base_m + params.axial_quad_per_m * np.square(z_j - params.axial_z0_m)
    beyond = theta_jc > knee
    z_safe = np.maximum(z_j, np.float32(1e-3))
    extra = params.axial_angle_m / np.sqrt(z_safe) * np.square(theta_jc) / np.square(np.float32(math.pi / 2) - theta_jc)
    sigma_z = np.where(beyond, sigma_z + extra, sigma_z).astype(np.float32)
    noisy = z_j + sigma_z * rng.standard_normal((h, w), dtype=np.float32)
    q = np.float32(params.depth_quantum_m)
    out = (np.rint(noisy / q) * q).astype(np.float32)
    invalid = (z_j <= 0.0) | (theta_j > theta_max) | (out < params.min_range_m) | (out > params.max_range_m)
    out[invalid] = 0.0
    return out


def noisy_depth_reference(depth_m: npt.ArrayLike, params: depth.StereoParams, rng: np.random.Generator) -> FloatImage:
    """sim/depth.py's noisy_depth before the speed-up (STEREO_NOISE_VERSION 1, the stream it still draws)."""
    z = np.array(depth_m, dtype=np.float32, copy=True)
    z[~np.isfinite(z)] = 0.0
    fb = params.fb_px_m
    valid = (z > 0.0) & (z >= params.min_depth_m) & (z <= fb / params.disparity_quantum_px)
    sigma = np.square(z, dtype=np.float32) * np.float32(params.sigma_disparity_px / fb)
    noisy = z + sigma * rng.standard_normal(z.shape, dtype=np.float32)
    q = np.float32(params.depth_quantum_m)
    out = (np.rint(noisy / q) * q).astype(np.float32)
    out[~valid | (out <= 0.0)] = 0.0
    return out


def grey_image_noise_reference(grey: npt.NDArray[np.uint8], sigma: float,
                               rng: np.random.Generator) -> npt.NDArray[np.uint8]:
    """sim/depth.py's grey_image_noise before the speed-up (the stream it still draws)."""
    noisy = grey.astype(np.float32) + np.float32(sigma) * rng.standard_normal(grey.shape, dtype=np.float32)
    return np.clip(np.rint(noisy), 0, 255).astype(np.uint8)


# -- timing ------------------------------------------------------------------------------------------------------------
def _median_ms_pair(fast: Callable[[], object], naive: Callable[[], object], frames: int,
                    block: int = 5) -> tuple[float, float]:
    """Median milliseconds per call of each, in alternating blocks of `block` calls so that load from other work
    on the machine slows both alike. The first call of each block is not counted: it pays for the other's use of
    the caches and the heap."""
    times_s: tuple[list[float], list[float]] = ([], [])
    while len(times_s[0]) < frames or len(times_s[1]) < frames:
        for fn, times in zip((fast, naive), times_s):
            for call in range(block + 1):
                t0 = time.perf_counter()
                fn()
                if call:
                    times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times_s[0])), 1e3 * float(np.median(times_s[1]))


def bench_sensors(frames: int = 50) -> dict:
    """Median milliseconds per frame of each noise model at 640 x 480 and 320 x 240, and of its naive way.

    Keys `<model>_<W>x<H>_ms` and `<model>_naive_<W>x<H>_ms` for model xtion, noisy_depth (the Guidance's stereo
    model, default parameters, on the same depth image: its range of 0.58 m to hundreds of metres keeps most of it
    valid) and grey_image_noise (sigma 1 grey level); `<model>_speedup_<W>x<H>` is naive / rigbench in this run.
    The two ways alternate in blocks of frames, so that load from other work on the machine slows both alike. One
    generator per model, as sim/sensors.py keeps one per sensor. The naive Xtion model's time depends on the heap's
    state (it makes some 40 fresh VGA-sized temporaries a frame, each paying page faults when malloc has just
    returned memory to the system): 17 to 33 ms per VGA frame on a 2-core machine, where rigbench's takes 4.
    """
    result: dict = {"machine": f"{platform.machine()} {os.cpu_count()} cpu, opencv threads {cv2.getNumThreads()}",
                    "frames": frames}
    stereo = depth.StereoParams()
    for width_px, height_px in SIZES_PX:
        z_m, k = floor_scene_depth(width_px, height_px)
        grey = np.random.default_rng(1).integers(0, 256, (height_px, width_px), dtype=np.uint8)
        size = f"{width_px}x{height_px}"
        rng = np.random.default_rng(0)
        models: dict[str, tuple[Callable[[], object], Callable[[], object]]] = {
            "xtion": (lambda: depth.xtion_depth(z_m, k, rng), lambda: xtion_depth_reference(z_m, k, rng)),
            "noisy_depth": (lambda: depth.noisy_depth(z_m, stereo, rng),
                            lambda: noisy_depth_reference(z_m, stereo, rng)),
            "grey_image_noise": (lambda: depth.grey_image_noise(grey, 1.0, rng),
                                 lambda: grey_image_noise_reference(grey, 1.0, rng)),
        }
        for name, (fast, naive) in models.items():
            fast_ms, naive_ms = _median_ms_pair(fast, naive, frames)
            result[f"{name}_{size}_ms"] = fast_ms
            result[f"{name}_naive_{size}_ms"] = naive_ms
            result[f"{name}_speedup_{size}"] = naive_ms / fast_ms
    return result

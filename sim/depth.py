"""Depth and image noise models, applied to rendered images after rendering.

All functions are pure: they take the ideal rendered arrays and an explicit `np.random.Generator` and
return new arrays. Depth is metres along the optical axis (z-depth), float32, 0 = invalid / no return,
as everywhere in rigbench. Device numbers are the datasheets' (cited on each parameter class); values marked
est. were not confirmed by a primary source.

Imports numpy, OpenCV and `rigbench.algorithms.types` only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import CameraIntrinsics

FloatImage = npt.NDArray[np.float32]


@dataclass(frozen=True, slots=True)
class StereoParams:
    """A DJI Guidance-like stereo unit at 320 x 240 (Guidance SDK docs; f and b from its ROS driver's calibration)."""

    focal_px: float = 247.0
    baseline_m: float = 0.150
    max_disparity_px: int = 64  # on-board block matcher: no depth nearer than f b / 64, about 0.58 m
    sigma_disparity_px: float = 0.25  # est.: plain block matching at this resolution
    depth_quantum_m: float = 1.0 / 128.0  # 16-bit depth image in 1/128 m
    disparity_quantum_px: float = 1.0 / 16.0
    block_size_px: int = 9
    # est.: speckle filter of the matcher. Connected regions of under this many pixels whose disparity varies
    # by more than speckle_range_px are dropped: chance matches (e.g. where the true disparity is beyond the
    # search range) form such specks, true surfaces form large smooth regions.
    speckle_window_px: int = 200
    speckle_range_px: int = 1

    @property
    def fb_px_m(self) -> float:
        """Focal length times baseline: disparity_px = fb / z_m."""
        return self.focal_px * self.baseline_m

    @property
    def min_depth_m(self) -> float:
        return self.fb_px_m / self.max_disparity_px


@dataclass(frozen=True, slots=True)
class XtionParams:
    """Asus Xtion Pro Live structured-light depth (ASUS spec; Nguyen, Izadi and Lovell 2012, 3DIMPVT)."""

    min_range_m: float = 0.8
    max_range_m: float = 3.5
    axial_base_m: float = 0.0012  # sigma_z = base + quad (z - z0)^2 for incidence up to knee_deg
    axial_quad_per_m: float = 0.0019
    axial_z0_m: float = 0.4
    axial_angle_m: float = 0.0001  # beyond knee_deg: + angle z^-0.5 theta^2 / (pi/2 - theta)^2
    axial_knee_deg: float = 60.0
    lateral_base_px: float = 0.8  # sigma_L = base + angle theta / (pi/2 - theta), pixels
    lateral_angle_px: float = 0.035
    max_incidence_deg: float = 85.0  # est.: grazing surfaces return no pattern; also bounds the formulas
    depth_quantum_m: float = 0.001  # OpenNI depth in mm


def ideal_depth(depth_m: npt.ArrayLike) -> FloatImage:
    """The rendered depth as a sensor would give it with no noise: a float32 copy, invalid (0, non-finite) as 0."""
    depth = np.array(depth_m, dtype=np.float32, copy=True)
    depth[~np.isfinite(depth)] = 0.0
    return depth


def noisy_depth(depth_m: npt.ArrayLike, params: StereoParams, rng: np.random.Generator) -> FloatImage:
    """Stereo depth from the analytic error model, no matching: fast, and independent of texture.

    sigma_z = z^2 sigma_d / (f b) (disparity noise propagated through z = f b / d), Gaussian per pixel,
    quantised to `depth_quantum_m`. Invalid (0) where the true disparity f b / z exceeds the matcher's
    search range (nearer than f b / max_disparity), where it is below one disparity quantum, or where
    the input is invalid.

    Args:
      depth_m: (H, W) ideal z-depth, metres, 0 = invalid.
      params: the stereo unit.
      rng: noise source.
    Returns:
      (H, W) float32 depth, metres, 0 = invalid.
    """
    z = ideal_depth(depth_m)
    fb = params.fb_px_m
    valid = (z > 0.0) & (z >= params.min_depth_m) & (z <= fb / params.disparity_quantum_px)
    sigma = np.square(z, dtype=np.float32) * np.float32(params.sigma_disparity_px / fb)
    noisy = z + sigma * rng.standard_normal(z.shape, dtype=np.float32)
    out = _quantise(noisy, params.depth_quantum_m)
    out[~valid | (out <= 0.0)] = 0.0
    return out


def stereo_depth(
    left_grey: npt.NDArray[np.uint8], right_grey: npt.NDArray[np.uint8], params: StereoParams
) -> FloatImage:
    """Depth of the left camera by block matching a rectified grey pair, as the Guidance does on board.

    OpenCV StereoBM (numDisparities = max disparity, blockSize = block size, speckle filter) gives disparity
    in 1/16 px (its fixed-point output is exactly the device's quantum); z = f b / d, quantised to the depth
    quantum. The leftmost max-disparity columns have no match (the search window leaves the right image).
    The right camera must sit `baseline_m` to the right of the left one with the same orientation.
    No noise is added: the matcher's own errors on the rendered texture are the noise.

    Args:
      left_grey, right_grey: (H, W) uint8 rectified images, row 0 = top.
      params: the stereo unit.
    Returns:
      (H, W) float32 depth of the left camera, metres, 0 = no match.
    """
    if left_grey.shape != right_grey.shape or left_grey.ndim != 2:
        raise ValueError(f"need two (H, W) grey images of one size, got {left_grey.shape} and {right_grey.shape}")
    num_disparities = int(math.ceil(params.max_disparity_px / 16.0) * 16)  # StereoBM needs a multiple of 16
    matcher = cv2.StereoBM_create(numDisparities=num_disparities, blockSize=params.block_size_px)
    matcher.setSpeckleWindowSize(params.speckle_window_px)
    matcher.setSpeckleRange(params.speckle_range_px)
    disparity_16 = matcher.compute(np.ascontiguousarray(left_grey), np.ascontiguousarray(right_grey))
    disparity_px = disparity_16.astype(np.float32) * np.float32(1.0 / 16.0)
    disparity_px = _quantise(disparity_px, params.disparity_quantum_px)
    valid = (disparity_px >= params.disparity_quantum_px) & (disparity_px <= params.max_disparity_px)
    depth = np.zeros(disparity_px.shape, np.float32)
    np.divide(np.float32(params.fb_px_m), disparity_px, out=depth, where=valid)
    return _quantise(depth, params.depth_quantum_m)


def xtion_depth(
    depth_m: npt.ArrayLike,
    intrinsics: CameraIntrinsics,
    rng: np.random.Generator,
    params: XtionParams = XtionParams(),
) -> FloatImage:
    """Structured-light depth noise after Nguyen, Izadi and Lovell 2012 (3DIMPVT).

    * incidence angle theta per pixel from the normals of the depth image itself;
    * lateral noise: each pixel samples the depth at a position jittered by N(0, sigma_L) px in u and v,
      sigma_L = 0.8 + 0.035 theta / (pi/2 - theta) (nearest neighbour: edges move, they do not blend);
    * axial noise: N(0, sigma_z), sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 m, plus
      0.0001 z^-0.5 theta^2 / (pi/2 - theta)^2 for theta beyond 60 deg;
    * no return beyond `max_incidence_deg`, outside 0.8 - 3.5 m, or where the input is invalid;
    * quantised to 1 mm.

    Args:
      depth_m: (H, W) ideal z-depth, metres, 0 = invalid.
      intrinsics: of the depth camera (for back-projection to estimate normals).
      rng: noise source.
      params: sensor parameters.
    Returns:
      (H, W) float32 depth, metres, 0 = invalid.
    """
    z = ideal_depth(depth_m)
    h, w = z.shape
    if (h, w) != (intrinsics.height_px, intrinsics.width_px):
        raise ValueError(f"depth shape {z.shape} does not match intrinsics {intrinsics.width_px} x {intrinsics.height_px}")
    theta = incidence_angle_rad(z, intrinsics)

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
    extra = (
        params.axial_angle_m
        / np.sqrt(z_safe)
        * np.square(theta_jc)
        / np.square(np.float32(math.pi / 2) - theta_jc)
    )
    sigma_z = np.where(beyond, sigma_z + extra, sigma_z).astype(np.float32)
    noisy = z_j + sigma_z * rng.standard_normal((h, w), dtype=np.float32)
    out = _quantise(noisy, params.depth_quantum_m)
    invalid = (
        (z_j <= 0.0)
        | (theta_j > theta_max)
        | (out < params.min_range_m)
        | (out > params.max_range_m)
    )
    out[invalid] = 0.0
    return out


def incidence_angle_rad(depth_m: FloatImage, intrinsics: CameraIntrinsics) -> FloatImage:
    """Angle between each pixel's viewing ray and the surface normal, from the depth image alone.

    Back-projects to camera-frame points, takes the normal as the cross product of the central
    differences along u and v, and returns arccos(|n . ray|). Pixels whose neighbourhood holds an invalid
    depth get pi/2 (no usable surface: treated as grazing).

    Args:
      depth_m: (H, W) z-depth, metres, 0 = invalid.
      intrinsics: pinhole intrinsics of the depth image.
    Returns:
      (H, W) float32 angle, radians, in [0, pi/2].
    """
    z = np.ascontiguousarray(depth_m, dtype=np.float32)
    h, w = z.shape
    u = (np.arange(w, dtype=np.float32) + 0.5 - intrinsics.cx_px) / intrinsics.fx_px
    v = (np.arange(h, dtype=np.float32) + 0.5 - intrinsics.cy_px) / intrinsics.fy_px
    x = z * u[None, :]
    y = z * v[:, None]
    # Central differences (one-sided at the border, like np.gradient) with OpenCV filters: the per-frame cost of
    # a 640 x 480 image drops from tens of milliseconds (stacked numpy arrays, np.cross) to a few.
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
    # Any invalid pixel among the 3 x 3 neighbours makes the differences meaningless.
    invalid = cv2.erode((z > 0).astype(np.uint8), np.ones((3, 3), np.uint8), borderType=cv2.BORDER_REPLICATE) == 0
    theta[invalid] = np.float32(math.pi / 2)
    return theta


def grey_image_noise(grey: npt.NDArray[np.uint8], sigma: float, rng: np.random.Generator) -> npt.NDArray[np.uint8]:
    """Camera sensor noise: additive Gaussian of `sigma` grey levels, rounded and clipped to uint8."""
    noisy = grey.astype(np.float32) + np.float32(sigma) * rng.standard_normal(grey.shape, dtype=np.float32)
    return np.clip(np.rint(noisy), 0, 255).astype(np.uint8)


def _quantise(values: FloatImage, quantum: float) -> FloatImage:
    q = np.float32(quantum)
    return (np.rint(values / q) * q).astype(np.float32)

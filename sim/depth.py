"""Depth and image noise models, applied to rendered images after rendering.

All functions are pure: they take the ideal rendered arrays and an explicit `np.random.Generator` and
return new arrays. Depth is metres along the optical axis (z-depth), float32, 0 = invalid / no return,
as everywhere in rigbench. Device numbers are the datasheets' (cited on each parameter class); values marked
est. were not confirmed by a primary source.

Imports numpy, OpenCV and `rigbench.algorithms.types` only.

Speed: a sensor suite applies these to every frame (sim/sensors.py), so the per-pixel work runs as whole-image
float32 passes, mostly OpenCV's (vectorised, and faster than numpy's), into scratch images kept per image size and
thread, with one fresh array for the result. `scenarios/bench_sensors.py` times each model against the model as
first written.
"""

from __future__ import annotations

import functools
import math
import threading
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import CameraIntrinsics

FloatImage = npt.NDArray[np.float32]

# Versions of the random streams: the numbers a seed gives. A change of a model's stream (another way of drawing,
# another order) with the same statistics bumps its version, so whatever caches data made with the old stream sees
# the change: the recognition family's view databases hash XTION_NOISE_VERSION
# (scenarios/families/recognition/keys.py). 1: the first models. XTION 2: Gaussians by Box-Muller from raw 64-bit
# words (`_standard_normal_polar`) instead of three `standard_normal` images, about 5 times cheaper, the words from
# an SFC64 generator seeded per frame by three words of the sensor's generator (`_frame_bits`).
XTION_NOISE_VERSION = 2
STEREO_NOISE_VERSION = 1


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
    fb = params.fb_px_m
    # Depth outside the matcher's range (and 0, NaN, inf) becomes 0 before the noise, so it stays 0: the same
    # numbers as masking afterwards (STEREO_NOISE_VERSION 1), with in-place passes.
    z = _within(_finite_depth(depth_m), params.min_depth_m, fb / params.disparity_quantum_px)
    noise = rng.standard_normal(z.shape, dtype=np.float32)
    out = np.square(z, dtype=np.float32)
    out *= np.float32(params.sigma_disparity_px / fb)
    out *= noise
    out += z
    _quantise_in_place(out, params.depth_quantum_m)
    cv2.threshold(out, 0.0, 0.0, cv2.THRESH_TOZERO, dst=out)  # a negative or zero depth is no return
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
      0.0001 z^-0.5 theta^2 / (pi/2 - theta)^2 for theta beyond 60 deg, z and theta those of the sampled pixel;
    * no return beyond `max_incidence_deg`, outside 0.8 - 3.5 m, or where the input is invalid;
    * quantised to 1 mm.

    The random stream is XTION_NOISE_VERSION's: three raw words of `rng` per frame seed the frame's noise.

    Args:
      depth_m: (H, W) ideal z-depth, metres, 0 = invalid.
      intrinsics: of the depth camera (for back-projection to estimate normals).
      rng: noise source.
      params: sensor parameters.
    Returns:
      (H, W) float32 depth, metres, 0 = invalid.
    """
    z = _finite_depth(depth_m)
    h, w = z.shape
    if (h, w) != (intrinsics.height_px, intrinsics.width_px):
        raise ValueError(f"depth shape {z.shape} does not match intrinsics "
                         f"{intrinsics.width_px} x {intrinsics.height_px}")
    if h < 2 or w < 2:
        # No differences along one axis: no normal, theta = pi/2 and no return anywhere. The frame draws its seed
        # all the same.
        _frame_bits(rng)
        return np.zeros((h, w), np.float32)
    # Scratch float32 images a, b, p, q, t, v: each pass below reads and writes whole images, and a small set
    # (about 14 VGA images with the rays, the random words and the result) stays in the L3 cache.
    buf = _scratch((h, w))
    theta = _incidence_angle_into(z, intrinsics, buf, buf["t"])
    theta_max = float(np.float32(math.radians(params.max_incidence_deg)))

    # What the sampled pixel contributes, its depth and sigma_z, is computed at the source, before the jitter, so
    # that a remap of each carries it (a remap commutes with per-pixel functions); sigma_L is the pixel's own.
    theta_c = cv2.threshold(theta, theta_max, 0.0, cv2.THRESH_TRUNC, dst=buf["a"])[1]
    angle_ratio = cv2.divide(theta_c, cv2.subtract(_HALF_PI, theta_c, dst=buf["b"]), dst=buf["p"])
    sigma_l_px = cv2.addWeighted(angle_ratio, params.lateral_angle_px, angle_ratio, 0.0, params.lateral_base_px,
                                 dst=buf["q"])
    seen = cv2.threshold(theta, theta_max, 1.0, cv2.THRESH_BINARY_INV, dst=buf["b"])[1]
    # sigma_z = angle ratio^2 / sqrt(z) (beyond the knee) + (sqrt(quad) (z - z0))^2 + base; theta is used up.
    ratio_beyond = cv2.threshold(angle_ratio, _knee_ratio(params.axial_knee_deg), 0.0, cv2.THRESH_TOZERO,
                                 dst=buf["a"])[1]
    sigma_src = cv2.multiply(ratio_beyond, ratio_beyond, dst=buf["a"])
    root_z = cv2.sqrt(cv2.max(z, 1e-3, dst=buf["t"]), dst=buf["t"])  # 1 mm: no division by 0 at invalid pixels
    sigma_src = cv2.divide(sigma_src, root_z, dst=buf["a"], scale=params.axial_angle_m)
    root_quad = math.sqrt(params.axial_quad_per_m)
    cv2.accumulateSquare(cv2.addWeighted(z, root_quad, z, 0.0, -root_quad * params.axial_z0_m, dst=buf["t"]),
                         sigma_src)
    cv2.addWeighted(sigma_src, 1.0, sigma_src, 0.0, params.axial_base_m, dst=sigma_src)
    # A source with no return (beyond the incidence cut, which includes invalid neighbourhoods: theta = pi/2) gets
    # depth 0 and sigma_z 0: its samples stay 0, under the range cut.
    sigma_src = cv2.multiply(sigma_src, seen, dst=buf["a"])
    z_src = cv2.multiply(z, seen, dst=buf["b"])

    n = h * w
    half = (n + 1) // 2
    radius, angle = _standard_normal_polar(_frame_bits(rng), n + half)
    # Lateral: one Box-Muller pair per pixel is an isotropic 2-D Gaussian, (du, dv) = sigma_L R (cos phi, sin phi).
    jitter = cv2.multiply(radius[:n].reshape(h, w), sigma_l_px, dst=buf["q"])
    jitter_u, jitter_v = cv2.polarToCart(jitter, angle[:n].reshape(h, w), x=buf["p"], y=buf["v"])
    # The maps are offsets (WARP_RELATIVE_MAP: no pixel grid to add; two distinct arrays, as OpenCV misreads one
    # array passed as both); INTER_NEAREST rounds the jittered position to the nearest pixel, BORDER_REPLICATE
    # clamps it into the image.
    z_j = cv2.remap(z_src, jitter_u, jitter_v, _NEAREST_OFFSET, dst=buf["t"], borderMode=cv2.BORDER_REPLICATE)
    sigma_j = cv2.remap(sigma_src, jitter_u, jitter_v, _NEAREST_OFFSET, dst=buf["q"], borderMode=cv2.BORDER_REPLICATE)
    # Axial: the other pairs give both members, n / 2 cosines then n / 2 sines, one Gaussian per pixel (written
    # over the lateral radii, used by now).
    axial = radius[: 2 * half] if n % 2 == 0 else np.empty((2 * half, 1), np.float32)
    cv2.polarToCart(radius[n:], angle[n:], x=axial[:half], y=axial[half:])

    cv2.accumulateProduct(sigma_j, axial[:n].reshape(h, w), z_j)  # z_j + sigma_z n
    q = np.float32(params.depth_quantum_m)
    out = np.divide(z_j, q)  # the result: a new array, then the rest of the quantisation in place
    np.rint(out, out=out)
    np.multiply(out, q, out=out)
    return _within(out, params.min_range_m, params.max_range_m, dst=out)


def incidence_angle_rad(depth_m: FloatImage, intrinsics: CameraIntrinsics) -> FloatImage:
    """Angle between each pixel's viewing ray and the surface normal, from the depth image alone.

    Back-projects to camera-frame points, takes the normal as the cross product of the central
    differences along u and v (one-sided at the image border, like np.gradient), and returns
    arccos(|n . ray|). Pixels whose neighbourhood holds an invalid depth (0, negative, not finite) get pi/2
    (no usable surface: treated as grazing).

    Args:
      depth_m: (H, W) z-depth, metres, 0 = invalid.
      intrinsics: pinhole intrinsics of the depth image.
    Returns:
      (H, W) float32 angle, radians, in [0, pi/2].
    """
    z = _finite_depth(depth_m)
    return _incidence_angle_into(z, intrinsics, _scratch(z.shape), np.empty(z.shape, np.float32))


def _incidence_angle_into(z: FloatImage, intrinsics: CameraIntrinsics, buf: _Scratch, out: FloatImage) -> FloatImage:
    """incidence_angle_rad of a finite depth image into `out`, with scratch a, b, p, q and the mask `valid`.

    The normal needs no back-projection. With r = (u', v', 1) the pixel's ray and P = z r, the central difference
    along u is P(u+1) - P(u-1) = (z+ - z-) r + (z+ + z-) / fx e_x (e_x = (1, 0, 0)), and likewise along v. Their
    cross product, divided by its component along r, is n' = (-p, -q, 1 + p u' + q v') with
    p = fx (z+ - z-) / (z+ + z-) and q alike along v; n' . r = 1, so cos theta = 1 / (|n'| |r|).
    At the border the one-sided difference P(1) - P(0) = (z1 - z0) r + z1 / fx e_x has z+ + z- replaced by z1.
    """
    h, w = z.shape
    if h < 2 or w < 2:
        out.fill(_HALF_PI)  # no differences along one axis: no normal
        return out
    ray_u, ray_v, ray_norm = _rays(intrinsics)
    p = _slope(z, 1, intrinsics.fx_px, buf["p"], buf["a"], buf["b"])
    q = _slope(z, 0, intrinsics.fy_px, buf["q"], buf["a"], buf["b"])
    along_r = cv2.addWeighted(cv2.multiply(p, ray_u, dst=buf["a"]), 1.0, cv2.multiply(q, ray_v, dst=buf["b"]), 1.0,
                              1.0, dst=buf["a"])  # 1 + p u' + q v'
    # |n'| |r| = 1 / cos theta; magnitude is sqrt(x^2 + y^2) in one pass. Rounding can leave it a hair under 1:
    # cos would then exceed 1 and arccos fail.
    sec = cv2.magnitude(cv2.magnitude(p, q, magnitude=buf["b"]), along_r, magnitude=buf["b"])
    sec = cv2.max(cv2.multiply(sec, ray_norm, dst=sec), 1.0, dst=sec)
    # Any invalid pixel among the 3 x 3 neighbours makes the differences meaningless: cos 0, theta pi/2 (sec is
    # not NaN there, see _slope, so 0 / sec is an exact 0). The mask is 255 or 0, uint8: a quarter of the bytes.
    valid = buf.mask("valid")
    cv2.erode(cv2.compare(z, 0.0, cv2.CMP_GT, dst=valid), _KERNEL_3X3, dst=valid, borderType=cv2.BORDER_REPLICATE)
    cos = cv2.divide(valid, sec, dst=buf["a"], scale=1.0 / 255.0, dtype=cv2.CV_32F)
    return _arccos_into(cos, out, buf)


def _slope(z: FloatImage, axis: int, f_px: float, out: FloatImage, diff: FloatImage,
           total: FloatImage) -> FloatImage:
    """p = f (z+ - z-) / (z+ + z-), z+ and z- the neighbours along `axis` (1: u, 0: v); one-sided at the border:
    (z1 - z0) / z1 at the first pixel, (z[-1] - z[-2]) / z[-2] at the last.

    1e-12 in the denominator keeps p finite where the neighbours are 0 (0 / 0, and at the border z0 / 0) without
    changing it elsewhere (depths are far above 1e-12 m), and where depths are negative (unless z+ + z- is -1e-12
    to the bit). Such pixels are invalid; a huge p there only makes cos 0 (theta pi/2): no NaN arises."""

    def at(index: slice | int) -> FloatImage:  # a slice of rows (axis 0) or columns (axis 1)
        return z[index] if axis == 0 else z[:, index]

    def into(image: FloatImage, index: slice | int) -> FloatImage:
        return image[index] if axis == 0 else image[:, index]

    inner = slice(1, -1)
    cv2.subtract(at(slice(2, None)), at(slice(None, -2)), dst=into(diff, inner))
    cv2.addWeighted(at(slice(2, None)), 1.0, at(slice(None, -2)), 1.0, 1e-12, dst=into(total, inner))
    np.subtract(at(1), at(0), out=into(diff, 0))
    np.subtract(at(-1), at(-2), out=into(diff, -1))
    np.add(at(1), np.float32(1e-12), out=into(total, 0))
    np.add(at(-2), np.float32(1e-12), out=into(total, -1))
    return cv2.divide(diff, total, dst=out, scale=f_px)


# arccos x = sqrt(1 - x) (c0 + c1 x + ... + c6 x^6) on [0, 1]: a weighted minimax fit of arccos x / sqrt(1 - x),
# with c0 = pi/2 rounded to float32 so that arccos 0 is exactly the pi/2 invalid pixels get. Evaluated in float32 it
# is within 4e-7 rad of the exact arccos of its float32 argument (numpy's float32 arccos: 1e-7, at 6 times the cost
# here). The float32 cosine is itself further off: its rounding alone moves the angle by up to 1e-4 rad near normal
# incidence, in any float32 evaluation. tests/sim/test_depth.py compares the angle with a float64 evaluation.
_ARCCOS = (float(np.float32(math.pi / 2)), -0.21459604117045755, 0.08888409577093505, -0.04939036927803778,
           0.028129136411631367, -0.012331496929280913, 0.002723368015833432)


def _arccos_into(x: FloatImage, out: FloatImage, buf: _Scratch) -> FloatImage:
    """arccos of x in [0, 1] into `out` (x in scratch a; uses b, p, q), 10 passes: Estrin's scheme,
    (c0 + c1 x) + x^2 (c2 + c3 x) + x^4 (c4 + c5 x + c6 x^2), the last term one two-image addWeighted."""
    c = _ARCCOS
    x2 = cv2.multiply(x, x, dst=buf["b"])
    poly = cv2.addWeighted(x, c[1], x, 0.0, c[0], dst=out)
    cv2.accumulateProduct(x2, cv2.addWeighted(x, c[3], x, 0.0, c[2], dst=buf["q"]), poly)
    high = cv2.addWeighted(x, c[5], x2, c[6], c[4], dst=buf["q"])
    cv2.accumulateProduct(cv2.multiply(x2, x2, dst=buf["p"]), high, poly)
    root = cv2.sqrt(cv2.subtract(1.0, x, dst=buf["b"]), dst=buf["b"])
    return cv2.multiply(poly, root, dst=out)


def _standard_normal_polar(bits: np.random.BitGenerator, pairs: int) -> tuple[FloatImage, FloatImage]:
    """`pairs` Box-Muller pairs (R, phi): R cos phi and R sin phi are independent N(0, 1) (float32 (pairs, 1)).

    From `pairs` raw 64-bit words of `bits`, read as 2 `pairs` 32-bit integers k: the first half gives the radii's
    uniforms u = (k + 1/2) 2^-32 in (0, 1] (so R = sqrt(-2 ln u) reaches 6.8: a Gaussian goes beyond with chance
    1e-11), the second half, read as signed, the angles k pi 2^-31 in [-pi, pi). The integers convert to float32
    exactly below 2^24 and rounded above, as u itself would be; OpenCV's log and polarToCart are good to 3e-7
    relative. About 5 times cheaper than `standard_normal` (numpy's float32 ziggurat) for the same number of
    Gaussians. The float32 results overwrite the words in place.
    """
    words = bits.random_raw(pairs)
    # (n, 1) columns: OpenCV takes a short 1-D array for a scalar.
    values = words.view(np.float32).reshape(-1, 1)
    radius, angle = values[:pairs], values[pairs:]
    # In place (numpy minds the overlap): unsigned for the radii, signed for the angles.
    np.copyto(radius, words.view(np.uint32).reshape(-1, 1)[:pairs], casting="unsafe")
    np.copyto(angle, words.view(np.int32).reshape(-1, 1)[pairs:], casting="unsafe")
    cv2.addWeighted(radius, 2.0**-32, radius, 0.0, 2.0**-33, dst=radius)
    cv2.log(radius, dst=radius)
    cv2.sqrt(cv2.multiply(radius, -2.0, dst=radius), dst=radius)
    cv2.addWeighted(angle, math.pi * 2.0**-31, angle, 0.0, 0.0, dst=angle)
    return radius, angle


def _frame_bits(rng: np.random.Generator) -> np.random.SFC64:
    """This thread's SFC64 generator, seeded for one frame from three words of `rng` (counter 1, 12 outputs
    discarded, as SFC64 seeds itself): its words cost 30 % less than those of the PCG64 in
    `np.random.default_rng`, and the stream still follows `rng`'s seed alone."""
    bits = _THREAD.__dict__.get("sfc64")
    if bits is None:
        bits = _THREAD.sfc64 = np.random.SFC64(0)
    seed = rng.bit_generator.random_raw(3)
    bits.state = {"bit_generator": "SFC64", "state": {"state": np.array([*seed, 1], np.uint64)},
                  "has_uint32": 0, "uinteger": 0}
    bits.random_raw(12)
    return bits


def _finite_depth(depth_m: npt.ArrayLike) -> FloatImage:
    """The depth as float32 with no NaN or inf, not copied when it already is (a rendered image always is: only
    reads follow); otherwise ideal_depth's copy, non-finite values 0. (Depths <= 0 are invalid everywhere, as in the
    first model, and keep every pass finite: see _slope.)"""
    depth = np.asarray(depth_m, dtype=np.float32)
    return depth if np.isfinite(depth).all() else ideal_depth(depth)


@functools.lru_cache(maxsize=16)
def _knee_ratio(knee_deg: float) -> float:
    """The largest float32 ratio theta / (pi/2 - theta) of a theta at or below the knee (float32, computed as
    xtion_depth does): ratio > it exactly when theta > knee. The float32 ratio is monotonic in theta (correctly
    rounded - and /), and strictly so at the knee, which is checked."""
    knee = np.float32(math.radians(knee_deg))
    theta = np.array([[knee], [np.nextafter(knee, np.float32(np.inf))]], np.float32)
    ratio = cv2.divide(theta, cv2.subtract(_HALF_PI, theta)).ravel()
    if not ratio[1] > ratio[0]:
        raise ValueError(f"axial_knee_deg {knee_deg}: the float32 angle ratio does not resolve it")
    return float(ratio[0])


_HALF_PI = float(np.float32(math.pi / 2))
_KERNEL_3X3 = np.ones((3, 3), np.uint8)
_NEAREST_OFFSET = cv2.INTER_NEAREST | cv2.WARP_RELATIVE_MAP


class _Scratch:
    """Scratch float32 images of one size, made on first use and reused by every later call in this thread."""

    def __init__(self, shape: tuple[int, int]) -> None:
        self.shape = shape
        self._images: dict[str, np.ndarray] = {}

    def __getitem__(self, name: str) -> FloatImage:
        image = self._images.get(name)
        if image is None:
            image = self._images[name] = np.empty(self.shape, np.float32)
        return image

    def mask(self, name: str) -> npt.NDArray[np.uint8]:
        image = self._images.get(name)
        if image is None:
            image = self._images[name] = np.empty(self.shape, np.uint8)
        return image


_THREAD = threading.local()


def _scratch(shape: tuple[int, ...]) -> _Scratch:
    """This thread's scratch for images of `shape` (a few sizes at most: one per camera resolution)."""
    by_shape: dict[tuple[int, ...], _Scratch] = _THREAD.__dict__.setdefault("by_shape", {})
    if shape not in by_shape:
        if len(by_shape) >= 4:
            by_shape.clear()
        by_shape[shape] = _Scratch(shape)
    return by_shape[shape]


@functools.lru_cache(maxsize=4)
def _rays(intrinsics: CameraIntrinsics) -> tuple[FloatImage, FloatImage, FloatImage]:
    """u', v' of each pixel's ray r = (u', v', 1) and |r|, float32 images (PTZ zoom gives a camera a few
    intrinsics). Read-only: shared between calls and threads."""
    h, w = intrinsics.height_px, intrinsics.width_px
    u = ((np.arange(w, dtype=np.float32) + 0.5 - intrinsics.cx_px) / intrinsics.fx_px).astype(np.float32)
    v = ((np.arange(h, dtype=np.float32) + 0.5 - intrinsics.cy_px) / intrinsics.fy_px).astype(np.float32)
    ray_u, ray_v = (np.ascontiguousarray(a) for a in np.broadcast_arrays(u[None, :], v[:, None]))
    ray_norm = np.sqrt(ray_u * ray_u + ray_v * ray_v + np.float32(1.0), dtype=np.float32)
    for image in (ray_u, ray_v, ray_norm):
        image.flags.writeable = False
    return ray_u, ray_v, ray_norm


def grey_image_noise(grey: npt.NDArray[np.uint8], sigma: float, rng: np.random.Generator) -> npt.NDArray[np.uint8]:
    """Camera sensor noise: additive Gaussian of `sigma` grey levels, rounded and clipped to uint8."""
    noise = rng.standard_normal(grey.shape, dtype=np.float32)
    noise *= np.float32(sigma)
    # One OpenCV pass: grey + noise in float32, rounded half to even and saturated to 0 - 255, which is
    # clip(rint(grey + noise)) to the bit.
    return cv2.add(np.ascontiguousarray(grey), noise, dtype=cv2.CV_8U)


def _quantise(values: FloatImage, quantum: float) -> FloatImage:
    q = np.float32(quantum)
    return (np.rint(values / q) * q).astype(np.float32)


def _quantise_in_place(values: FloatImage, quantum: float) -> None:
    """values = rint(values / quantum) quantum, float32, as _quantise."""
    q = np.float32(quantum)
    np.divide(values, q, out=values)
    np.rint(values, out=values)
    np.multiply(values, q, out=values)


def _within(values: FloatImage, low: float, high: float, dst: FloatImage | None = None) -> FloatImage:
    """values where low <= values <= high (float32 comparisons, as numpy's with Python floats), else 0; values
    without NaN (OpenCV's thresholds keep NaN).

    Two OpenCV thresholds: to zero above `high`, then to zero at or below the float32 just under `low`."""
    below_low = float(np.nextafter(np.float32(low), np.float32(-np.inf)))
    out = cv2.threshold(values, float(np.float32(high)), 0.0, cv2.THRESH_TOZERO_INV, dst=dst)[1]
    return cv2.threshold(out, below_low, 0.0, cv2.THRESH_TOZERO, dst=out)[1]

"""The Viewpoint Feature Histogram of one cluster (paper 003, section II-C.1), PCL-compatible, in numpy.

Paper 003 (../shared/papers/003_*.txt, section II-C.1) describes each segmented object by its VFH (Rusu et al.,
IROS 2010), computed on the robot with PCL's `pcl::VFHEstimation` into a `pcl::VFHSignature308`. There is no PCL
for this Python, so this module re-implements that estimator in numpy, following PCL's
`features/include/pcl/features/impl/vfh.hpp` and `pcl::computePairFeatures` (`features/src/pfh.cpp`) fact by fact:

- the centroid c is the mean of the points; the centroid's normal n_c is the plain mean of the normals, NOT
  renormalised (PCL divides the sum by the count and uses it as is, so |n_c| <= 1 scales f3, or f2 after a swap);
- for every point p_i (normal n_i) the pair features between (c, n_c) and (p_i, n_i) in the Darboux frame:
  d = p_i - c, f4 = |d|; the pair is skipped (counts in no shape bin) when f4 == 0 or when d x u == 0;
  the source of the frame is whichever of the two makes the smaller angle with d: PCL swaps (u = n_i, d -> -d,
  f3 = -n_i.d/|d|) when acos(|n_c.d|/|d|) > acos(|n_i.d|/|d|), else u = n_c and f3 = n_c.d/|d|;
  v = (d x u)/|d x u|, w = u x v, f2 = v.n2, f1 = atan2(w.n2, u.n2) with n2 the other normal;
- f1, f2, f3 each into 45 bins over [-pi, pi]: bin = floor(45 (f + pi) / (2 pi)), clamped; f2 and f3 lie in
  [-1, 1], so (as in PCL) only their middle bins 15..29 are ever used;
- f4 into 45 bins: floor(45 f4 / d_max) with normalize_distances (d_max: the largest |p_i - c|), otherwise
  round(100 f4) (f4 in metres, so centimetres), clamped; only filled when size_component is on;
- each shape bin adds hist_incr = 100 / (N - 1) with normalize_bins (PCL's SPFH constant: the "- 1" is PCL's, so a
  shape component sums to 100 N_valid / (N - 1), e.g. 100.033 for N = 3000 and no skipped pair), otherwise 1;
- the viewpoint component: 128 bins of alpha = (n_i . d_vp + 1) / 2 with d_vp the unit vector from the centroid to
  the viewpoint, bin = floor(128 alpha), clamped, each point adding 100 / N with normalize_bins (sum 100), else 1.
  With normals turned towards the camera, a face seen head-on lands in the top bins.

PCL's own defaults (vfh.h, VFHEstimation's members) are normalize_bins_ = true, normalize_distances_ = false,
size_component_ = false, i.e. PCL's plain VFH leaves the f4 component all zero; PCL's CVFH (impl/cvfh.hpp) turns
on both distance options. `VfhOptions()` (what `vfh` uses unless told) fills f4 normalised by d_max, as the task
for paper 003 asks; `PCL_VFH_DEFAULTS` reproduces plain `pcl::VFHEstimation` output.

One more PCL fact, off by default here: `compute3DCentroid` returns the centroid as a homogeneous 4-vector with
w = 1, and VFHEstimation (unless given a centroid) then takes two 4-vector norms with it. The viewing direction
(viewpoint, w = 0) - (centroid, w = 1) is normalised with its w = -1 inside, so the viewpoint "cosine" becomes
n.(vp - c) / sqrt(|vp - c|^2 + 1 m^2) (at 1.5 m it reaches only 0.83, so the top bins stay empty), and the f4
normaliser becomes sqrt(d_max^2 + 1 m^2) (with d_max = 0.3 m f4 then fills only bins 0..12). Both make the
descriptor depend on the unit of length. `VfhOptions(pcl_homogeneous_w=True)` reproduces it (`PCL_VFH_DEFAULTS`
has it on), for comparing with histograms computed by PCL; the default computes the geometric quantities the
descriptor is defined by (a true cosine, a true d_max), which is also what PCL does when CVFH hands it a centroid.

PCL computes in float32; this module computes in float64 and returns float32, so a value lying within float32
rounding of a bin edge may land one bin away from PCL's. `vfh` is the vectorised estimator (no loop over points);
`vfh_reference` follows PCL's loops literally, point by point with 4-vectors, as the check of `vfh` and the
"naive way" a benchmark compares it with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.recognition.types import VFH_BINS

SHAPE_BINS = 45  # PCL's nr_bins_f_ = {45, 45, 45, 45}
VIEWPOINT_BINS = 128  # PCL's nr_bins_vp_
# PCL's d_pi_ = 1.0f / (2.0f * float(M_PI)), kept in float32 as PCL does, so bins split where PCL's split.
_D_PI = float(np.float32(1.0) / (np.float32(2.0) * np.float32(np.pi)))
_UNIT_TOL = 1e-3  # |n| may differ from 1 by this much (float32 normals from Open3D are unit to ~1e-7)

# Where each component sits in the 308 bins, in PCL's output order: f1, f2, f3, f4 (distance), viewpoint.
VFH_COMPONENTS: MappingProxyType[str, slice] = MappingProxyType({
    "f1": slice(0, SHAPE_BINS),
    "f2": slice(SHAPE_BINS, 2 * SHAPE_BINS),
    "f3": slice(2 * SHAPE_BINS, 3 * SHAPE_BINS),
    "f4": slice(3 * SHAPE_BINS, 4 * SHAPE_BINS),
    "viewpoint": slice(4 * SHAPE_BINS, 4 * SHAPE_BINS + VIEWPOINT_BINS),
})
assert 4 * SHAPE_BINS + VIEWPOINT_BINS == VFH_BINS


@dataclass(frozen=True, slots=True)
class VfhOptions:
    """PCL's VFHEstimation switches, plus one for its homogeneous-coordinate quirk (see the module docstring).

    normalize_bins: PCL's setNormalizeBins: shape bins add 100 / (N - 1), viewpoint bins 100 / N (else 1 each).
    normalize_distances: PCL's setNormalizeDistance: f4 binned as 45 f4 / d_max (else as round(100 f4 / m)).
    size_component: PCL's setFillSizeComponent: fill the f4 component at all (else it stays zero).
    pcl_homogeneous_w: carry PCL's w = 1 of the centroid into the viewing direction and the f4 normaliser.
    """

    normalize_bins: bool = True
    normalize_distances: bool = True
    size_component: bool = True
    pcl_homogeneous_w: bool = False


# What a plain `pcl::VFHEstimation` with only setViewPoint called produces (vfh.h member defaults).
PCL_VFH_DEFAULTS = VfhOptions(normalize_bins=True, normalize_distances=False, size_component=False,
                              pcl_homogeneous_w=True)


def _checked(points: npt.ArrayLike, normals: npt.ArrayLike,
             viewpoint: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """float64 copies of the inputs, or ValueError naming what is wrong."""
    points_m = np.asarray(points, dtype=np.float64)
    normals_unit = np.asarray(normals, dtype=np.float64)
    viewpoint_m = np.asarray(viewpoint, dtype=np.float64)
    if points_m.ndim != 2 or points_m.shape[1] != 3:
        raise ValueError(f"points must be (N, 3), got {points_m.shape}")
    if normals_unit.shape != points_m.shape:
        raise ValueError(f"normals must match points {points_m.shape}, got {normals_unit.shape}")
    if viewpoint_m.shape != (3,):
        raise ValueError(f"viewpoint must be (3,), got {viewpoint_m.shape}")
    if len(points_m) < 3:
        raise ValueError(f"a VFH needs at least 3 points, got {len(points_m)}")
    if not (np.isfinite(points_m).all() and np.isfinite(normals_unit).all() and np.isfinite(viewpoint_m).all()):
        raise ValueError("points, normals and viewpoint must be finite (drop invalid depth pixels first)")
    norm_error = np.abs(np.einsum("ij,ij->i", normals_unit, normals_unit) - 1.0)
    if norm_error.max() > 2 * _UNIT_TOL:  # |n|^2 - 1 ~ 2 (|n| - 1)
        raise ValueError(f"normals must be unit vectors (worst |n|^2 - 1 = {norm_error.max():.3g})")
    return points_m, normals_unit, viewpoint_m


def _angle_bins(feature: np.ndarray) -> np.ndarray:
    """PCL's f1..f3 binning: floor(45 (f + pi) / (2 pi)), clamped to 0..44."""
    raw = np.floor(SHAPE_BINS * ((feature + math.pi) * _D_PI))
    return np.clip(raw, 0, SHAPE_BINS - 1).astype(np.intp)


def vfh(points: npt.ArrayLike, normals: npt.ArrayLike, viewpoint: npt.ArrayLike = (0.0, 0.0, 0.0), *,
        options: VfhOptions = VfhOptions()) -> npt.NDArray[np.float32]:
    """The 308-bin VFH of one cluster: points (N, 3) in metres, unit normals (N, 3), the viewpoint (3,) in the
    same frame (the camera origin, zeros, for a cluster in the camera's frame). Vectorised over the points.

    Raises ValueError for N < 3, mismatched shapes, non-finite input or non-unit normals.
    """
    points_m, normals_unit, viewpoint_m = _checked(points, normals, viewpoint)
    count = len(points_m)
    centroid_m = points_m.mean(axis=0)
    centroid_normal = normals_unit.mean(axis=0)  # not renormalised: PCL uses the mean as it is

    # Rows x, y, z: every product below runs on contiguous rows of N.
    d = np.ascontiguousarray((points_m - centroid_m).T)  # centroid -> point, PCL's dp2p1 with p1 = the centroid
    n_i = np.ascontiguousarray(normals_unit.T)
    n_c = centroid_normal[:, None]
    f4 = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    inv_f4 = 1.0 / np.where(f4 > 0, f4, 1.0)
    angle_c = (n_c * d).sum(axis=0) * inv_f4  # cos(n_c, d), scaled by |n_c|
    angle_i = (n_i * d).sum(axis=0) * inv_f4
    with np.errstate(invalid="ignore"):  # |angle| > 1 by rounding gives NaN, and NaN > x is False, as in C++
        swap = np.arccos(np.abs(angle_c)) > np.arccos(np.abs(angle_i))
    # The frame's source u and the other normal n2: the centroid's unless swapped; a swap also turns d around.
    u = np.where(swap, n_i, n_c)
    n2 = np.where(swap, n_c, n_i)
    d = np.where(swap, -d, d)
    f3 = np.where(swap, -angle_i, angle_c)
    v = np.stack((d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]))
    v_norm = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    valid = (f4 > 0) & (v_norm > 0)  # computePairFeatures returns false on either: the pair counts nowhere
    v *= 1.0 / np.where(v_norm > 0, v_norm, 1.0)
    w = np.stack((u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]))
    f2 = (v * n2).sum(axis=0)
    f1 = np.arctan2((w * n2).sum(axis=0), (u * n2).sum(axis=0))

    histogram = np.zeros(VFH_BINS, dtype=np.float64)
    shape_incr = 100.0 / (count - 1) if options.normalize_bins else 1.0
    for name, feature in (("f1", f1), ("f2", f2), ("f3", f3)):
        histogram[VFH_COMPONENTS[name]] = np.bincount(_angle_bins(feature[valid]), minlength=SHAPE_BINS) * shape_incr
    if options.size_component:
        if options.normalize_distances:
            d_max_m = float(f4.max())  # getMaxDistance: the point farthest from the centroid
            normaliser = math.sqrt(d_max_m * d_max_m + 1.0) if options.pcl_homogeneous_w else d_max_m
            raw = np.floor(SHAPE_BINS * (f4[valid] / normaliser))
        else:
            raw = np.floor(f4[valid] * 100 + 0.5)  # pcl_round of a non-negative number
        bins = np.clip(raw, 0, SHAPE_BINS - 1).astype(np.intp)
        histogram[VFH_COMPONENTS["f4"]] = np.bincount(bins, minlength=SHAPE_BINS) * shape_incr

    to_viewpoint = viewpoint_m - centroid_m
    length = math.sqrt(float(to_viewpoint @ to_viewpoint) + (1.0 if options.pcl_homogeneous_w else 0.0))
    if length > 0:  # Eigen's normalize() leaves a zero vector as it is
        to_viewpoint = to_viewpoint / length
    alpha = (normals_unit @ to_viewpoint + 1.0) * 0.5
    bins = np.clip(np.floor(alpha * VIEWPOINT_BINS), 0, VIEWPOINT_BINS - 1).astype(np.intp)
    viewpoint_incr = 100.0 / count if options.normalize_bins else 1.0
    histogram[VFH_COMPONENTS["viewpoint"]] = np.bincount(bins, minlength=VIEWPOINT_BINS) * viewpoint_incr
    return histogram.astype(np.float32)


# --- the literal reference: PCL's loops, one point at a time, with Eigen's 4-vectors as tuples ---------------------

Vec4 = tuple[float, float, float, float]


def _sub4(a: Vec4, b: Vec4) -> Vec4:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3])


def _dot4(a: Vec4, b: Vec4) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]


def _scale4(a: Vec4, s: float) -> Vec4:
    return (a[0] * s, a[1] * s, a[2] * s, a[3] * s)


def _cross3(a: Vec4, b: Vec4) -> Vec4:
    """Eigen's cross3: the cross product of the xyz parts, w = 0."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0], 0.0)


def _acos_or_nan(x: float) -> float:
    """std::acos: NaN outside [-1, 1] (math.acos raises there)."""
    return math.acos(x) if -1.0 <= x <= 1.0 else math.nan


def _pair_features(p1: Vec4, n1: Vec4, p2: Vec4, n2: Vec4) -> tuple[float, float, float, float] | None:
    """pcl::computePairFeatures, line by line: (f1, f2, f3, f4), or None where PCL returns false."""
    dp2p1 = _sub4(p2, p1)
    dp2p1 = (dp2p1[0], dp2p1[1], dp2p1[2], 0.0)
    f4 = math.sqrt(_dot4(dp2p1, dp2p1))
    if f4 == 0.0:
        return None
    n1_copy = (n1[0], n1[1], n1[2], 0.0)
    n2_copy = (n2[0], n2[1], n2[2], 0.0)
    angle1 = _dot4(n1_copy, dp2p1) / f4
    angle2 = _dot4(n2_copy, dp2p1) / f4
    # Make sure the same point is selected as 1 and 2 for each pair (PCL's comment): std::acos of |x| > 1 is NaN,
    # and a comparison with NaN is false, so such a pair is not swapped.
    if _acos_or_nan(abs(angle1)) > _acos_or_nan(abs(angle2)):
        n1_copy, n2_copy = (n2[0], n2[1], n2[2], 0.0), (n1[0], n1[1], n1[2], 0.0)
        dp2p1 = _scale4(dp2p1, -1.0)
        f3 = -angle2
    else:
        f3 = angle1
    v = _cross3(dp2p1, n1_copy)
    v_norm = math.sqrt(_dot4(v, v))
    if v_norm == 0.0:
        return None
    v = _scale4(v, 1.0 / v_norm)
    w = _cross3(n1_copy, v)
    f2 = _dot4(v, n2_copy)
    f1 = math.atan2(_dot4(w, n2_copy), _dot4(n1_copy, n2_copy))
    return f1, f2, f3, f4


def vfh_reference(points: npt.ArrayLike, normals: npt.ArrayLike, viewpoint: npt.ArrayLike = (0.0, 0.0, 0.0), *,
                  options: VfhOptions = VfhOptions()) -> npt.NDArray[np.float32]:
    """The same histogram as `vfh`, by PCL's loops taken literally (VFHEstimation::computeFeature and
    computePointSPFHSignature): slow, the check and the naive baseline of the vectorised one."""
    points_m, normals_unit, viewpoint_m = _checked(points, normals, viewpoint)
    cloud: list[Vec4] = [(float(x), float(y), float(z), 1.0) for x, y, z in points_m]  # PointXYZ: w = 1
    cloud_normals: list[Vec4] = [(float(x), float(y), float(z), 0.0) for x, y, z in normals_unit]
    count = len(cloud)

    # Step 1a: compute3DCentroid, w = 1 (kept only where PCL's quirk is asked for).
    sx = sy = sz = 0.0
    for p in cloud:
        sx, sy, sz = sx + p[0], sy + p[1], sz + p[2]
    centroid: Vec4 = (sx / count, sy / count, sz / count, 1.0 if options.pcl_homogeneous_w else 0.0)
    # Step 1b: the normal centroid, the mean of the normals.
    nx = ny = nz = 0.0
    for n in cloud_normals:
        nx, ny, nz = nx + n[0], ny + n[1], nz + n[2]
    normal_centroid: Vec4 = (nx / count, ny / count, nz / count, 0.0)
    d_vp_p = _sub4((float(viewpoint_m[0]), float(viewpoint_m[1]), float(viewpoint_m[2]), 0.0), centroid)
    length = math.sqrt(_dot4(d_vp_p, d_vp_p))
    if length > 0:
        d_vp_p = _scale4(d_vp_p, 1.0 / length)

    # computePointSPFHSignature
    hist_f = [[0.0] * SHAPE_BINS for _ in range(4)]
    distance_normalization_factor = 1.0
    if options.normalize_distances:
        max_dist, max_pt = -math.inf, cloud[0]
        for p in cloud:
            dist = math.sqrt(sum((centroid[k] - p[k]) ** 2 for k in range(3)))
            if dist > max_dist:
                max_dist, max_pt = dist, p
        max_pt = (max_pt[0], max_pt[1], max_pt[2], 0.0)
        diff = _sub4(centroid, max_pt)
        distance_normalization_factor = math.sqrt(_dot4(diff, diff))
    hist_incr = 100.0 / (count - 1) if options.normalize_bins else 1.0
    hist_incr_size_component = hist_incr if options.size_component else 0.0
    for p, n in zip(cloud, cloud_normals):
        pfh_tuple = _pair_features(centroid, normal_centroid, p, n)
        if pfh_tuple is None:
            continue
        for i in range(3):
            raw_index = math.floor(SHAPE_BINS * ((pfh_tuple[i] + math.pi) * _D_PI))
            hist_f[i][max(min(raw_index, SHAPE_BINS - 1), 0)] += hist_incr
        if hist_incr_size_component:
            if options.normalize_distances:
                h_index = math.floor(SHAPE_BINS * (pfh_tuple[3] / distance_normalization_factor))
            else:
                h_index = math.floor(pfh_tuple[3] * 100 + 0.5)
            hist_f[3][max(min(h_index, SHAPE_BINS - 1), 0)] += hist_incr_size_component

    # Step 2: the viewpoint component.
    hist_vp = [0.0] * VIEWPOINT_BINS
    vp_incr = 100.0 / count if options.normalize_bins else 1.0
    for n in cloud_normals:
        alpha = (_dot4(n, d_vp_p) + 1.0) * 0.5
        fi = min(max(math.floor(alpha * VIEWPOINT_BINS), 0), VIEWPOINT_BINS - 1)
        hist_vp[fi] += vp_incr
    return np.array([*hist_f[0], *hist_f[1], *hist_f[2], *hist_f[3], *hist_vp], dtype=np.float32)

"""The VFH of paper 003 (rigbench.algorithms.recognition.vfh) on analytic shapes: points and exact normals sampled on
a sphere, a box, a cylinder and flat patches, only the half a viewpoint 1.5 m away sees, normals towards it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.recognition import vfh as vfh_module
from rigbench.algorithms.recognition.types import VFH_BINS
from rigbench.algorithms.recognition.vfh import PCL_VFH_DEFAULTS, VFH_COMPONENTS, VfhOptions, vfh, vfh_reference

VIEWPOINT_M = np.zeros(3)
CENTRE_M = np.array([0.0, 0.0, 1.5])  # the object 1.5 m in front of the camera (the paper's learning distance)
N_POINTS = 3000  # a QVGA Xtion cluster
SHAPE_NAMES = ("f1", "f2", "f3", "f4")
OPTION_SETS = {
    "default": VfhOptions(),
    "pcl_defaults": PCL_VFH_DEFAULTS,
    "pcl_w_with_f4": VfhOptions(pcl_homogeneous_w=True),
    "counts_cm": VfhOptions(normalize_bins=False, normalize_distances=False),
}


def rotation(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """Rodrigues: the rotation by angle_rad about the unit vector along axis."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle_rad) * k + (1 - math.cos(angle_rad)) * (k @ k)


POSE = rotation([1.0, 0.0, 0.0], 0.5) @ rotation([0.0, 1.0, 0.0], 0.7)  # generic: three box faces in view


def visible(points: np.ndarray, normals: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The first n samples whose outward normal faces the viewpoint: on a convex shape, exactly what it sees."""
    facing = np.einsum("ij,ij->i", normals, VIEWPOINT_M - points) > 0
    assert facing.sum() >= n, "draw more candidates"
    return points[facing][:n], normals[facing][:n]


def sphere(seed: int, n: int = N_POINTS, radius_m: float = 0.15) -> tuple[np.ndarray, np.ndarray]:
    directions = np.random.default_rng(seed).normal(size=(3 * n, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return visible(CENTRE_M + radius_m * directions, directions, n)


def box(seed: int, n: int = N_POINTS, half_m: tuple[float, float, float] = (0.2, 0.12, 0.08)):
    """Uniform on the surface: a face chosen by area, a point uniform on it; posed by POSE."""
    rng = np.random.default_rng(seed)
    h = np.asarray(half_m)
    areas = np.array([h[1] * h[2], h[0] * h[2], h[0] * h[1]])
    axis = rng.choice(3, size=4 * n, p=areas / areas.sum())
    sign = rng.choice([-1.0, 1.0], size=4 * n)
    local = rng.uniform(-1.0, 1.0, size=(4 * n, 3)) * h
    local[np.arange(4 * n), axis] = sign * h[axis]
    normals = np.zeros((4 * n, 3))
    normals[np.arange(4 * n), axis] = sign
    return visible(CENTRE_M + local @ POSE.T, normals @ POSE.T, n)


def cylinder(seed: int, n: int = N_POINTS, radius_m: float = 0.1, half_height_m: float = 0.18):
    """Uniform on the side and both caps (chosen by area), axis along local y, posed by POSE."""
    rng = np.random.default_rng(seed)
    m = 4 * n
    side_area, cap_area = 2 * math.pi * radius_m * 2 * half_height_m, math.pi * radius_m**2
    on_side = rng.random(m) < side_area / (side_area + 2 * cap_area)
    phi = rng.uniform(0, 2 * math.pi, m)
    rho = radius_m * np.sqrt(rng.random(m))  # uniform on a disc
    cap_sign = rng.choice([-1.0, 1.0], size=m)
    local = np.where(on_side[:, None],
                     np.stack([radius_m * np.cos(phi), rng.uniform(-half_height_m, half_height_m, m),
                               radius_m * np.sin(phi)], axis=1),
                     np.stack([rho * np.cos(phi), cap_sign * half_height_m, rho * np.sin(phi)], axis=1))
    normals = np.where(on_side[:, None], np.stack([np.cos(phi), np.zeros(m), np.sin(phi)], axis=1),
                       np.stack([np.zeros(m), cap_sign, np.zeros(m)], axis=1))
    return visible(CENTRE_M + local @ POSE.T, normals @ POSE.T, n)


SHAPES = {"sphere": sphere, "box": box, "cylinder": cylinder}


def chi2(a: np.ndarray, b: np.ndarray) -> float:
    """The symmetric chi-squared distance (independent of knn.py, which holds eq. 1)."""
    a, b = a.astype(np.float64), b.astype(np.float64)
    total = a + b
    return float(np.sum(np.divide((a - b) ** 2, total, out=np.zeros_like(total), where=total > 0)))


def rings(radii_m, counts, normal=(0.0, 0.0, -1.0)) -> tuple[np.ndarray, np.ndarray]:
    """A flat patch at CENTRE_M facing the camera: count points equally spaced on a circle of each radius."""
    points = [CENTRE_M + r * np.array([math.cos(t), math.sin(t), 0.0])
              for r, c in zip(radii_m, counts) for t in np.arange(c) * 2 * math.pi / c]
    return np.array(points), np.tile(np.asarray(normal), (len(points), 1))


# --- the layout and PCL's scaling -----------------------------------------------------------------------------------

def test_components_tile_the_308_bins():
    covered = np.concatenate([np.arange(VFH_BINS)[s] for s in VFH_COMPONENTS.values()])
    np.testing.assert_array_equal(covered, np.arange(VFH_BINS))
    assert [s.stop - s.start for s in VFH_COMPONENTS.values()] == [45, 45, 45, 45, 128]


@pytest.mark.parametrize("shape", SHAPES)
def test_each_component_sums_as_pcl_scales_it(shape):
    points, normals = SHAPES[shape](seed=1)
    histogram = vfh(points, normals, VIEWPOINT_M)
    assert histogram.shape == (VFH_BINS,) and histogram.dtype == np.float32
    for name in SHAPE_NAMES:  # PCL's hist_incr = 100 / (N - 1), every pair valid on these shapes
        assert histogram[VFH_COMPONENTS[name]].sum() == pytest.approx(100 * N_POINTS / (N_POINTS - 1), rel=1e-5)
    assert histogram[VFH_COMPONENTS["viewpoint"]].sum() == pytest.approx(100.0, rel=1e-5)  # 100 / N
    pcl_plain = vfh(points, normals, VIEWPOINT_M, options=PCL_VFH_DEFAULTS)
    assert not pcl_plain[VFH_COMPONENTS["f4"]].any()  # PCL's default size_component_ = false
    counts = vfh(points, normals, VIEWPOINT_M, options=VfhOptions(normalize_bins=False))
    assert [counts[VFH_COMPONENTS[c]].sum() for c in VFH_COMPONENTS] == [N_POINTS] * 5


def test_a_point_at_the_centroid_counts_in_no_shape_bin():
    """A symmetric cross whose centre point is the centroid: PCL skips that pair (f4 = 0), so the shape parts sum
    to 100 (N - 1) / (N - 1) and the viewpoint part, which counts every point, to 100."""
    a = 0.05
    points = CENTRE_M + np.array([[0, 0, 0], [a, 0, 0], [-a, 0, 0], [0, a, 0], [0, -a, 0]])
    normals = np.tile([0.0, 0.0, -1.0], (5, 1))
    for histogram in (vfh(points, normals), vfh_reference(points, normals)):
        assert [float(histogram[VFH_COMPONENTS[c]].sum()) for c in VFH_COMPONENTS] == pytest.approx([100.0] * 5)


# --- analytic values on a flat patch ---------------------------------------------------------------------------------

def test_flat_patch_puts_each_feature_where_the_geometry_says():
    """Normals all equal the mean normal and are orthogonal to every centroid->point vector, so f1 = f2 = f3 = 0
    (bin floor(45 * 0.5) = 22); rings at the centres of the f4 bins fill exactly their bins."""
    outer_m = 0.2
    ring_bins = np.arange(0, 45, 4)
    radii = [outer_m * (j + 0.5) / 45 for j in ring_bins] + [outer_m]  # the outer ring sets d_max (bin 45 -> 44)
    counts = [8 + 2 * j for j in ring_bins] + [10]
    points, normals = rings(radii, counts)
    histogram = vfh(points, normals, VIEWPOINT_M, options=VfhOptions(normalize_bins=False))
    for name in ("f1", "f2", "f3"):
        expected = np.zeros(45)
        expected[22] = len(points)
        np.testing.assert_array_equal(histogram[VFH_COMPONENTS[name]], expected)
    expected_f4 = np.zeros(45)
    expected_f4[ring_bins] = counts[:-1]
    expected_f4[44] += counts[-1]
    np.testing.assert_array_equal(histogram[VFH_COMPONENTS["f4"]], expected_f4)
    # Without distance normalisation PCL bins f4 in centimetres: round(100 f4).
    centimetres = vfh(points[:-10], normals[:-10], options=VfhOptions(normalize_bins=False, normalize_distances=False))
    expected_cm = np.zeros(45)
    np.add.at(expected_cm, np.minimum(np.floor(100 * np.repeat(radii[:-1], counts[:-1]) + 0.5), 44).astype(int), 1)
    np.testing.assert_array_equal(centimetres[VFH_COMPONENTS["f4"]], expected_cm)


@pytest.mark.parametrize("pcl_w", [False, True])
@pytest.mark.parametrize("angle_deg", [0.0, 30.0, 50.0, 75.0])
def test_viewpoint_bin_of_a_flat_patch_follows_the_viewing_angle(angle_deg, pcl_w):
    """All normals equal, so all points fall in one viewpoint bin: floor(128 (cos(theta) + 1) / 2) for a viewpoint
    seen theta off the patch's normal; PCL's w = 1 shrinks the cosine by |vp - c| / sqrt(|vp - c|^2 + 1)."""
    points, normals = rings([0.05, 0.1], [12, 24])
    theta = math.radians(angle_deg)
    viewpoint = CENTRE_M + 1.5 * np.array([math.sin(theta), 0.0, -math.cos(theta)])
    cosine = math.cos(theta) * (1.5 / math.sqrt(1.5**2 + 1) if pcl_w else 1.0)
    expected_bin = min(math.floor(128 * (cosine + 1) / 2), 127)
    part = vfh(points, normals, viewpoint, options=VfhOptions(pcl_homogeneous_w=pcl_w))[VFH_COMPONENTS["viewpoint"]]
    assert np.flatnonzero(part).tolist() == [expected_bin]
    assert part[expected_bin] == pytest.approx(100.0)


# --- discrimination and invariances -----------------------------------------------------------------------------------

def test_different_shapes_are_far_apart_and_resamplings_close():
    histograms = {name: [vfh(*make(seed=s), VIEWPOINT_M) for s in (1, 2)] for name, make in SHAPES.items()}
    same = max(chi2(*pair) for pair in histograms.values())
    names = list(SHAPES)
    different = min(chi2(histograms[a][0], histograms[b][0]) for i, a in enumerate(names) for b in names[i + 1:])
    assert different > 10 * same, (different, same)  # measured: 192 vs 5.8


@pytest.mark.parametrize("options", OPTION_SETS.values(), ids=OPTION_SETS.keys())
@pytest.mark.parametrize("shape", SHAPES)
def test_rotation_about_the_viewing_axis_changes_nothing(shape, options):
    points, normals = SHAPES[shape](seed=3)
    axis = points.mean(axis=0) - VIEWPOINT_M
    turn = rotation(axis, 1.1)
    turned = VIEWPOINT_M + (points - VIEWPOINT_M) @ turn.T
    before = vfh(points, normals, VIEWPOINT_M, options=options)
    after = vfh(turned, normals @ turn.T, VIEWPOINT_M, options=options)
    np.testing.assert_allclose(after, before, atol=1e-4)
    # and any rigid motion of cloud and viewpoint together
    move, shift = rotation([0.3, -1.0, 0.4], 2.0), np.array([0.4, -0.2, 1.0])
    moved = vfh(points @ move.T + shift, normals @ move.T, move @ VIEWPOINT_M + shift, options=options)
    np.testing.assert_allclose(moved, before, atol=1e-4)


@pytest.mark.parametrize("shape", SHAPES)
def test_a_sideways_viewpoint_moves_only_the_viewpoint_component(shape):
    """The shape bins do not see the viewpoint at all. The viewpoint bins' mean is predictable: bin = floor(x) with
    x = 64 (n_i . d + 1), so mean(bin + 1/2) lies within 1/2 of mean(x) = 64 (mean normal . d + 1), d the unit
    vector from the centroid to the viewpoint."""
    points, normals = SHAPES[shape](seed=4)
    centres = np.arange(128) + 0.5
    vp = VFH_COMPONENTS["viewpoint"]
    ahead = vfh(points, normals, VIEWPOINT_M)
    means = []
    for viewpoint in (VIEWPOINT_M, VIEWPOINT_M + np.array([0.8, 0.0, 0.0])):
        histogram = vfh(points, normals, viewpoint)
        for name in SHAPE_NAMES:
            np.testing.assert_array_equal(histogram[VFH_COMPONENTS[name]], ahead[VFH_COMPONENTS[name]])
        to_viewpoint = viewpoint - points.mean(axis=0)
        predicted = 64 * (normals.mean(axis=0) @ to_viewpoint / np.linalg.norm(to_viewpoint) + 1)
        means.append(float(histogram[vp] @ centres) / 100)
        assert abs(means[-1] - predicted) <= 0.5
    assert means[0] - means[1] > 3  # the move is resolved: several bins


# --- the vectorised estimator is PCL's loop ---------------------------------------------------------------------------

@pytest.mark.parametrize("options", OPTION_SETS.values(), ids=OPTION_SETS.keys())
@pytest.mark.parametrize("shape", SHAPES)
def test_vectorised_equals_the_literal_loop(shape, options):
    points, normals = SHAPES[shape](seed=5, n=1500)
    viewpoint = np.array([0.3, -0.2, 0.1])
    np.testing.assert_allclose(vfh(points.astype(np.float32), normals.astype(np.float32), viewpoint, options=options),
                               vfh_reference(points.astype(np.float32), normals.astype(np.float32), viewpoint,
                                             options=options), rtol=1e-6, atol=1e-6)


def test_swapped_pairs_are_exercised():
    """The loop comparison means something only if both branches of PCL's swap occur on the test shapes."""
    points, normals = box(seed=5, n=1500)
    d = points - points.mean(axis=0)
    unit_d = d / np.linalg.norm(d, axis=1, keepdims=True)
    swap = np.abs(unit_d @ normals.mean(axis=0)) < np.abs(np.einsum("ij,ij->i", unit_d, normals))
    assert 0.05 < swap.mean() < 0.95


# --- input checks ----------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("estimator", [vfh, vfh_reference])
def test_bad_input_raises(estimator):
    points, normals = sphere(seed=6, n=50)
    with pytest.raises(ValueError, match="at least 3"):
        estimator(points[:2], normals[:2])
    with pytest.raises(ValueError, match="match"):
        estimator(points, normals[:-1])
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        estimator(points[:, :2], normals[:, :2])
    with pytest.raises(ValueError, match=r"viewpoint"):
        estimator(points, normals, np.zeros(2))
    bad = points.copy()
    bad[7, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        estimator(bad, normals)
    with pytest.raises(ValueError, match="finite"):
        estimator(points, normals, np.array([0.0, np.inf, 0.0]))
    with pytest.raises(ValueError, match="unit"):
        estimator(points, 2 * normals)


def test_module_constants_match_pcl():
    assert vfh_module.SHAPE_BINS == 45 and vfh_module.VIEWPOINT_BINS == 128
    assert PCL_VFH_DEFAULTS == VfhOptions(normalize_bins=True, normalize_distances=False, size_component=False,
                                          pcl_homogeneous_w=True)

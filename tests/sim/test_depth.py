"""Depth and image noise models against their analytic statistics, and block matching on a rendered pair."""

from __future__ import annotations

import math
from dataclasses import replace

import cv2
import mujoco
import numpy as np
import pytest
from scipy.special import ndtr

from rigbench.scenarios.bench_sensors import (
    floor_scene_depth,
    grey_image_noise_reference,
    noisy_depth_reference,
    xtion_depth_reference,
)
from rigbench.sim.conventions import fovy_deg_from_focal, intrinsics_from_fovy
from rigbench.sim.depth import (
    STEREO_NOISE_VERSION,
    XTION_NOISE_VERSION,
    StereoParams,
    XtionParams,
    grey_image_noise,
    ideal_depth,
    incidence_angle_rad,
    noisy_depth,
    stereo_depth,
    xtion_depth,
)
from rigbench.sim.render import RenderBackendError, TiledRenderer, ViewRequest

STEREO = StereoParams()


def _plane(z_m: float, shape: tuple[int, int] = (200, 200)) -> np.ndarray:
    return np.full(shape, z_m, np.float32)


def test_ideal_depth_is_a_float32_copy() -> None:
    depth = np.array([[0.0, 1.5], [np.inf, 2.0]], np.float64)
    out = ideal_depth(depth)
    assert out.dtype == np.float32 and out is not depth
    np.testing.assert_array_equal(out, [[0.0, 1.5], [0.0, 2.0]])


@pytest.mark.parametrize("z_m", [1.0, 3.0, 6.0])
def test_noisy_depth_statistics_follow_the_stereo_model(z_m: float) -> None:
    rng = np.random.default_rng(0)
    out = noisy_depth(_plane(z_m), STEREO, rng)
    sigma_model = z_m**2 * STEREO.sigma_disparity_px / (STEREO.focal_px * STEREO.baseline_m)
    error = out - z_m
    assert np.all(out > 0)
    # 40,000 samples: the mean's standard error is sigma / 200; quantisation (1/128 m) is unbiased.
    assert abs(error.mean()) < 5 * sigma_model / 200 + 1e-4
    # Uniform quantisation adds q^2 / 12 of variance: 5 % at 1 m, nothing measurable at 3 m.
    assert abs(error.std() / sigma_model - 1.0) < 0.15, (error.std(), sigma_model)
    steps = out * 128.0
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-3)


def test_noisy_depth_is_invalid_nearer_than_the_disparity_range() -> None:
    rng = np.random.default_rng(1)
    near_limit_m = STEREO.focal_px * STEREO.baseline_m / STEREO.max_disparity_px  # about 0.58 m
    depth = np.concatenate([_plane(near_limit_m - 0.01, (10, 10)), _plane(near_limit_m + 0.01, (10, 10))])
    depth[0, 0] = 0.0
    out = noisy_depth(depth, STEREO, rng)
    assert np.all(out[:10] == 0.0)
    assert np.all(out[10:] > 0.0)
    # Same seed, same data.
    np.testing.assert_array_equal(out, noisy_depth(depth, STEREO, np.random.default_rng(1)))


def test_noisy_depth_keeps_its_random_stream() -> None:
    # STEREO_NOISE_VERSION 1: the very numbers of the model as first written (scenarios/bench_sensors.py), on a
    # scene with depths from 0 (sky) through the near limit (0.58 m) to 9 m, NaN and inf included.
    depth = floor_scene_depth(320, 240)[0] * np.linspace(0.3, 3.0, 320, dtype=np.float32)
    depth[0, :3] = [np.nan, np.inf, -1.0]
    out = noisy_depth(depth, STEREO, np.random.default_rng(11))
    expected = noisy_depth_reference(depth, STEREO, np.random.default_rng(11))
    assert 0.5 < (expected > 0).mean() < 0.9 and (depth[depth > 0] < STEREO.min_depth_m).mean() > 0.05
    np.testing.assert_array_equal(out, expected)
    assert STEREO_NOISE_VERSION == 1


# Two Guidance cameras 0.150 m apart (the right one at +x of the left camera, same orientation) facing a
# wall with a random-noise texture. Camera x axis = world -y, so "right" is world -y.
STEREO_SCENE = """
<mujoco>
  <visual>
    <global offwidth="320" offheight="480"/>
    <quality offsamples="0" numquads="1" numslices="12" numstacks="6"/>
    <headlight active="true" ambient=".6 .6 .6" diffuse="0 0 0" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="noise" type="2d" file="noise.png"/>
    <material name="noise" texture="noise" texrepeat="1 1"/>
  </asset>
  <worldbody>
    <light directional="true" dir="1 0 -0.3" castshadow="false" diffuse=".4 .4 .4"/>
    <geom name="wall" type="plane" size="4 4 1" pos="{x} 0 1" zaxis="-1 0 0" material="noise"/>
    <camera name="left" pos="0 0 1" xyaxes="0 -1 0 0 0 1" fovy="{fovy}"/>
    <camera name="right" pos="0 -0.15 1" xyaxes="0 -1 0 0 0 1" fovy="{fovy}"/>
  </worldbody>
</mujoco>"""


def _render_pair(wall_x_m: float) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(7)
    # About 2 cm texels on an 8 m wall: 2-3 px at 2 m, plenty of texture for a 9 x 9 block.
    noise = rng.integers(0, 256, (400, 400), dtype=np.uint8)
    png = cv2.imencode(".png", noise)[1].tobytes()
    xml = STEREO_SCENE.format(x=wall_x_m, fovy=fovy_deg_from_focal(STEREO.focal_px, 240))
    model = mujoco.MjModel.from_xml_string(xml, assets={"noise.png": png})
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    requests = [ViewRequest("left", 320, 240, grey=True), ViewRequest("right", 320, 240, grey=True)]
    try:
        with TiledRenderer(model, requests) as renderer:
            views = renderer.render(data)
    except RenderBackendError as err:
        pytest.skip(f"no offscreen OpenGL here: {err}")
    return views["left"].image, views["right"].image


def test_stereo_depth_of_a_textured_wall_at_2_m() -> None:
    left, right = _render_pair(2.0)
    depth = stereo_depth(left, right, STEREO)
    assert depth.shape == (240, 320) and depth.dtype == np.float32
    # Where block matching can work: the full 64 px search window and the 9 x 9 block inside both images.
    margin = STEREO.block_size_px // 2
    region = depth[margin:-margin, STEREO.max_disparity_px + margin : -margin]
    valid = region > 0
    assert valid.mean() > 0.80, f"valid fraction {valid.mean():.3f}"
    assert abs(np.median(region[valid]) - 2.0) / 2.0 < 0.03, np.median(region[valid])
    steps = region[valid] * 128.0
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-3)


def test_stereo_depth_is_invalid_nearer_than_the_search_range() -> None:
    left, right = _render_pair(0.4)  # true disparity 93 px > 64
    depth = stereo_depth(left, right, STEREO)
    assert (depth > 0).mean() < 0.05, f"valid fraction {(depth > 0).mean():.3f}"
    assert np.all(depth[depth > 0] >= STEREO.focal_px * STEREO.baseline_m / STEREO.max_disparity_px)


XTION = XtionParams()
XTION_INTRINSICS = intrinsics_from_fovy(45.0, width_px=160, height_px=120)
XTION_VGA = intrinsics_from_fovy(45.0, width_px=640, height_px=480)
# The lateral noise off: each pixel keeps its own depth, so the axial noise and the masks show alone.
XTION_NO_LATERAL = replace(XTION, lateral_base_px=0.0, lateral_angle_px=0.0)
XTION_NO_NOISE = replace(XTION_NO_LATERAL, axial_base_m=0.0, axial_quad_per_m=0.0, axial_angle_m=0.0)


def _xtion_axial_sigma_m(z_m: np.ndarray, theta_rad: np.ndarray, p: XtionParams = XTION) -> np.ndarray:
    """sigma_z of Nguyen et al. 2012 (float64), the angle term beyond the knee."""
    ratio = theta_rad / (math.pi / 2 - theta_rad)
    beyond = theta_rad > math.radians(p.axial_knee_deg)
    return (p.axial_base_m + p.axial_quad_per_m * (z_m - p.axial_z0_m) ** 2
            + np.where(beyond, p.axial_angle_m * ratio**2 / np.sqrt(z_m), 0.0))


def _tilted_plane(k, tilt_deg: float, z_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Depth (float32, 0 where the ray misses) and true incidence (float64, radians) of the plane through
    (0, 0, z_m) tilted `tilt_deg` about the camera's y axis."""
    tilt = math.radians(tilt_deg)
    normal = np.array([math.sin(tilt), 0.0, -math.cos(tilt)])
    u = (np.arange(k.width_px) + 0.5 - k.cx_px) / k.fx_px
    v = (np.arange(k.height_px) + 0.5 - k.cy_px) / k.fy_px
    rays = np.stack(np.broadcast_arrays(u[None, :], v[:, None], np.ones((k.height_px, 1))), axis=-1)
    along = rays @ normal
    depth = np.where(along < 0, (normal @ [0.0, 0.0, z_m]) / np.where(along < 0, along, -1.0), 0.0)
    theta = np.arccos(np.abs(along) / np.linalg.norm(rays, axis=-1))
    return depth.astype(np.float32), theta


def _level_probabilities(z_m: float, sigma_m: float, quantum_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The quantised values k q (float32, as the model computes them) near z_m and the chance that a Gaussian of
    sigma_m about z_m rounds to each."""
    centre, half = round(z_m / quantum_m), int(8 * sigma_m / quantum_m) + 2
    ks = np.arange(centre - half, centre + half + 1, dtype=np.float64)
    prob = ndtr(((ks + 0.5) * quantum_m - z_m) / sigma_m) - ndtr(((ks - 0.5) * quantum_m - z_m) / sigma_m)
    return ks.astype(np.float32) * np.float32(quantum_m), prob


@pytest.mark.parametrize("z_m", [1.0, 2.0, 3.0])
def test_xtion_axial_noise_on_a_facing_plane(z_m: float) -> None:
    rng = np.random.default_rng(2)
    out = xtion_depth(_plane(z_m, (120, 160)), XTION_INTRINSICS, rng, XTION)
    sigma_model = 0.0012 + 0.0019 * (z_m - 0.4) ** 2  # Nguyen et al. 2012, incidence below 60 deg
    inner = out[1:-1, 1:-1]
    assert np.all(inner > 0)
    error = inner - z_m
    assert abs(error.mean()) < 5 * sigma_model / math.sqrt(error.size) + 2e-4
    # 1 mm quantisation adds at most 0.29 mm rms: 4 % of the 1 m sigma.
    assert abs(error.std() / sigma_model - 1.0) < 0.15, (error.std(), sigma_model)
    np.testing.assert_allclose(inner * 1000.0, np.round(inner * 1000.0), atol=1e-2)


def test_xtion_quantisation_steps_follow_the_gaussian() -> None:
    # Facing plane at 1 m (incidence below the knee everywhere): the share of pixels at each 1 mm step is the
    # Gaussian's mass over that step, 300,000 samples.
    z_m = 1.0
    out = xtion_depth(_plane(z_m, (480, 640)), XTION_VGA, np.random.default_rng(12), XTION)[1:-1, 1:-1]
    sigma_m = XTION.axial_base_m + XTION.axial_quad_per_m * (z_m - XTION.axial_z0_m) ** 2
    levels, prob = _level_probabilities(z_m, sigma_m, XTION.depth_quantum_m)
    assert np.isin(out, levels).all(), "every value is a whole number of millimetres"
    observed = np.array([(out == level).mean() for level in levels])
    tolerance = 5 * np.sqrt(prob * (1 - prob) / out.size) + 1e-4
    assert np.all(np.abs(observed - prob) < tolerance), np.c_[levels, observed, prob]


def test_xtion_quantises_to_the_nearest_millimetre() -> None:
    for z_m, expected_m in ((1.0004, 1.000), (1.0006, 1.001), (2.3449, 2.345)):
        out = xtion_depth(_plane(z_m, (120, 160)), XTION_INTRINSICS, np.random.default_rng(0), XTION_NO_NOISE)
        np.testing.assert_allclose(out, expected_m, atol=1e-6)


def test_xtion_axial_noise_grows_at_high_incidence() -> None:
    # A plane at about 70 deg incidence, lateral noise off: sigma_z gains 0.0001 z^-0.5 theta^2 / (pi/2 - theta)^2,
    # about 30 % over the facing-plane law here.
    depth, theta = _tilted_plane(XTION_VGA, 70.0, 1.5)
    out = xtion_depth(depth, XTION_VGA, np.random.default_rng(13), XTION_NO_LATERAL)
    band = (theta > math.radians(65)) & (theta < math.radians(75)) & (depth > 0.9) & (depth < 3.0)
    band[[0, -1], :] = band[:, [0, -1]] = False
    z = depth[band].astype(np.float64)
    assert band.sum() > 40_000 and np.all(out[band] > 0)
    error = out[band] - z
    normalised = error / _xtion_axial_sigma_m(z, theta[band])
    assert abs(normalised.mean()) < 0.03, normalised.mean()
    assert abs(normalised.std() - 1.0) < 0.03, normalised.std()
    # Without the angle term the spread would be far off: the test sees it.
    facing_sigma = XTION.axial_base_m + XTION.axial_quad_per_m * (z - XTION.axial_z0_m) ** 2
    assert (error / facing_sigma).std() > 1.2


@pytest.mark.parametrize("axis", ["u", "v"])
def test_xtion_lateral_noise_moves_a_depth_edge_by_sigma_l(axis: str) -> None:
    # A step from 1 m to 2 m. The two columns at the step see a grazing "surface" (incidence above 85 deg) and
    # return nothing; every other pixel samples the depth N(0, sigma_L) px away, to the nearest pixel. So near the
    # step a pixel keeps its own depth, takes 0 or takes the other side's, with shares given by sigma_L.
    k = XTION_INTRINSICS
    depth = _plane(1.0, (k.height_px, k.width_px))
    edge = k.width_px // 2 if axis == "u" else k.height_px // 2
    if axis == "u":
        depth[:, edge:] = 2.0
    else:
        depth[edge:, :] = 2.0
    theta = incidence_angle_rad(depth, k).astype(np.float64)
    ratio = np.minimum(theta, math.radians(85)) / (math.pi / 2 - np.minimum(theta, math.radians(85)))
    sigma_l = XTION.lateral_base_px + XTION.lateral_angle_px * ratio
    if axis == "v":  # work on columns of the transposed images from here on
        depth, theta, sigma_l = depth.T, theta.T, sigma_l.T
    source_silent = theta.max(axis=0) > math.radians(85)  # per column: the step's two columns
    assert np.flatnonzero(source_silent).tolist() == [edge - 1, edge]

    frames, columns = 250, np.arange(edge - 5, edge + 5)
    rng = np.random.default_rng(14)
    counts = np.zeros((3, len(columns)))  # own side, 0, other side
    errors: dict[float, list[np.ndarray]] = {1.0: [], 2.0: []}  # by the depth taken
    for _ in range(frames):
        out = xtion_depth(depth.T if axis == "v" else depth, k, rng, XTION)
        out = out.T if axis == "v" else out
        near_side = np.where(columns < edge, 1.0, 2.0)
        cut = out[:, columns]
        counts[0] += (np.abs(cut - near_side) < 0.3).sum(axis=0)
        counts[1] += (cut == 0).sum(axis=0)
        counts[2] += (np.abs(cut - (3.0 - near_side)) < 0.3).sum(axis=0)
        for side in errors:
            errors[side].append(cut[np.abs(cut - side) < 0.3] - side)
    n = frames * depth.shape[0]
    assert np.all(counts.sum(axis=0) == n)
    # A sample carries the axial noise of the pixel it took: sigma_z of that side's depth.
    for side, error in errors.items():
        spread = np.concatenate(error).std()
        sigma_side = XTION.axial_base_m + XTION.axial_quad_per_m * (side - XTION.axial_z0_m) ** 2
        assert abs(spread / sigma_side - 1) < 0.06, (side, spread, sigma_side)

    def expected(scale: float) -> np.ndarray:
        # Offset j along the axis with chance Phi((j + 1/2) / sigma) - Phi((j - 1/2) / sigma); the image border
        # replicates.
        out = np.zeros((3, len(columns)))
        for i, col in enumerate(columns):
            sigma = sigma_l[:, col][:, None] * scale
            offsets = np.arange(-12, 13)[None, :]
            prob = ndtr((offsets + 0.5) / sigma) - ndtr((offsets - 0.5) / sigma)
            source = np.clip(col + offsets[0], 0, depth.shape[1] - 1)
            kind = np.where(source_silent[source], 1, np.where((source < edge) == (col < edge), 0, 2))
            for c in range(3):
                out[c, i] = prob[:, kind == c].sum(axis=1).mean()
        return out

    observed, model = counts / n, expected(1.0)
    tolerance = 5 * np.sqrt(model * (1 - model) / n) + 2e-3
    assert np.all(np.abs(observed - model) < tolerance), (observed.round(4), model.round(4))
    # The shares resolve sigma_L to better than 10 %.
    assert np.any(np.abs(expected(1.1) - model) > 2 * tolerance)
    assert np.any(np.abs(expected(0.9) - model) > 2 * tolerance)


def test_xtion_has_no_return_outside_its_range() -> None:
    rng = np.random.default_rng(3)
    for z_m in (0.6, 4.0):
        assert np.all(xtion_depth(_plane(z_m, (120, 160)), XTION_INTRINSICS, rng, XTION) == 0.0), z_m


@pytest.mark.parametrize("z_m", [0.8, 3.5])
def test_xtion_range_cut_applies_to_the_noisy_depth(z_m: float) -> None:
    # At the range limits about half the pixels survive: the cut is on the noisy, quantised depth.
    out = xtion_depth(_plane(z_m, (480, 640)), XTION_VGA, np.random.default_rng(15), XTION)[1:-1, 1:-1]
    sigma_m = XTION.axial_base_m + XTION.axial_quad_per_m * (z_m - XTION.axial_z0_m) ** 2
    levels, prob = _level_probabilities(z_m, sigma_m, XTION.depth_quantum_m)
    inside = (levels >= np.float32(XTION.min_range_m)) & (levels <= np.float32(XTION.max_range_m))
    expected = prob[inside].sum()
    assert 0.3 < expected < 0.7
    assert abs((out > 0).mean() - expected) < 5 * math.sqrt(0.25 / out.size), ((out > 0).mean(), expected)


@pytest.mark.parametrize("params", [XTION_NO_LATERAL, XTION], ids=["no_lateral", "default"])
def test_xtion_has_no_return_beyond_85_deg_incidence(params: XtionParams) -> None:
    # A plane seen at 80 - 87 deg incidence within the range, about 0.1 deg per pixel. Lateral noise moves a
    # pixel's sample by at most about 7 px (5 sigma_L), under 1 deg of incidence: a margin of 1.5 deg covers it.
    depth, theta = _tilted_plane(XTION_VGA, 84.0, 1.5)
    out = xtion_depth(depth, XTION_VGA, np.random.default_rng(16), params)
    margin = math.radians(0.5 if params is XTION_NO_LATERAL else 1.5)
    in_range = (depth > 0.9) & (depth < 3.0 if params is XTION else depth < 3.3)
    in_range[[0, -1], :] = in_range[:, [0, -1]] = False
    grazing = in_range & (theta > math.radians(85) + margin)
    seen = in_range & (theta < math.radians(85) - margin)
    assert grazing.sum() > 500 and seen.sum() > 10_000
    assert np.all(out[grazing] == 0.0)
    assert np.all(out[seen] > 0.0)


def test_xtion_is_deterministic_by_seed() -> None:
    depth, k = floor_scene_depth(320, 240)
    first = xtion_depth(depth, k, np.random.default_rng(21), XTION)
    np.testing.assert_array_equal(first, xtion_depth(depth, k, np.random.default_rng(21), XTION))
    assert (first != xtion_depth(depth, k, np.random.default_rng(22), XTION)).mean() > 0.5
    rng = np.random.default_rng(21)
    xtion_depth(depth, k, rng, XTION)
    assert (first != xtion_depth(depth, k, rng, XTION)).mean() > 0.5, "each frame draws new noise"


def test_xtion_is_the_same_in_threads() -> None:
    # Scratch images and the frame's generator are per thread: sensors in threads give what they give alone.
    from concurrent.futures import ThreadPoolExecutor

    depth, k = floor_scene_depth(320, 240)

    def frames(seed: int) -> list[np.ndarray]:
        rng = np.random.default_rng(seed)
        return [xtion_depth(depth, k, rng, XTION) for _ in range(20)]

    alone = [frames(seed) for seed in (51, 52)]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(frames, (51, 52)))
    for a, b in zip(alone, threaded):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)


def test_xtion_of_images_too_small_for_normals() -> None:
    # A row or a column has no normal (theta = pi/2 everywhere): no return, as in the first model.
    for h, w in ((1, 1), (1, 5), (4, 1)):
        k = intrinsics_from_fovy(45.0, width_px=w, height_px=h)
        assert np.all(xtion_depth(_plane(1.5, (h, w)), k, np.random.default_rng(0), XTION) == 0.0)
        np.testing.assert_array_equal(incidence_angle_rad(_plane(1.5, (h, w)), k), np.float32(math.pi / 2))
    k = intrinsics_from_fovy(45.0, width_px=2, height_px=2)
    assert np.all(np.abs(xtion_depth(_plane(1.5, (2, 2)), k, np.random.default_rng(0), XTION) - 1.5) < 0.02)


def test_xtion_stream_takes_three_words_of_the_generator_per_frame() -> None:
    # XTION_NOISE_VERSION 2 seeds a frame's SFC64 with three raw words of the sensor's generator and draws the
    # noise from it, 1.5 words per pixel. A change of how a frame draws changes every later frame: bump
    # XTION_NOISE_VERSION with it (the recognition family's view databases hash it).
    assert XTION_NOISE_VERSION == 2
    for size_px in ((320, 240), (5, 3)):  # an odd pixel count rounds the axial pairs up
        depth, k = floor_scene_depth(*size_px)
        rng, twin = np.random.default_rng(41), np.random.default_rng(41)
        xtion_depth(depth, k, rng, XTION)
        twin.bit_generator.random_raw(3)
        assert rng.bit_generator.state == twin.bit_generator.state, size_px


class _RawWords:
    """Stands in for a bit generator: random_raw gives chosen words."""

    def __init__(self, words: np.ndarray) -> None:
        self._words = np.asarray(words, np.uint64)

    def random_raw(self, size: int) -> np.ndarray:
        assert size == self._words.size
        return self._words.copy()


def test_box_muller_uniforms_span_the_tail() -> None:
    # The radius of a pair comes from an unsigned 32-bit integer k as u = (k + 1/2) 2^-32: k = 0 gives the largest
    # radius sqrt(-2 ln 2^-33) = 6.76 (exactly: small integers convert exactly), k = 2^32 - 1 gives u = 1 in float32,
    # R = 0, never NaN; the angle is k pi 2^-31 for k read as signed.
    from rigbench.sim.depth import _standard_normal_polar

    radius_k = np.array([0, 2**32 - 1, 2**31, 1000], np.uint32)
    angle_k = np.array([0, 2**30, -(2**31), 2**31 - 1], np.int32)
    words = np.concatenate([radius_k, angle_k.view(np.uint32)]).view(np.uint64)  # radii first, then angles
    radius, angle = (a.ravel() for a in _standard_normal_polar(_RawWords(words), 4))
    u = ((radius_k.astype(np.float64) + 0.5) * 2.0**-32).astype(np.float32)  # float32: 1 - 2^-33 is 1
    np.testing.assert_allclose(radius, np.sqrt(-2 * np.log(u.astype(np.float64))), rtol=1e-6, atol=1e-6)
    assert radius[0] == pytest.approx(math.sqrt(2 * 33 * math.log(2)), rel=1e-6) and radius[1] == 0.0
    np.testing.assert_allclose(angle, angle_k * math.pi / 2**31, rtol=1e-6)


@pytest.mark.parametrize("size_px", [(640, 480), (320, 240)])
def test_xtion_masks_match_the_reference_model_without_noise(size_px: tuple[int, int]) -> None:
    # Floor, box and wall (incidence from 0 to 90 deg, depth steps, empty sky, 0.5 - 3 m): with the noise off the
    # model is its masks (range, incidence, invalid neighbourhoods, image borders) and quantisation; they must
    # agree with the model as first written (scenarios/bench_sensors.py) up to float32 ties at the 85 deg cut.
    depth, k = floor_scene_depth(*size_px)
    out = xtion_depth(depth, k, np.random.default_rng(0), XTION_NO_NOISE)
    reference = xtion_depth_reference(depth, k, np.random.default_rng(0), XTION_NO_NOISE)
    assert 0.3 < (reference > 0).mean() < 0.9
    differ = out != reference
    assert differ.sum() <= 2, np.argwhere(differ)[:10]


def test_xtion_statistics_match_the_reference_model_on_a_scene() -> None:
    # The whole model on floor, box and wall, against the model as first written (another random stream), pixel by
    # pixel over 200 frames: the chance of a return and the mean depth agree to sampling noise everywhere, at the
    # box's edges and the grazing floor too (z-scores of the differences spread as N(0, 1)).
    depth, k = floor_scene_depth(160, 120)
    frames = 200
    rng_new, rng_ref = np.random.default_rng(31), np.random.default_rng(32)
    new = np.stack([xtion_depth(depth, k, rng_new, XTION) for _ in range(frames)]).astype(np.float64)
    ref = np.stack([xtion_depth_reference(depth, k, rng_ref, XTION) for _ in range(frames)]).astype(np.float64)
    seen_new, seen_ref = (new > 0).mean(axis=0), (ref > 0).mean(axis=0)
    pooled = (seen_new + seen_ref) / 2
    mixed = (pooled > 0) & (pooled < 1)
    assert mixed.sum() > 300
    z_seen = (seen_new - seen_ref)[mixed] / np.sqrt(pooled[mixed] * (1 - pooled[mixed]) * 2 / frames)
    assert abs(z_seen.std() - 1) < 0.1 and np.abs(z_seen).max() < 6, (z_seen.std(), np.abs(z_seen).max())
    assert abs(seen_new.mean() - seen_ref.mean()) < 0.002

    def moments(out: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        count = (out > 0).sum(axis=0)
        mean = out.sum(axis=0) / np.maximum(count, 1)
        var = ((out - mean) ** 2 * (out > 0)).sum(axis=0) / np.maximum(count - 1, 1)
        return count, mean, var

    (n_new, m_new, v_new), (n_ref, m_ref, v_ref) = moments(new), moments(ref)
    both = (n_new > 50) & (n_ref > 50) & (v_new > 0) & (v_ref > 0)
    assert both.sum() > 0.5 * depth.size
    z_mean = (m_new - m_ref)[both] / np.sqrt(v_new[both] / n_new[both] + v_ref[both] / n_ref[both])
    assert abs(z_mean.mean()) < 0.05 and abs(z_mean.std() - 1) < 0.05, (z_mean.mean(), z_mean.std())
    # The spread, pixel by pixel: the ratio of the variances scatters by about 0.1 (200 samples each) around 1.
    log_ratio = np.log(v_new[both] / v_ref[both])
    assert abs(np.median(log_ratio)) < 0.02, np.median(log_ratio)


def test_incidence_angle_of_a_tilted_plane() -> None:
    # Plane through (0, 0, 2) tilted 50 deg about the camera's y axis: n . p = n . (0, 0, 2).
    tilt = math.radians(50.0)
    normal = np.array([math.sin(tilt), 0.0, -math.cos(tilt)])
    k = XTION_INTRINSICS
    u = (np.arange(k.width_px) + 0.5 - k.cx_px) / k.fx_px
    v = (np.arange(k.height_px) + 0.5 - k.cy_px) / k.fy_px
    rays = np.stack(np.broadcast_arrays(u[None, :], v[:, None], np.ones((k.height_px, 1))), axis=-1)
    depth = (normal @ [0.0, 0.0, 2.0]) / (rays @ normal)
    expected = np.arccos(np.abs(rays @ normal) / np.linalg.norm(rays, axis=-1))
    theta = incidence_angle_rad(depth.astype(np.float32), k)
    np.testing.assert_allclose(theta[1:-1, 1:-1], expected[1:-1, 1:-1], atol=math.radians(0.5))


def _incidence_float64(depth_m: np.ndarray, k) -> np.ndarray:
    """incidence_angle_rad's definition evaluated in float64: points, np.gradient, cross product, arccos."""
    z = depth_m.astype(np.float64)
    u = (np.arange(k.width_px) + 0.5 - k.cx_px) / k.fx_px
    v = (np.arange(k.height_px) + 0.5 - k.cy_px) / k.fy_px
    rays = np.stack(np.broadcast_arrays(u[None, :], v[:, None], np.ones((k.height_px, 1))), axis=-1)
    points = z[..., None] * rays
    normal = np.cross(np.gradient(points, axis=1), np.gradient(points, axis=0))
    length = np.linalg.norm(normal, axis=-1) * np.linalg.norm(rays, axis=-1)
    cos = np.abs((normal * rays).sum(axis=-1)) / np.where(length > 0, length, 1.0)
    theta = np.arccos(np.clip(cos, 0.0, 1.0))
    invalid = cv2.erode((z > 0).astype(np.uint8), np.ones((3, 3), np.uint8), borderType=cv2.BORDER_REPLICATE) == 0
    theta[invalid] = math.pi / 2
    return theta


@pytest.mark.parametrize("size_px", [(640, 480), (320, 240)])
def test_incidence_angle_matches_a_float64_evaluation_on_a_scene(size_px: tuple[int, int]) -> None:
    # Every pixel, borders, depth steps and invalid neighbourhoods included. The float32 cosine near 1 limits any
    # float32 evaluation to about 1e-4 rad at normal incidence (the model as first written: 1.1e-4 at 640 x 480);
    # elsewhere the error is at float32 rounding (median 1e-7 rad; first model 3e-7).
    depth, k = floor_scene_depth(*size_px)
    theta = incidence_angle_rad(depth, k)
    assert theta.dtype == np.float32 and theta.shape == depth.shape
    error = np.abs(theta - _incidence_float64(depth, k))
    assert error.max() < 2e-4 and np.percentile(error, 99.9) < 1e-5 and np.median(error) < 3e-7, \
        (error.max(), np.percentile(error, 99.9), np.median(error))


def test_grey_image_noise() -> None:
    grey = np.full((100, 100), 128, np.uint8)
    grey[:, :10] = 255
    out = grey_image_noise(grey, 3.0, np.random.default_rng(4))
    assert out.dtype == np.uint8 and out.shape == grey.shape
    centre = out[:, 10:].astype(np.float64) - 128
    assert abs(centre.std() - 3.0) < 0.15 and abs(centre.mean()) < 0.1
    assert out[:, :10].max() == 255  # clipped, not wrapped
    np.testing.assert_array_equal(out, grey_image_noise(grey, 3.0, np.random.default_rng(4)))


def test_grey_image_noise_keeps_its_random_stream() -> None:
    # Every grey camera's images depend on these very numbers: those of the model as first written.
    grey = np.random.default_rng(5).integers(0, 256, (240, 320), dtype=np.uint8)
    for sigma in (1.0, 2.5, 40.0):  # 40: many values clip at 0 and 255
        np.testing.assert_array_equal(grey_image_noise(grey, sigma, np.random.default_rng(6)),
                                      grey_image_noise_reference(grey, sigma, np.random.default_rng(6)))

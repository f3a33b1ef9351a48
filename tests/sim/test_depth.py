"""Depth and image noise models against their analytic statistics, and block matching on a rendered pair."""

from __future__ import annotations

import math

import cv2
import mujoco
import numpy as np
import pytest

from rigbench.sim.conventions import fovy_deg_from_focal, intrinsics_from_fovy
from rigbench.sim.depth import (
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


@pytest.mark.parametrize("z_m", [1.0, 3.0])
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


@pytest.mark.parametrize("z_m", [1.0, 3.0])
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


def test_xtion_has_no_return_outside_its_range() -> None:
    rng = np.random.default_rng(3)
    for z_m in (0.6, 4.0):
        assert np.all(xtion_depth(_plane(z_m, (120, 160)), XTION_INTRINSICS, rng, XTION) == 0.0), z_m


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


def test_grey_image_noise() -> None:
    grey = np.full((100, 100), 128, np.uint8)
    grey[:, :10] = 255
    out = grey_image_noise(grey, 3.0, np.random.default_rng(4))
    assert out.dtype == np.uint8 and out.shape == grey.shape
    centre = out[:, 10:].astype(np.float64) - 128
    assert abs(centre.std() - 3.0) < 0.15 and abs(centre.mean()) < 0.1
    assert out[:, :10].max() == 255  # clipped, not wrapped
    np.testing.assert_array_equal(out, grey_image_noise(grey, 3.0, np.random.default_rng(4)))

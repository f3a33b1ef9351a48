"""The renderers against analytic truth and against each other (tiny MJCF models built here)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rigbench.sim import render
from rigbench.sim.conventions import T_world_cvcamera, intrinsics_from_fovy, project_point
from rigbench.sim.render import NaiveRenderer, RenderBackendError, TiledRenderer, ViewRequest

# The sensor visual settings of sim.visual.apply_sensor_visuals, written out in XML.
SENSOR_VISUAL = """
  <visual>
    <global offwidth="{w}" offheight="{h}"/>
    <quality offsamples="0" numquads="1" numslices="12" numstacks="6"/>
    <headlight active="true" ambient=".3 .3 .3" diffuse="0 0 0" specular="0 0 0"/>
  </visual>"""

# Camera at 1 m height looking along +x (camera z axis = -x world), a wall facing it at x = 3.
WALL = """
<mujoco>{visual}
  <worldbody>
    <light directional="true" dir="0 0 -1" castshadow="false"/>
    <geom name="wall" type="box" size="0.05 20 20" pos="3.05 0 1"/>
    <camera name="front" pos="0 0 1" xyaxes="0 -1 0 0 0 1" fovy="60"/>
  </worldbody>
</mujoco>"""

# A floor with a texture, a few boxes in view, some behind and beside the cameras (culled), a marker.
ROOM = """
<mujoco>{visual}
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="64" height="64" rgb1=".9 .9 .9" rgb2=".2 .3 .4"/>
    <material name="floor" texture="grid" texrepeat="2 2" texuniform="true"/>
  </asset>
  <worldbody>
    <light directional="true" dir="0.3 0.2 -1" castshadow="false"/>
    <geom name="floor" type="plane" size="10 10 1" material="floor"/>
    <geom name="box_a" type="box" size="0.3 0.3 0.3" pos="3 0.5 0.3" rgba="0.8 0.2 0.2 1"/>
    <geom name="box_b" type="box" size="0.2 0.4 0.5" pos="4 -1 0.5" rgba="0.2 0.8 0.2 1"/>
    <geom name="ball" type="sphere" size="0.25" pos="2.5 -0.6 0.8" rgba="0.2 0.2 0.9 1"/>
    <geom name="behind" type="box" size="0.3 0.3 0.3" pos="-3 0 0.3"/>
    <geom name="left" type="cylinder" size="0.2 0.5" pos="0 4 0.5"/>
    <geom name="marker" type="sphere" size="0.04" pos="{marker}" rgba="1 1 0 1"/>
    <site name="mount" pos="1 0 1" size="0.3"/>
    <camera name="grey" pos="0 0 1" xyaxes="0 -1 0 0.2 0 1" fovy="50"/>
    <camera name="rgbd" pos="0 0.2 1.2" xyaxes="0.1 -1 0 0.3 0 1" fovy="45"/>
  </worldbody>
</mujoco>"""

MARKER_WORLD = np.array([2.0, 0.3, 1.2])


def _model(template: str, w: int, h: int, **kw: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(template.format(visual=SENSOR_VISUAL.format(w=w, h=h), **kw))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


@pytest.fixture(scope="module", autouse=True)
def _gl_available() -> None:
    try:
        render._create_gl_context(8, 8).free()
    except RenderBackendError as err:
        pytest.skip(f"no offscreen OpenGL here: {err}")


def _room(w: int = 320, h: int = 360) -> tuple[mujoco.MjModel, mujoco.MjData]:
    return _model(ROOM, w, h, marker=" ".join(map(str, MARKER_WORLD)))


def _pixel_centres(mask: np.ndarray) -> np.ndarray:
    """Mean (u, v) of a mask, continuous pixel coordinates (centre of pixel (0, 0) at (0.5, 0.5))."""
    v, u = np.nonzero(mask)
    return np.array([u.mean() + 0.5, v.mean() + 0.5])


def test_depth_of_wall_is_z_depth_everywhere() -> None:
    model, data = _model(WALL, 64, 48)
    with TiledRenderer(model, [ViewRequest("front", 64, 48, depth=True)]) as renderer:
        depth = renderer.render(data)["front"].depth_m
    assert depth.shape == (48, 64) and depth.dtype == np.float32
    # z-depth, so 3 m at the centre and at the corners (ray length at a corner would be about 1.3x).
    for v, u in [(24, 32), (0, 0), (0, 63), (47, 0), (47, 63)]:
        np.testing.assert_allclose(depth[v, u], 3.0, rtol=0.01, err_msg=f"pixel {(v, u)}")


def test_marker_lands_on_projected_pixel() -> None:
    model, data = _room()
    cid = model.camera("grey").id
    with TiledRenderer(model, [ViewRequest("grey", 160, 120, grey=True, segmentation=True)]) as renderer:
        seg = renderer.render(data)["grey"].segmentation
    intrinsics = intrinsics_from_fovy(model.cam_fovy[cid], width_px=160, height_px=120)
    uv, z = project_point(intrinsics, T_world_cvcamera(data.cam_xpos[cid], data.cam_xmat[cid]), MARKER_WORLD)
    mask = seg == model.geom("marker").id
    assert z > 0 and mask.sum() >= 4, f"marker not seen: {mask.sum()} px"
    np.testing.assert_allclose(_pixel_centres(mask), uv, atol=1.0)


def test_zoom_by_editing_fovy_moves_marker_and_culling_follows() -> None:
    model, data = _room()
    cid = model.camera("grey").id
    marker = model.geom("marker").id
    with TiledRenderer(model, [ViewRequest("grey", 160, 120, grey=True, segmentation=True)]) as renderer:
        model.cam_fovy[cid] = 8.0  # tele: the marker is outside the view (and culled)
        assert not np.any(renderer.render(data)["grey"].segmentation == marker)
        model.cam_fovy[cid] = 70.0  # wide again: it must reappear where the new fovy predicts
        seg = renderer.render(data)["grey"].segmentation
    intrinsics = intrinsics_from_fovy(70.0, width_px=160, height_px=120)
    uv, _ = project_point(intrinsics, T_world_cvcamera(data.cam_xpos[cid], data.cam_xmat[cid]), MARKER_WORLD)
    np.testing.assert_allclose(_pixel_centres(seg == marker), uv, atol=1.0)


def test_segmentation_ids_are_geom_ids() -> None:
    model, data = _room()
    with TiledRenderer(model, [ViewRequest("rgbd", 320, 240, depth=True, segmentation=True)]) as renderer:
        view = renderer.render(data)["rgbd"]
    seg = view.segmentation
    assert seg.dtype == np.int32 and seg.shape == (240, 320)
    names = {model.geom(i).name for i in np.unique(seg) if i >= 0}
    assert {"floor", "box_a", "box_b", "ball", "marker"} <= names, names
    assert not names & {"behind", "left"}
    cid = model.camera("rgbd").id
    intrinsics = intrinsics_from_fovy(model.cam_fovy[cid], width_px=320, height_px=240)
    T_world_camera = T_world_cvcamera(data.cam_xpos[cid], data.cam_xmat[cid])
    for name in ("box_a", "ball"):
        uv, _ = project_point(intrinsics, T_world_camera, model.geom(name).pos)
        assert seg[int(uv[1]), int(uv[0])] == model.geom(name).id, name
    # The sky above the horizon is background; the site is not seen by a sensor.
    assert seg[0, 0] == -1 and view.depth_m[0, 0] == 0.0


@pytest.fixture(scope="module")
def room_views() -> dict[str, dict[str, render.View]]:
    model, data = _room()
    requests = [
        ViewRequest("grey", 160, 120, grey=True, segmentation=True),
        ViewRequest("rgbd", 320, 240, depth=True, segmentation=True),
    ]
    views = {}
    with TiledRenderer(model, requests, cull=True) as renderer:
        views["tiled"] = renderer.render(data)
        views["rgbd_only"] = renderer.render(data, cameras=["rgbd"])
    with TiledRenderer(model, requests, cull=False) as renderer:
        views["unculled"] = renderer.render(data)
    with NaiveRenderer(model, requests) as renderer:
        views["naive"] = renderer.render(data)
    return views


def test_tiled_equals_one_renderer_per_camera(room_views) -> None:
    tiled, naive = room_views["tiled"], room_views["naive"]
    assert set(tiled) == set(naive) == {"grey", "rgbd"}
    assert tiled["grey"].image.shape == (120, 160) and tiled["rgbd"].image.shape == (240, 320, 3)
    for name in tiled:
        a, b = tiled[name], naive[name]
        assert a.image.shape == b.image.shape and a.image.dtype == np.uint8
        # Viewport offsets change rasterisation rounding by 1 grey level at a few pixels (render_perf.md 8).
        differ = np.any(a.image.reshape(*a.image.shape[:2], -1) != b.image.reshape(*b.image.shape[:2], -1), axis=-1)
        assert differ.mean() < 0.005, f"{name}: {differ.mean():.4%} of pixels differ"
        np.testing.assert_array_equal(a.segmentation, b.segmentation)
    da, db = tiled["rgbd"].depth_m, naive["rgbd"].depth_m
    np.testing.assert_array_equal(da > 0, db > 0)
    np.testing.assert_allclose(da, db, atol=1e-4)


def test_culling_and_subsets_change_nothing(room_views) -> None:
    for name in ("grey", "rgbd"):
        a, b = room_views["tiled"][name], room_views["unculled"][name]
        np.testing.assert_array_equal(a.image, b.image)
        np.testing.assert_array_equal(a.segmentation, b.segmentation)
    np.testing.assert_array_equal(room_views["tiled"]["rgbd"].depth_m, room_views["unculled"]["rgbd"].depth_m)
    only = room_views["rgbd_only"]
    assert set(only) == {"rgbd"}
    np.testing.assert_array_equal(only["rgbd"].image, room_views["tiled"]["rgbd"].image)
    np.testing.assert_array_equal(only["rgbd"].depth_m, room_views["tiled"]["rgbd"].depth_m)


def test_depth_of_a_tile_away_from_the_packing_origin() -> None:
    # Depth is read back only over the cameras that ask for it; here that is the smaller tile, packed beside
    # the larger one, so its depth comes from a read-back rectangle offset from the colour one.
    model, data = _room()
    requests = [ViewRequest("grey", 160, 120, grey=True, depth=True), ViewRequest("rgbd", 320, 240)]
    with TiledRenderer(model, requests) as renderer:
        assert renderer.layout["grey"][:2] != (0, 0)
        tiled = renderer.render(data)
    with NaiveRenderer(model, requests) as renderer:
        naive = renderer.render(data)
    assert tiled["rgbd"].depth_m is None
    da, db = tiled["grey"].depth_m, naive["grey"].depth_m
    np.testing.assert_array_equal(da > 0, db > 0)
    np.testing.assert_allclose(da, db, atol=1e-4)


def test_stage_seconds_cover_every_call() -> None:
    model, data = _room()
    with TiledRenderer(model, [ViewRequest("grey", 160, 120, grey=True, segmentation=True)]) as renderer:
        assert renderer.seconds == dict.fromkeys(render.RENDER_STAGES, 0.0)
        renderer.render(data)
        first = dict(renderer.seconds)
        renderer.render(data)
    assert all(first[stage] > 0 for stage in render.RENDER_STAGES), first
    assert all(renderer.seconds[stage] > first[stage] for stage in render.RENDER_STAGES)


def test_nearest_mipmap_changes_only_minified_texture() -> None:
    model, data = _room()
    requests = [ViewRequest("rgbd", 320, 240, depth=True, segmentation=True)]
    with TiledRenderer(model, requests) as renderer:
        trilinear = renderer.render(data)["rgbd"]
    with TiledRenderer(model, requests, trilinear=False) as renderer:
        nearest = renderer.render(data)["rgbd"]
    np.testing.assert_array_equal(trilinear.depth_m, nearest.depth_m)
    np.testing.assert_array_equal(trilinear.segmentation, nearest.segmentation)
    differ = np.any(trilinear.image != nearest.image, axis=-1)
    # Only the textured floor can change, and only far off, where its checker is minified; the near floor
    # (the bottom rows, magnified) and the untextured geoms stay as they were.
    assert differ.any()
    assert np.all(trilinear.segmentation[differ] == model.geom("floor").id)
    assert not differ[-40:].any()


def test_frustum_test_keeps_touching_spheres_and_drops_outside_ones() -> None:
    model, data = _model(WALL, 64, 48)
    scene = mujoco.MjvScene(model, maxgeom=10)
    camera = mujoco.MjvCamera()
    camera.type, camera.fixedcamid = mujoco.mjtCamera.mjCAMERA_FIXED, 0
    mujoco.mjv_updateScene(model, data, mujoco.MjvOption(), None, camera, mujoco.mjtCatBit.mjCAT_ALL, scene)
    half_h = np.tan(np.deg2rad(30.0))
    half_w = half_h * 64 / 48
    y_edge = -2.0 * half_w  # world y of the right image edge at 2 m ahead (camera x = world -y)
    centres = np.array([[2.0, 0.0, 1.0], [-1.0, 0.0, 1.0], [2.0, y_edge - 0.3, 1.0], [2.0, y_edge - 0.3, 1.0]])
    radii = np.array([0.1, 0.5, 0.1, 0.5])
    visible = render._frustum_visible(scene.camera[0], 64 / 48, centres, radii)
    np.testing.assert_array_equal(visible, [True, False, False, True])


def test_context_failure_names_backend_and_fix(monkeypatch) -> None:
    def refuse(*args, **kwargs):
        raise ImportError("libEGL.so.1: cannot open shared object file")

    monkeypatch.setattr(mujoco, "GLContext", refuse)
    monkeypatch.setenv("MUJOCO_GL", "egl")
    model, _ = _model(WALL, 64, 48)
    with pytest.raises(RenderBackendError) as info:
        TiledRenderer(model, [ViewRequest("front", 64, 48)])
    message = str(info.value)
    for needle in ("MUJOCO_GL='egl'", "libegl1", "libegl-mesa0", "libgl1-mesa-dri", "libosmesa6", "MUJOCO_GL=osmesa"):
        assert needle in message, needle


def test_bad_configurations_are_refused() -> None:
    model, _ = _model(WALL, 64, 48)
    with pytest.raises(ValueError, match="offwidth"):
        TiledRenderer(model, [ViewRequest("front", 128, 48)])
    msaa = mujoco.MjModel.from_xml_string(WALL.format(visual='<visual><global offwidth="64" offheight="48"/></visual>'))
    with pytest.raises(ValueError, match="offsamples"):
        TiledRenderer(msaa, [ViewRequest("front", 64, 48, depth=True)])
    with pytest.raises(ValueError, match="not in the model"):
        TiledRenderer(model, [ViewRequest("nope", 64, 48)])


def test_packing_is_tight_for_the_guidance_rig() -> None:
    rig = [ViewRequest(f"g{i}", 320, 240, grey=True) for i in range(5)] + [ViewRequest("rgbd", 640, 480, depth=True)]
    assert TiledRenderer.offscreen_size(rig) == (960, 720)  # 691,200 px: every pixel used once


def test_apply_sensor_visuals_sets_section_9_options() -> None:
    from dm_control import mjcf

    from rigbench.sim.visual import apply_sensor_visuals, set_offscreen_size

    root = mjcf.from_xml_string(
        """<mujoco><asset>
          <texture name="sky" type="skybox" builtin="gradient" width="8" height="8"/>
          <material name="shiny" reflectance="0.2"/></asset>
          <worldbody><light pos="1 2 3" dir="0 0 -1"/><geom type="plane" size="5 5 0.1" material="shiny"/></worldbody>
        </mujoco>"""
    )
    apply_sensor_visuals(root)
    set_offscreen_size(root, 960, 720)
    model = mujoco.MjModel.from_xml_string(root.to_xml_string(), assets=root.get_assets())
    assert not model.light_castshadow.any() and model.ntex == 0 and not model.mat_reflectance.any()
    np.testing.assert_allclose(model.light_pos[0], [1, 2, 3])  # lights are not moved
    q = model.vis.quality
    assert (q.offsamples, q.numquads, q.numslices, q.numstacks) == (0, 1, 12, 6)
    np.testing.assert_allclose(model.vis.headlight.ambient, 0.3)
    assert not model.vis.headlight.diffuse.any() and not model.vis.headlight.specular.any()
    assert (model.vis.global_.offwidth, model.vis.global_.offheight) == (960, 720)

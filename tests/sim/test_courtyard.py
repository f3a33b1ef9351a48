"""The courtyard scenes of paper 002 (scenes/courtyard1.xml, courtyard2.xml).

Pins what scenarios and methods rely on: the scene contract of tests/sim/test_scenes.py, the sizes, the benches' seat
height, the area of interest and the markers where scenes/README.md says they are, rooftop mounts at realistic
heights looking down into the courtyard, and the calibration geometry itself: every marker seen by every mount's
camera where a pinhole at the mount site puts it.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import cv2
import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from rigbench.sim import presets
from rigbench.sim.cameras import CameraSpec
from rigbench.sim.conventions import intrinsics_from_fovy
from rigbench.sim.render import TiledRenderer, ViewRequest
from rigbench.sim.world import World, WorldConfig

SCENES_DIR = Path(__file__).resolve().parents[2] / "scenes"
COURTYARDS = ("courtyard1", "courtyard2")
# Half sizes of the floor (the courtyard inside the facades): about 20 x 15 m and 25 x 20 m (issue 11, item 1).
HALF_SIZE_M = {"courtyard1": (10.0, 7.5), "courtyard2": (12.5, 10.0)}
MOUNTS = {"courtyard1": ("cam_mount_1", "cam_mount_2", "cam_mount_3"),
          "courtyard2": ("cam_mount_1", "cam_mount_2", "cam_mount_3", "cam_mount_ptz")}
BENCH_SEAT_TOP_M = 0.45
MARKER_TOP_M = 0.004
MARKER_SIDE_M = 0.6
W, H = 160, 120  # render small: a marker is then 3 - 95 px


def _model(scene: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_path(str(SCENES_DIR / f"{scene}.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def _readme_section(scene: str) -> str:
    text = (SCENES_DIR / "README.md").read_text()
    start = text.index(f"### {scene}:")
    end = text.find("\n### ", start + 1)
    return text[start:end if end > 0 else None]


def _numbers(text: str) -> list[float]:
    return [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?", text)]


@pytest.mark.parametrize("scene", COURTYARDS)
def test_courtyard_follows_the_scene_contract(scene: str) -> None:
    model, data = _model(scene)
    root = mjcf.from_path(str(SCENES_DIR / f"{scene}.xml"))
    assert mjcf.Physics.from_mjcf_model(root).model.ngeom == model.ngeom  # also composes through dm_control
    for i in range(model.nsite):  # sites are invisible markers
        assert model.site_group[i] == 5 and model.site_rgba[i, 3] == 0.0, model.site(i).name
    floor = model.geom("floor")
    assert floor.type[0] == mujoco.mjtGeom.mjGEOM_PLANE and floor.pos[2] == 0.0
    np.testing.assert_allclose(floor.size[:2], HALF_SIZE_M[scene])
    assert [model.light(i).name for i in range(model.nlight)] == ["sun", "sky_1", "sky_2"]
    assert all(model.light_type[i] == mujoco.mjtLightType.mjLIGHT_DIRECTIONAL and model.light_dir[i, 2] < -0.5
               and np.linalg.norm(model.light_dir[i, :2]) > 0.1 for i in range(model.nlight))
    for g in range(model.ngeom):
        name = model.geom(g).name
        collides = model.geom_contype[g] != 0 or model.geom_conaffinity[g] != 0
        assert model.geom_bodyid[g] == 0, f"{name}: the scene is static"
        assert model.geom_group[g] == (0 if collides else 1), f"{name}: collidable in group 0, decor in group 1"
    # Nothing stands on the floor inside a person's height band but what is meant to: every collidable geom in the
    # courtyard is a wall, a roof, a trunk, a lamp post or a bench.
    kinds = re.compile(r"^(floor|wall_\w+|block_\w+|roof_\w+|tree_\d+_trunk|lamp_\d+_post|bench_\d+(_leg_\d+)?)$")
    assert all(kinds.match(model.geom(g).name) for g in range(model.ngeom) if model.geom_contype[g])


@pytest.mark.parametrize("scene", COURTYARDS)
def test_benches_seat_a_person_at_0_45_m(scene: str) -> None:
    model, data = _model(scene)
    seats = [g for g in range(model.ngeom) if re.fullmatch(r"bench_\d+", model.geom(g).name)]
    assert len(seats) >= 3
    for g in seats:
        top = data.geom_xpos[g, 2] + model.geom_size[g, 2]
        assert top == pytest.approx(BENCH_SEAT_TOP_M, abs=1e-9), model.geom(g).name
        assert 2 * max(model.geom_size[g, :2]) >= 1.8  # long enough to lie on (a 1.75 m person)


@pytest.mark.parametrize("scene", COURTYARDS)
def test_area_of_interest_is_the_readme_polygon(scene: str) -> None:
    model, data = _model(scene)
    g = model.geom("area_of_interest").id
    R = data.geom_xmat[g].reshape(3, 3)
    hx, hy, _ = model.geom_size[g]
    corners = [data.geom_xpos[g, :2] + R[:2, :2] @ (sx * hx, sy * hy)
               for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    line = next(ln for ln in _readme_section(scene).splitlines() if "area of interest" in ln and "polygon" in ln)
    polygon = np.array(_numbers(line.split("m:")[1])).reshape(-1, 2)
    np.testing.assert_allclose(np.array(corners), polygon, atol=1e-9)
    floor = HALF_SIZE_M[scene]
    assert np.all(np.abs(polygon) <= floor)  # inside the courtyard
    assert model.geom_matid[g] == model.material("aoi_setts").id  # the distinct paving


@pytest.mark.parametrize("scene", COURTYARDS)
def test_markers_are_where_the_readme_says(scene: str) -> None:
    model, data = _model(scene)
    markers = sorted((model.geom(g).name, g) for g in range(model.ngeom) if model.geom(g).name.startswith("marker_"))
    assert len(markers) >= 6
    line = next(ln for ln in _readme_section(scene).splitlines() if ln.startswith("- markers"))
    listed = np.array(_numbers(line.split("m:")[1])).reshape(-1, 3)  # index, x, y
    assert [f"marker_{int(i)}" for i in listed[:, 0]] == [name for name, _ in markers]
    for (name, g), (_, x, y) in zip(markers, listed):
        np.testing.assert_allclose(data.geom_xpos[g, :2], (x, y), atol=1e-9, err_msg=name)
        assert data.geom_xpos[g, 2] + model.geom_size[g, 2] == pytest.approx(MARKER_TOP_M, abs=1e-12)
        np.testing.assert_allclose(2 * model.geom_size[g, :2], MARKER_SIDE_M)


@pytest.mark.parametrize("scene", COURTYARDS)
def test_rooftop_mounts_look_down_into_the_courtyard(scene: str) -> None:
    model, data = _model(scene)
    half = HALF_SIZE_M[scene]
    for name in MOUNTS[scene]:
        s = model.site(name).id
        pos, R = data.site_xpos[s], data.site_xmat[s].reshape(3, 3)
        assert 6.0 <= pos[2] <= 12.0, name  # rooftops 6 - 12 m up (issue 11)
        assert abs(pos[0]) <= half[0] and abs(pos[1]) <= half[1], f"{name}: in front of its facade"
        look = R[:, 0]
        assert look[2] < -0.35, name  # at least 20 degrees down
        aim = pos - pos[2] / look[2] * look
        assert abs(aim[0]) < half[0] - 3 and abs(aim[1]) < half[1] - 3, f"{name} looks at {aim[:2]}"
        assert abs(R[2, 1]) < 1e-6, f"{name}: no roll (+y level)"
        if name != "cam_mount_ptz":  # the scene camera at the mount: image right = -y, image up = +z
            k = name.removeprefix("cam_mount_")
            c = model.camera(f"cam_{k}").id
            np.testing.assert_allclose(data.cam_xpos[c], pos, atol=1e-9)
            np.testing.assert_allclose(data.cam_xmat[c].reshape(3, 3), np.column_stack([-R[:, 1], R[:, 2], -R[:, 0]]),
                                       atol=1e-6)


def _T_cv_world_from_site(data: mujoco.MjData, site: int) -> np.ndarray:
    """A pinhole at a mount site looking along its +x with +z up: OpenCV camera x = -site y, y = -site z, z = +x."""
    R_world_site = data.site_xmat[site].reshape(3, 3)
    R_world_cv = np.column_stack([-R_world_site[:, 1], -R_world_site[:, 2], R_world_site[:, 0]])
    T = np.eye(4)
    T[:3, :3] = R_world_cv.T
    T[:3, 3] = -R_world_cv.T @ data.site_xpos[site]
    return T


@pytest.mark.parametrize("scene", COURTYARDS)
def test_every_marker_is_seen_by_every_mount_where_the_pinhole_puts_it(scene: str) -> None:
    cams = [f"cam_{k}" for k in (1, 2, 3)]
    fovy = 50.0
    world = World.build(WorldConfig(scene=scene, robot=None, rig=None, cameras=tuple(
        CameraSpec(c, W, H, fovy, 30.0, kind="rgb", mount="scene") for c in cams)))
    model, data = world.model, world.data
    markers = [g for g in range(model.ngeom) if model.geom(g).name.startswith("marker_")]
    K = intrinsics_from_fovy(fovy, width_px=W, height_px=H).K
    with TiledRenderer(model, [ViewRequest(c, W, H, segmentation=True) for c in cams]) as renderer:
        views = renderer.render(data)
    checked = 0
    for c in cams:
        T_cv_world = _T_cv_world_from_site(data, model.site(c.replace("cam_", "cam_mount_")).id)
        seg = views[c].segmentation
        for g in markers:
            centre = T_cv_world @ np.append(data.geom_xpos[g] + (0.0, 0.0, model.geom_size[g, 2]), 1.0)
            u, v = (K @ centre[:3])[:2] / centre[2]
            assert 0 <= u < W and 0 <= v < H, f"{c}: {model.geom(g).name} projects outside the image at {(u, v)}"
            assert seg[int(v), int(u)] == g, f"{c}: {model.geom(g).name} is hidden at its projection {(u, v)}"
            rows, cols = np.nonzero(seg == g)
            # The projected square, corner by corner: every marker pixel lies inside it (1 px of rasterisation).
            corners = np.array([T_cv_world @ (*(data.geom_xpos[g, :2] + (sx * 0.3, sy * 0.3)), MARKER_TOP_M, 1.0)
                                for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
            quad = (corners[:, :3] @ K.T)[:, :2] / corners[:, 2:3]
            dist = [cv2.pointPolygonTest(quad.astype(np.float32), (float(x) + 0.5, float(y) + 0.5), True)
                    for y, x in zip(rows, cols)]
            assert min(dist) > -1.0, f"{c}: {model.geom(g).name} has pixels outside its projected square"
            area = cv2.contourArea(quad.astype(np.float32))
            if area >= 16:  # and fills it: nothing stands in front (a lamp post would take a strip; 16 px: the
                #             rasterised edge of a smaller square is too large a share of it to tell)
                assert 0.8 <= rows.size / area <= 1.25, f"{c}: {model.geom(g).name} shows {rows.size} of {area:.0f} px"
            if rows.size >= 9:  # the centroid of a marker a few pixels wide is its projected centre (perspective
                #               bias < 0.1 px at these distances; pixel centres at +0.5, sim/conventions.py)
                assert np.hypot(cols.mean() + 0.5 - u, rows.mean() + 0.5 - v) < 0.75, f"{c}: {model.geom(g).name}"
                checked += 1
    assert checked >= 12


def test_previews_exist_and_are_small() -> None:
    for scene in COURTYARDS:
        path = SCENES_DIR / "preview" / f"{scene}.jpg"
        assert path.stat().st_size < 150_000
        assert cv2.imread(str(path)).shape == (480, 720, 3)


def test_doors_and_spawn_are_sites_inside_the_courtyard() -> None:
    """What scenarios name: a door site per wing and a spawn, inside the courtyard, on the floor."""
    for scene in COURTYARDS:
        model, data = _model(scene)
        half = HALF_SIZE_M[scene]
        for name in ("door_1", "door_2", "door_3", "door_4", "spawn"):
            p = data.site_xpos[model.site(name).id]
            assert p[2] == 0.0 and abs(p[0]) < half[0] and abs(p[1]) < half[1], (scene, name)
        # Each door site faces into the courtyard (its +x points at the centre within 90 degrees).
        for name in ("door_1", "door_2", "door_3", "door_4"):
            s = model.site(name).id
            assert data.site_xmat[s].reshape(3, 3)[:2, 0] @ -data.site_xpos[s, :2] > 0, (scene, name)


def test_cameras_and_a_ptz_head_mount_at_the_sites() -> None:
    """The scenario `mount:` of a camera can be a scene site (sim/world.py): at yaw = pitch = 0 a camera there sees
    what the scene camera sees, and the PTZ head at pan = tilt = 0 looks along the site's +x."""
    ptz = dataclasses.replace(presets.ptz_vcc50i("ptz"), mount="cam_mount_ptz")
    wide = CameraSpec("wide", W, H, 50.0, 30.0, kind="rgb", mount="cam_mount_1")
    world = World.build(WorldConfig(scene="courtyard2", robot=None, rig=None, cameras=(
        wide, CameraSpec("cam_1", W, H, 50.0, 30.0, kind="rgb", mount="scene"), ptz)))
    m, d = world.model, world.data
    a, b = m.camera(world.names.cameras["wide"]).id, m.camera("cam_1").id
    np.testing.assert_allclose(d.cam_xpos[a], d.cam_xpos[b], atol=1e-9)
    np.testing.assert_allclose(d.cam_xmat[a], d.cam_xmat[b], atol=1e-6)
    c = m.camera(world.names.cameras["ptz"]).id
    site = m.site("cam_mount_ptz").id
    np.testing.assert_allclose(-d.cam_xmat[c].reshape(3, 3)[:, 2], d.site_xmat[site].reshape(3, 3)[:, 0], atol=1e-6)
    assert np.linalg.norm(d.cam_xpos[c] - d.site_xpos[site]) < 0.15  # on the head, a few cm from its foot

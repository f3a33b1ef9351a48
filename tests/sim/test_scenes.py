"""The MJCF scenes (scenes/*.xml) and their generated textures.

Pins the scene contract that sim/world.py relies on (compiles alone and through dm_control.mjcf, named sites,
floor, lights, collision groups), the office patrol loop's clearance, the paper numbers the layouts encode
(0.88 m passages, the lab's best remaining view), and the "texture floor": every view a horizontal camera
gets along the routes has enough ORB corners for the papers' feature-based methods.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import math
import subprocess
import sys
from pathlib import Path

import cv2
import mujoco
import numpy as np
import pytest
from dm_control import mjcf

SCENES_DIR = Path(__file__).resolve().parents[2] / "scenes"
TEXTURES_DIR = SCENES_DIR / "textures"
SCENES = ("office", "lab", "corridor", "hrc_cell", "object_room")
OFFICE_LOOP_SITES = tuple(f"loop_{k:02d}" for k in range(10))
REQUIRED_SITES = {
    "office": ("spawn", *OFFICE_LOOP_SITES),
    "lab": ("spawn", "person_start", "block_front"),
    "corridor": ("spawn", "person_enter", "corridor_end"),
    "hrc_cell": ("spawn", "person_start", "table_centre"),
    "object_room": ("spawn",),
}
FREE_BODIES = {"hrc_cell": ("ball", "green_box", "target_brick")}

# PatrolBot footprint (sim/robot_spec.py) and the clearances the brief asks of the office loop.
ROBOT_LENGTH_M, ROBOT_WIDTH_M = 0.51, 0.48
LOOP_CLEARANCE_M = 0.35
PASSAGE_WIDTH_M = 0.88  # paper 004

# The texture floor: Guidance-like horizontal camera, 320 x 240, VFOV 51.8 deg, at 0.45 m.
WIDTH_PX, HEIGHT_PX, FOVY_DEG, CAMERA_HEIGHT_M = 320, 240, 51.8, 0.45
MIN_ORB_FEATURES = 100
MIN_GOOD_FRACTION = 0.95
VIEW_YAWS_DEG = {"front": 0.0, "left": 90.0, "back": 180.0, "right": -90.0}


def scene_path(name: str) -> Path:
    return SCENES_DIR / f"{name}.xml"


def site_names(model: mujoco.MjModel) -> set[str]:
    return {model.site(i).name for i in range(model.nsite)}


def office_loop_xy(model: mujoco.MjModel) -> np.ndarray:
    """(N, 2) loop waypoints in order, from the loop_NN sites."""
    return np.array([model.site(name).pos[:2] for name in OFFICE_LOOP_SITES])


def yaw_quat_wxyz(yaw_rad: float) -> np.ndarray:
    return np.array([math.cos(yaw_rad / 2), 0.0, 0.0, math.sin(yaw_rad / 2)])


# ---------------------------------------------------------------------------------------------- compile


@pytest.mark.parametrize("scene", SCENES)
def test_scene_compiles_alone(scene):
    model = mujoco.MjModel.from_xml_path(str(scene_path(scene)))
    assert model.ngeom > 0
    assert model.ntex > 0  # textured, and the relative texture paths resolved


@pytest.mark.parametrize("scene", SCENES)
def test_scene_compiles_through_dm_control(scene):
    root = mjcf.from_path(str(scene_path(scene)))
    assert root.model == scene
    assert f'model="{scene}"' in root.to_xml_string()
    physics = mjcf.Physics.from_mjcf_model(root)
    assert physics.model.ngeom == mujoco.MjModel.from_xml_path(str(scene_path(scene))).ngeom


@pytest.mark.parametrize("scene", SCENES)
def test_scene_contract(scene):
    model = mujoco.MjModel.from_xml_path(str(scene_path(scene)))
    missing = set(REQUIRED_SITES[scene]) - site_names(model)
    assert not missing, f"{scene}: missing sites {sorted(missing)}"
    for i in range(model.nsite):  # markers are invisible and out of the way
        assert model.site_group[i] == 5 and model.site_rgba[i, 3] == 0.0, model.site(i).name

    floor = model.geom("floor")
    assert floor.type[0] == mujoco.mjtGeom.mjGEOM_PLANE and floor.pos[2] == 0.0

    assert 2 <= model.nlight <= 3
    assert all(model.light_type[i] == mujoco.mjtLightType.mjLIGHT_DIRECTIONAL for i in range(model.nlight))
    assert all(model.light_dir[i, 2] < -0.5 and np.linalg.norm(model.light_dir[i, :2]) > 0.1
               for i in range(model.nlight)), "lights should be slanted, from above"

    free_bodies = {model.body(b).id for b in FREE_BODIES.get(scene, ())}
    for b in free_bodies:
        assert model.body_jntnum[b] == 1 and model.jnt_type[model.body_jntadr[b]] == mujoco.mjtJoint.mjJNT_FREE
    for i in range(model.ngeom):
        name = model.geom(i).name
        collides = model.geom_contype[i] != 0 or model.geom_conaffinity[i] != 0
        if collides:
            assert model.geom_group[i] == 0, f"{scene}/{name}: collidable geoms belong in group 0"
            assert model.geom_contype[i] == 1 and model.geom_conaffinity[i] == 1, name
            assert model.geom_bodyid[i] == 0 or model.geom_bodyid[i] in free_bodies, f"{name} is not static"
        else:
            assert model.geom_group[i] in (1, 2), f"{scene}/{name}: decoration belongs in group 1 (ceiling 2)"


# ---------------------------------------------------------------------------------------------- textures


def test_textures_are_reproducible_and_small(tmp_path):
    """Regenerating the textures gives the committed bytes; sizes stay within the asset budget."""
    subprocess.run([sys.executable, str(SCENES_DIR / "make_textures.py"), "--out", str(tmp_path)], check=True,
                   capture_output=True, timeout=60)
    generated = sorted(p.name for p in tmp_path.glob("*.png"))
    committed = sorted(p.name for p in TEXTURES_DIR.glob("*.png"))
    assert generated == committed
    for name in generated:
        assert (tmp_path / name).read_bytes() == (TEXTURES_DIR / name).read_bytes(), name
    total = 0
    for path in TEXTURES_DIR.glob("*.png"):
        img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        assert max(img.shape[:2]) <= 512, path.name
        total += path.stat().st_size
    assert total < 3_000_000


def test_every_scene_texture_file_exists():
    for scene in SCENES:
        root = mjcf.from_path(str(scene_path(scene)))
        for texture in root.find_all("texture"):
            assert texture.file is not None, f"{scene}: texture {texture.name} is not a file"


def test_target_brick_template_is_its_frontal_face():
    texture = cv2.imread(str(TEXTURES_DIR / "target_brick.png"))
    template = cv2.imread(str(TEXTURES_DIR / "target_brick_template.png"))
    model = mujoco.MjModel.from_xml_path(str(scene_path("hrc_cell")))
    half = model.geom("target_brick_geom").size
    # the top face (what the overhead cameras see) is 2 * half_x wide and 2 * half_y tall
    assert template.shape[1] / template.shape[0] == pytest.approx(half[0] / half[1], rel=0.05)
    face = cv2.resize(texture, (template.shape[1], template.shape[0]), interpolation=cv2.INTER_AREA)
    assert np.abs(face.astype(int) - template.astype(int)).mean() < 2.0
    sift = cv2.SIFT_create()
    assert len(sift.detect(cv2.cvtColor(template, cv2.COLOR_BGR2GRAY), None)) >= 30  # identifiable


# ---------------------------------------------------------------------------------------------- office layout


def _probe_model(scene: str) -> tuple[mujoco.MjModel, int]:
    """The scene plus a mocap box of the robot's footprint (0.02 - 2.0 m high: everything above counts)."""
    spec = mujoco.MjSpec.from_file(str(scene_path(scene)))
    body = spec.worldbody.add_body(name="footprint_probe", mocap=True)
    body.add_geom(name="footprint_probe", type=mujoco.mjtGeom.mjGEOM_BOX,
                  size=[ROBOT_LENGTH_M / 2, ROBOT_WIDTH_M / 2, 0.99], pos=[0, 0, 1.01],
                  contype=0, conaffinity=0, group=4)
    model = spec.compile()
    return model, model.geom("footprint_probe").id


def _clearance_m(model, data, probe, obstacles, x, y, yaw_rad, distmax):
    data.mocap_pos[0] = (x, y, 0.0)
    data.mocap_quat[0] = yaw_quat_wxyz(yaw_rad)
    mujoco.mj_kinematics(model, data)
    best = distmax
    probe_radius = math.hypot(ROBOT_LENGTH_M, ROBOT_WIDTH_M) / 2
    for g in obstacles:
        if np.linalg.norm(data.geom_xpos[g, :2] - (x, y)) - model.geom_rbound[g] - probe_radius > distmax:
            continue
        best = min(best, mujoco.mj_geomDistance(model, data, probe, g, distmax, None))
    return best


def test_office_loop_is_collision_free_with_clearance():
    """Along every segment (robot heading along it) and turning in place at every waypoint."""
    model, probe = _probe_model("office")
    data = mujoco.MjData(model)
    floor = model.geom("floor").id
    obstacles = [g for g in range(model.ngeom) if g not in (floor, probe) and model.geom_group[g] == 0
                 and model.geom_contype[g] != 0]
    loop = office_loop_xy(model)
    worst = (np.inf, None)
    for k in range(len(loop)):
        a, b, c = loop[k], loop[(k + 1) % len(loop)], loop[(k + 2) % len(loop)]
        heading = math.atan2(*(b - a)[::-1])
        for s in np.arange(0.0, 1.0, 0.05 / np.linalg.norm(b - a)):
            p = a + s * (b - a)
            d = _clearance_m(model, data, probe, obstacles, *p, heading, 1.0)
            worst = min(worst, (d, f"segment {k} at {p.round(2)}"), key=lambda t: t[0])
        turn = math.remainder(math.atan2(*(c - b)[::-1]) - heading, math.tau)
        for f in np.linspace(0.0, 1.0, 7):
            d = _clearance_m(model, data, probe, obstacles, *b, heading + f * turn, 1.0)
            worst = min(worst, (d, f"turning at waypoint {(k + 1) % len(loop)}"), key=lambda t: t[0])
    assert worst[0] >= LOOP_CLEARANCE_M, f"clearance {worst[0]:.3f} m at {worst[1]}"


def test_office_loop_shape():
    model = mujoco.MjModel.from_xml_path(str(scene_path("office")))
    loop = office_loop_xy(model)
    assert 8 <= len(loop) <= 14
    assert f"loop_{len(loop):02d}" not in site_names(model)
    length_m = float(np.sum(np.linalg.norm(np.roll(loop, -1, axis=0) - loop, axis=1)))
    assert 20.0 <= length_m <= 28.0, length_m  # about 60 s at 0.4 m/s, turns included
    assert np.allclose(model.site("spawn").pos[:2], loop[0])
    spawn_yaw = 2 * math.atan2(model.site("spawn").quat[3], model.site("spawn").quat[0])
    assert spawn_yaw == pytest.approx(math.atan2(*(loop[1] - loop[0])[::-1]), abs=1e-6)


def test_office_has_the_papers_narrow_passages():
    model = mujoco.MjModel.from_xml_path(str(scene_path("office")))
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    for pillar, desk in (("pillar_n", "desk_n2_top"), ("pillar_s", "desk_s2_top")):
        gap = mujoco.mj_geomDistance(model, data, model.geom(pillar).id, model.geom(desk).id, 2.0, None)
        assert gap == pytest.approx(PASSAGE_WIDTH_M, abs=0.005), (pillar, desk)


def test_office_geom_count_and_identical_furniture():
    model = mujoco.MjModel.from_xml_path(str(scene_path("office")))
    assert 150 <= model.ngeom <= 250
    tops = [model.geom(i) for i in range(model.ngeom) if model.geom(i).name.endswith("_top")]
    assert len(tops) >= 12
    assert all(np.allclose(t.size, tops[0].size) for t in tops)  # repeated identical desks (aliasing)


# ---------------------------------------------------------------------------------------------- HRC cell


def test_hrc_cell_cameras_look_at_the_table():
    model = mujoco.MjModel.from_xml_path(str(scene_path("hrc_cell")))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    table = model.site("table_centre").pos
    for k in range(1, 5):
        cam = model.camera(f"cam_{k}")
        assert 2.0 <= data.cam_xpos[cam.id][2] <= 2.5
        assert cam.fovy[0] == pytest.approx(50.0)
        axis = -data.cam_xmat[cam.id].reshape(3, 3)[:, 2]  # MuJoCo cameras look down their -z
        to_table = table - data.cam_xpos[cam.id]
        assert np.dot(axis, to_table) / np.linalg.norm(to_table) > math.cos(math.radians(3))


def test_hrc_cell_cameras_see_the_objects_and_texture():
    """Each fixed camera sees texture (SIFT/ORB for paper 001) and most see each movable object."""
    model = mujoco.MjModel.from_xml_path(str(scene_path("hrc_cell")))
    model.light_castshadow[:] = 0
    model.vis.quality.offsamples = 0
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    objects = {name: model.geom(f"{name}_geom").id for name in FREE_BODIES["hrc_cell"]}
    seen = {name: 0 for name in objects}
    orb = cv2.ORB_create(nfeatures=1000)
    with mujoco.Renderer(model, HEIGHT_PX, WIDTH_PX) as renderer:
        for k in range(1, 5):
            renderer.update_scene(data, f"cam_{k}")
            grey = cv2.cvtColor(renderer.render(), cv2.COLOR_RGB2GRAY)
            assert len(orb.detect(grey, None)) >= 300, f"cam_{k}"
            renderer.enable_segmentation_rendering()
            seg = renderer.render()
            renderer.disable_segmentation_rendering()
            geom_ids = np.where(seg[..., 1] == mujoco.mjtObj.mjOBJ_GEOM, seg[..., 0], -1)
            for name, gid in objects.items():
                seen[name] += int(np.count_nonzero(geom_ids == gid) >= 20)
    assert all(n >= 3 for n in seen.values()), seen


# ---------------------------------------------------------------------------------------------- texture floor


class _ViewRenderer:
    """Renders horizontal views from a free camera with the sensor-ish settings of the brief."""

    def __init__(self, scene: str):
        self.model = mujoco.MjModel.from_xml_path(str(scene_path(scene)))
        self.model.light_castshadow[:] = 0
        self.model.vis.quality.offsamples = 0
        self.model.vis.global_.fovy = FOVY_DEG
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.renderer = mujoco.Renderer(self.model, HEIGHT_PX, WIDTH_PX)
        self.orb = cv2.ORB_create(nfeatures=1000)

    def orb_count(self, x: float, y: float, yaw_deg: float) -> int:
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.azimuth, cam.elevation, cam.distance = yaw_deg, 0.0, 1.0
        yaw = math.radians(yaw_deg)
        cam.lookat[:] = (x + math.cos(yaw), y + math.sin(yaw), CAMERA_HEIGHT_M)
        self.renderer.update_scene(self.data, cam)
        grey = cv2.cvtColor(self.renderer.render(), cv2.COLOR_RGB2GRAY)
        return len(self.orb.detect(grey, None))

    def close(self) -> None:
        self.renderer.close()


def _poses_along_loop(loop: np.ndarray, step_m: float) -> list[tuple[float, float, float]]:
    poses = []
    for k in range(len(loop)):
        a, b = loop[k], loop[(k + 1) % len(loop)]
        heading_deg = math.degrees(math.atan2(*(b - a)[::-1]))
        n = max(1, round(np.linalg.norm(b - a) / step_m))
        poses += [(*(a + (i / n) * (b - a)), heading_deg) for i in range(n)]
    return poses


def _report(scene: str, counts: list[int]) -> None:
    c = np.array(counts)
    print(f"\n{scene}: {len(c)} views, ORB features min {c.min()} p5 {np.percentile(c, 5):.0f} "
          f"median {np.median(c):.0f} max {c.max()}; >= {MIN_ORB_FEATURES} in {np.mean(c >= MIN_ORB_FEATURES):.0%}")


def _assert_texture_floor(scene: str, counts: list[int]) -> None:
    _report(scene, counts)
    good = np.mean(np.array(counts) >= MIN_ORB_FEATURES)
    assert good >= MIN_GOOD_FRACTION, f"{scene}: only {good:.0%} of views have >= {MIN_ORB_FEATURES} ORB features"


def test_office_texture_floor_along_the_loop():
    views = _ViewRenderer("office")
    try:
        poses = _poses_along_loop(office_loop_xy(views.model), step_m=1.0)
        counts = [views.orb_count(x, y, h + dyaw) for x, y, h in poses for dyaw in VIEW_YAWS_DEG.values()]
    finally:
        views.close()
    assert len(counts) >= 80
    _assert_texture_floor("office", counts)


@pytest.mark.parametrize("scene", ["lab", "corridor"])
def test_texture_floor_from_spawn(scene):
    views = _ViewRenderer(scene)
    try:
        spawn = views.model.site("spawn")
        yaw_deg = math.degrees(2 * math.atan2(spawn.quat[3], spawn.quat[0]))
        counts = [views.orb_count(*spawn.pos[:2], yaw_deg + dyaw) for dyaw in VIEW_YAWS_DEG.values()]
    finally:
        views.close()
    print(f"\n{scene} from spawn:", dict(zip(VIEW_YAWS_DEG, counts)))
    _assert_texture_floor(scene, counts)


def test_lab_has_one_clear_best_remaining_view():
    """Paper 000's static test: with the front view blocked, one of the other three is clearly best (back)."""
    views = _ViewRenderer("lab")
    try:
        counts = {name: views.orb_count(0.0, 0.0, yaw) for name, yaw in VIEW_YAWS_DEG.items()}
    finally:
        views.close()
    remaining = sorted((counts[n] for n in ("left", "back", "right")), reverse=True)
    assert counts["back"] == remaining[0], counts
    assert remaining[0] >= 1.4 * remaining[1], counts
    assert counts["left"] < counts["right"] < counts["back"], counts

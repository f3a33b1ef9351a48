"""The object catalogue of paper 003 (sim/objects.py) and its room (scenes/object_room.xml).

Geometry is checked on the compiled model, against truth derived here and not from the builders: each geom's
support function h(d) = max over the geom of p . d is exact for MuJoCo's primitives (box, sphere, capsule, cylinder,
ellipsoid) and for meshes (their compiled vertices), so the lowest point, the top and the footprint radius follow
from it, and so do symmetries (h is invariant under a symmetry of the object).
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from rigbench.sim import render
from rigbench.sim.cameras import CameraSpec
from rigbench.sim.ground_truth import GeomClasses
from rigbench.sim.objects import (OBJECT_KINDS, ObjectPlacement, Part, add_objects, body_name, ellipsoid_mesh,
                                  frustum_mesh, geom_name, kind_signature, object_of_body, object_set_hash)
from rigbench.sim.render import RenderBackendError, TiledRenderer, ViewRequest
from rigbench.sim.world import World, WorldConfig

SCENES_DIR = Path(__file__).resolve().parents[2] / "scenes"
KINDS = ("monitor", "box_small", "box_medium", "box_large", "chair", "office_chair", "trash_can",
         "trash_can_square", "person", "fan", "penguin", "table_small", "lamp", "plant", "suitcase", "backpack",
         "bottle_crate", "printer", "coat_stand", "bin_bag")

# The room's layout (scenes/object_room.xml): twenty objects on a 5 m grid, each circled at 1.5 m (paper 003, III-A).
GRID_XY_M = tuple((x, y) for y in (-7.5, -2.5, 2.5, 7.5) for x in (-10.0, -5.0, 0.0, 5.0, 10.0))
CIRCLE_RADIUS_M = 1.5
ROOM_HALF_M = (13.0, 11.0)  # inner wall faces
LANE_M = 1.5  # free space the robot needs between a circle and a wall, or between two circles
ROBOT_HALF_DIAGONAL_M = math.hypot(0.51, 0.48) / 2  # the PatrolBot's footprint (sim/robot_spec.py)

# Plausible real-world heights, metres (what a reader would accept for the thing named).
HEIGHT_RANGE_M = {
    "monitor": (0.30, 0.70), "box_small": (0.25, 0.35), "box_medium": (0.25, 0.50), "box_large": (0.60, 1.00),
    "chair": (0.75, 1.00), "office_chair": (0.90, 1.30), "trash_can": (0.30, 0.80), "trash_can_square": (0.30, 0.80),
    "person": (1.60, 1.90), "fan": (0.90, 1.50), "penguin": (0.40, 0.80), "table_small": (0.40, 0.80),
    "lamp": (1.30, 1.90), "plant": (0.50, 1.50), "suitcase": (0.50, 0.85), "backpack": (0.30, 0.60),
    "bottle_crate": (0.25, 0.40), "printer": (0.25, 0.60), "coat_stand": (1.60, 2.00), "bin_bag": (0.40, 0.90),
}

# The lopsided plant again, turned: between grid rows, 2.5 m from its neighbours.
TURNED = ObjectPlacement("plant_turned", "plant", 0.0, 0.0, 37.0)

_G = mujoco.mjtGeom
UP = np.array([0.0, 0.0, 1.0])
HORIZONTAL = np.stack([(math.cos(a), math.sin(a), 0.0) for a in np.radians(np.arange(0.0, 360.0, 0.5))])


def _placements() -> list[ObjectPlacement]:
    return [ObjectPlacement(kind, kind, x, y, 0.0) for kind, (x, y) in zip(KINDS, GRID_XY_M)] + [TURNED]


def _bare_config(**kw) -> WorldConfig:
    return WorldConfig(scene="object_room", robot=None, rig=None, **kw)


@pytest.fixture(scope="module")
def world() -> World:
    return World.build(_bare_config(cameras=()), edit=[add_objects(_placements())])


def support_m(model: mujoco.MjModel, data: mujoco.MjData, g: int, d: np.ndarray) -> np.ndarray:
    """max over geom g of p . d for each unit vector d (world frame, (..., 3)): exact for each geom type."""
    c, R, s = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3), model.geom_size[g]
    dl = d @ R  # the directions in the geom frame
    t = model.geom_type[g]
    if t == _G.mjGEOM_BOX:
        extra = np.abs(dl) @ s
    elif t == _G.mjGEOM_SPHERE:
        extra = np.full(d.shape[:-1], s[0])
    elif t == _G.mjGEOM_CAPSULE:
        extra = s[1] * np.abs(dl[..., 2]) + s[0]
    elif t == _G.mjGEOM_CYLINDER:
        extra = s[1] * np.abs(dl[..., 2]) + s[0] * np.hypot(dl[..., 0], dl[..., 1])
    elif t == _G.mjGEOM_ELLIPSOID:
        extra = np.linalg.norm(s * dl, axis=-1)
    elif t == _G.mjGEOM_MESH:
        m = model.geom_dataid[g]
        start, n = model.mesh_vertadr[m], model.mesh_vertnum[m]
        return np.max((model.mesh_vert[start:start + n] @ R.T + c) @ d.T, axis=0).reshape(d.shape[:-1])
    else:
        raise AssertionError(f"unexpected geom type {t}")
    return d @ c + extra


def object_geoms(model: mujoco.MjModel, instance: str) -> list[int]:
    body = model.body(body_name(instance)).id
    return [g for g in range(model.ngeom) if model.geom_bodyid[g] == body]


def object_support_m(world: World, instance: str, d: np.ndarray) -> np.ndarray:
    """Support of the whole object in each direction d, measured from the floor point below its body's origin."""
    origin = world.data.xpos[world.model.body(body_name(instance)).id] * [1.0, 1.0, 0.0]
    supports = [support_m(world.model, world.data, g, d) for g in object_geoms(world.model, instance)]
    return np.max(supports, axis=0) - d @ origin


def horizontal_supports_m(world: World, instance: str) -> np.ndarray:
    return object_support_m(world, instance, HORIZONTAL)


# ---------------------------------------------------------------------------------------------- catalogue


def test_catalogue_holds_the_twenty_kinds_in_order():
    assert tuple(OBJECT_KINDS) == KINDS
    assert set(HEIGHT_RANGE_M) == set(KINDS)
    for name, kind in OBJECT_KINDS.items():
        assert kind.name == name and kind.doc and "\n" not in kind.doc
        assert kind.height_m > 0 and kind.footprint_radius_m > 0
        assert all(isinstance(p, Part) for p in kind.parts())
    with pytest.raises(dataclasses.FrozenInstanceError):
        OBJECT_KINDS["chair"].height_m = 2.0  # type: ignore[misc]


def test_every_kind_is_one_static_body_of_named_collidable_geoms(world):
    model = world.model
    classes = GeomClasses(model, None)
    for p in _placements():
        b = model.body(body_name(p.instance)).id
        assert model.body_parentid[b] == 0 and model.body_jntnum[b] == 0, p.instance  # child of the world, no joint
        assert model.body_weldid[b] == 0 and model.body_mocapid[b] == -1, p.instance
        np.testing.assert_allclose(world.data.xpos[b], (p.x_m, p.y_m, 0.0), atol=1e-12)
        assert not any(model.body_parentid[c] == b for c in range(model.nbody) if c != b), "no sub-bodies"
        geoms = object_geoms(model, p.instance)
        names = {model.geom(g).name for g in geoms}
        assert names == {geom_name(p.instance, part.name) for part in OBJECT_KINDS[p.kind].parts()}
        for g in geoms:
            assert model.geom_group[g] == 0 and model.geom_contype[g] == 1 and model.geom_conaffinity[g] == 1
            assert classes.cls[g] == GeomClasses.STATIC, model.geom(g).name  # segmentation: static scene geometry


@pytest.mark.parametrize("kind", KINDS)
def test_kind_rests_on_the_floor_within_its_height_and_footprint(world, kind):
    declared = OBJECT_KINDS[kind]
    lowest = -float(object_support_m(world, kind, -UP))
    top = float(object_support_m(world, kind, UP))
    radius = float(horizontal_supports_m(world, kind).max())
    assert -0.001 <= lowest <= 0.01, f"{kind}: lowest point at z = {lowest:.4f} m"
    # The declared numbers hold the geometry and are tight: what placement and routes plan with is what is there.
    assert declared.height_m - 0.01 <= top <= declared.height_m + 1e-6, f"{kind}: top {top:.4f} m"
    assert declared.footprint_radius_m - 0.02 <= radius <= declared.footprint_radius_m + 1e-6, \
        f"{kind}: footprint radius {radius:.4f} m"
    lo, hi = HEIGHT_RANGE_M[kind]
    assert lo <= top <= hi, f"{kind}: {top:.2f} m tall, expected {lo}-{hi} m"
    assert radius + ROBOT_HALF_DIAGONAL_M < CIRCLE_RADIUS_M, f"a robot circling the {kind} at 1.5 m would touch it"


def test_yaw_turns_the_object_counter_clockwise_about_its_origin(world):
    # h_turned(R d) = h(d) for R the turn by +yaw about z, in directions all over the sphere.
    c, s = math.cos(math.radians(TURNED.yaw_deg)), math.sin(math.radians(TURNED.yaw_deg))
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    d = np.random.default_rng(0).normal(size=(200, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    np.testing.assert_allclose(object_support_m(world, TURNED.instance, d @ turn.T),
                               object_support_m(world, TURNED.kind, d), atol=1e-6)


# ---------------------------------------------------------------------------------------------- what makes it hard


def test_round_trash_can_looks_the_same_from_every_view(world):
    h = horizontal_supports_m(world, "trash_can")
    assert np.ptp(h) < 0.001  # round to a millimetre all around
    views = object_support_m(world, "trash_can", HORIZONTAL[::90])  # every 45 deg
    assert np.ptp(views) < 1e-6  # the paper's eight views are alike facet for facet (float32 vertices, 1 um rounding)


@pytest.mark.parametrize("kind, period_deg", [("trash_can_square", 90.0), ("box_small", 180.0),
                                              ("box_medium", 180.0), ("box_large", 180.0),
                                              ("table_small", 180.0), ("bottle_crate", 180.0)])
def test_symmetric_kinds_repeat_and_mirror(world, kind, period_deg):
    h = horizontal_supports_m(world, kind)
    shift = int(period_deg / 0.5)
    np.testing.assert_allclose(np.roll(h, shift), h, atol=1e-9)
    mirrored = np.roll(h[::-1], 1)  # h(-angle): the mirror image about the object's x axis
    np.testing.assert_allclose(mirrored, h, atol=1e-9)


def test_pairs_that_share_views(world):
    def extent_m(instance: str, axis: int) -> float:
        d = np.eye(3)[axis]
        return float(object_support_m(world, instance, d) + object_support_m(world, instance, -d))

    # box_medium's narrow end is box_small's face.
    assert extent_m("box_medium", 1) == pytest.approx(extent_m("box_small", 1), abs=0.03)
    assert extent_m("box_medium", 2) == pytest.approx(extent_m("box_small", 2), abs=0.03)
    assert extent_m("box_medium", 0) > 1.8 * extent_m("box_small", 0)
    # chair and office chair: flat backrest panels of about the same width; bin bag and penguin: the same size.
    model = world.model
    chair_back = model.geom(geom_name("chair", "backrest")).size
    office_back = model.geom(geom_name("office_chair", "backrest")).size
    assert chair_back[1] == pytest.approx(office_back[1], abs=0.03)
    assert chair_back[0] < 0.2 * chair_back[2] and office_back[0] < 0.2 * office_back[2]  # thin: a flat back
    assert extent_m("bin_bag", 1) == pytest.approx(extent_m("penguin", 1), abs=0.06)
    assert extent_m("bin_bag", 2) == pytest.approx(extent_m("penguin", 2), abs=0.15)


def test_penguin_back_is_large_and_almost_flat():
    part = next(p for p in OBJECT_KINDS["penguin"].parts() if p.name == "back")
    v = np.array(part.mesh.vertices_m).reshape(-1, 3)
    a, b, c = np.abs(v).max(axis=0)  # the semi-axes
    assert math.pi * b * c > 0.12 and a <= 0.06 + 1e-9  # an elliptic face of >= 0.12 m^2, at most 6 cm deep
    # Radius of curvature across the back at its centre, b^2 / a: far flatter than the toy is wide.
    assert b * b / a > 2.0 * b


# ---------------------------------------------------------------------------------------------- meshes


@pytest.mark.parametrize("r_bottom, r_top, height", [(0.15, 0.175, 0.42), (0.2, 0.2, 0.05)])
def test_frustum_mesh_is_closed_outward_with_the_polygon_volume(r_bottom, r_top, height):
    mesh = frustum_mesh(r_bottom, r_top, height, segments=48)
    v = np.array(mesh.vertices_m).reshape(-1, 3)
    f = np.array(mesh.faces).reshape(-1, 3)
    volume = np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]])).sum() / 6.0
    area = lambda r: 0.5 * 48 * r * r * math.sin(2 * math.pi / 48)  # noqa: E731 - the 48-gon
    expected = height / 3.0 * (area(r_bottom) + area(r_top) + math.sqrt(area(r_bottom) * area(r_top)))
    assert volume == pytest.approx(expected, rel=1e-4)  # positive: faces wind outwards
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)  # watertight: every edge shared by exactly two faces


def test_ellipsoid_mesh_volume_and_flat_cut():
    semi = (0.27, 0.25, 0.30)
    full = ellipsoid_mesh(semi)
    cut = ellipsoid_mesh(semi, cut_z_m=-0.22)
    for mesh in (full, cut):
        v = np.array(mesh.vertices_m).reshape(-1, 3)
        f = np.array(mesh.faces).reshape(-1, 3)
        volume = np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]])).sum() / 6.0
        if mesh is full:
            assert volume == pytest.approx(4.0 / 3.0 * math.pi * np.prod(semi), rel=0.02)
        else:
            assert v[:, 2].min() == pytest.approx(-0.22, abs=1e-6)
            # The whole ellipsoid less the cap below z: pi a b (c + z)^2 (2c - z) / (3 c^2) (a scaled sphere cap).
            a, b, c, z = *semi, -0.22
            kept = 4.0 / 3.0 * math.pi * a * b * c - math.pi * a * b * (c + z) ** 2 * (2 * c - z) / (3 * c * c)
            assert volume == pytest.approx(kept, rel=0.02)


# ---------------------------------------------------------------------------------------------- collisions


def test_the_robot_would_collide_with_an_object():
    """A free probe body (standing in for the robot) overlapping the small box touches it; one beside it does not."""

    def add_probes(root: mjcf.RootElement) -> None:
        for name, x in (("probe_hit", 0.25), ("probe_clear", 1.0)):
            body = root.worldbody.add("body", name=name, pos=[x, 0.0, 0.2])
            body.add("freejoint")
            body.add("geom", name=name, type="box", size=[0.12, 0.12, 0.12])

    world = World.build(_bare_config(cameras=()),
                        edit=[add_objects([ObjectPlacement("crate", "box_small", 0.0, 0.0)]), add_probes])
    model, data = world.model, world.data
    carton = model.geom(geom_name("crate", "carton")).id
    pairs = {tuple(sorted((int(c.geom1), int(c.geom2)))) for c in data.contact[:data.ncon]}
    assert tuple(sorted((carton, model.geom("probe_hit").id))) in pairs
    assert not any(model.geom("probe_clear").id in pair for pair in pairs)


# ---------------------------------------------------------------------------------------------- fingerprints


def test_signature_is_deterministic_and_the_hash_follows_geometry():
    assert kind_signature("chair") == kind_signature("chair")
    assert "object.chair.backrest" in kind_signature("chair")
    kinds = ("box_small", "chair", "penguin")
    reference = object_set_hash(kinds)
    assert re.fullmatch(r"[0-9a-f]{64}", reference)
    assert object_set_hash(list(kinds)) == reference
    assert object_set_hash(kinds, catalogue=dict(OBJECT_KINDS)) == reference  # same geometry, another mapping
    assert object_set_hash(kinds[::-1]) != reference  # in order: the database's state indices follow it

    def resized(kind: str, grow_m: float) -> dict:
        original = OBJECT_KINDS[kind]

        def builder() -> tuple[Part, ...]:
            parts = original.builder()
            return (dataclasses.replace(parts[0], size_m=tuple(v + grow_m for v in parts[0].size_m)), *parts[1:])

        return {**OBJECT_KINDS, kind: dataclasses.replace(original, builder=builder)}

    assert object_set_hash(kinds, catalogue=resized("box_small", 0.001)) != reference  # 1 mm changes it
    assert object_set_hash(kinds, catalogue=resized("box_small", 0.0)) == reference
    assert object_set_hash(kinds, catalogue=resized("monitor", 0.05)) == reference  # a kind not in the set
    with pytest.raises(ValueError, match="'sofa'"):
        kind_signature("sofa")


# ---------------------------------------------------------------------------------------------- names and errors


def test_unknown_kind_and_duplicate_instance_are_refused():
    with pytest.raises(ValueError, match="'sofa'"):
        add_objects([ObjectPlacement("a", "sofa", 0.0, 0.0)])
    with pytest.raises(ValueError, match="'twin'"):
        add_objects([ObjectPlacement("twin", "chair", 0.0, 0.0), ObjectPlacement("twin", "fan", 5.0, 0.0)])
    for bad in ("chair.1", "chair/1", "", "chair 1"):
        with pytest.raises(ValueError, match="instance name"):
            ObjectPlacement(bad, "chair", 0.0, 0.0)
    with pytest.raises(ValueError, match="finite"):
        ObjectPlacement("a", "chair", math.nan, 0.0)


def test_object_of_body_round_trips(world):
    model = world.model
    found = {object_of_body(model.body(b).name) for b in range(model.nbody)} - {None}
    assert found == {p.instance for p in _placements()}
    for p in _placements():
        assert object_of_body(body_name(p.instance)) == p.instance
    for other in ("world", "floor", "object", "object.chair.seat", "person.alice.body", "patrolbot/base", "objects.a"):
        assert object_of_body(other) is None, other


# ---------------------------------------------------------------------------------------------- rendering


def test_segmentation_sees_each_object_as_static_geometry():
    """A 64 x 48 world camera 1.5 m or more in front of each object (looking back along its -x), all in one
    tiled render: the object's geoms cover the view's middle and count as static scene geometry."""
    try:
        render._create_gl_context(8, 8).free()
    except RenderBackendError as err:
        pytest.skip(f"no offscreen OpenGL here: {err}")
    cameras = []
    for kind, (x, y) in zip(KINDS, GRID_XY_M):
        height = OBJECT_KINDS[kind].height_m
        distance = max(CIRCLE_RADIUS_M, 1.2 * height)  # the whole object in the 50 deg vertical field of view
        cameras.append(CameraSpec(f"look_{kind}", 64, 48, fovy_deg=50.0, rate_hz=1.0, mount="world",
                                  pos_m=(x + distance, y, 0.5 * height), yaw_deg=180.0))
    world = World.build(_bare_config(cameras=tuple(cameras)),
                        edit=[add_objects([ObjectPlacement(k, k, x, y) for k, (x, y) in zip(KINDS, GRID_XY_M)])])
    requests = [ViewRequest(world.names.cameras[c.name], 64, 48, segmentation=True) for c in cameras]
    classes = GeomClasses(world.model, None)
    with TiledRenderer(world.model, requests) as renderer:
        views = renderer.render(world.data)
    for kind, spec in zip(KINDS, cameras):
        seg = views[world.names.cameras[spec.name]].segmentation
        mask = np.isin(seg, object_geoms(world.model, kind))
        assert mask.sum() >= 30, f"{kind}: only {mask.sum()} pixels"
        _, cols = np.nonzero(mask)
        assert abs(cols.mean() + 0.5 - 32.0) < 6.0, f"{kind}: not in the middle of the view ({cols.mean():.1f})"
        assert classes.static_mask(seg)[mask].all(), kind


# ---------------------------------------------------------------------------------------------- the room


def _room_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(SCENES_DIR / "object_room.xml"))


def test_object_room_follows_the_scene_contract():
    model = _room_model()
    assert model.ntex > 0
    root = mjcf.from_path(str(SCENES_DIR / "object_room.xml"))
    assert root.model == "object_room" and all(t.file is not None for t in root.find_all("texture"))
    assert mjcf.Physics.from_mjcf_model(root).model.ngeom == model.ngeom
    floor = model.geom("floor")
    assert floor.type[0] == _G.mjGEOM_PLANE and floor.pos[2] == 0.0
    np.testing.assert_allclose(floor.size[:2], ROOM_HALF_M)  # exactly the room's inside
    assert 2 <= model.nlight <= 3
    for i in range(model.nlight):
        assert model.light_type[i] == mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
        assert model.light_dir[i, 2] < -0.5 and np.linalg.norm(model.light_dir[i, :2]) > 0.1
    assert [model.site(i).name for i in range(model.nsite)] == ["spawn"]
    assert model.site_group[0] == 5 and model.site_rgba[0, 3] == 0.0
    for g in range(model.ngeom):  # nothing but the floor and the walls: static, collidable, group 0
        assert model.geom_bodyid[g] == 0 and model.geom_group[g] == 0, model.geom(g).name
        assert model.geom_contype[g] == 1 and model.geom_conaffinity[g] == 1, model.geom(g).name
        assert g == floor.id or model.geom_type[g] == _G.mjGEOM_BOX
    readme = (SCENES_DIR / "README.md").read_text()
    assert f"| `object_room.xml` | 003 | {model.ngeom} |" in readme


def test_object_room_walls_close_the_room_and_leave_the_layout_room():
    model = _room_model()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    walls = [g for g in range(model.ngeom) if model.geom_type[g] == _G.mjGEOM_BOX]
    hx, hy = ROOM_HALF_M
    # The inner wall faces are the room's bounds: no wall reaches inside, every wall touches the boundary.
    axes = np.vstack([np.eye(3), -np.eye(3)])
    for g in walls:
        x_hi, y_hi, z_hi, x_lo, y_lo, z_lo = support_m(model, data, g, axes) * [1, 1, 1, -1, -1, -1]
        assert (x_hi <= -hx + 1e-6 or x_lo >= hx - 1e-6 or y_hi <= -hy + 1e-6 or y_lo >= hy - 1e-6), \
            model.geom(g).name
        assert min(abs(x_hi + hx), abs(x_lo - hx), abs(y_hi + hy), abs(y_lo - hy)) < 1e-6, model.geom(g).name
        assert z_lo == pytest.approx(0.0, abs=1e-9) and z_hi >= 2.0, model.geom(g).name
    # Closed: every point 5 cm outside the boundary, corners included, is inside some wall.
    ring = [(x, s * (hy + 0.05)) for x in np.arange(-hx - 0.05, hx + 0.06, 0.05) for s in (-1, 1)]
    ring += [(s * (hx + 0.05), y) for y in np.arange(-hy - 0.05, hy + 0.06, 0.05) for s in (-1, 1)]
    points = np.array([(x, y, 1.0) for x, y in ring])
    covered = np.zeros(len(points), bool)
    for g in walls:
        local = (points - data.geom_xpos[g]) @ data.geom_xmat[g].reshape(3, 3)
        covered |= np.all(np.abs(local) <= model.geom_size[g], axis=1)
    assert covered.all(), points[~covered][:5].round(2)
    # The grid of paper 003's experiments fits: circles 1.5 m round, lanes between them and along the walls.
    for x, y in GRID_XY_M:
        assert hx - abs(x) - CIRCLE_RADIUS_M >= LANE_M and hy - abs(y) - CIRCLE_RADIUS_M >= LANE_M
    spacing = min(math.dist(a, b) for a in GRID_XY_M for b in GRID_XY_M if a != b)
    assert spacing - 2 * CIRCLE_RADIUS_M >= LANE_M
    # The robot starts in a corner area, outside every circle and clear of the walls, facing into the room.
    spawn = model.site("spawn")
    sx, sy = spawn.pos[:2]
    assert abs(sx) > hx - 2.0 and abs(sy) > hy - 2.0
    assert hx - abs(sx) >= 0.75 and hy - abs(sy) >= 0.75
    assert min(math.dist((sx, sy), c) for c in GRID_XY_M) - CIRCLE_RADIUS_M >= 1.0
    yaw = 2.0 * math.atan2(spawn.quat[3], spawn.quat[0])
    assert abs(math.remainder(yaw - math.atan2(-sy, -sx), math.tau)) < math.radians(5.0)

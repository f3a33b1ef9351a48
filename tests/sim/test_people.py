"""People actors: geometry of the figure, timing of scripted motion, lens covering seen through segmentation,
carrying free bodies, sitting and lying on a bench, getting up, ids for ground truth, determinism and validation.
(The Activity labels and the people's ground truth: tests/sim/test_people_truth.py.)"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from rigbench.sim.ground_truth import GeomClasses
from rigbench.sim.people import (Clothing, CoverLens, Fall, GetUp, LieDown, Loiter, People, PeopleError, PersonConfig,
                                 Pick, Place, RaiseHand, Stand, Turn, WaitUntil, Walk, attach_people, body_name)
from rigbench.sim.cameras import CameraSpec
from rigbench.sim.conventions import T_world_cvcamera
from rigbench.sim.rig import RigConfig
from rigbench.sim.world import World, WorldConfig

FRONT = "patrolbot/rig/front/left"
OTHER_UNITS = ("patrolbot/rig/back/left", "patrolbot/rig/left/left", "patrolbot/rig/right/left")


def _world(configs, **kw) -> World:
    config = WorldConfig(**{"scene": "lab", "robot": None, "rig": None, **kw})
    return World.build(config, edit=[attach_people(configs)])


def _robot_world(configs) -> World:
    return _world(configs, robot="patrolbot", rig=RigConfig())


def _run(world: World, people: People, until_s: float, every=None) -> None:
    """Physics steps with people.update before each, calling every(t) after each step."""
    while world.time_s < until_s - 1e-9:
        people.update(world.time_s)
        world.step()
        if every is not None:
            every(world.time_s)


def _geoms_of(model: mujoco.MjModel, person: str, part: str) -> list[int]:
    bid = model.body(body_name(person, part)).id
    return [g for g in range(model.ngeom) if model.geom_bodyid[g] == bid]


def _lowest_z(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> float:
    R = data.geom_xmat[g].reshape(3, 3)
    size = model.geom_size[g]
    t = model.geom_type[g]
    if t == mujoco.mjtGeom.mjGEOM_BOX:
        return float(data.geom_xpos[g, 2] - np.abs(R[2]) @ size)
    if t == mujoco.mjtGeom.mjGEOM_CAPSULE:
        return float(data.geom_xpos[g, 2] - size[0] - size[1] * abs(R[2, 2]))
    if t == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
        return float(data.geom_xpos[g, 2] - np.linalg.norm(R[2] * size[:3]))
    return float(data.geom_xpos[g, 2] - model.geom_rbound[g])


def _leg_pitch_deg(data: mujoco.MjData, model: mujoco.MjModel, person: str, side: str) -> float:
    """Forward swing of a leg: angle of its axis (body -z) from the vertical, signed by the person's +x."""
    bid = model.body(body_name(person, f"{side}_leg")).id
    axis = -data.xmat[bid].reshape(3, 3)[:, 2]
    return math.degrees(math.atan2(axis[0], -axis[2]))


def _segmentation(model: mujoco.MjModel, data: mujoco.MjData, cameras) -> dict[str, np.ndarray]:
    mujoco.mj_forward(model, data)
    renderer = mujoco.Renderer(model, 48, 64)
    try:
        renderer.enable_segmentation_rendering()
        out = {}
        for cam in cameras:
            renderer.update_scene(data, camera=cam)
            seg = renderer.render()
            ids = seg[..., 0].copy()
            ids[seg[..., 1] != mujoco.mjtObj.mjOBJ_GEOM] = -1
            out[cam] = ids
        return out
    finally:
        renderer.close()


def test_walk_arrives_on_time_and_feet_stay_on_the_floor() -> None:
    cfg = PersonConfig("alice", start_xy_m=(-1.0, 0.5), actions=(Walk(to_xy_m=(1.0, 0.5), speed_m_s=1.0), Stand(1.0)))
    world = _world([cfg])
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    feet = _geoms_of(world.model, "alice", "left_leg") + _geoms_of(world.model, "alice", "right_leg")
    arrival, lowest = [], []

    def check(t_s: float) -> None:
        s = people.state("alice")
        if s.action != "walking" and not arrival:
            arrival.append((t_s, s.xy_m))
        low = [_lowest_z(world.model, world.data, g) for g in feet]
        lowest.append(min(low))

    _run(world, people, 2.5, check)
    t_arrive, xy = arrival[0]
    assert t_arrive == pytest.approx(2.0, abs=0.01)
    assert np.hypot(xy[0] - 1.0, xy[1] - 0.5) < 0.02
    # The lower foot touches the floor at every tick: no floating, no sinking.
    assert min(lowest) > -0.01 and max(lowest) < 0.01


def test_figure_is_about_1_75_m_tall_with_a_human_shoulder_width() -> None:
    cfgs = [PersonConfig("alice", start_xy_m=(0.0, 0.0)), PersonConfig("bob", start_xy_m=(1.0, 0.0), height_m=1.6)]
    world = _world(cfgs)
    People(world.model, world.data, cfgs, np.random.default_rng(0))
    mujoco.mj_forward(world.model, world.data)
    m, d = world.model, world.data
    for name, height in (("alice", 1.75), ("bob", 1.6)):
        head = m.geom(f"{body_name(name, 'body')}.head").id
        assert d.geom_xpos[head, 2] + m.geom_size[head, 2] == pytest.approx(height, abs=0.01)
        feet = [g for part in ("left_leg", "right_leg") for g in _geoms_of(m, name, part)]
        assert min(_lowest_z(m, d, g) for g in feet) == pytest.approx(0.0, abs=0.005)
    arms = [d.xpos[m.body(body_name("alice", side)).id, 1] for side in ("left_arm", "right_arm")]
    across_m = abs(arms[0] - arms[1]) + 2 * m.geom(f"{body_name('alice', 'left_arm')}.arm").size[0]
    assert 0.40 < across_m < 0.52


def test_legs_swing_while_walking_and_are_still_while_standing() -> None:
    cfg = PersonConfig("alice", start_xy_m=(-1.0, 0.0), actions=(Walk(to_xy_m=(1.0, 0.0), speed_m_s=1.2), Stand(2.0)))
    world = _world([cfg])
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    walking, standing = [], []

    def record(t_s: float) -> None:
        pitch = _leg_pitch_deg(world.data, world.model, "alice", "left")
        if 0.5 < t_s < 1.6:
            walking.append(pitch)
        elif t_s > 2.4:  # 0.7 s after arriving: the gait has died away
            standing.append(pitch)

    _run(world, people, 3.5, record)
    assert max(walking) > 15 and min(walking) < -15  # about +-23 deg for 0.7 m steps
    assert np.ptp(standing) < 1e-6 and abs(standing[0]) < 1e-6
    # Walking takes about one step per 0.7 m: the leg crosses the vertical about twice per 1.4 m.
    crossings = np.count_nonzero(np.diff(np.sign(walking)) != 0)
    assert 2 <= crossings <= 4  # 1.1 s at 1.2 m/s is 1.3 m, nearly two steps


def test_walk_to_camera_ends_in_front_of_its_lens() -> None:
    cfg = PersonConfig("alice", start_xy_m=(1.77, 1.77), start_yaw_deg=-90.0,
                       actions=(Walk(to_camera=FRONT, distance_m=0.6), Turn(face_camera=FRONT)))
    world = _robot_world([cfg])
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    _run(world, people, 4.0)
    assert people.done("alice")
    cid = world.model.camera(FRONT).id
    T = T_world_cvcamera(world.data.cam_xpos[cid], world.data.cam_xmat[cid])
    s = people.state("alice")
    p_cam = np.linalg.inv(T) @ np.array([s.xy_m[0], s.xy_m[1], T[2, 3], 1.0])
    assert p_cam[2] == pytest.approx(0.6, abs=0.02) and abs(p_cam[0]) < 0.02  # on the optical axis, 0.6 m out
    assert abs(math.remainder(s.yaw_rad - math.atan2(T[1, 3] - s.xy_m[1], T[0, 3] - s.xy_m[0]), math.tau)) < 0.01
    seg = _segmentation(world.model, world.data, [FRONT])[FRONT]
    ids = people.person_ids(world.model)[seg.ravel()].reshape(seg.shape)
    ids[seg < 0] = -1
    mask = ids == 0
    assert mask.mean() > 0.3
    assert np.nonzero(mask)[1].mean() + 0.5 == pytest.approx(32.0, abs=3.0)  # centred across the image


def test_cover_lens_fills_that_camera_with_the_palm_and_leaves_the_others() -> None:
    cfg = PersonConfig("alice", start_xy_m=(1.77, 1.77), actions=(
        Walk(to_camera=FRONT, distance_m=0.45), Turn(face_camera=FRONT), CoverLens(FRONT, duration_s=1.0),
        Walk(to_xy_m=(1.77, 1.77))))
    world = _robot_world([cfg])
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    palm = world.model.geom(f"{body_name('alice', 'hand')}.palm").id
    while people.state("alice").action != "covering_lens":
        _run(world, people, world.time_s + 0.01)
    # The palm reaches the lens within reach_s (0.5 s) and stays for duration_s: look in the middle.
    _run(world, people, world.time_s + 1.0)
    assert people.state("alice").action == "covering_lens"
    cams = (FRONT, "patrolbot/rig/front/right") + OTHER_UNITS
    seg = _segmentation(world.model, world.data, cams)
    assert np.mean(seg[FRONT] == palm) > 0.9
    assert np.mean(seg["patrolbot/rig/front/right"] == palm) < 0.05
    ids = people.person_ids(world.model)
    for cam in OTHER_UNITS:
        assert not np.any(ids[seg[cam][seg[cam] >= 0]] == 0), cam
    _run(world, people, world.time_s + 3.0)
    # After the person walked away the lens is clear again.
    seg_after = _segmentation(world.model, world.data, [FRONT])[FRONT]
    assert np.mean(seg_after == palm) == 0.0
    assert people.state("alice").action == "standing" and people.done("alice")


def test_cover_lens_follows_a_moving_camera() -> None:
    cfg = PersonConfig("alice", start_xy_m=(0.55, 0.075), start_yaw_deg=180.0,
                       actions=(CoverLens(FRONT, duration_s=5.0, reach_s=0.2),))
    world = _robot_world([cfg])
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    world.set_wheel_speeds(3.0, 3.0)
    _run(world, people, 1.0)
    mujoco.mj_forward(world.model, world.data)
    cid, hand = world.model.camera(FRONT).id, world.model.body(body_name("alice", "hand")).id
    assert np.linalg.norm(world.data.cam_xpos[cid] - [0.11, 0.075, 0.41]) > 0.05  # the robot did move
    p = world.data.cam_xmat[cid].reshape(3, 3).T @ (world.data.xpos[hand] - world.data.cam_xpos[cid])
    assert p[2] == pytest.approx(-0.04, abs=0.005) and np.hypot(p[0], p[1]) < 0.005  # 3 cm + half the palm, on axis


def test_pick_carries_the_ball_and_place_puts_it_down() -> None:
    cfg = PersonConfig("alice", start_xy_m=(0.05, -0.75), start_yaw_deg=90.0, actions=(
        Pick("ball"), Walk(to_xy_m=(1.0, -1.2), speed_m_s=1.0), Place((1.0, -1.45), height_m=0.06), Stand(1.5)))
    world = _world([cfg], scene="hrc_cell")
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    ball = world.model.body("ball").id
    start = world.data.xpos[ball].copy()
    gaps, path = [], []

    def watch(t_s: float) -> None:
        s = people.state("alice")
        path.append(world.data.xpos[ball].copy())
        if s.action == "walking":
            assert s.carrying == "ball"
            gaps.append(np.hypot(*(world.data.xpos[ball, :2] - s.xy_m)))

    _run(world, people, 4.5, watch)
    assert gaps and max(gaps) < 0.6  # the ball stays at the person's hand while walking
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).max() < 0.01  # picked up and put down without jumps
    assert people.state("alice").carrying is None
    end = world.data.xpos[ball]
    assert np.linalg.norm(end[:2] - start[:2]) > 1.0
    assert end == pytest.approx([1.0, -1.45, 0.06], abs=0.02)  # resting on the floor where it was put
    assert np.linalg.norm(world.data.cvel[ball]) < 0.05


def test_two_people_get_distinct_ids_in_segmentation() -> None:
    cfgs = [PersonConfig("alice", start_xy_m=(1.0, -0.6), shirt_rgba=(0.8, 0.1, 0.1, 1)),
            PersonConfig("bob", start_xy_m=(1.2, 0.6), start_yaw_deg=180.0)]
    overview = CameraSpec("overview", width_px=64, height_px=48, fovy_deg=60.0, rate_hz=10.0, mount="world",
                          pos_m=(-1.5, 0.0, 1.0))
    world = _world(cfgs, cameras=(overview,))
    people = People(world.model, world.data, cfgs, np.random.default_rng(0))
    ids = people.person_ids(world.model)
    assert people.names == ("alice", "bob")
    assert ids.dtype == np.int32 and ids.shape == (world.model.ngeom,)
    assert np.count_nonzero(ids == 0) == np.count_nonzero(ids == 1) == 12
    assert ids[world.model.geom("floor").id] == -1
    classes = GeomClasses(world.model, None)
    assert np.all(classes.cls[ids >= 0] == GeomClasses.DYNAMIC)
    seg = _segmentation(world.model, world.data, ["overview"])["overview"]
    seen = ids[seg[seg >= 0]]
    assert np.count_nonzero(seen == 0) > 20 and np.count_nonzero(seen == 1) > 20
    # Visibility truth groups each person's parts into one actor, with that person's own pixel fraction.
    vis = classes.visibility(seg)
    assert set(vis.actors) == {"person.alice", "person.bob"}
    assert vis.actors["person.alice"] == pytest.approx(np.count_nonzero(seen == 0) / seg.size)
    assert vis.occluder in vis.actors and sum(vis.actors.values()) == pytest.approx(vis.dynamic_fraction)


def _trajectory(seed: int) -> np.ndarray:
    cfgs = [PersonConfig("alice", start_xy_m=(0.0, 0.0), actions=(Loiter(3.0, radius_m=1.0, speed_m_s=0.8),
                                                                  Walk(to_xy_m=(1.0, 1.0), speed_m_s=2.5))),
            PersonConfig("bob", start_xy_m=(-1.0, -1.0), start_s=0.3, actions=(Loiter(3.0, radius_m=0.8),))]
    world = _world(cfgs)
    people = People(world.model, world.data, cfgs, np.random.default_rng(seed))
    out = []
    for k in range(0, 2000, 5):  # 10 ms ticks, kinematics only
        people.update(k * 0.002)
        out.append(np.concatenate([world.data.mocap_pos.ravel(), world.data.mocap_quat.ravel()]))
    return np.array(out)


def test_same_seed_same_motion_and_the_seed_matters() -> None:
    a, b, c = _trajectory(7), _trajectory(7), _trajectory(8)
    np.testing.assert_array_equal(a, b)
    assert np.abs(a - c).max() > 0.1


def test_motion_does_not_depend_on_the_tick_length() -> None:
    cfg = PersonConfig("alice", start_xy_m=(0.0, 0.0), actions=(
        Walk(to_xy_m=(1.3, 0.4)), Turn(yaw_deg=90.0), RaiseHand(0.7), WaitUntil(4.0), Walk(to_xy_m=(0.0, 0.0))))
    finals = []
    for dt in (0.002, 0.05, 0.37):
        world = _world([cfg])
        people = People(world.model, world.data, [cfg], np.random.default_rng(0))
        for t in np.arange(0.0, 4.5, dt):
            people.update(float(t))
        people.update(4.5)
        finals.append(world.data.mocap_pos.copy())
    np.testing.assert_allclose(finals[0], finals[1], atol=1e-9)
    np.testing.assert_allclose(finals[0], finals[2], atol=1e-9)


def test_turn_raise_hand_fall_and_activities() -> None:
    cfg = PersonConfig("alice", start_xy_m=(0.0, 0.0), start_s=0.5, actions=(
        Turn(yaw_deg=90.0, rate_deg_s=90.0), RaiseHand(1.0, side="left"), Walk(to_xy_m=(0.0, 1.0), speed_m_s=2.5),
        Fall(1.0)))
    world = _world([cfg])
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    m, d = world.model, world.data
    seen = {}

    def watch(t_s: float) -> None:
        seen.setdefault(people.state("alice").action, t_s)
        if 2.3 < t_s < 2.5:  # arm fully up after 0.5 s of the raise
            hand = m.geom(f"{body_name('alice', 'left_arm')}.hand").id
            assert d.geom_xpos[hand, 2] > 1.8

    _run(world, people, 4.5, watch)
    assert seen["standing"] == pytest.approx(0.002, abs=1e-6)  # before start_s
    assert seen["turning"] == pytest.approx(0.502, abs=0.003)
    assert seen["raising_hand"] == pytest.approx(1.5, abs=0.003)  # 90 deg at 90 deg/s
    assert seen["running"] == pytest.approx(2.5, abs=0.003)
    assert seen["falling"] == pytest.approx(2.9, abs=0.003)  # 1 m at 2.5 m/s
    assert people.state("alice").action == "fallen" and people.done("alice")
    assert people.state("alice").yaw_rad == pytest.approx(math.pi / 2)
    mine = np.flatnonzero(people.person_ids(m) == 0)
    head = m.geom(f"{body_name('alice', 'body')}.head").id
    assert d.geom_xpos[head, 2] < 0.2  # lying down
    assert min(_lowest_z(m, d, g) for g in mine) > -0.01  # and not through the floor


def test_bad_names_and_sequences_are_rejected() -> None:
    good = PersonConfig("alice", start_xy_m=(0.0, 0.0))
    world = _world([good], scene="hrc_cell")
    with pytest.raises(PeopleError, match="no camera 'nope'"):
        People(world.model, world.data, [PersonConfig("alice", (0.0, 0.0), actions=(Walk(to_camera="nope"),))],
               np.random.default_rng(0))
    with pytest.raises(PeopleError, match="no body 'balloon'.*ball"):
        People(world.model, world.data, [PersonConfig("alice", (0.0, 0.0), actions=(Pick("balloon"),))],
               np.random.default_rng(0))
    with pytest.raises(PeopleError, match="no mocap body 'person.bob.body'"):
        People(world.model, world.data, [PersonConfig("bob", (0.0, 0.0))], np.random.default_rng(0))
    with pytest.raises(PeopleError, match="Place without a Pick"):
        PersonConfig("alice", (0.0, 0.0), actions=(Place((1.0, 0.0), 0.06),))
    with pytest.raises(PeopleError, match="lying down after action 0 .Fall.; only .*GetUp"):
        PersonConfig("alice", (0.0, 0.0), actions=(Fall(), Stand(1.0), Walk(to_xy_m=(1.0, 0.0))))
    with pytest.raises(PeopleError, match="GetUp needs a Fall or a LieDown"):
        PersonConfig("alice", (0.0, 0.0), actions=(Stand(1.0), GetUp()))
    with pytest.raises(PeopleError, match="no geom 'sofa'"):
        People(world.model, world.data, [PersonConfig("alice", (0.0, 0.0), actions=(LieDown("sofa", 1.0),))],
               np.random.default_rng(0))
    with pytest.raises(PeopleError, match="duration_s"):
        Stand(-1.0)
    with pytest.raises(PeopleError, match="speed_m_s"):
        Walk(to_xy_m=(1.0, 0.0), speed_m_s=-0.5)
    with pytest.raises(PeopleError, match="exactly one"):
        Walk()
    with pytest.raises(PeopleError, match="unique"):
        attach_people([good, good])
    people = People(world.model, world.data, [good], np.random.default_rng(0))
    people.update(1.0)
    with pytest.raises(PeopleError, match="backwards"):
        people.update(0.5)


def test_cover_lens_needs_the_near_plane_closer_than_the_palm() -> None:
    # Built without attach_people's znear change (the person has no CoverLens at build time).
    built = PersonConfig("alice", start_xy_m=(1.0, 0.0))
    world = _robot_world([built])
    assert world.model.vis.map.znear * world.model.stat.extent > 0.05
    with pytest.raises(PeopleError, match="near clip plane"):
        People(world.model, world.data, [PersonConfig("alice", (1.0, 0.0), actions=(CoverLens(FRONT, 1.0),))],
               np.random.default_rng(0))


# -- clothing: patterns as scenario data ----------------------------------------------------------------------------
_FACING = CameraSpec("facing", width_px=160, height_px=120, fovy_deg=60.0, rate_hz=10.0, mount="world",
                     pos_m=(0.0, 0.0, 1.0))


def _look_at_person(clothing: Clothing | None, name: str = "alice"):
    """(grey image, mask of the person's pixels) of one person standing 1 m in front of a camera, facing it."""
    import cv2

    kw = {} if clothing is None else {"clothing": clothing}
    cfg = PersonConfig(name, start_xy_m=(1.0, 0.0), start_yaw_deg=180.0, **kw)
    world = _world([cfg], cameras=(_FACING,))
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    mujoco.mj_forward(world.model, world.data)
    renderer = mujoco.Renderer(world.model, 120, 160)
    try:
        renderer.update_scene(world.data, camera="facing")
        grey = cv2.cvtColor(renderer.render(), cv2.COLOR_RGB2GRAY)
    finally:
        renderer.close()
    seg = _segmentation(world.model, world.data, ["facing"])["facing"]  # 64 x 48: scaled up to the image
    ids = people.person_ids(world.model)
    person = np.zeros_like(seg, bool)
    person[seg >= 0] = ids[seg[seg >= 0]] == 0
    mask = cv2.resize(person.astype(np.uint8), (160, 120), interpolation=cv2.INTER_NEAREST).astype(bool)
    return grey, mask, world


def _orb_in(grey: np.ndarray, mask: np.ndarray) -> int:
    import cv2

    keypoints = cv2.ORB_create(nfeatures=2000, edgeThreshold=8, patchSize=15).detect(grey, None)
    return sum(bool(mask[int(k.pt[1]), int(k.pt[0])]) for k in keypoints)


def _interior_gradient_energy(grey: np.ndarray, mask: np.ndarray) -> float:
    """Mean squared Sobel gradient inside the person, away from the silhouette (the mask eroded by 4 px)."""
    import cv2

    inner = cv2.erode(mask.astype(np.uint8), np.ones((9, 9), np.uint8)).astype(bool)
    g = grey.astype(np.float32)
    gx, gy = cv2.Sobel(g, cv2.CV_32F, 1, 0), cv2.Sobel(g, cv2.CV_32F, 0, 1)
    return float(np.mean((gx * gx + gy * gy)[inner]))


def test_plain_clothing_adds_nothing_to_the_model_or_the_image() -> None:
    default, mask, world = _look_at_person(None)
    plain, _, plain_world = _look_at_person(Clothing())
    bare = World.build(WorldConfig(scene="lab", robot=None, rig=None, cameras=(_FACING,)))
    assert plain_world.model.ntex == world.model.ntex == bare.model.ntex
    assert plain_world.model.nmat == world.model.nmat == bare.model.nmat
    np.testing.assert_array_equal(default, plain)
    assert mask.mean() > 0.1  # the person is in view


def test_patterned_clothing_is_full_of_corners_where_plain_has_few() -> None:
    plain, mask, _ = _look_at_person(Clothing())
    plain_orb, plain_energy = _orb_in(plain, mask), _interior_gradient_energy(plain, mask)
    for pattern in ("checker", "stripes", "noise"):
        grey, mask_p, _ = _look_at_person(Clothing(pattern, scale_m=0.05))
        np.testing.assert_array_equal(mask_p, mask)  # same place, same silhouette: only the surface differs
        # A plain garment is one shaded colour inside its outline; a pattern puts an edge every 5 cm (8 px at 1 m).
        assert _interior_gradient_energy(grey, mask) > 5.0 * plain_energy + 100.0, pattern
        if pattern != "stripes":  # stripes have edges; corners only where they meet the outline
            assert _orb_in(grey, mask) > 2.0 * plain_orb + 20, pattern


def test_each_person_wears_their_own_textures() -> None:
    noise = Clothing("noise", scale_m=0.05)
    cfgs = [PersonConfig("alice", start_xy_m=(1.0, -0.6), clothing=noise),
            PersonConfig("bob", start_xy_m=(1.2, 0.6), clothing=noise),
            PersonConfig("carol", start_xy_m=(1.4, 0.0))]
    model = _world(cfgs).model
    torso = {n: model.geom(f"{body_name(n, 'body')}.torso").id for n in ("alice", "bob", "carol")}
    mats = {n: int(model.geom_matid[g]) for n, g in torso.items()}
    assert mats["alice"] >= 0 and mats["bob"] >= 0 and mats["alice"] != mats["bob"]
    assert mats["carol"] == -1  # plain: coloured by its rgba as before
    np.testing.assert_allclose(model.geom_rgba[torso["carol"]], cfgs[2].shirt_rgba)

    def texels(n: str) -> np.ndarray:
        tex = int(model.mat_texid[mats[n]][mujoco.mjtTextureRole.mjTEXROLE_RGB])
        adr, size = int(model.tex_adr[tex]), int(model.tex_width[tex] * model.tex_height[tex] * model.tex_nchannel[tex])
        return model.tex_data[adr:adr + size]

    a, b = texels("alice"), texels("bob")
    assert a.shape == b.shape and not np.array_equal(a, b)  # the noise is seeded by the name
    with pytest.raises(PeopleError, match="pattern"):
        Clothing("tartan")  # type: ignore[arg-type]
    with pytest.raises(PeopleError, match="scale_m"):
        Clothing("checker", scale_m=0.0)


def test_scenario_clothing_and_tremble_reach_the_person() -> None:
    from rigbench.scenarios.build import people_configs
    from rigbench.scenarios.spec import PATTERN_RGB, SHIRT_RGB, TROUSERS_RGB, ScenarioSpec
    from rigbench.sim.people.script import PATTERN_RGBA, SHIRT_RGBA, TROUSERS_RGBA

    # The file format repeats the simulator's default colours (so that loading a file needs no simulator).
    assert (SHIRT_RGB, TROUSERS_RGB, PATTERN_RGB) == (SHIRT_RGBA[:3], TROUSERS_RGBA[:3], PATTERN_RGBA[:3])
    spec = ScenarioSpec.model_validate({
        "name": "t", "duration_s": 1.0, "world": {"scene": "lab"},
        "people": {"persons": [
            {"name": "a", "start": [1.0, 0.0],
             "clothing": {"pattern": "checker", "scale_m": 0.04, "shirt_rgb": [0.5, 0.1, 0.1]},
             "actions": [{"do": "cover_lens", "camera": "front", "duration_s": 1.0, "tremble_mm": 2.0}]},
            {"name": "b", "start": [1.0, 1.0]}]}})
    a, b = people_configs(spec, 0, {"front/left": FRONT})
    assert a.clothing == Clothing("checker", 0.04, PATTERN_RGBA) and a.shirt_rgba == (0.5, 0.1, 0.1, 1.0)
    assert a.trousers_rgba == TROUSERS_RGBA
    assert a.actions[0] == CoverLens(FRONT, 1.0, tremble_mm=2.0, tremble_hz=8.0)
    assert b == PersonConfig("b", start_xy_m=(1.0, 1.0))  # nothing said: today's plain person


# -- a trembling palm -----------------------------------------------------------------------------------------------
def _palm_in_camera(tremble_mm: float) -> np.ndarray:
    """(N, 3) palm centre in the front camera's frame (MuJoCo's: x right, y up, -z forward) at every physics step
    of one second in the middle of covering."""
    cfg = PersonConfig("alice", start_xy_m=(0.55, 0.075), start_yaw_deg=180.0,
                       actions=(CoverLens(FRONT, duration_s=3.0, reach_s=0.2, tremble_mm=tremble_mm),))
    world = _robot_world([cfg])
    people = People(world.model, world.data, [cfg], np.random.default_rng(3))
    cid, hand = world.model.camera(FRONT).id, world.model.body(body_name("alice", "hand")).id
    _run(world, people, 1.0)
    out = []

    def record(_t: float) -> None:
        mujoco.mj_kinematics(world.model, world.data)
        R = world.data.cam_xmat[cid].reshape(3, 3)
        out.append(R.T @ (world.data.xpos[hand] - world.data.cam_xpos[cid]))

    _run(world, people, 2.0, every=record)
    return np.array(out)


def test_a_trembling_palm_moves_by_its_amplitude_at_its_frequency_and_a_still_one_not_at_all() -> None:
    still = _palm_in_camera(0.0)
    assert np.ptp(still, axis=0).max() < 1e-9
    shaking = _palm_in_camera(2.0)
    for axis in (0, 1):  # image right and up: each peaks at the amplitude
        assert np.abs(shaking[:, axis] - still[0, axis]).max() == pytest.approx(0.002, abs=1e-4)
        # 8 Hz over one second: 16 zero crossings (give or take the ends)
        crossings = np.count_nonzero(np.diff(np.sign(shaking[:, axis] - still[0, axis])) != 0)
        assert 15 <= crossings <= 17
    np.testing.assert_allclose(shaking[:, 2], still[:, 2], atol=1e-9)  # in the lens plane: the distance is kept


# -- benches, falls and getting up ----------------------------------------------------------------------------------
BENCH = "bench_4"  # courtyard 2: seat centre (0, -4.75), along x, 2.0 x 0.5 m, top at 0.45 m


def _lowest_of(model: mujoco.MjModel, data: mujoco.MjData, person: str, parts: tuple[str, ...]) -> float:
    return min(_lowest_z(model, data, g) for part in parts for g in _geoms_of(model, person, part))


def test_lie_down_sits_on_the_seat_then_lies_along_it() -> None:
    cfg = PersonConfig("alice", start_xy_m=(0.0, -2.3), start_yaw_deg=90.0,
                       actions=(LieDown(BENCH, duration_s=3.0, sit_s=1.0, lie_s=1.5),))
    world = _world([cfg], scene="courtyard2")
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    m, d = world.model, world.data
    # 2 m to the point 0.2 m in front of the seat at 1.2 m/s, facing it (south), then a half turn at 90 deg/s.
    t_sit = 2.0 / 1.2 + 2.0
    people.update(t_sit + 1.0 - 1e-6)  # seated, just before lying down begins (1e-9 is the scripts' own tolerance)
    mujoco.mj_kinematics(m, d)
    assert people.state("alice").action == "sitting_down"
    assert _lowest_of(m, d, "alice", ("body",)) == pytest.approx(0.45, abs=1e-3)  # the pelvis on the seat
    assert _lowest_of(m, d, "alice", ("left_leg", "right_leg")) == pytest.approx(0.0, abs=1e-3)  # a foot on the floor
    hands = [m.geom(f"{body_name('alice', 'left_arm')}.hand").id, m.geom(f"{body_name('alice', 'hand')}.palm").id]
    for g in hands:  # resting on the thighs, in front of the seat's edge (y = -4.5), not inside the seat
        assert d.geom_xpos[g, 1] - m.geom_rbound[g] > -4.5 or _lowest_z(m, d, g) > 0.45
    people.update(t_sit + 2.5 + 1.0)  # lying
    mujoco.mj_kinematics(m, d)
    assert people.state("alice").action == "lying"
    assert _lowest_of(m, d, "alice", ("body",)) == pytest.approx(0.45, abs=1e-3)  # on their back on the seat
    assert _lowest_of(m, d, "alice", ("left_leg", "right_leg", "left_arm", "right_arm")) > 0.45 - 1e-3
    head = m.geom(f"{body_name('alice', 'body')}.head").id
    # The head towards the seat's -x end (the feet towards its +x): the hips 0.025 m off the middle, the head's
    # centre 0.735 m beyond them, at the hips' height (0.11 m above the seat: the torso's half depth).
    np.testing.assert_allclose(d.geom_xpos[head], (-0.025 - 0.735, -4.75, 0.45 + 0.11 + 0.01), atol=1e-3)
    mine = np.flatnonzero(people.person_ids(m) == 0)
    xs = np.concatenate([[d.geom_xpos[g, 0] - m.geom_rbound[g], d.geom_xpos[g, 0] + m.geom_rbound[g]] for g in mine])
    assert xs.min() > -1.1 and xs.max() < 1.1  # the whole body within the 2 m bench (bounding spheres: 0.1 m slack)


def test_get_up_from_a_bench_and_from_the_floor_stands_the_person_up() -> None:
    cfgs = [PersonConfig("alice", start_xy_m=(0.0, -2.3), start_yaw_deg=90.0,
                         actions=(LieDown(BENCH, duration_s=1.0), GetUp(2.0))),
            PersonConfig("bob", start_xy_m=(3.0, -2.0), actions=(Fall(1.0), Stand(2.0), GetUp(2.0)))]
    world = _world(cfgs, scene="courtyard2")
    people = People(world.model, world.data, cfgs, np.random.default_rng(0))
    people.update(10.0)
    mujoco.mj_kinematics(world.model, world.data)
    m, d = world.model, world.data
    for name in ("alice", "bob"):
        head = m.geom(f"{body_name(name, 'body')}.head").id
        assert d.geom_xpos[head, 2] + m.geom_size[head, 2] == pytest.approx(1.75, abs=0.01), name
        assert _lowest_of(m, d, name, ("left_leg", "right_leg")) == pytest.approx(0.0, abs=1e-3)
        assert people.done(name) and people.state(name).action == "standing"
    assert people.state("alice").xy_m == pytest.approx((0.0, -4.3), abs=1e-9)  # in front of the bench
    assert people.state("bob").xy_m == pytest.approx((3.0, -2.0), abs=1e-9)  # where they fell


def test_posture_changes_do_not_depend_on_the_tick_length() -> None:
    cfg = PersonConfig("alice", start_xy_m=(2.0, -2.0), actions=(
        LieDown(BENCH, duration_s=1.3), Stand(0.4), GetUp(1.7), Walk(to_xy_m=(2.0, -2.5), speed_m_s=2.5), Fall(0.8),
        WaitUntil(12.0), GetUp(), Walk(to_xy_m=(3.0, -3.0), speed_m_s=5.0)))
    finals = []
    for dt in (0.002, 0.05, 0.37):
        world = _world([cfg], scene="courtyard2")
        people = People(world.model, world.data, [cfg], np.random.default_rng(0))
        for t in np.arange(0.0, 16.0, dt):
            people.update(float(t))
        people.update(16.0)
        assert people.done("alice")
        finals.append(world.data.mocap_pos.copy())
    np.testing.assert_allclose(finals[0], finals[1], atol=1e-9)
    np.testing.assert_allclose(finals[0], finals[2], atol=1e-9)


def test_bad_benches_are_rejected() -> None:
    world = _world([PersonConfig("alice", start_xy_m=(0.0, 0.0))], scene="courtyard2")
    for bench, message in (("floor", "not a static box"), ("lamp_1_head", "too high"),
                           ("seating_area", "too low"), ("bench_9", r"no geom 'bench_9'.*bench_1")):
        with pytest.raises(PeopleError, match=message):
            People(world.model, world.data, [PersonConfig("alice", (0.0, 0.0), actions=(LieDown(bench, 1.0),))],
                   np.random.default_rng(0))
    with pytest.raises(PeopleError, match="Place it before lying down"):
        PersonConfig("alice", (0.0, 0.0), actions=(Pick("ball"), LieDown(BENCH, 1.0)))
    with pytest.raises(PeopleError, match="LieDown.sit_s"):
        LieDown(BENCH, 1.0, sit_s=0.0)
    with pytest.raises(PeopleError, match="loiter_s"):
        People(world.model, world.data, [PersonConfig("alice", (0.0, 0.0))], np.random.default_rng(0), loiter_s=-1.0)

"""People's ground truth: the Activity label per tick (sim/people/activity.py), the position and velocity, and per
camera the visible box and visible fraction (sim/ground_truth.py people_truth)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np
import pytest

from rigbench.algorithms.types import WALKING_TOP_SPEED_M_S, Activity
from rigbench.sim.cameras import CameraSpec
from rigbench.sim.conventions import T_world_cvcamera, intrinsics_from_fovy
from rigbench.sim.ground_truth import PersonTruth, Truth, people_truth
from rigbench.sim.people import (Fall, GetUp, LieDown, Loiter, People, PersonConfig, RaiseHand, Stand, Turn, Walk,
                                 attach_people)
from rigbench.sim.render import TiledRenderer, ViewRequest
from rigbench.sim.world import World, WorldConfig

TICK_S = 0.01
W, H = 160, 120
A, S, R, L, F = Activity.WALKING, Activity.STOPPED, Activity.RUNNING, Activity.LOITERING, Activity.FALLEN


def _world(scene: str, configs: Sequence[PersonConfig], cameras: Sequence[CameraSpec] = ()) -> World:
    return World.build(WorldConfig(scene=scene, robot=None, rig=None, cameras=tuple(cameras)),
                       edit=[attach_people(configs)])


def _timeline(scene: str, configs: Sequence[PersonConfig], until_s: float, **kw) -> dict[str, list]:
    """person -> [(t_s, activity, action, state)] at every tick (kinematics only: nothing rendered)."""
    world = _world(scene, configs)
    people = People(world.model, world.data, configs, np.random.default_rng(0), **kw)
    out: dict[str, list] = {c.name: [] for c in configs}
    for k in range(round(until_s / TICK_S) + 1):
        people.update(k * TICK_S)
        for s in people.states():
            out[s.name].append((k * TICK_S, s.activity, s.action, s))
    return out


def _segments(timeline: list) -> list[tuple[Activity, float]]:
    """[(activity, first tick time)] of each run of equal labels."""
    out = []
    for t, activity, _, _ in timeline:
        if not out or out[-1][0] != activity:
            out.append((activity, t))
    return out


def _assert_segments(timeline: list, expected: list[tuple[Activity, float]]) -> None:
    got = _segments(timeline)
    assert [a for a, _ in got] == [a for a, _ in expected], got
    for (a, t), (_, t_exp) in zip(got, expected):
        # A label changes at the first tick at or after the scripted instant.
        assert t_exp - 1e-9 <= t <= t_exp + TICK_S + 1e-9, (a, t, t_exp)


def test_walking_running_and_cycling_follow_the_top_walking_speed() -> None:
    legs = [(1.2, 6.0), (WALKING_TOP_SPEED_M_S, 4.5), (3.0, 6.0), (5.0, 10.0)]  # (speed m/s, length m) along +x
    x, actions, times = -9.0, [], [0.0]
    for speed, length in legs:
        x += length
        actions.append(Walk(to_xy_m=(x, -6.0), speed_m_s=speed))
        times.append(times[-1] + length / speed)
    cfg = PersonConfig("ann", start_xy_m=(-9.0, -6.0), actions=(*actions, Stand(1.0)))
    tl = _timeline("courtyard2", [cfg], times[-1] + 0.5)["ann"]
    # 2.25 m/s exactly is still walking (paper 002: the top walking speed); 3 m/s runs; 5 m/s (a cyclist) too.
    _assert_segments(tl, [(A, 0.0), (R, times[2]), (S, times[4])])
    assert [a for _, a, act, _ in tl if act == "running"].count(A) > 0  # the gait runs from 2 m/s, the label not
    # The cyclist arrives when 10 m at 5 m/s says, at the walking speed of 5 m/s.
    s_mid = next(s for t, _, _, s in tl if t >= times[3] + 1.0)
    assert s_mid.velocity_xy_m_s == pytest.approx((5.0, 0.0), abs=1e-9) and s_mid.speed_m_s == 5.0
    arrive = next(t for t, _, act, _ in tl if t > times[3] and act == "standing")
    assert arrive == pytest.approx(times[4], abs=TICK_S + 1e-9)


def test_loiter_and_stops() -> None:
    cfg = PersonConfig("bea", start_xy_m=(5.0, -6.0), start_s=1.0, actions=(
        Loiter(4.0, radius_m=1.5), Stand(1.0), Turn(yaw_deg=90.0), RaiseHand(1.0), Walk(to_xy_m=(6.0, -6.0))))
    tl = _timeline("courtyard2", [cfg], 9.0, loiter_s=2.5)["bea"]
    segs = _segments(tl)
    # before start_s: stopped; the loiter's wander is walking until it has lasted loiter_s (2.5 s), then loitering;
    # stand (1 s, shorter than loiter_s), turn and raise: stopped
    assert [a for a, _ in segs] == [S, A, L, S, A, S]
    assert segs[1][1] == pytest.approx(1.0, abs=TICK_S) and segs[2][1] == pytest.approx(3.5, abs=TICK_S)
    assert segs[3][1] == pytest.approx(5.0, abs=TICK_S)
    assert any(s.speed_m_s > 0 for _, a, _, s in tl if a == L) and any(s.speed_m_s == 0 for _, a, _, s in tl if a == L)


def test_standing_longer_than_the_loitering_time_is_loitering() -> None:
    cfg = PersonConfig("dee", start_xy_m=(5.0, -6.0), actions=(Stand(6.0), Walk(to_xy_m=(6.0, -6.0))))
    segs = _segments(_timeline("courtyard2", [cfg], 8.0, loiter_s=4.0)["dee"])
    assert [a for a, _ in segs] == [S, L, A, S]
    assert segs[1][1] == pytest.approx(4.0, abs=TICK_S) and segs[2][1] == pytest.approx(6.0, abs=TICK_S)


def test_fall_lie_get_up_and_walk_on() -> None:
    """Paper 002, courtyard 1 sequence 1: pedestrian #2 falls, lies there, gets up and walks on."""
    cfg = PersonConfig("cal", start_xy_m=(0.0, -2.0), start_yaw_deg=90.0, actions=(
        Walk(to_xy_m=(0.0, 0.0)), Fall(1.0), Stand(9.4), GetUp(2.0), Walk(to_xy_m=(3.0, 0.0))))
    tl = _timeline("courtyard1", [cfg], 20.0)["cal"]
    t_fall = 2.0 / 1.2
    # Fallen from the fall's start, through the 9.4 s lying and the first half of getting up (body > 45 deg down).
    _assert_segments(tl, [(A, 0.0), (F, t_fall), (S, t_fall + 1.0 + 9.4 + 1.0), (A, t_fall + 12.4), (S, t_fall + 14.9)])
    lying = next(s for t, _, _, s in tl if t >= t_fall + 5.0)
    assert lying.action == "fallen"
    # The person's position is the middle of the body: the hips, 0.9 m behind the feet (they fell backwards).
    assert lying.xy_m == pytest.approx((0.0, 0.0), abs=1e-9)
    assert lying.hip_xy_m == pytest.approx((0.0, -0.9), abs=1e-6) and lying.velocity_xy_m_s == (0.0, 0.0)
    up = next(s for t, _, _, s in tl if t >= t_fall + 12.4)  # the first tick of the walk on
    assert up.hip_xy_m[1] == pytest.approx(0.0, abs=1e-9) and 0.0 <= up.hip_xy_m[0] <= 1.2 * TICK_S  # upright again


def test_lying_on_a_bench_is_stopped_then_loitering() -> None:
    """Paper 002, courtyard 2 sequence 6: a pedestrian walks to a bench and lies down; the system "classified the
    pedestrian as loitering once he or she had remained on the bench for an extended period"."""
    loiter_s = 6.0
    cfg = PersonConfig("dan", start_xy_m=(0.0, -2.0), start_yaw_deg=-90.0, actions=(
        LieDown("bench_4", duration_s=8.0, sit_s=1.0, lie_s=1.5), Stand(2.0), GetUp(2.0), Walk(to_xy_m=(2.0, -3.0))))
    tl = _timeline("courtyard2", [cfg], 22.0, loiter_s=loiter_s)["dan"]
    # bench_4: seat centre (0, -4.75), 0.5 m deep; the person comes from the north, stands 0.2 m off its edge at
    # y = -4.3, already facing south, and turns their back to it (180 deg at 90 deg/s).
    t_arrive = 2.3 / 1.2
    t_sit = t_arrive + 2.0
    t_up = t_sit + 1.0 + 1.5 + 8.0 + 2.0
    t_end = t_up + 2.0 + math.hypot(2.0, 1.3) / 1.2
    _assert_segments(tl, [(A, 0.0), (S, t_arrive), (L, t_sit + loiter_s), (S, t_up), (A, t_up + 2.0), (S, t_end)])
    actions = [act for _, _, act, _ in tl]
    assert actions.index("sitting_down") < actions.index("lying_down") < actions.index("lying") < actions.index(
        "getting_up")
    lying = next(s for t, _, _, s in tl if t >= t_sit + 4.0)
    assert lying.hip_xy_m == pytest.approx((-0.025, -4.75), abs=1e-6)  # body centred on the seat, lengthwise
    stood = next(s for t, _, _, s in tl if t >= t_up + 2.0)  # the first tick of the walk on (up to 10 ms into it)
    assert stood.xy_m == pytest.approx((0.0, -4.3), abs=1.2 * TICK_S)  # back on their feet in front of the bench
    assert math.remainder(stood.yaw_rad - math.pi / 2, math.tau) == pytest.approx(0.0, abs=0.07)  # their back to it


def test_velocity_is_that_of_the_hips_on_the_floor() -> None:
    cfg = PersonConfig("eve", start_xy_m=(-5.0, -6.0), actions=(
        Walk(to_xy_m=(-5.0 + 3.0 * math.cos(0.5), -6.0 + 3.0 * math.sin(0.5)), speed_m_s=1.4), Stand(1.0)))
    tl = _timeline("courtyard1", [cfg], 3.5)["eve"]
    for t, _, _, s in tl:
        if 0.05 < t < 2.1:
            assert s.velocity_xy_m_s == pytest.approx((1.4 * math.cos(0.5), 1.4 * math.sin(0.5)), abs=1e-9)
            assert s.hip_xy_m == pytest.approx(s.xy_m, abs=1e-12)  # upright: the hips above the frame origin
        elif t > 2.2:
            assert s.velocity_xy_m_s == (0.0, 0.0)


# -- views ------------------------------------------------------------------------------------------------------------
def _scene_cameras(n: int = 3) -> tuple[CameraSpec, ...]:
    return tuple(CameraSpec(f"cam_{k}", W, H, 50.0, 30.0, kind="rgb", mount="scene") for k in range(1, n + 1))


def _render_truth(world: World, people: People, cams: Sequence[str],
                  renderer: TiledRenderer | None = None) -> tuple[dict, dict[str, PersonTruth]]:
    mujoco.mj_kinematics(world.model, world.data)
    if renderer is None:
        with TiledRenderer(world.model, [ViewRequest(c, W, H, segmentation=True) for c in cams]) as own:
            views = own.render(world.data)
    else:
        views = renderer.render(world.data)
    seg = {c: views[c].segmentation for c in cams}
    return seg, people_truth(world.model, world.data, people, seg, {c: c for c in cams})


def _project(world: World, cam: str, p_world: Sequence[float]) -> np.ndarray:
    cid = world.model.camera(cam).id
    T = T_world_cvcamera(world.data.cam_xpos[cid], world.data.cam_xmat[cid])
    p = np.linalg.inv(T) @ np.append(p_world, 1.0)
    K = intrinsics_from_fovy(float(world.model.cam_fovy[cid]), width_px=W, height_px=H).K
    return (K @ p[:3])[:2] / p[2]


def test_a_walkers_box_holds_them_and_an_unoccluded_walker_is_fully_visible() -> None:
    # Courtyard 1, open paving south-west of the crossing: no path, lawn, marker or bench under or in front of them.
    cfg = PersonConfig("fay", start_xy_m=(-2.5, -2.0), start_yaw_deg=-90.0,
                       actions=(Walk(to_xy_m=(-2.5, -3.6), speed_m_s=1.2),))
    cams = ("cam_1", "cam_2", "cam_3")
    world = _world("courtyard1", [cfg], _scene_cameras())
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    ids = people.person_ids(world.model)
    full_views = 0
    for t in (0.3, 0.7, 1.1):
        people.update(t)
        seg, truth = _render_truth(world, people, cams)
        fay = truth["fay"]
        assert fay.activity == A and fay.xy_m == pytest.approx((-2.5, -2.0 - 1.2 * t), abs=1e-9)
        for cam in cams:
            view = fay.views[cam]
            mine = np.zeros(seg[cam].shape, bool)
            mine[seg[cam] >= 0] = ids[seg[cam][seg[cam] >= 0]] == 0
            rows, cols = np.nonzero(mine)
            assert view.visible_px == rows.size > 10
            x, y, w, h = view.bbox_xywh_px
            assert (x, y, x + w - 1, y + h - 1) == (cols.min(), rows.min(), cols.max(), rows.max())
            # The head's top and the point between the feet project inside the box (1 px: rasterisation).
            for p in ((*fay.xy_m, 1.75), (*fay.xy_m, 0.0)):
                u, v = _project(world, cam, p)
                assert x - 1 <= u <= x + w + 1 and y - 1 <= v <= y + h + 1, (cam, p, (u, v), view.bbox_xywh_px)
            fx, fy, fw, fh = view.full_bbox_xywh_px
            assert fx - 1 <= x and fy - 1 <= y and x + w <= fx + fw + 1 and y + h <= fy + fh + 1  # within the full box
            if 0 <= fx and 0 <= fy and fx + fw <= W and fy + fh <= H:
                assert view.visible_fraction == 1.0, (cam, t)  # unoccluded and inside the image: exactly 1
                full_views += 1
    assert full_views >= 6


def _hide(world: World, geoms: Sequence[str]) -> None:
    """Moves static geoms 100 m down (out of every view), for a render without them."""
    for name in geoms:
        world.model.geom_pos[world.model.geom(name).id, 2] -= 100.0


@pytest.mark.parametrize("occluder, camera, person_xy, fraction_range", [
    # A camera 2 m up, 6 m in front of tree 2's trunk (6, -4.2); the person 1 m behind it, a little to the side.
    (("tree_2_trunk", "tree_2_crown"), CameraSpec("probe", W, H, 50.0, 30.0, kind="rgb", mount="world",
                                                  pos_m=(0.0, -4.2, 2.0), pitch_deg=-5.0), (7.0, -4.1), (0.15, 0.9)),
    # A camera 1 m up, 4.4 m south of bench 1 (-4.5, -1.6); the person just behind the bench. A backless bench is a
    # slab on two legs: it hides a band across the shins, some 10 % of the person.
    (("bench_1", "bench_1_leg_0", "bench_1_leg_1"), CameraSpec("probe", W, H, 50.0, 30.0, kind="rgb", mount="world",
                                                              pos_m=(-4.5, -6.0, 1.0), yaw_deg=90.0, pitch_deg=-8.0),
     (-4.5, -1.0), (0.75, 0.97)),
])
def test_visible_fraction_behind_a_tree_or_a_bench_matches_the_pixels(occluder, camera, person_xy,
                                                                       fraction_range) -> None:
    cfg = PersonConfig("gus", start_xy_m=person_xy, start_yaw_deg=180.0)
    world = _world("courtyard1", [cfg], (camera,))
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    people.update(0.0)
    _, truth = _render_truth(world, people, ["probe"])
    hidden = truth["gus"].views["probe"]
    _hide(world, occluder)
    _, clear_truth = _render_truth(world, people, ["probe"])
    clear = clear_truth["gus"].views["probe"]
    assert clear.visible_fraction == 1.0 and clear.visible_px > 100
    assert fraction_range[0] < hidden.visible_fraction < fraction_range[1]
    # Two independent measures of the same thing: rays against exact primitives, and rendered (tessellated) pixels
    # with the occluder there and gone. They agree to the rasterised silhouette's edge (about 1 px around 100 - 300).
    assert hidden.visible_fraction == pytest.approx(hidden.visible_px / clear.visible_px, abs=0.08)


def test_out_of_view_is_zero_and_truth_holds_no_people_unless_asked() -> None:
    cfg = PersonConfig("hal", start_xy_m=(9.0, -7.0))  # in the courtyard's south-east corner, behind cam_1
    world = _world("courtyard1", [cfg], _scene_cameras(1))
    people = People(world.model, world.data, [cfg], np.random.default_rng(0))
    _, truth = _render_truth(world, people, ["cam_1"])
    view = truth["hal"].views["cam_1"]
    assert view.bbox_xywh_px is None and view.visible_px == 0 and view.visible_fraction == 0.0
    assert Truth(0.0, 0, None, None, {}, {}, {}, {}).people == {}


def _truths(seed: int) -> list[dict[str, PersonTruth]]:
    cfgs = [PersonConfig("ivy", start_xy_m=(-2.5, -2.5), actions=(Loiter(3.0, radius_m=1.0, speed_m_s=0.8),)),
            PersonConfig("jon", start_xy_m=(1.0, 3.0), actions=(Walk(to_xy_m=(2.0, 1.0), speed_m_s=3.0),))]
    world = _world("courtyard1", cfgs, _scene_cameras(2))
    people = People(world.model, world.data, cfgs, np.random.default_rng(seed))
    out = []
    with TiledRenderer(world.model, [ViewRequest(c, W, H, segmentation=True) for c in ("cam_1", "cam_2")]) as r:
        for t in (0.5, 1.5, 2.5):
            people.update(t)
            out.append(_render_truth(world, people, ["cam_1", "cam_2"], r)[1])
    return out


def test_same_seed_same_truth() -> None:
    a, b, c = _truths(3), _truths(3), _truths(4)

    def flat(truths):
        return [(p.name, p.xy_m, p.velocity_xy_m_s, p.activity, p.action, dict(p.views))
                for tick in truths for p in tick.values()]

    assert flat(a) == flat(b)
    assert [p.xy_m for tick in a for p in tick.values()] != [p.xy_m for tick in c for p in tick.values()]
    assert [p.activity for p in a[0].values()] == [A, R]  # at 0.5 s: wandering (not yet loitering), running (3 m/s)

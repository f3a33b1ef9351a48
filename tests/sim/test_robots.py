"""The robot MJCF files: they compose into a world, agree with sim/robot_spec.py, and rest stably."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

import rigbench.sim.world as sim_world
from rigbench.sim.rig import RigConfig
from rigbench.sim.robot_spec import ROBOT_SPECS, RobotSpec
from rigbench.sim.world import World, WorldConfig

FLAT = Path(__file__).parent / "assets" / "flat.xml"
ROBOTS = sorted(ROBOT_SPECS)


def build_world(robot: str, *, rig: RigConfig | None = None,
                spawn: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> World:
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sim_world, "scene_path", lambda name: FLAT)
        return World.build(WorldConfig(scene="flat", robot=robot, rig=rig, spawn=spawn))


def robot_geoms(world: World) -> np.ndarray:
    m = world.model
    root = m.body_rootid[m.body(world.names.base_body).id]
    return np.flatnonzero(m.body_rootid[m.geom_bodyid] == root)


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("rig", [None, RigConfig()], ids=["no_rig", "default_rig"])
def test_robot_composes_with_the_names_the_world_expects(robot: str, rig: RigConfig | None) -> None:
    world = build_world(robot, rig=rig)
    m, prefix = world.model, world.names.robot
    for name in ("left_wheel", "right_wheel"):
        assert m.actuator(f"{prefix}{name}").trntype == mujoco.mjtTrn.mjTRN_JOINT
        assert m.joint(f"{prefix}{name}").type == mujoco.mjtJoint.mjJNT_HINGE
    sites = ["rig_mount", "rgbd_mount", "floor_cam_mount", "ptz_mount", "laser"] + [f"sonar_{i:02d}" for i in range(16)]
    for site in sites:
        assert m.site(f"{prefix}{site}").group == 5
    if rig is not None:
        assert set(world.names.sonar_sites) == set(rig.units)


@pytest.mark.parametrize("robot", ROBOTS)
def test_mass_and_body_size_follow_specs(robot: str) -> None:
    spec: RobotSpec = ROBOT_SPECS[robot]
    world = build_world(robot)
    m, d = world.model, world.data
    base = m.body(world.names.base_body).id
    np.testing.assert_allclose(m.body_subtreemass[m.body_rootid[base]], spec.mass_kg, rtol=1e-9)
    # Every inertia comes from geoms: no body carries mass without a geom that explains it.
    for b in range(m.nbody):
        if m.body_mass[b] > 0:
            assert np.any(m.geom_bodyid == b), m.body(b).name
    # Chassis extents from the visible (group 0) geoms of the base body, in the base frame.
    T_base_world = np.linalg.inv(world.T_world_base())
    corners = []
    for g in np.flatnonzero((m.geom_bodyid == base) & (m.geom_group == 0) & (m.geom_type == mujoco.mjtGeom.mjGEOM_BOX)):
        half = m.geom_size[g]
        local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
        world_pts = local @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
        corners.append(world_pts @ T_base_world[:3, :3].T + T_base_world[:3, 3])
    pts = np.concatenate(corners)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    # 1 mm: the tolerance of the published (mm) numbers themselves.
    np.testing.assert_allclose(hi[0] - lo[0], spec.body_length_m, atol=1e-3)
    np.testing.assert_allclose(hi[1] - lo[1], spec.body_width_m, atol=1e-3)
    np.testing.assert_allclose(hi[2], spec.body_height_m, atol=1e-3)
    np.testing.assert_allclose(0.5 * (hi[0] + lo[0]), spec.body_centre_x_m, atol=1e-3)


@pytest.mark.parametrize("robot", ROBOTS)
def test_mjcf_geometry_matches_the_robot_spec(robot: str) -> None:
    spec = ROBOT_SPECS[robot]
    world = build_world(robot)
    m, prefix = world.model, world.names.robot
    left, right = m.body(f"{prefix}left_wheel"), m.body(f"{prefix}right_wheel")
    np.testing.assert_allclose(left.pos, [0.0, spec.track_m / 2, spec.wheel_radius_m], atol=1e-9)
    np.testing.assert_allclose(right.pos, [0.0, -spec.track_m / 2, spec.wheel_radius_m], atol=1e-9)
    for side in ("left", "right"):
        geom = m.geom(f"{prefix}{side}_wheel")
        np.testing.assert_allclose(geom.size[0], spec.wheel_radius_m)
        # Positive wheel rotation about +y rolls the robot forward.
        np.testing.assert_allclose(m.joint(f"{prefix}{side}_wheel").axis, [0.0, 1.0, 0.0])
    laser = m.site(f"{prefix}laser")
    np.testing.assert_allclose(laser.pos[[0, 2]], [spec.laser_x_m, spec.laser_z_m], atol=1e-9)
    R_base_laser = np.zeros(9)
    mujoco.mju_quat2Mat(R_base_laser, laser.quat)
    assert (R_base_laser.reshape(3, 3)[2, 2] < 0) == spec.laser_upside_down
    for i, (x_m, y_m, heading_deg) in enumerate(spec.sonar_poses):
        site = m.site(f"{prefix}sonar_{i:02d}")
        np.testing.assert_allclose(site.pos[:2], [x_m, y_m], atol=1e-9)
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, site.quat)
        x_axis = R.reshape(3, 3)[:, 0]
        np.testing.assert_allclose(math.degrees(math.atan2(x_axis[1], x_axis[0])), heading_deg, atol=1e-6)


@pytest.mark.parametrize("robot", ROBOTS)
def test_robot_rests_stably_on_its_wheels(robot: str) -> None:
    world = build_world(robot, rig=RigConfig())
    world.step(150)  # drop the 2 mm spawn clearance and settle
    before = world.base_pose2d()
    angles_before = np.array(world.wheel_angles_rad())
    world.step(500)  # 1 s with zero wheel command
    after = world.base_pose2d()
    assert math.hypot(after.x_m - before.x_m, after.y_m - before.y_m) < 1e-4
    assert abs(after.theta_rad - before.theta_rad) < 1e-5
    np.testing.assert_allclose(world.wheel_angles_rad(), angles_before, atol=1e-5)
    # Level, origin on the ground, and only the wheels and caster(s) touch the floor.
    T = world.T_world_base()
    assert abs(T[2, 3]) < 1e-3 and T[2, 2] > math.cos(math.radians(0.2))
    m, d = world.model, world.data
    touching = {m.geom(int(g)).name.removeprefix(world.names.robot)
                for c in d.contact[: d.ncon] for g in (c.geom1, c.geom2) if m.geom_bodyid[g] != 0}
    assert touching <= {"left_wheel", "right_wheel", "caster", "rear_caster", "front_caster"}
    assert {"left_wheel", "right_wheel"} <= touching


def test_robot_parts_do_not_collide_with_each_other() -> None:
    for robot in ROBOTS:
        world = build_world(robot, rig=RigConfig())
        m = world.model
        geoms = robot_geoms(world)
        for i in geoms:
            for j in geoms:
                if i < j:
                    collide = (m.geom_contype[i] & m.geom_conaffinity[j]) or (m.geom_contype[j] & m.geom_conaffinity[i])
                    assert not collide, (m.geom(i).name, m.geom(j).name)
        floor = m.geom("floor").id
        wheel = m.geom(f"{world.names.robot}left_wheel").id
        assert m.geom_contype[floor] & m.geom_conaffinity[wheel] or m.geom_contype[wheel] & m.geom_conaffinity[floor]


def test_patrolbot_rig_cameras_sit_at_the_papers_height() -> None:
    world = build_world("patrolbot", rig=RigConfig())
    for unit in ("front", "back", "left", "right"):
        z = world.data.cam_xpos[world.camera_id(f"{unit}/left")][2]
        assert 0.40 <= z <= 0.45, (unit, z)

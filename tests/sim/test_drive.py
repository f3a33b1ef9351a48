"""Drive controller, waypoint follower and PTZ head: limits kept, commanded motion achieved in the physics."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

import rigbench.sim.world as sim_world
from rigbench.sim import presets
from rigbench.sim.conventions import vfov_from_hfov_deg
from rigbench.sim.drive import DriveController, WaypointFollower, wheel_speeds
from rigbench.sim.ptz import PtzController, ptz_set_servos, ptz_set_zoom
from rigbench.sim.robot_spec import PIONEER_3DX, ROBOT_SPECS
from rigbench.sim.world import World, WorldConfig

FLAT = Path(__file__).parent / "assets" / "flat.xml"
CONTROL_EVERY = 10  # 50 Hz control at the 2 ms step, as the runner does


def build_world(robot: str, *, spawn=(0.0, 0.0, 0.0), cameras=()) -> World:
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sim_world, "scene_path", lambda name: FLAT)
        world = World.build(WorldConfig(scene="flat", robot=robot, rig=None, spawn=spawn, cameras=cameras))
    world.step(100)  # settle onto the floor
    return world


def true_body_speed(world: World) -> tuple[float, float]:
    """Forward speed of the base origin (m/s) and yaw rate (rad/s), in the base frame (not the inertial frame)."""
    vel = np.zeros(6)
    mujoco.mj_objectVelocity(world.model, world.data, mujoco.mjtObj.mjOBJ_XBODY,
                             world.model.body(world.names.base_body).id, vel, 1)
    return float(vel[3]), float(vel[2])


# -- pure controller ---------------------------------------------------------------------------------------------

def test_wheel_speeds_of_a_body_velocity() -> None:
    spec = PIONEER_3DX
    left, right = wheel_speeds(spec, 0.5, 0.0)
    assert left == right == pytest.approx(0.5 / spec.wheel_radius_m)
    left, right = wheel_speeds(spec, 0.0, 1.0)  # spin in place, counter-clockwise
    assert right == pytest.approx(0.5 * spec.track_m / spec.wheel_radius_m) and left == pytest.approx(-right)


def test_controller_clamps_and_slews_at_the_limits() -> None:
    spec = PIONEER_3DX
    ctl = DriveController(spec)
    dt = 0.02
    states = [ctl.step(5.0, 10.0, dt) for _ in range(400)]
    v = np.array([s.v_m_s for s in states])
    w = np.array([s.omega_rad_s for s in states])
    assert v.max() == pytest.approx(spec.max_speed_m_s) and w.max() == pytest.approx(spec.max_yaw_rate_rad_s)
    assert np.abs(np.diff(v)).max() <= spec.max_accel_m_s2 * dt + 1e-12
    assert np.abs(np.diff(w)).max() <= spec.max_yaw_accel_rad_s2 * dt + 1e-12
    np.testing.assert_allclose(v[0], spec.max_accel_m_s2 * dt)
    # Reverse: slews back through zero at the same rate.
    s = ctl.step(-5.0, 0.0, dt)
    assert s.v_m_s == pytest.approx(spec.max_speed_m_s - spec.max_accel_m_s2 * dt)
    with pytest.raises(ValueError):
        ctl.step(0.0, 0.0, 0.0)


def test_controller_never_exceeds_the_absolute_wheel_speed() -> None:
    spec = ROBOT_SPECS["patrolbot"]
    ctl = DriveController(spec, max_speed_m_s=2.2, max_yaw_rate_rad_s=math.radians(500))
    ctl.reset(2.2, 0.0)
    s = ctl.step(2.2, 8.0, 1.0)
    fastest = max(abs(s.left_rad_s), abs(s.right_rad_s)) * spec.wheel_radius_m
    assert fastest == pytest.approx(spec.abs_max_speed_m_s)


# -- in the physics ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("robot", sorted(ROBOT_SPECS))
def test_straight_drive_achieves_the_commanded_distance_without_slip(robot: str) -> None:
    spec = ROBOT_SPECS[robot]
    world = build_world(robot)
    ctl = DriveController(spec)
    dt = world.model.opt.timestep
    start = world.base_pose2d()
    angles0 = np.array(world.wheel_angles_rad())
    commanded_m = 0.0
    for step in range(int(3.0 / dt)):
        if step % CONTROL_EVERY == 0:
            s = ctl.step(0.4, 0.0, CONTROL_EVERY * dt)
            world.set_wheel_speeds(s.left_rad_s, s.right_rad_s)
        commanded_m += s.v_m_s * dt
        world.step()
    end = world.base_pose2d()
    moved_m = math.hypot(end.x_m - start.x_m, end.y_m - start.y_m)
    assert moved_m == pytest.approx(commanded_m, rel=0.03)
    rolled_m = float(np.mean(np.array(world.wheel_angles_rad()) - angles0)) * spec.wheel_radius_m
    assert moved_m == pytest.approx(rolled_m, rel=0.01)  # no slip
    assert abs(end.y_m - start.y_m) < 1e-3 and abs(end.theta_rad - start.theta_rad) < 1e-3
    assert true_body_speed(world)[0] == pytest.approx(0.4, rel=0.01)


def test_waypoint_follower_reaches_an_oblique_waypoint_within_the_limits() -> None:
    spec = PIONEER_3DX
    world = build_world("pioneer3dx")
    target = np.array([2.0 * math.cos(math.radians(60)), 2.0 * math.sin(math.radians(60))])
    follower = WaypointFollower(spec, [target], speed_m_s=0.6)
    dt = world.model.opt.timestep
    states, speeds = [], []
    for step in range(int(15.0 / dt)):
        if step % CONTROL_EVERY == 0:
            s = follower.step(world.base_pose2d(), CONTROL_EVERY * dt)
            world.set_wheel_speeds(s.left_rad_s, s.right_rad_s)
            states.append(s)
            speeds.append(true_body_speed(world))
            if follower.done and abs(s.v_m_s) < 1e-9 and abs(s.omega_rad_s) < 1e-9:
                break
        world.step()
    assert follower.done and follower.reached == 1
    world.step(200)
    end = world.base_pose2d()
    assert math.hypot(end.x_m - target[0], end.y_m - target[1]) < follower.tolerance_m
    v = np.array([s.v_m_s for s in states])
    w = np.array([s.omega_rad_s for s in states])
    ctl_dt = CONTROL_EVERY * dt
    assert np.abs(v).max() <= 0.6 + 1e-12 and np.abs(w).max() <= spec.max_yaw_rate_rad_s + 1e-12
    assert np.abs(np.diff(v)).max() <= spec.max_accel_m_s2 * ctl_dt + 1e-12
    assert np.abs(np.diff(w)).max() <= spec.max_yaw_accel_rad_s2 * ctl_dt + 1e-12
    true_v, true_w = np.array(speeds).T
    # The physics follows the slewed commands: 2 % of the limits covers the servo lag.
    assert np.abs(true_v).max() <= 0.6 * 1.02 and np.abs(true_w).max() <= spec.max_yaw_rate_rad_s * 1.02


def test_waypoint_follower_drives_a_closed_loop() -> None:
    spec = ROBOT_SPECS["patrolbot"]
    world = build_world("patrolbot")
    square = [(1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)]
    follower = WaypointFollower(spec, square, speed_m_s=0.5, loop=True)
    dt = world.model.opt.timestep
    visited = []
    for step in range(int(40.0 / dt)):
        if step % CONTROL_EVERY == 0:
            before = follower.reached
            s = follower.step(world.base_pose2d(), CONTROL_EVERY * dt)
            world.set_wheel_speeds(s.left_rad_s, s.right_rad_s)
            if follower.reached > before:
                visited.append(world.base_pose2d())
            if follower.laps >= 1 and follower.reached >= len(square) + 1:
                break
        world.step()
    # The four corners in order, then the first corner again.
    assert follower.laps >= 1 and follower.reached >= len(square) + 1 and not follower.done
    for pose, wp in zip(visited, square + square[:1]):
        assert math.hypot(pose.x_m - wp[0], pose.y_m - wp[1]) < follower.tolerance_m


# -- PTZ head ----------------------------------------------------------------------------------------------------

def test_ptz_controller_slews_and_clips() -> None:
    ptz = PtzController()
    dt = 0.02
    pan, tilt = ptz.step(math.radians(180), math.radians(-80), dt)
    assert pan == pytest.approx(math.radians(90) * dt) and tilt == pytest.approx(-math.radians(70) * dt)
    for _ in range(200):
        pan, tilt = ptz.step(math.radians(180), math.radians(-80), dt)
    assert pan == pytest.approx(math.radians(98)) and tilt == pytest.approx(math.radians(-30))


def test_ptz_head_pans_tilts_and_zooms_in_the_world() -> None:
    cam = presets.ptz_vcc50i("ptz")
    world = build_world("patrolbot", cameras=(cam,))
    actuators = world.names.ptz["ptz"]
    cam_id = world.camera_id("ptz")
    m, d = world.model, world.data

    def look_dir() -> np.ndarray:
        return -d.cam_xmat[cam_id].reshape(3, 3)[:, 2]  # MuJoCo cameras look down their -z

    np.testing.assert_allclose(look_dir(), [1.0, 0.0, 0.0], atol=1e-3)
    ptz = PtzController()
    dt = world.model.opt.timestep
    pan_joint = d.joint(actuators[0].removesuffix("pan") + "pan")
    pan_track = []
    for step in range(int(1.5 / dt)):
        if step % CONTROL_EVERY == 0:
            ptz_set_servos(d, actuators, *ptz.step(math.radians(60), math.radians(20), CONTROL_EVERY * dt))
        world.step()
        pan_track.append(float(pan_joint.qpos[0]))
    # Pan speed stays within 90 deg/s (5 % for the servo's transient), and the head arrives.
    pan_rate = np.diff(pan_track) / dt
    assert np.abs(pan_rate).max() <= math.radians(90) * 1.05
    look = look_dir()
    np.testing.assert_allclose(math.degrees(math.atan2(look[1], look[0])), 60.0, atol=0.5)
    np.testing.assert_allclose(math.degrees(math.asin(look[2])), 20.0, atol=0.5)  # positive tilt looks up
    fovy = ptz_set_zoom(m, cam_id, 10.0, cam.width_px, cam.height_px)
    assert m.cam_fovy[cam_id] == pytest.approx(vfov_from_hfov_deg(10.0, 320, 240)) == pytest.approx(fovy)
    ptz_set_zoom(m, cam_id, 0.5, cam.width_px, cam.height_px)  # beyond the tele end: clipped to 1.97 deg
    assert m.cam_fovy[cam_id] == pytest.approx(vfov_from_hfov_deg(1.97, 320, 240))

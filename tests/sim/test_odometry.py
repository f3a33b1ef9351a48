"""Wheel encoders and dead reckoning: analytic integration, and odometry against the physics' true pose."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import rigbench.sim.world as sim_world
from rigbench.algorithms.types import EncoderReading, Pose2D
from rigbench.sim.drive import DriveController
from rigbench.sim.odometry import EncoderParams, OdometryIntegrator, WheelEncoders
from rigbench.sim.robot_spec import DEFAULT_TICKS_PER_WHEEL_REV, PIONEER_3DX, ROBOT_SPECS
from rigbench.sim.world import World, WorldConfig

FLAT = Path(__file__).parent / "assets" / "flat.xml"
CONTROL_EVERY = 10  # 50 Hz control and encoder sampling at the 2 ms step, as the runner does


def build_world(robot: str) -> World:
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sim_world, "scene_path", lambda name: FLAT)
        world = World.build(WorldConfig(scene="flat", robot=robot, rig=None, spawn=(0.3, -0.2, 30.0)))
    world.step(100)  # settle onto the floor
    return world


def drive(robot: str, v_m_s: float, omega_rad_s: float, duration_s: float, params: EncoderParams, seed: int = 0):
    """Drive with a constant command; returns the odometry readings and the true poses at the same instants."""
    spec = ROBOT_SPECS[robot]
    world = build_world(robot)
    encoders = WheelEncoders(spec, params, np.random.default_rng(seed), initial_angles_rad=world.wheel_angles_rad())
    odometry = OdometryIntegrator(spec, world.base_pose2d())
    ctl = DriveController(spec)
    dt = world.model.opt.timestep
    readings, truth = [], []
    for step in range(int(duration_s / dt) + 1):
        if step % CONTROL_EVERY == 0:
            readings.append(odometry.update(encoders.read(world.time_s, *world.wheel_angles_rad())))
            truth.append(world.base_pose2d())
            s = ctl.step(v_m_s, omega_rad_s, CONTROL_EVERY * dt)
            world.set_wheel_speeds(s.left_rad_s, s.right_rad_s)
        world.step()
    return readings, truth


def errors(readings, truth) -> tuple[np.ndarray, np.ndarray]:
    pos = np.array([math.hypot(r.pose.x_m - t.x_m, r.pose.y_m - t.y_m) for r, t in zip(readings, truth)])
    head = np.array([abs(math.remainder(r.pose.theta_rad - t.theta_rad, 2 * math.pi)) for r, t in zip(readings, truth)])
    return pos, head


# -- integration, analytic ---------------------------------------------------------------------------------------

def test_integrator_straight_line_and_spin_in_place() -> None:
    spec = PIONEER_3DX
    odo = OdometryIntegrator(spec, Pose2D(1.0, 2.0, math.pi / 2))
    ticks = 10_000
    r = odo.update(EncoderReading(1.0, ticks, ticks))
    d = ticks * spec.metres_per_tick
    np.testing.assert_allclose([r.pose.x_m, r.pose.y_m, r.pose.theta_rad], [1.0, 2.0 + d, math.pi / 2], atol=1e-12)
    # Spin in place by a quarter turn: the wheels travel -+ (track / 2) * (pi / 2).
    quarter = round(0.5 * spec.track_m * (math.pi / 2) / spec.metres_per_tick)
    r = odo.update(EncoderReading(2.0, ticks - quarter, ticks + quarter))
    np.testing.assert_allclose([r.pose.x_m, r.pose.y_m], [1.0, 2.0 + d], atol=1e-12)
    # Heading pi (either wrap of it); rounding the quarter turn to whole ticks leaves <= 1 tick over the track.
    assert abs(math.remainder(r.pose.theta_rad - math.pi, 2 * math.pi)) <= spec.metres_per_tick / spec.track_m


@pytest.mark.parametrize("samples", [1, 7, 1000])
def test_arc_integration_is_exact_whatever_the_sample_rate(samples: int) -> None:
    """A quarter circle of radius R ends at (R, R) from a start heading +x, in one sample or in many."""
    spec = PIONEER_3DX
    radius = 1.0
    arc = math.pi / 2
    left_m, right_m = (radius - spec.track_m / 2) * arc, (radius + spec.track_m / 2) * arc
    odo = OdometryIntegrator(spec)
    for k in range(1, samples + 1):
        r = odo.update(EncoderReading(float(k), round(left_m * k / samples / spec.metres_per_tick),
                                      round(right_m * k / samples / spec.metres_per_tick)))
    # Tolerance: rounding to whole ticks, a few tick lengths over the arc.
    np.testing.assert_allclose([r.pose.x_m, r.pose.y_m, r.pose.theta_rad], [radius, radius, arc],
                               atol=5 * spec.metres_per_tick)


# -- encoders ----------------------------------------------------------------------------------------------------

def test_ideal_encoders_count_whole_ticks_of_the_true_rotation() -> None:
    enc = WheelEncoders(PIONEER_3DX, EncoderParams.noise_off(), np.random.default_rng(0))
    r = enc.read(0.1, 2 * math.pi * 1.5, -2 * math.pi * 0.25 - 1e-9)
    ticks = DEFAULT_TICKS_PER_WHEEL_REV
    assert (r.left_ticks, r.right_ticks) == (int(1.5 * ticks), math.floor(-0.25 * ticks - 1e-9 * ticks / (2 * math.pi)))
    assert r.stamp_s == 0.1


def test_scale_error_scales_the_count() -> None:
    params = EncoderParams(ticks_per_rev=1000, scale_error_left=0.01, scale_error_right=-0.02, slip_sigma=0.0)
    enc = WheelEncoders(PIONEER_3DX, params, np.random.default_rng(0))
    r = enc.read(0.0, 2 * math.pi * 10, 2 * math.pi * 10)
    assert (r.left_ticks, r.right_ticks) == (10100, 9800)


def test_ticks_per_rev_none_takes_the_robots() -> None:
    enc = WheelEncoders(PIONEER_3DX, EncoderParams(ticks_per_rev=None), np.random.default_rng(0))
    assert enc.ticks_per_rev == PIONEER_3DX.ticks_per_wheel_rev


# -- against the physics -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("robot", sorted(ROBOT_SPECS))
@pytest.mark.parametrize(("v_m_s", "omega_rad_s"), [(0.4, 0.0), (0.3, 0.3)], ids=["straight", "arc"])
def test_noise_free_odometry_equals_the_true_pose(robot: str, v_m_s: float, omega_rad_s: float) -> None:
    readings, truth = drive(robot, v_m_s, omega_rad_s, 4.0, EncoderParams.noise_off())
    pos, head = errors(readings, truth)
    # The key requirement: tick quantisation (two ticks, 64 um) plus 2 mm of contact compliance.
    spec = ROBOT_SPECS[robot]
    assert pos.max() <= 2 * spec.metres_per_tick + 0.002, pos.max()
    assert head.max() <= math.radians(0.1), math.degrees(head.max())
    # It did drive: a metre or more, and on the arc most of a radian.
    travelled = math.hypot(truth[-1].x_m - truth[0].x_m, truth[-1].y_m - truth[0].y_m)
    assert travelled > 0.9
    if omega_rad_s:
        assert abs(math.remainder(truth[-1].theta_rad - truth[0].theta_rad, 2 * math.pi)) > 0.8


def test_encoder_noise_makes_drift_that_is_deterministic_per_seed() -> None:
    noisy = EncoderParams(scale_error_left=0.01, scale_error_right=-0.01, slip_sigma=0.05)
    a, truth = drive("pioneer3dx", 0.3, 0.3, 3.0, noisy, seed=1)
    b, _ = drive("pioneer3dx", 0.3, 0.3, 3.0, noisy, seed=1)
    c, _ = drive("pioneer3dx", 0.3, 0.3, 3.0, noisy, seed=2)
    ideal, _ = drive("pioneer3dx", 0.3, 0.3, 3.0, EncoderParams.noise_off())
    assert [r.encoders for r in a] == [r.encoders for r in b]
    assert [r.pose for r in a] == [r.pose for r in b]
    assert [r.encoders for r in a] != [r.encoders for r in c]
    pos_noisy, head_noisy = errors(a, truth)
    pos_ideal, _ = errors(ideal, truth)
    # 2 % differential scale error over ~0.8 m gives ~50 mrad of heading error: far beyond the ideal case.
    assert pos_noisy[-1] > 5 * pos_ideal[-1] + 0.005
    assert head_noisy[-1] > math.radians(1.0)
    # Drift grows: the error over the second half exceeds the first half's.
    half = len(pos_noisy) // 2
    assert pos_noisy[-1] > pos_noisy[half] > pos_noisy[half // 2]

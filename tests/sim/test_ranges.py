"""Laser, sonar ring and Guidance ultrasonic ranges against a wall at a known distance.

The test scene's wall has its near face on the plane x = 2.95 m, for |y| <= 1 m; nothing else stands above the floor.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import rigbench.sim.world as sim_world
from rigbench.sim import presets
from rigbench.sim.ranges import (Laser, LaserParams, RangeSensorError, SonarParams, SonarRing, UltrasonicParams,
                        UltrasonicRanges)
from rigbench.sim.rig import RigConfig
from rigbench.sim.robot_spec import ROBOT_SPECS
from rigbench.sim.world import World, WorldConfig

FLAT = Path(__file__).parent / "assets" / "flat.xml"
WALL_X_M = 2.95
ROBOTS = sorted(ROBOT_SPECS)


def build_world(robot: str | None, *, yaw_deg: float = 0.0, rig: RigConfig | None = None, cameras=()) -> World:
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sim_world, "scene_path", lambda name: FLAT)
        world = World.build(WorldConfig(scene="flat", robot=robot, rig=rig, spawn=(0.0, 0.0, yaw_deg),
                                        cameras=cameras))
    if robot is not None:
        world.step(100)  # settle onto the floor
    return world


def site_pos(world: World, name: str) -> np.ndarray:
    return world.data.site(f"{world.names.robot}{name}").xpos.copy()


@pytest.mark.parametrize("robot", ROBOTS)
def test_laser_centre_beam_measures_the_wall(robot: str) -> None:
    world = build_world(robot)
    laser = Laser(world, LaserParams.noise_off(), np.random.default_rng(0))
    scan = laser.scan(world.time_s)
    assert scan.ranges_m.shape == (181,) and scan.device == "laser" and scan.max_range_m == pytest.approx(8.19)
    np.testing.assert_allclose(scan.angles_rad[[0, 90, 180]], [-math.pi / 2, 0.0, math.pi / 2], atol=1e-12)
    # 2 cm: the requirement; against the spec's laser x it is exact but for the settled pose (< 1 mm).
    assert scan.ranges_m[90] == pytest.approx(WALL_X_M - ROBOT_SPECS[robot].laser_x_m, abs=0.02)
    assert scan.ranges_m[90] == pytest.approx(WALL_X_M - site_pos(world, "laser")[0], abs=1e-6)


@pytest.mark.parametrize("robot", ROBOTS)
def test_laser_scans_counter_clockwise_from_the_right(robot: str) -> None:
    """Facing +y, the wall is on the robot's right: the first beams see it, the last ones see nothing.

    The PatrolBot's laser is mounted upside down; its scan must come out in the same order.
    """
    world = build_world(robot, yaw_deg=90.0)
    scan = Laser(world, LaserParams.noise_off(), np.random.default_rng(0)).scan(world.time_s)
    origin = site_pos(world, "laser")
    # Beam k is (k - 90) deg from the robot's forward (+y), so it meets the wall plane at (wall - x) / cos(k deg).
    k = np.arange(0, 15)
    expected = (WALL_X_M - origin[0]) / np.cos(np.radians(k))
    np.testing.assert_allclose(scan.ranges_m[k], expected, atol=1e-6)
    assert np.isnan(scan.ranges_m[60:]).all()  # forward and left: no return within 8.19 m


def test_laser_noise_is_seeded_gaussian_at_the_device_resolution() -> None:
    world = build_world("pioneer3dx")
    true = Laser(world, LaserParams.noise_off(), np.random.default_rng(0)).true_ranges()[90]
    a = Laser(world, LaserParams(), np.random.default_rng(7))
    b = Laser(world, LaserParams(), np.random.default_rng(7))
    c = Laser(world, LaserParams(), np.random.default_rng(8))
    scans_a = [a.scan(0.0).ranges_m for _ in range(300)]
    scans_b = [b.scan(0.0).ranges_m for _ in range(300)]
    np.testing.assert_array_equal(np.array(scans_a), np.array(scans_b))
    assert not np.array_equal(scans_a[0], c.scan(0.0).ranges_m, equal_nan=True)
    centre = np.array([s[90] for s in scans_a])
    np.testing.assert_allclose(centre * 1000, np.round(centre * 1000), atol=1e-6)  # mm mode
    # 300 draws: the sample std is within ~15 % of sigma (4 standard errors); the mean within 2 mm.
    assert centre.std() == pytest.approx(0.005, rel=0.15)
    assert centre.mean() == pytest.approx(true, abs=0.002)


@pytest.mark.parametrize("robot", ROBOTS)
def test_sonar_facing_the_wall_measures_it(robot: str) -> None:
    # Turn the robot so sonar 3 (heading +10 deg) looks straight at the wall.
    world = build_world(robot, yaw_deg=-10.0)
    ring = SonarRing(world, SonarParams.noise_off(), np.random.default_rng(0))
    scan = ring.scan(world.time_s)
    spec = ROBOT_SPECS[robot]
    assert scan.ranges_m.shape == (16,) and scan.max_range_m == pytest.approx(4.335)
    np.testing.assert_allclose(np.degrees(scan.angles_rad), [p[2] for p in spec.sonar_poses], atol=1e-4)
    # A cone's nearest return from a wall it faces is the perpendicular: the site's distance to the plane.
    assert scan.ranges_m[3] == pytest.approx(WALL_X_M - site_pos(world, "sonar_03")[0], abs=1e-6)
    assert np.isnan(scan.ranges_m[8:]).all()  # the rear half faces open floor
    assert np.isnan(scan.ranges_m[[0, 7]]).all()  # the sides too


def test_sonar_cone_sees_a_wall_off_its_axis() -> None:
    """Sonar 4 (heading -10 deg) is 10 deg off the wall normal: its nearest return is the cone edge, 2.5 deg off."""
    world = build_world("pioneer3dx")
    scan = SonarRing(world, SonarParams.noise_off(), np.random.default_rng(0)).scan(0.0)
    origin = site_pos(world, "sonar_04")
    assert scan.ranges_m[4] == pytest.approx((WALL_X_M - origin[0]) / math.cos(math.radians(2.5)), abs=1e-6)


def test_ranges_ignore_the_robots_own_parts() -> None:
    """A PTZ head on the 3-DX's deck stands in the laser's plane near beam 50 deg: the laser looks through it."""
    world = build_world("pioneer3dx", cameras=(presets.ptz_vcc50i("ptz"),), rig=RigConfig())
    laser = Laser(world, LaserParams.noise_off(), np.random.default_rng(0))
    ranges = laser.true_ranges()
    head = world.data.body(f"{world.names.robot}ptz/tilt").xpos - site_pos(world, "laser")
    beam = int(round(math.degrees(math.atan2(head[1], head[0])))) + 90
    assert np.isnan(ranges[beam - 3: beam + 4]).all()
    finite = ranges[np.isfinite(ranges)]
    assert finite.size > 0 and finite.min() > 2.5  # only the wall, never the robot


def test_guidance_ultrasonic_per_unit() -> None:
    rig = RigConfig(units=("front", "back", "left", "right", "down"))
    world = build_world("patrolbot", rig=rig)
    sensors = UltrasonicRanges(world, UltrasonicParams.noise_off(), np.random.default_rng(0))
    scans = sensors.scan(world.time_s)
    assert set(scans) == set(rig.units)
    assert all(s.device == f"{u}/ultrasonic" and s.ranges_m.shape == (1,) for u, s in scans.items())
    sites = {u: world.data.site(n).xpos for u, n in world.names.sonar_sites.items()}
    assert scans["front"].ranges_m[0] == pytest.approx(WALL_X_M - sites["front"][0], abs=1e-6)
    assert scans["down"].ranges_m[0] == pytest.approx(sites["down"][2], abs=1e-6)  # the floor below
    for unit in ("back", "left", "right"):
        assert np.isnan(scans[unit].ranges_m[0])  # open floor: nothing within 8 m (the SDK's -1)
    noisy = UltrasonicRanges(world, UltrasonicParams(), np.random.default_rng(3)).scan(0.0)
    front_mm = noisy["front"].ranges_m[0] * 1000
    assert front_mm == pytest.approx(round(front_mm), abs=1e-6)  # mm resolution


def test_range_sensors_need_a_robot() -> None:
    world = build_world(None)
    with pytest.raises(RangeSensorError, match="robot"):
        Laser(world, LaserParams(), np.random.default_rng(0))
    with pytest.raises(RangeSensorError, match="robot"):
        SonarRing(world, SonarParams(), np.random.default_rng(0))

"""Camera carts and tripods (sim/carts.py): a cart follows its velocity commands within its limits, its camera on
the mast; a tripod is put where it is told and zooms."""

from __future__ import annotations

import math

import numpy as np

from rigbench.algorithms.types import TripodCommand, WheelCommand
from rigbench.sim.cameras import camera_from_hfov
from rigbench.sim.carts import MountConfig, build_mounts
from rigbench.sim.world import World, WorldConfig


def _world():
    mounts = (MountConfig("c", "cart", (1.0, 2.0), 90.0, slip_std=0.0), MountConfig("t", "tripod", (0.0, 0.0)))
    cameras = (camera_from_hfov("cv", width_px=64, height_px=48, hfov_deg=60, rate_hz=10.0, mount="c_mast"),
               camera_from_hfov("tv", width_px=64, height_px=48, hfov_deg=60, rate_hz=10.0, mount="t_head"))
    world = World.build(WorldConfig(scene="courtyard1", robot=None, rig=None, cameras=cameras, mounts=mounts))
    runtime = build_mounts(world.model, world.data, mounts, {"t": {world.camera_id("tv"): (64, 48)}},
                           lambda name: np.random.default_rng(0))
    return world, runtime


def test_a_cart_drives_as_commanded_and_carries_its_camera() -> None:
    world, mounts = _world()
    cart = mounts.carts["c"]
    dt = 0.05
    for _ in range(40):  # 2 s at 0.3 m/s straight ahead (north), from rest at 0.5 m/s^2
        mounts.step({"c": WheelCommand(0.3, 0.0)}, {}, dt)
    # 0.6 s of ramp (0.09 m) and 1.4 s at full speed (0.42 m), in 0.05 s ticks
    assert abs(cart.pose.y_m - 2.0 - 0.51) < 0.02 and abs(cart.pose.x_m - 1.0) < 1e-9
    world.forward()
    camera = world.data.cam_xpos[world.camera_id("cv")]
    np.testing.assert_allclose(camera, (cart.pose.x_m, cart.pose.y_m, 1.0), atol=1e-9)
    for _ in range(40):  # turning is capped at 90 deg/s
        mounts.step({"c": WheelCommand(0.0, 10.0)}, {}, dt)
    assert cart.omega_rad_s <= math.pi / 2 + 1e-12


def test_a_tripod_is_put_where_it_is_told_and_zooms() -> None:
    world, mounts = _world()
    mounts.step({}, {"t": TripodCommand(2.0, -1.0, 1.5, math.radians(45.0), math.radians(-20.0), 30.0)}, 0.05)
    world.forward()
    cid = world.camera_id("tv")
    np.testing.assert_allclose(world.data.cam_xpos[cid], (2.0, -1.0, 1.5), atol=1e-9)
    look = -world.data.cam_xmat[cid].reshape(3, 3)[:, 2]  # MuJoCo cameras look along -z
    assert abs(math.degrees(math.asin(look[2])) + 20.0) < 1e-6
    assert abs(math.degrees(math.atan2(look[1], look[0])) - 45.0) < 1e-6
    hfov = 2 * math.degrees(math.atan(64 / 48 * math.tan(math.radians(world.model.cam_fovy[cid]) / 2)))
    assert abs(hfov - 30.0) < 1e-6

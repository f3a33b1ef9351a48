"""Ground truth from the model: occupancy grid of a known wall, visibility classes, camera poses."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rigbench.sim.world as world_mod
from rigbench.sim.ground_truth import GeomClasses, camera_poses, occupancy_grid
from rigbench.sim.rig import RigConfig
from rigbench.sim.world import World, WorldConfig

FLAT = Path(__file__).parent / "assets" / "flat.xml"


@pytest.fixture()
def world(monkeypatch) -> World:
    monkeypatch.setattr(world_mod, "scene_path", lambda name: FLAT)
    return World.build(WorldConfig(scene="flat", robot="patrolbot", rig=RigConfig(units=("front",))))


def test_occupancy_grid_marks_exactly_the_wall_and_not_the_robot(world: World) -> None:
    # flat.xml: a wall box centred at (3.0, 0) with half sizes 0.05 x 1.0, 1 m tall; the robot stands at the origin.
    grid = occupancy_grid(world.model, world.data, resolution_m=0.05, bounds_xy_m=(-2.0, -2.0, 4.0, 2.0),
                          robot_prefix=world.names.robot)
    occupied_xy = [(grid.origin_xy_m[0] + (c + 0.5) * 0.05, grid.origin_xy_m[1] + (r + 0.5) * 0.05)
                   for r, c in zip(*np.nonzero(grid.occupied))]
    xs, ys = np.array(occupied_xy).T
    assert xs.min() >= 2.95 and xs.max() <= 3.05
    assert ys.min() == pytest.approx(-0.975) and ys.max() == pytest.approx(0.975)
    assert grid.occupied.sum() == 2 * 40  # two cell columns, 40 rows
    assert grid.is_occupied(3.0, 0.5) and not grid.is_occupied(0.0, 0.0)


def test_a_band_above_the_wall_is_free(world: World) -> None:
    grid = occupancy_grid(world.model, world.data, resolution_m=0.05, z_band_m=(1.2, 1.8),
                          bounds_xy_m=(-2.0, -2.0, 4.0, 2.0), robot_prefix=world.names.robot)
    assert not grid.occupied.any()


def test_visibility_classes_static_robot_and_background(world: World) -> None:
    classes = GeomClasses(world.model, world.names.robot)
    wall = world.model.geom("wall").id
    robot_geom = next(g for g in range(world.model.ngeom)
                      if world.model.body(world.model.geom_bodyid[g]).name.startswith(world.names.robot))
    seg = np.full((10, 10), -1, np.int32)
    seg[:5] = wall
    seg[5:7] = robot_geom
    vis = classes.visibility(seg)
    assert vis.static_fraction == pytest.approx(0.5)
    assert vis.self_fraction == pytest.approx(0.2)
    assert vis.dynamic_fraction == 0.0 and vis.occluder is None


def test_camera_poses_are_opencv_frames_looking_forward(world: World) -> None:
    T = camera_poses(world.model, world.data, {"front/left": world.names.cameras["front/left"]})["front/left"]
    # The front unit looks along the robot's +x (spawn yaw 0): the OpenCV z axis is world +x, y points down.
    assert T[:3, 2] == pytest.approx([1, 0, 0], abs=1e-6)
    assert T[:3, 1] == pytest.approx([0, 0, -1], abs=1e-6)
    # Left camera of the pair sits 0.075 m to the robot's left of the unit centre.
    assert T[1, 3] == pytest.approx(0.075, abs=1e-3)

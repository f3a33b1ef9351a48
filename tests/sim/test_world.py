"""Every scene compiles alone and with either robot attached at its spawn pose, rig and cameras included."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rigbench.sim import presets
from rigbench.sim.assets import known_scenes, scene_path
from rigbench.sim.rig import RigConfig, RigConfigError
from rigbench.sim.world import World, WorldBuildError, WorldConfig

SCENES = known_scenes()


def test_the_scenes_the_scenarios_need_exist() -> None:
    assert {"office", "lab", "corridor", "hrc_cell"} <= set(SCENES)


@pytest.mark.parametrize("scene", SCENES)
def test_scene_compiles_alone(scene: str) -> None:
    model = mujoco.MjModel.from_xml_path(str(scene_path(scene)))
    assert model.ngeom > 10


@pytest.mark.parametrize("robot", ["patrolbot", "pioneer3dx"])
@pytest.mark.parametrize("scene", SCENES)
def test_scene_with_robot_rig_and_cameras_at_spawn(scene: str, robot: str) -> None:
    rig = RigConfig(units=("front", "back", "left", "right", "down"), depth_units=("front", "down"))
    world = World.build(WorldConfig(scene=scene, robot=robot, rig=rig,
                                    cameras=(presets.xtion(), presets.floor_camera(), presets.ptz_vcc50i())))
    start = world.base_pose2d()
    world.step(250)  # 0.5 s with zero command
    end = world.base_pose2d()
    assert np.hypot(end.x_m - start.x_m, end.y_m - start.y_m) < 0.005
    assert {"front/left", "down/right", "rgbd", "floor", "ptz"} <= set(world.names.cameras)
    assert world.data.ncon > 0  # the wheels stand on the floor


def test_composition_errors_name_what_is_missing() -> None:
    with pytest.raises(WorldBuildError, match="no site 'nowhere'"):
        World.build(WorldConfig(scene="lab", cameras=(presets.xtion().__class__(
            "cam", 64, 48, 45.0, 10.0, mount="nowhere"),)))
    with pytest.raises(RigConfigError, match="at most 2"):
        RigConfig(depth_units=("front", "back", "left"), units=("front", "back", "left"))

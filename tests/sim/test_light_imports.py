"""The configuration modules of sim/ load without the simulator: a scenario file names UNIT_NAMES and RigConfig,
and loading one should not pay for importing mujoco and dm_control (about 0.4 s on a 2-core machine)."""

from __future__ import annotations

import subprocess
import sys

import pytest

LIGHT_MODULES = ("rigbench.sim.rig", "rigbench.sim.assets", "rigbench.sim.robot_spec", "rigbench.sim.cameras",
                 "rigbench.sim.presets", "rigbench.sim.conventions")


@pytest.mark.parametrize("module", LIGHT_MODULES)
def test_importing_loads_neither_mujoco_nor_dm_control(module: str) -> None:
    # A fresh interpreter: this test process has imported mujoco already.
    code = f"import {module}, sys; print('mujoco' in sys.modules, 'dm_control' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"], out.stdout


def test_the_rig_module_still_exports_its_names() -> None:
    from rigbench.sim.rig import UNIT_NAMES, RigConfig, RigConfigError, build_rig_mjcf

    assert UNIT_NAMES == ("front", "back", "left", "right", "down")
    with pytest.raises(RigConfigError):
        RigConfig(units=("front", "front"))
    rig = build_rig_mjcf(RigConfig(units=("front",)))
    assert rig.find("camera", "front/left") is not None

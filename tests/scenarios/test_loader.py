"""Scenario validation: a wrong file names the file and the field, exits 2 and writes nothing."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.loader import SUITES_DIR, load, scenario_names

BASE = yaml.safe_load((SUITES_DIR / "drive" / "office_loop.yaml").read_text())


def _write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _mutate(**changes) -> dict:
    data = yaml.safe_load(yaml.safe_dump(BASE))
    for dotted, value in changes.items():
        node = data
        parts = dotted.split("__")
        for p in parts[:-1]:
            node = node[p]
        node[parts[-1]] = value
    return data


def test_every_committed_scenario_loads() -> None:
    names = scenario_names()
    assert "drive/office_loop" in names
    for name in names:
        assert load(name).name == name


@pytest.mark.parametrize("changes, field, words", [
    ({"rig__colour": True}, "rig.colour", "unknown key"),
    ({"duration_s": "long"}, "duration_s", "number"),
    ({"rig__units": ["front", "top"]}, "rig.units[1]", "front"),
    ({"world__scene": "moon_base"}, "world.scene", "no scene 'moon_base'"),
    ({"rig__depth_units": ["front", "back", "left"]}, "rig", "at most 2"),
    ({"criteria": [{"metric": "happiness", "success": ">= 1"}]}, "criteria[0].metric", "not a metric"),
    ({"criteria": [{"metric": "odom_ate_m", "success": "small"}]}, "criteria[0].success", "comparison"),
    ({"motion__waypoints": "nowhere_"}, "motion.waypoints", "no sites"),
])
def test_bad_fields_are_named(tmp_path: Path, changes: dict, field: str, words: str) -> None:
    path = _write(tmp_path, _mutate(**changes))
    with pytest.raises(ScenarioError) as info:
        load(str(path))
    assert info.value.file == str(path)
    assert info.value.field == field
    assert words in info.value.message


def test_lifting_the_depth_stream_limit_explicitly_is_allowed(tmp_path: Path) -> None:
    path = _write(tmp_path, _mutate(rig__depth_units=["front", "back", "left"], rig__max_depth_streams=3))
    assert load(str(path)).rig.depth_units == ("front", "back", "left")


def test_overrides_set_nested_fields_with_yaml_values() -> None:
    spec = load("drive/office_loop", ["duration_s=2.5", "rig.units=[front]", "rig.depth_units=[front]"])
    assert spec.duration_s == 2.5 and spec.rig.units == ("front",)
    with pytest.raises(ScenarioError) as info:
        load("drive/office_loop", ["rig.nonsense=1"])
    assert info.value.field == "rig.nonsense"


def test_cli_exits_2_and_writes_nothing(tmp_path: Path) -> None:
    path = _write(tmp_path, _mutate(rig__colour=True))
    out = tmp_path / "out"
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    proc = subprocess.run([sys.executable, "-m", "rigbench", "run", str(path), "--out", str(out)],
                          capture_output=True, text=True, env=env)
    assert proc.returncode == 2, proc.stderr
    assert "rig.colour" in proc.stderr and str(path) in proc.stderr
    assert not out.exists()

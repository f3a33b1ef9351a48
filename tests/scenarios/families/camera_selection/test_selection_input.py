"""Bad input to a camera-selection scenario is refused when the scenario loads, naming the field (exit code 2)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.loader import SUITES_DIR, load
from rigbench.scenarios.cameras import resolve_camera
from rigbench.scenarios.families.camera_selection.task import selection_cameras

STATIC = yaml.safe_load((SUITES_DIR / "camera_switch" / "static_block.yaml").read_text())
HRC = yaml.safe_load((SUITES_DIR / "camera_select" / "hrc_testbed.yaml").read_text())


def _write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _with(base: dict, **changes) -> dict:
    data = yaml.safe_load(yaml.safe_dump(base))
    for dotted, value in changes.items():
        node = data
        parts = dotted.split("__")
        keys = [int(p) if p.isdigit() else p for p in parts]
        for p in keys[:-1]:
            node = node[p]
        node[keys[-1]] = value
    return data


@pytest.mark.parametrize("base, changes, field, words", [
    (STATIC, {"selection__main_camera": "top"}, "selection.main_camera", "not one of"),
    (STATIC, {"rig__units": ["back", "left", "right"], "rig__depth_units": ["back"]}, "selection.main_camera",
     "not one of"),
    (STATIC, {"selection__method": "no_such_method"}, "selection.method", "registered methods"),
    (STATIC, {"selection__method": "mypkg.nowhere:Policy"}, "selection.method", "cannot import"),
    (STATIC, {"selection__params": {"window_s": 0.01}}, "selection.params.window_s", "shorter than one frame"),
    (STATIC, {"selection__cameras": ["front", "up"]}, "selection.cameras[1]", "no camera 'up'"),
    (STATIC, {"people__persons__0__start": "nowhere"}, "people.persons[0].start", "no site 'nowhere'"),
    (STATIC, {"people__persons__0__actions": [{"do": "cover_lens", "camera": "top", "duration_s": 1}]},
     "people.persons[0].actions[0].camera", "no camera 'top'"),
    (STATIC, {"people__persons__0__actions": [{"do": "dance"}]}, "people.persons[0].actions[0]", "dance"),
    (HRC, {"selection__params__template_path": "textures/missing_template.png"},
     "selection.params.template_path", "no template image"),
    (HRC, {"selection__params__segment_s": 0.02}, "selection.params.segment_s", "shorter than one frame"),
    (HRC, {"people__persons__0__actions": [{"do": "pick", "body": "anvil"}]}, "people.persons[0].actions[0].body",
     "no body 'anvil'"),
    (HRC, {"selection": None}, "selection", "camera-selection method"),
])
def test_bad_selection_input_is_named(tmp_path: Path, base: dict, changes: dict, field: str, words: str) -> None:
    path = _write(tmp_path, _with(base, **changes))
    with pytest.raises(ScenarioError) as info:
        load(str(path))
    assert info.value.file == str(path)
    assert info.value.field == field, info.value
    assert words in info.value.message, info.value


def test_cli_refuses_a_main_camera_the_rig_lacks_with_exit_2(tmp_path: Path) -> None:
    path = _write(tmp_path, _with(STATIC, selection__main_camera="top"))
    out = tmp_path / "out"
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    proc = subprocess.run([sys.executable, "-m", "rigbench", "run", str(path), "--out", str(out)],
                          capture_output=True, text=True, env=env)
    assert proc.returncode == 2, proc.stderr
    assert "selection.main_camera" in proc.stderr and not out.exists()


def test_rig_units_name_their_left_cameras() -> None:
    spec = load("camera_switch/static_block")
    assert selection_cameras(spec) == ("front/left", "back/left", "left/left", "right/left")
    assert resolve_camera(spec, "front") == "front/left" and resolve_camera(spec, "back/left") == "back/left"
    assert resolve_camera(spec, "top") is None
    assert selection_cameras(load("camera_select/hrc_testbed")) == ("cam_1", "cam_2", "cam_3", "cam_4")


def test_a_user_policy_is_named_by_import_path(tmp_path: Path) -> None:
    spec = load("camera_switch/static_block", ["selection.method=rigbench.algorithms.camera_selection:KeepMain"])
    assert spec.selection.import_path == "rigbench.algorithms.camera_selection:KeepMain"
    # A file written before the package was `rigbench` names the method by its old path and still loads.
    load("camera_switch/static_block", ["selection.method=algorithms.camera_selection:KeepMain"])
    assert load("camera_switch/static_block").selection.import_path.endswith(":VelocityMapSelector")


def test_unknown_method_parameters_are_refused_at_load(tmp_path: Path) -> None:
    path = _write(tmp_path, _with(STATIC, selection__params={"orb_featurez": 100}))
    with pytest.raises(ScenarioError) as info:
        load(str(path))
    assert info.value.field == "selection.params" and "orb_featurez" in info.value.message

"""The Rerun recording: a recording id per run, and a world view that opens with the whole scene in front of it."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rigbench.scenarios import recording
from rigbench.scenarios.loader import load
from rigbench.scenarios.recording import EYE_FOV_DEG, eye_for_bounds, recording_id
from rigbench.scenarios.runner import run

# office_loop as the smoke suite shortens it, smaller still and 1 s long.
TINY = ["duration_s=1", "rig.width_px=80", "rig.height_px=60", "rig.focal_px=61.75",
        "cameras=[{name: floor, preset: floor_camera}]"]
RERUN = shutil.which("rerun") or str(Path(sys.executable).parent / "rerun")
STORE_ID = re.compile(r'StoreId\(\s*Recording,\s*"([^"]*)",\s*"([^"]*)",?\s*\)')


def _rrd(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([RERUN, "rrd", *args], capture_output=True, text=True, timeout=120)


def test_recording_id_is_per_seed_and_per_resolved_spec() -> None:
    spec = load("drive/office_loop", TINY)
    assert recording_id(spec, 0) != recording_id(spec, 1)
    assert recording_id(spec, 3) == recording_id(load("drive/office_loop", TINY), 3)
    assert recording_id(spec, 0).startswith("drive/office_loop-seed0-")
    # The same name resolved with other overrides is another scenario.
    assert recording_id(load("drive/office_loop", TINY + ["rig.width_px=96"]), 0) != recording_id(spec, 0)


def test_recording_id_covers_family_sections() -> None:
    plain = load("camera_switch/static_block")
    assert "selection" in plain.model_dump(mode="json")
    tuned = load("camera_switch/static_block", ["selection.params={orb_features: 125}"])
    assert recording_id(plain, 0) != recording_id(tuned, 0)


def test_the_rrd_carries_the_run_recording_id_and_the_eye(tmp_path: Path, monkeypatch) -> None:
    bounds = []

    def spy(lo, hi, **kwargs):
        bounds.append((np.array(lo), np.array(hi)))
        return eye_for_bounds(lo, hi, **kwargs)

    monkeypatch.setattr(recording, "eye_for_bounds", spy)
    ids = {}
    for seed in (0, 1):
        rrd = tmp_path / f"seed{seed}.rrd"
        result = run(load("drive/office_loop", TINY), seed=seed, rerun_path=rrd)
        assert result.error is None, result.traceback
        verify = _rrd("verify", str(rrd))
        assert verify.returncode == 0, verify.stdout + verify.stderr
        printed = _rrd("print", str(rrd))
        assert printed.returncode == 0, printed.stderr
        found = {rid for app, rid in STORE_ID.findall(printed.stdout) if app == "rigbench"}
        assert len(found) == 1, printed.stdout[:2000]
        ids[seed] = found.pop()
        assert ids[seed] == recording_id(load("drive/office_loop", TINY), seed)
        blueprint = _rrd("print", "-vvv", str(rrd)).stdout
        assert "EyeControls3D:position" in blueprint and "EyeControls3D:look_target" in blueprint
    assert ids[0] != ids[1]
    # The bounds come from the office (10 m square, 2.7 m high walls), not from a constant.
    lo, hi = bounds[0]
    assert lo[0] < -4.9 and hi[0] > 4.9 and lo[1] < -4.9 and hi[1] > 4.9
    assert -0.01 < lo[2] <= 0.0 and 2.6 < hi[2] < 3.5  # the floor, not below it


@pytest.mark.parametrize("lo, hi", [
    ([-5.1, -5.1, 0.0], [5.1, 5.1, 2.7]),      # a room
    ([-2.1, -2.1, 0.0], [2.1, 2.1, 2.2]),      # a small cell
    ([3.0, -20.0, 0.0], [5.0, 12.0, 3.0]),     # a long corridor, off the origin
    ([-0.5, -0.5, 1.0], [0.5, 0.5, 9.0]),      # a tall shaft, floor above zero
])
def test_the_eye_has_the_whole_box_in_its_view_cone(lo, hi) -> None:
    lo, hi = np.array(lo), np.array(hi)
    eye, target = eye_for_bounds(lo, hi)
    centre = (lo + hi) / 2
    np.testing.assert_allclose(target, [centre[0], centre[1], lo[2]])
    forward = (target - eye) / np.linalg.norm(target - eye)
    half_angle = np.radians(EYE_FOV_DEG) / 2
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    for point in [centre, *corners]:
        ray = point - eye
        assert ray @ forward > 0, "behind the eye"
        assert np.arccos(np.clip(ray @ forward / np.linalg.norm(ray), -1, 1)) < half_angle
    # Above the scene and outside it: not inside a wall.
    assert eye[2] > hi[2]
    assert np.any(eye < lo) or np.any(eye > hi)
    # Looking down, from one side.
    assert forward[2] < -0.5 and np.hypot(forward[0], forward[1]) > 0.2

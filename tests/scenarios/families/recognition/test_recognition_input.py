"""Bad input to a recognition scenario: the file, the field and what was expected, before anything is built (exit 2)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from rigbench.algorithms.recognition.database import DatabaseKey, ViewDatabase, equally_spaced_bearings
from rigbench.algorithms.recognition.types import VFH_BINS
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families.recognition.keys import database_key
from rigbench.scenarios.loader import ScenarioErrors, load

SMALL = "recognition.objects=[trash_can, fan]"


def _field_of(exc: Exception) -> list[str]:
    if isinstance(exc, ScenarioErrors):
        return [e.field for e in exc.errors]
    return [exc.field]


@pytest.mark.parametrize("overrides, field", [
    ([SMALL, "recognition.method.k_neighbours=17"], "recognition.method.k_neighbours"),
    (["recognition.objects=[trash_can, sofa]"], "recognition.objects[1]"),
    (["recognition.orbit.kinds=[penguin]", SMALL], "recognition.orbit.kinds[0]"),
    (["recognition.database.file=/nonexistent/views.npz"], "recognition.database.file"),
    (["recognition.camera=floor"], "recognition.camera"),
    (["recognition.drive=active", "recognition.layout=given"], "recognition.drive"),
])
def test_orbits_refuses_with_the_field_named(overrides, field) -> None:
    with pytest.raises((ScenarioError, ScenarioErrors)) as info:
        load("recognition/orbits", overrides)
    assert field in _field_of(info.value), str(info.value)


def test_an_object_kind_the_catalogue_lacks_is_named() -> None:
    with pytest.raises((ScenarioError, ScenarioErrors)) as info:
        load("recognition/room5", ["objects[0].kind=sofa"])
    assert "objects[0].kind" in _field_of(info.value)


def test_a_scene_without_a_floor_is_refused(tmp_path) -> None:
    scene = tmp_path / "no_floor.xml"
    scene.write_text('<mujoco><worldbody><light pos="0 0 3"/><geom type="box" size="1 1 0.1" pos="0 0 -0.1"/>'
                     '<site name="spawn" pos="0 0 0"/></worldbody></mujoco>')
    with pytest.raises(ScenarioError) as info:
        load("recognition/room5", [f"world.scene={scene}"])
    assert info.value.field == "world.scene" and "no floor" in info.value.message


def _small_database(key: DatabaseKey) -> ViewDatabase:
    return ViewDatabase(key, ("trash_can", "fan"), equally_spaced_bearings(8), np.ones((2, 8, VFH_BINS), np.float32),
                        np.ones((2, 8), bool))


def test_a_foreign_database_is_refused_at_load(tmp_path) -> None:
    spec = load("recognition/orbits", [SMALL])
    key = database_key(spec)
    other = DatabaseKey(key.sensor_hash, "0" * 64, key.pipeline_hash)  # made for other objects
    path = tmp_path / "foreign.npz"
    path.write_bytes(_small_database(other).to_bytes())
    with pytest.raises(ScenarioError) as info:
        load("recognition/orbits", [SMALL, f"recognition.database.file={path}"])
    assert info.value.field == "recognition.database.file" and "object set" in info.value.message
    # the same file with the right key loads
    path.write_bytes(_small_database(key).to_bytes())
    assert load("recognition/orbits", [SMALL, f"recognition.database.file={path}"]).recognition.database.file


def test_the_command_line_exits_2_naming_the_field(tmp_path) -> None:
    out = subprocess.run([sys.executable, "-m", "rigbench", "run", "recognition/orbits", "--set", SMALL, "--set",
                          "recognition.method.k_neighbours=17", "--out", str(tmp_path / "o")],
                         capture_output=True, text=True)
    assert out.returncode == 2, out.stdout + out.stderr
    assert "recognition.method.k_neighbours" in out.stdout + out.stderr
    assert not (tmp_path / "o").exists()


def test_the_database_key_follows_the_code_its_views_come_from(tmp_path, monkeypatch) -> None:
    import sys

    from rigbench.scenarios.families.recognition import keys

    module = tmp_path / "noise_model_for_test.py"
    module.write_text("SIGMA = 1.0\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(keys, "SOURCE_MODULES", ("noise_model_for_test",))
    spec = load("recognition/orbits", [SMALL])
    before = keys.database_key(spec)
    assert keys.database_key(spec) == before
    module.write_text("SIGMA = 1.1\n")  # a change nobody versioned
    sys.modules.pop("noise_model_for_test", None)
    assert keys.database_key(spec).pipeline_hash != before.pipeline_hash

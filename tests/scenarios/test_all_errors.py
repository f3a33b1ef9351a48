"""Every mistake of a scenario file at once: each with the file, the line and column (or the `--set` override it
came from), the field path, what was expected and what was found."""

from __future__ import annotations

import pickle
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rigbench.scenarios import yamlsafe
from rigbench.scenarios.cli import app
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.loader import MAX_LISTED, SUITES_DIR, ScenarioErrors, load

THREE_MISTAKES = """\
name: three_mistakes
duration_s: "ten"
world:
  scene: office
rig:
  units: [front]
  depth_units: [front]
  colour: red
motion:
  kind: hover
"""


def _write(tmp_path: Path, text: str, name: str = "bad.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_three_mistakes_are_listed_together_with_their_lines(tmp_path: Path) -> None:
    path = _write(tmp_path, THREE_MISTAKES)
    with pytest.raises(ScenarioErrors) as info:
        load(str(path))
    errors = {e.field: e for e in info.value.errors}
    assert set(errors) == {"duration_s", "rig.colour", "motion.kind"}, info.value
    assert (errors["duration_s"].line, errors["duration_s"].column) == (2, 1)
    assert (errors["rig.colour"].line, errors["rig.colour"].column) == (8, 3)
    assert (errors["motion.kind"].line, errors["motion.kind"].column) == (10, 3)
    assert errors["duration_s"].got == "'ten'" and "number" in errors["duration_s"].expected
    assert "'stand'" in errors["motion.kind"].expected and errors["motion.kind"].got == "'hover'"
    assert errors["rig.colour"].message.startswith("unknown key")
    text = str(info.value).splitlines()
    assert text[0] == f"{path}: 3 errors:"
    assert f"{path}:2:1: duration_s: wrong type (expected a valid number, got 'ten')" in text
    assert any(line.startswith(f"{path}:8:3: rig.colour: unknown key (expected ") for line in text), text
    assert any(line.startswith(f"{path}:10:3: motion.kind: not one of the choices (expected ") for line in text)
    # compatibility: a ScenarioError whose field and message are the first mistake's
    assert isinstance(info.value, ScenarioError) and info.value.field == "duration_s"
    assert info.value.file == str(path) and "number" in info.value.message
    again = pickle.loads(pickle.dumps(info.value))  # a batch worker may send it to its parent
    assert str(again) == str(info.value) and again.errors == info.value.errors


def test_family_sections_are_checked_with_the_common_ones(tmp_path: Path) -> None:
    text = (SUITES_DIR / "camera_switch/static_block.yaml").read_text()
    text = text.replace("\nduration_s:", "\nduration_s: -1\nold_duration_s:", 1)
    path = _write(tmp_path, text + "oracle_typo: 1\n")
    with pytest.raises(ScenarioErrors) as info:
        load(str(path), ["selection.bogus=1", "oracle.v_min_px='fast'"])
    assert [e.field for e in info.value.errors] == [
        "duration_s", "old_duration_s", "oracle_typo", "selection.bogus", "oracle.v_min_px"], info.value
    by_field = {e.field: e for e in info.value.errors}
    assert by_field["selection.bogus"].location == "--set selection.bogus=1"
    assert by_field["oracle.v_min_px"].location == "--set oracle.v_min_px='fast'"
    assert by_field["oracle_typo"].line == len((text + "oracle_typo: 1\n").splitlines())


def test_a_set_mistake_is_named_as_an_override(tmp_path: Path) -> None:
    path = _write(tmp_path, THREE_MISTAKES.replace('"ten"', "10"))
    with pytest.raises(ScenarioErrors) as info:
        load(str(path), ["duration_s='2'", "rig.units=[front, top]"])
    errors = {e.field: e for e in info.value.errors}
    assert errors["duration_s"].location == "--set duration_s='2'" and errors["duration_s"].line is None
    assert errors["rig.units[1]"].location == "--set rig.units=[front, top]"
    assert errors["rig.colour"].line == 8  # still a line of the file
    text = str(info.value)
    assert f"{path}: --set duration_s='2': duration_s: wrong type (expected a valid number, got '2')" in text
    assert ":2:" not in text.split("duration_s")[0]


def test_non_finite_numbers_are_all_listed(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: t\nduration_s: .nan\nmotion:\n  kind: velocity\n  v_m_s: .inf\n")
    with pytest.raises(ScenarioErrors) as info:
        load(str(path))
    assert [(e.field, e.line) for e in info.value.errors] == [("duration_s", 2), ("motion.v_m_s", 5)]


def test_the_command_line_prints_every_mistake_and_exits_2(tmp_path: Path) -> None:
    path = _write(tmp_path, THREE_MISTAKES)
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    output = " ".join(result.output.split())
    for field in ("duration_s", "rig.colour", "motion.kind"):
        assert field in output, output
    assert not (tmp_path / "out").exists()


def test_a_mistake_repeated_many_times_is_listed_once_with_a_count(tmp_path: Path) -> None:
    items = "\n".join(f"  - top{i}" for i in range(5000))
    path = _write(tmp_path, f"name: t\nduration_s: 1\nrig:\n  units:\n{items}\n"
                  + "".join(f"k{i}: 1\n" for i in range(MAX_LISTED + 5)))
    with pytest.raises(ScenarioErrors) as info:
        load(str(path))
    assert len(info.value.errors) == 5000 + MAX_LISTED + 5
    text = str(info.value)
    assert "4999 more like it (rig.units[*])" in text and "6 more errors" in text and len(text) < 20_000


def test_compose_marks() -> None:
    marks = yamlsafe.compose_marks("# c\na: 1\nb:\n  c: [1, 2]\n  d:\n  - x: 3\n0: z\n")
    assert marks[("a",)] == (2, 1) and marks[("b", "c", 1)] == (4, 10) and marks[("b", "d", 0, "x")] == (6, 5)
    assert marks[(0,)] == (7, 1)
    alias = yamlsafe.compose_marks("a: &x {b: 1}\nc: *x\n")
    assert alias[("a", "b")] == (1, 8) and alias[("c",)] == (2, 1)

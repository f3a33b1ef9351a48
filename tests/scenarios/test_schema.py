"""The committed JSON Schemas of scenario and suite files (scenarios/schemas/): current, referenced by every file,
and both accepting every committed file and refusing broken copies."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import jsonschema
import pytest

from rigbench.scenarios import schema, yamlsafe
from rigbench.scenarios.families import FAMILIES
from rigbench.scenarios.loader import SUITES_DIR

REGENERATE = "regenerate with `python -m rigbench.scenarios.schema --write` and commit scenarios/schemas/"
SCENARIOS = sorted(p for p in SUITES_DIR.rglob("*.yaml") if not p.name.endswith(".suite.yaml"))
SUITES = sorted(SUITES_DIR.rglob("*.suite.yaml"))


def _validator(name: str) -> jsonschema.Draft202012Validator:
    committed = json.loads(schema.schema_path(name).read_text())
    jsonschema.Draft202012Validator.check_schema(committed)
    return jsonschema.Draft202012Validator(committed)


@pytest.mark.parametrize("name", sorted(schema.SCHEMAS))
def test_the_committed_schema_is_current(name: str) -> None:
    path = schema.schema_path(name)
    assert path.is_file(), f"{path} is missing: {REGENERATE}"
    assert json.loads(path.read_text()) == schema.SCHEMAS[name](), f"{path} is stale: {REGENERATE}"


def test_the_public_functions_return_schemas() -> None:
    assert schema.scenario_schema()["title"] == "rigbench scenario file"
    assert schema.suite_schema()["title"] == "rigbench suite file"


def test_the_scenario_schema_covers_every_family_section_and_scorer() -> None:
    generated = schema.scenario_schema()
    assert generated["additionalProperties"] is False
    for family in FAMILIES:
        assert set(family.sections) <= set(generated["properties"]), family.name
    assert generated["properties"]["scorer"]["enum"] == FAMILIES.scorers()


@pytest.mark.parametrize("path", [*SCENARIOS, *SUITES], ids=lambda p: p.relative_to(SUITES_DIR).as_posix())
def test_every_file_names_its_schema_and_is_valid(path: Path) -> None:
    first = path.read_text().split("\n", 1)[0]
    assert first == schema.header_line(path), f"{path}: the first line must be {schema.header_line(path)!r}"
    target = (path.parent / first.removeprefix(schema.HEADER_PREFIX)).resolve()
    assert target.is_file()
    name = "suite" if path.name.endswith(".suite.yaml") else "scenario"
    assert target == schema.schema_path(name).resolve()
    errors = [e.message for e in _validator(name).iter_errors(yamlsafe.load_text(path.read_text()))]
    assert not errors, f"{path}: {errors}"


def _refused(name: str, data: dict) -> list[str]:
    return [e.message for e in _validator(name).iter_errors(data)]


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.relative_to(SUITES_DIR).as_posix())
def test_the_scenario_schema_refuses_broken_copies(path: Path) -> None:
    data = yamlsafe.load_text(path.read_text())
    for mutate in (
        lambda d: d.update(colour="red"),  # an unknown top-level key
        lambda d: d.setdefault("rig", {}).update(colour="red") if d.get("rig") is not None else d.update(rig={"x": 1}),
        lambda d: d.update(duration_s="ten"),  # a wrong type
        lambda d: d.setdefault("world", {}).update(timestep_s=True),
        lambda d: d.update(scorer="happiness"),  # a bad scorer
        lambda d: d.setdefault("motion", {}).update(kind="hover"),  # a bad enum
    ):
        broken = copy.deepcopy(data)
        mutate(broken)
        assert _refused("scenario", broken), f"{path}: accepted {broken}"


def test_the_scenario_schema_refuses_broken_family_sections() -> None:
    data = yamlsafe.load_text((SUITES_DIR / "camera_switch/static_block.yaml").read_text())
    for section, change in (("selection", {"bogus": 1}), ("oracle", {"v_min_px": "fast"}), ("oracle", {"x": 1})):
        broken = copy.deepcopy(data)
        broken.setdefault(section, {}).update(change)
        assert _refused("scenario", broken), broken


@pytest.mark.parametrize("path", SUITES, ids=lambda p: p.name)
def test_the_suite_schema_refuses_broken_copies(path: Path) -> None:
    data = yamlsafe.load_text(path.read_text())
    for mutate in (
        lambda d: d.update(colour="red"),
        lambda d: d.update(seeds="0-9"),
        lambda d: d["runs"][0].update(seed=3),
        lambda d: d["runs"][0].update(set="rig.units=[front]"),
        lambda d: d.update(runs=[]),
    ):
        broken = copy.deepcopy(data)
        mutate(broken)
        assert _refused("suite", broken), f"{path}: accepted {broken}"


def test_the_module_prints_and_writes(tmp_path: Path, monkeypatch, capsys) -> None:
    assert schema.main(["scenario"]) == 0
    assert json.loads(capsys.readouterr().out) == schema.scenario_schema()
    monkeypatch.setattr(schema, "SCHEMAS_DIR", tmp_path / "schemas")
    schema.main(["--write"])
    assert json.loads((tmp_path / "schemas" / "suite.schema.json").read_text()) == schema.suite_schema()

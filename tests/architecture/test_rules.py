"""The architecture rules of README.md ("How it is built"), as tests: each rule over the real tree, and each checker
shown a planted violation so that a broken checker cannot pass silently.

The algorithms boundary (rule 5: rigbench.algorithms imports nothing of sim, scenarios, mujoco, dm_control) is held
by test_boundaries.py, with the same reader (imports.py).

Every import checker below takes modules as {dotted name: source file}: the real tree is `package_modules()`, and a
planted test adds a temporary file under the dotted name it pretends to have (so relative imports resolve as they
would there), then asserts the checker reports it, and does not report the allowed imports planted beside it.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import re
from collections.abc import Mapping
from pathlib import Path

import pytest

from tests.architecture.imports import ROOT, is_within, module_name, package_modules, violations

FAMILIES_PKG = "rigbench.scenarios.families"
FAMILIES_DIR = ROOT / "scenarios" / "families"
SHARED = ("base", "common")  # families/ parts every family may use: the seam's types, and shared helpers

Offenders = dict[str, list[str]]


def _offenders(modules: Mapping[str, Path], forbidden_for) -> Offenders:
    """{module: its forbidden imports} for the modules that have any; `forbidden_for(name)` gives the forbidden
    prefixes for one module, or () when the rule does not apply to it."""
    out: Offenders = {}
    for name, path in modules.items():
        forbidden = tuple(forbidden_for(name))
        if forbidden and (bad := violations(path, forbidden, module=name)):
            out[name] = bad
    return out


def _plant(tmp_path: Path, module: str, source: str) -> dict[str, Path]:
    """A fake module `module` in tmp_path (a package if `module` ends in `.__init__`): {dotted name: file}."""
    is_package = module.endswith(".__init__")
    name = module.removesuffix(".__init__")
    path = tmp_path.joinpath(*name.split("."), "__init__.py") if is_package else \
        tmp_path.joinpath(*name.split(".")).with_suffix(".py")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(source)
    return {name: path}


def _family_subpackages(families_dir: Path = FAMILIES_DIR) -> list[str]:
    """The folder name of every family: each folder under scenarios/families/ but common/ (and __pycache__)."""
    return sorted(p.name for p in families_dir.iterdir()
                  if p.is_dir() and p.name not in ("common", "__pycache__") and not p.name.startswith("."))


def _families_children(families_dir: Path = FAMILIES_DIR) -> list[str]:
    """Every module or package directly under scenarios/families/ (base, common, each family, any loose module).

    Read from the file system, not from the import names: `from rigbench.scenarios.families import FAMILIES` reads as
    a possible submodule `families.FAMILIES`, which is the registry's attribute, not a module inside a family."""
    out = {p.name for p in families_dir.iterdir()
           if p.is_dir() and p.name != "__pycache__" and not p.name.startswith(".")}
    out |= {p.stem for p in families_dir.glob("*.py") if p.stem != "__init__"}
    return sorted(out)


def _tree_offenders(offenders: Offenders) -> dict[str, list[str]]:
    """For a message: the offending files relative to the checkout."""
    modules = package_modules()
    return {str(modules[m].relative_to(ROOT)) if m in modules else m: bad for m, bad in offenders.items()}


# --- rule 1: rigbench.sim never imports rigbench.scenarios -------------------------------------------------------

SIM = "rigbench.sim"
SIM_FORBIDDEN = ("rigbench.scenarios", "scenarios")  # `scenarios`: the checkout folder imported uninstalled


def sim_offenders(modules: Mapping[str, Path]) -> Offenders:
    return _offenders(modules, lambda name: SIM_FORBIDDEN if is_within(name, [SIM]) else ())


def test_sim_never_imports_scenarios() -> None:
    modules = package_modules()
    assert any(is_within(m, [SIM]) for m in modules), "no sim modules found"
    offenders = sim_offenders(modules)
    assert not offenders, f"sim imports the scenario layer: {_tree_offenders(offenders)}"


def test_sim_checker_catches_a_planted_import(tmp_path: Path) -> None:
    planted = _plant(tmp_path, "rigbench.sim.planted",
                     "import numpy\nfrom rigbench.sim.world import World\n"
                     "def f():\n    from ..scenarios.spec import ScenarioSpec\n    import rigbench.scenarios.runner\n")
    beside = _plant(tmp_path, "rigbench.scenarios.not_sim", "from rigbench.scenarios.spec import ScenarioSpec\n")
    offenders = sim_offenders(package_modules() | planted | beside)
    assert offenders.get("rigbench.sim.planted") == ["rigbench.scenarios.runner", "rigbench.scenarios.spec",
                                                     "rigbench.scenarios.spec.ScenarioSpec"]
    assert "rigbench.scenarios.not_sim" not in offenders  # the rule is about sim only


# --- rule 2: generic scenario modules name no family ---------------------------------------------------------------

GENERIC = tuple(f"rigbench.scenarios.{m}" for m in
                ("runner", "loader", "gate", "report", "recording", "context", "build", "cameras", "spec", "batch"))
TEXT_CHECKED = ("runner.py", "loader.py", "gate.py", "report.py", "recording.py")


def generic_offenders(modules: Mapping[str, Path], families_dir: Path = FAMILIES_DIR) -> Offenders:
    """Generic modules that import anything inside a family (or common/): all of families/ but the registry package
    itself and families.base."""
    forbidden = tuple(f"{FAMILIES_PKG}.{x}" for x in _families_children(families_dir) if x != "base")
    return _offenders(modules, lambda name: forbidden if is_within(name, GENERIC) else ())


def family_and_scorer_names() -> list[str]:
    from rigbench.scenarios.families import FAMILIES

    names = {n for family in FAMILIES for n in (family.name, *family.scorers)}
    assert names, "the registry holds no family"
    return sorted(names)


def named_families(source: str, names: list[str]) -> list[tuple[int, str]]:
    """(line, name) for each family or scorer name in the source text, as a whole word (not `drive` in `driver` or
    `drive_x`, not `camera_select` in `camera_selection`), in any case (`DRIVE` names the family too)."""
    pattern = re.compile(r"(?<![A-Za-z0-9_])(" + "|".join(map(re.escape, names)) + r")(?![A-Za-z0-9_])", re.IGNORECASE)
    return [(source.count("\n", 0, m.start()) + 1, m.group(0)) for m in pattern.finditer(source)]


def test_generic_modules_import_no_family() -> None:
    modules = package_modules()
    assert {m for m in modules if is_within(m, GENERIC)} >= {g for g in GENERIC if g != "rigbench.scenarios.batch"}, \
        "a generic module moved: update GENERIC"
    offenders = generic_offenders(modules)
    assert not offenders, f"generic modules import a family: {_tree_offenders(offenders)}"


def test_generic_import_checker_catches_a_planted_import(tmp_path: Path) -> None:
    allowed = ("from rigbench.scenarios.families import FAMILIES, FamilyRegistry\n"
               "from rigbench.scenarios.families.base import Family, TruthRequest\n"
               "from ..families import base\n")
    planted = _plant(tmp_path, "rigbench.scenarios.batch.planted", allowed +
                     "from rigbench.scenarios.families.drive.scorer import DriveScorer\n"
                     "def f():\n    from ..families.camera_selection import metrics\n"
                     "    from rigbench.scenarios.families import common\n")
    only_allowed = _plant(tmp_path, "rigbench.scenarios.runner", allowed)  # stands in for the real runner
    not_generic = _plant(tmp_path, "rigbench.scenarios.cli_planted",
                         "import rigbench.scenarios.families.drive.scorer\n")
    offenders = generic_offenders(package_modules() | planted | only_allowed | not_generic)
    assert offenders.get("rigbench.scenarios.batch.planted") == [
        "rigbench.scenarios.families.camera_selection", "rigbench.scenarios.families.camera_selection.metrics",
        "rigbench.scenarios.families.common", "rigbench.scenarios.families.drive.scorer",
        "rigbench.scenarios.families.drive.scorer.DriveScorer"]
    assert "rigbench.scenarios.runner" not in offenders  # the registry and the seam's types are allowed
    assert "rigbench.scenarios.cli_planted" not in offenders  # the rule is about the generic modules only


@pytest.mark.parametrize("file", TEXT_CHECKED)
def test_generic_source_names_no_family_or_scorer(file: str) -> None:
    found = named_families((ROOT / "scenarios" / file).read_text(), family_and_scorer_names())
    assert not found, f"scenarios/{file} names a family or scorer (line, name): {found}"


def test_family_name_search_catches_a_planted_name() -> None:
    names = family_and_scorer_names()
    assert {"drive", "camera_selection", "camera_switch", "camera_select"} <= set(names)
    source = ('"""The driver drives; drive_x and camera_selections are other words."""\n'
              'if spec.scorer == "camera_switch":\n    pass\nx = DRIVE\ny = "camera_selection/cell"\n')
    assert named_families(source, names) == [(2, "camera_switch"), (4, "DRIVE"), (5, "camera_selection")]


# --- rule 3: families do not import each other ---------------------------------------------------------------------

def cross_family_offenders(modules: Mapping[str, Path], families_dir: Path = FAMILIES_DIR) -> Offenders:
    """Modules of family x that import anything of families/ but x itself, base and common."""
    children = _families_children(families_dir)

    def forbidden_for(name: str) -> tuple[str, ...]:
        own = next((x for x in _family_subpackages(families_dir) if is_within(name, [f"{FAMILIES_PKG}.{x}"])), None)
        if own is None:
            return ()
        return tuple(f"{FAMILIES_PKG}.{y}" for y in children if y not in (own, *SHARED))
    return _offenders(modules, forbidden_for)


def common_offenders(modules: Mapping[str, Path], families_dir: Path = FAMILIES_DIR) -> Offenders:
    """Modules of common/ (helpers any family may share) that import a family: a family using common/ would then
    depend on that family through it."""
    forbidden = tuple(f"{FAMILIES_PKG}.{x}" for x in _family_subpackages(families_dir))
    return _offenders(modules, lambda name: forbidden if is_within(name, [f"{FAMILIES_PKG}.common"]) else ())


def test_families_do_not_import_each_other() -> None:
    families = _family_subpackages()
    assert {"drive", "camera_selection"} <= set(families), f"family folders not found: {families}"
    offenders = cross_family_offenders(package_modules())
    assert not offenders, f"a family imports another family: {_tree_offenders(offenders)}"


def test_common_helpers_import_no_family() -> None:
    offenders = common_offenders(package_modules())
    assert not offenders, f"families/common imports a family: {_tree_offenders(offenders)}"


def test_cross_family_checker_catches_a_planted_import(tmp_path: Path) -> None:
    planted = _plant(tmp_path, "rigbench.scenarios.families.drive.planted",
                     "from rigbench.scenarios.families.base import Family\n"
                     "from ..common.trajectory import path_length_m\n"
                     "from .metrics import DRIVE_METRICS\n"
                     "from rigbench.scenarios.families.drive.scorer import DriveScorer\n"
                     "def f():\n    from ..camera_selection.task import selection_cameras\n"
                     "from .. import camera_selection\n")
    in_package = _plant(tmp_path, "rigbench.scenarios.families.camera_selection.__init__",
                        "from .. import drive\n")
    offenders = cross_family_offenders(package_modules() | planted | in_package)
    assert offenders.get("rigbench.scenarios.families.drive.planted") == [
        "rigbench.scenarios.families.camera_selection", "rigbench.scenarios.families.camera_selection.task",
        "rigbench.scenarios.families.camera_selection.task.selection_cameras"]
    assert offenders.get("rigbench.scenarios.families.camera_selection") == ["rigbench.scenarios.families.drive"]


def test_cross_family_checker_finds_a_new_family_folder(tmp_path: Path) -> None:
    families_dir = tmp_path / "families"
    for folder in ("common", "__pycache__", "drive", "slam"):
        (families_dir / folder).mkdir(parents=True)
    (families_dir / "base.py").write_text("")
    assert _family_subpackages(families_dir) == ["drive", "slam"]
    planted = _plant(tmp_path, "rigbench.scenarios.families.slam.map", "from ..drive.scorer import DriveScorer\n")
    planted |= _plant(tmp_path, "rigbench.scenarios.families.common.helper", "from ..slam.map import Map\n")
    assert cross_family_offenders(planted, families_dir) == {
        "rigbench.scenarios.families.slam.map": ["rigbench.scenarios.families.drive.scorer",
                                                 "rigbench.scenarios.families.drive.scorer.DriveScorer"]}
    assert common_offenders(planted, families_dir) == {
        "rigbench.scenarios.families.common.helper": ["rigbench.scenarios.families.slam.map",
                                                      "rigbench.scenarios.families.slam.map.Map"]}


# --- rule 4: nothing outside the CLI imports the CLI ---------------------------------------------------------------

CLI = ("rigbench.scenarios.cli", "rigbench.scenarios.cli_gate")  # and rigbench.scenarios.cli.*, as a package
CLI_IMPORTERS = (*CLI, "rigbench.__main__")  # `python -m rigbench`; tests are exempt (they are not package modules)


def cli_offenders(modules: Mapping[str, Path]) -> Offenders:
    return _offenders(modules, lambda name: () if is_within(name, CLI_IMPORTERS) else CLI)


def test_nothing_outside_the_cli_imports_the_cli() -> None:
    modules = package_modules()
    assert set(CLI) <= set(modules) and "rigbench.__main__" in modules, "the CLI modules moved: update CLI"
    offenders = cli_offenders(modules)
    assert not offenders, f"modules outside the CLI import it: {_tree_offenders(offenders)}"


def test_cli_checker_catches_a_planted_import(tmp_path: Path) -> None:
    planted = _plant(tmp_path, "rigbench.scenarios.batch.planted",
                     "from rigbench.scenarios.clients import x\n"  # not the CLI: a name that only starts alike
                     "def f():\n    from ..cli_gate import register\n"
                     "from rigbench.scenarios import cli\n")
    planted |= _plant(tmp_path, "rigbench.sim.planted", "import rigbench.scenarios.cli.commands\n")
    planted |= _plant(tmp_path, "rigbench.scenarios.cli.commands", "from ..cli_gate import register\nfrom . import x\n")
    planted |= _plant(tmp_path, "rigbench.__main__", "from rigbench.scenarios.cli import main\n")
    offenders = cli_offenders(package_modules() | planted)
    assert offenders.get("rigbench.scenarios.batch.planted") == [
        "rigbench.scenarios.cli", "rigbench.scenarios.cli_gate", "rigbench.scenarios.cli_gate.register"]
    assert offenders.get("rigbench.sim.planted") == ["rigbench.scenarios.cli.commands"]
    assert "rigbench.scenarios.cli.commands" not in offenders and "rigbench.__main__" not in offenders


# --- rule 6: every family is registered, once ----------------------------------------------------------------------

def _defines_family(path: Path) -> bool:
    """family.py binds FAMILY at its top level (read, not run)."""
    for node in ast.parse(path.read_text(), filename=str(path)).body:
        targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) \
            else []
        if any(isinstance(t, ast.Name) and t.id == "FAMILY" for t in targets):
            return True
    return False


def family_file_problems(families_dir: Path = FAMILIES_DIR) -> list[str]:
    problems = []
    for folder in _family_subpackages(families_dir):
        file = families_dir / folder / "family.py"
        if not file.is_file():
            problems.append(f"{folder}/: no family.py")
        elif not _defines_family(file):
            problems.append(f"{folder}/family.py: defines no FAMILY")
    return problems


def unregistered(families: Mapping[str, object], registry) -> list[str]:
    """The folders whose FAMILY the registry does not hold (as that very object), or holds under another name than
    the folder's (base.Family: `name` is the family's folder name)."""
    held = list(registry)
    problems = []
    for folder, family in families.items():
        if not any(family is f for f in held):
            problems.append(f"{folder}: FAMILY is not in FAMILIES")
        elif getattr(family, "name", None) != folder:
            problems.append(f"{folder}: FAMILY.name is {getattr(family, 'name', None)!r}, not the folder's name")
    return problems


def test_every_family_folder_has_a_family_py_defining_family() -> None:
    assert _family_subpackages(), "no family folders found"
    problems = family_file_problems()
    assert not problems, f"family folders without their FAMILY: {problems}"


def test_family_file_checker_catches_planted_folders(tmp_path: Path) -> None:
    families_dir = tmp_path / "families"
    for folder in ("common", "__pycache__", "no_file", "no_family", "annotated", "ok"):
        (families_dir / folder).mkdir(parents=True)
    (families_dir / "no_family" / "family.py").write_text("def f():\n    FAMILY = 1\nOTHER = 2\n")
    (families_dir / "annotated" / "family.py").write_text("FAMILY: object = object()\n")
    (families_dir / "ok" / "family.py").write_text("FAMILY = Family(name='ok')\n")
    assert family_file_problems(families_dir) == ["no_family/family.py: defines no FAMILY", "no_file/: no family.py"]


def test_every_family_is_in_the_registry() -> None:
    from rigbench.scenarios.families import FAMILIES

    families = {folder: importlib.import_module(module_name(FAMILIES_DIR / folder / "family.py")).FAMILY
                for folder in _family_subpackages() if (FAMILIES_DIR / folder / "family.py").is_file()}
    assert families, "no family.py found"
    problems = unregistered(families, FAMILIES)
    assert not problems, f"families missing from the registry (scenarios/families/__init__.py): {problems}"


def test_registry_checker_catches_a_planted_family(tmp_path: Path) -> None:
    from rigbench.scenarios.families import FAMILIES

    file = tmp_path / "family.py"
    file.write_text("from rigbench.scenarios.families.base import Family\n"
                    "FAMILY = Family(name='forgotten', scorers={'forgotten_scorer': ()},\n"
                    "                make_scorer=lambda ctx: None)\n")
    spec = importlib.util.spec_from_file_location("planted_forgotten_family", file)
    planted = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(planted)
    drive = FAMILIES["drive"]
    assert unregistered({"forgotten": planted.FAMILY, "drive": drive}, FAMILIES) == [
        "forgotten: FAMILY is not in FAMILIES"]
    assert unregistered({"renamed": drive}, FAMILIES) == ["renamed: FAMILY.name is 'drive', not the folder's name"]


def _family(name: str, *scorers: str):
    from rigbench.scenarios.families import Family

    return Family(name=name, scorers={s: () for s in scorers}, make_scorer=lambda ctx: None)


def test_registry_refuses_a_family_registered_twice() -> None:
    from rigbench.scenarios.families import FamilyError, FamilyRegistry

    with pytest.raises(FamilyError, match="'twice'"):
        FamilyRegistry([_family("twice", "scorer_a"), _family("twice", "scorer_b")])


def test_registry_refuses_a_scorer_claimed_by_two_families() -> None:
    from rigbench.scenarios.families import FamilyError, FamilyRegistry

    with pytest.raises(FamilyError, match="'shared'"):
        FamilyRegistry([_family("one", "shared"), _family("other", "own", "shared")])


def test_registry_accepts_distinct_families() -> None:
    """So that the two refusals above cannot pass by a registry that refuses everything."""
    from rigbench.scenarios.families import FAMILIES, FamilyRegistry

    registry = FamilyRegistry([_family("one", "a", "b"), _family("other", "c")])
    assert [f.name for f in registry] == ["one", "other"] and registry.for_scorer("c").name == "other"
    assert isinstance(FAMILIES, FamilyRegistry)

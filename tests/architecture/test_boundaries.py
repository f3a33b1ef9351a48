"""The algorithms boundary: the same code must run on a real robot's logs, so rigbench.algorithms never imports
the simulator, the scenario layer, or anything that could hand it ground truth."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from tests.architecture.imports import ROOT, imported_modules, module_name, violations

FORBIDDEN = ("mujoco", "dm_control", "rigbench.sim", "rigbench.scenarios", "sim", "scenarios")


def test_algorithms_import_nothing_from_the_simulator() -> None:
    files = sorted((ROOT / "algorithms").rglob("*.py"))
    assert files, "no algorithm modules found"
    offenders = {str(f.relative_to(ROOT)): violations(f, FORBIDDEN) for f in files}
    offenders = {f: mods for f, mods in offenders.items() if mods}
    assert not offenders, f"algorithms import the simulator: {offenders}"


def test_importing_every_algorithm_module_loads_no_simulator() -> None:
    modules = sorted(module_name(p) for p in (ROOT / "algorithms").rglob("*.py"))
    code = ("import sys, importlib\n"
            f"for m in {modules!r}: importlib.import_module(m)\n"
            f"bad = sorted(m for m in sys.modules if any(m == f or m.startswith(f + '.') for f in {FORBIDDEN!r}))\n"
            "print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"importing algorithms pulled in: {out.stdout.strip()}"


def test_the_checker_catches_a_forbidden_import(tmp_path: Path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text("import numpy\nfrom rigbench.sim.world import World\nimport mujoco.viewer\n")
    found = violations(bad, FORBIDDEN)
    assert {"mujoco.viewer", "rigbench.sim.world"} <= set(found) and not any(m.startswith("numpy") for m in found)
    assert "numpy" in imported_modules(bad)

"""The algorithms boundary: the same code must run on a real robot's logs, so algorithms/ never imports the
simulator, the scenario layer, or anything that could hand it ground truth."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FORBIDDEN = {"mujoco", "dm_control", "sim", "scenarios"}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module.split(".")[0])
    return out


def test_algorithms_import_nothing_from_the_simulator() -> None:
    files = sorted((ROOT / "algorithms").rglob("*.py"))
    assert files, "no algorithm modules found"
    offenders = {str(f.relative_to(ROOT)): sorted(_imports(f) & FORBIDDEN) for f in files}
    offenders = {f: mods for f, mods in offenders.items() if mods}
    assert not offenders, f"algorithms import the simulator: {offenders}"


def test_importing_every_algorithm_module_loads_no_simulator() -> None:
    modules = sorted(".".join(p.relative_to(ROOT).with_suffix("").parts) for p in (ROOT / "algorithms").rglob("*.py"))
    modules = [m.removesuffix(".__init__") for m in modules]
    code = ("import sys, importlib\n"
            f"for m in {modules!r}: importlib.import_module(m)\n"
            f"bad = sorted(m for m in sys.modules if m.split('.')[0] in {sorted(FORBIDDEN)!r})\n"
            "print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"importing algorithms pulled in: {out.stdout.strip()}"


def test_the_checker_catches_a_forbidden_import(tmp_path: Path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text("import numpy\nfrom sim.world import World\nimport mujoco.viewer\n")
    assert _imports(bad) & FORBIDDEN == {"sim", "mujoco"}

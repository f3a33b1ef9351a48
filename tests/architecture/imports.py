"""What a module imports, read from its source (ast, so nothing is executed), for the architecture rules."""

from __future__ import annotations

import ast
from collections.abc import Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# Checkout folder -> the package it is installed as (pyproject.toml, package-dir).
PACKAGE_OF = {"algorithms": "rigbench.algorithms", "sim": "rigbench.sim", "scenarios": "rigbench.scenarios"}


def module_name(path: Path) -> str:
    """`scenarios/families/base.py` -> `rigbench.scenarios.families.base`."""
    parts = list(path.resolve().relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join([PACKAGE_OF[parts[0]], *parts[1:]])


def imported_modules(path: Path) -> set[str]:
    """Absolute names of every module the file imports, relative imports resolved, at any depth (also inside
    functions and `if TYPE_CHECKING:` blocks: a lazy import is still a dependency)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    out: set[str] = set()
    package = None
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if package is None:
                    name = module_name(path)
                    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                module = f"{base}.{node.module}" if node.module else base
            else:
                module = node.module or ""
            out.add(module)
            # `from pkg import sub` may import the submodule pkg.sub
            out |= {f"{module}.{alias.name}" for alias in node.names}
    return out


def violations(path: Path, forbidden: Iterable[str]) -> list[str]:
    """The imports of `path` that are, or are inside, one of the forbidden modules."""
    forbidden = tuple(forbidden)
    return sorted(m for m in imported_modules(path)
                  if any(m == f or m.startswith(f + ".") for f in forbidden))

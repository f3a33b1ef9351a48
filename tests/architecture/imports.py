"""What a module imports, read from its source (ast, so nothing is executed), for the architecture rules."""

from __future__ import annotations

import ast
import tomllib
from collections.abc import Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# Package -> the checkout folder it is installed from (pyproject.toml, [tool.setuptools.package-dir]), read from the
# file so that a new or moved package cannot leave these tests behind.
PACKAGE_DIRS: dict[str, str] = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-dir"]
# Checkout folder -> the package it is installed as; the longest folder wins (scenarios/_rigbench is `rigbench`).
PACKAGE_OF: dict[str, str] = {folder: package for package, folder in PACKAGE_DIRS.items()}


def module_name(path: Path) -> str:
    """`scenarios/families/base.py` -> `rigbench.scenarios.families.base`; `scenarios/_rigbench/__main__.py` ->
    `rigbench.__main__`."""
    parts = path.resolve().relative_to(ROOT).with_suffix("").parts
    for n in range(len(parts), 0, -1):
        package = PACKAGE_OF.get("/".join(parts[:n]))
        if package is not None:
            break
    else:
        raise ValueError(f"{path} is in no package folder of pyproject.toml: {sorted(PACKAGE_OF)}")
    rest = list(parts[n:])
    if rest and rest[-1] == "__init__":
        rest.pop()
    return ".".join([package, *rest])


def package_modules() -> dict[str, Path]:
    """Every module the installed package holds: dotted name -> source file (from the checkout, not site-packages)."""
    out: dict[str, Path] = {}
    for folder in PACKAGE_OF:
        for path in sorted((ROOT / folder).rglob("*.py")):
            if "__pycache__" in path.parts:
                continue
            name = module_name(path)
            out.setdefault(name, path)  # scenarios/_rigbench/* resolves to `rigbench.*` from either folder
    return dict(sorted(out.items()))


def is_within(module: str, prefixes: Iterable[str]) -> bool:
    """`module` is one of `prefixes`, or inside one (`a.b.c` is within `a.b`; `a.bc` is not)."""
    return any(module == p or module.startswith(p + ".") for p in prefixes)


def imported_modules(path: Path, module: str | None = None) -> set[str]:
    """Absolute names of every module the file imports, relative imports resolved, at any depth (also inside
    functions and `if TYPE_CHECKING:` blocks: a lazy import is still a dependency).

    module: the file's dotted name, for a file outside the checkout (a violation a test plants in a temporary
      folder); by default it is found from the file's place in the checkout. A file named `__init__.py` is a package.
    """
    tree = ast.parse(path.read_text(), filename=str(path))
    out: set[str] = set()
    package = None
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if package is None:
                    name = module if module is not None else module_name(path)
                    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
            out.add(target)
            # `from pkg import sub` may import the submodule pkg.sub
            out |= {f"{target}.{alias.name}" for alias in node.names}
    return out


def violations(path: Path, forbidden: Iterable[str], module: str | None = None) -> list[str]:
    """The imports of `path` that are, or are inside, one of the forbidden modules (`module`: as imported_modules)."""
    forbidden = tuple(forbidden)
    return sorted(m for m in imported_modules(path, module) if is_within(m, forbidden))

"""Where the MJCF scenes, robots and textures live: the `rigbench.scenes` and `rigbench.robots` packages.

They are found through the import system, never by paths relative to a checkout, so an installed wheel and an
editable checkout resolve them the same way (pyproject.toml maps the top-level scenes/ and robots/ folders to them).
"""

from __future__ import annotations

import importlib.util
from functools import cache
from pathlib import Path


class AssetError(FileNotFoundError):
    """A scene or robot name that has no MJCF file."""


@cache
def package_dir(package: str) -> Path:
    """The folder of a package of data files (a namespace package: no __init__.py)."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        raise AssetError(f"package {package!r} is not installed; install rigbench (`pip install -e .`)")
    return Path(next(iter(spec.submodule_search_locations)))


def scenes_dir() -> Path:
    return package_dir("rigbench.scenes")


def robots_dir() -> Path:
    return package_dir("rigbench.robots")


def scene_path(name: str) -> Path:
    """A scene by name (scenes/<name>.xml), or an MJCF file given by absolute path."""
    path = Path(name) if Path(name).is_absolute() else scenes_dir() / f"{name}.xml"
    if not path.is_file():
        raise AssetError(f"no scene {name!r} (looked for {path}); known scenes: {known_scenes()}")
    return path


def robot_path(name: str) -> Path:
    path = robots_dir() / f"{name}.xml"
    if not path.is_file():
        known = sorted(p.stem for p in robots_dir().glob("*.xml"))
        raise AssetError(f"no robot {name!r} (looked for {path}); known robots: {known}")
    return path


def known_scenes() -> list[str]:
    return sorted(p.stem for p in scenes_dir().glob("*.xml"))

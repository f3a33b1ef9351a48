"""Where the MJCF files live. The package is installed editable, so these resolve inside the checkout."""

from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
ROBOTS_DIR = REPO_ROOT / "robots"
SCENES_DIR = REPO_ROOT / "scenes"


class AssetError(FileNotFoundError):
    """A scene or robot name that has no MJCF file."""


def scene_path(name: str) -> Path:
    path = SCENES_DIR / f"{name}.xml"
    if not path.is_file():
        known = sorted(p.stem for p in SCENES_DIR.glob("*.xml"))
        raise AssetError(f"no scene {name!r} (looked for {path}); known scenes: {known}")
    return path


def robot_path(name: str) -> Path:
    path = ROBOTS_DIR / f"{name}.xml"
    if not path.is_file():
        known = sorted(p.stem for p in ROBOTS_DIR.glob("*.xml"))
        raise AssetError(f"no robot {name!r} (looked for {path}); known robots: {known}")
    return path


def known_scenes() -> list[str]:
    return sorted(p.stem for p in SCENES_DIR.glob("*.xml"))

"""One installable package: pyproject.toml names every package folder of the checkout, and a wheel built from the
working tree installs and runs away from the checkout (no editable install, no PYTHONPATH, no checkout on sys.path).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import time
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"

# The checkout folders and the packages they install as (pyproject.toml, [tool.setuptools.package-dir]).
PACKAGE_DIRS = {
    "rigbench": "scenarios/_rigbench",
    "rigbench.algorithms": "algorithms",
    "rigbench.sim": "sim",
    "rigbench.scenarios": "scenarios",
    "rigbench.scenes": "scenes",
    "rigbench.robots": "robots",
}
# Folders of code: every folder below them that holds an __init__.py is a package that must be listed.
CODE_FOLDERS = ("sim", "algorithms", "scenarios")
# Packages of data files only (MJCF, textures), listed whether or not they have an __init__.py.
DATA_PACKAGES = {"rigbench.scenes", "rigbench.robots"}
# Package data the wheel must hold: checkout glob -> the folder it lands in inside the wheel.
PACKAGE_DATA = {
    "scenarios/suites/**/*.yaml": "rigbench/scenarios",
    "scenarios/baselines/*.json": "rigbench/scenarios",
    "scenes/*.xml": "rigbench/scenes",
    "scenes/textures/*.png": "rigbench/scenes",
    "robots/*.xml": "rigbench/robots",
}


def _setuptools_config() -> dict:
    return tomllib.loads(PYPROJECT.read_text())["tool"]["setuptools"]


def _package_of(folder: Path) -> str:
    """The dotted package a checkout folder installs as: the longest mapped folder above it, plus the rest."""
    rel = folder.relative_to(ROOT).as_posix()
    best = max((p for p, d in PACKAGE_DIRS.items() if rel == d or rel.startswith(d + "/")),
               key=lambda p: len(PACKAGE_DIRS[p]))
    rest = rel[len(PACKAGE_DIRS[best]):].strip("/")
    return ".".join([best, *rest.split("/")]) if rest else best


def checkout_packages() -> dict[str, str]:
    """package -> folder, for every package folder of the checkout."""
    found = {p: PACKAGE_DIRS[p] for p in DATA_PACKAGES}
    for top in CODE_FOLDERS:
        for init in sorted((ROOT / top).rglob("__init__.py")):
            folder = init.parent
            if "__pycache__" in folder.relative_to(ROOT).parts:
                continue
            found[_package_of(folder)] = folder.relative_to(ROOT).as_posix()
    return found


def test_pyproject_lists_every_package_folder():
    config = _setuptools_config()
    assert config.get("package-dir") == PACKAGE_DIRS, (
        f"pyproject.toml [tool.setuptools.package-dir] is {config.get('package-dir')}, expected {PACKAGE_DIRS}")
    listed = set(config.get("packages", []))
    found = checkout_packages()
    missing = {p: d for p, d in sorted(found.items()) if p not in listed}
    extra = sorted(listed - set(found))
    problems = []
    if missing:
        problems.append("add to pyproject.toml [tool.setuptools] packages (their folders would be left out of the "
                        "wheel): " + ", ".join(f'"{p}" ({d}/)' for p, d in missing.items()))
    if extra:
        problems.append("remove from pyproject.toml [tool.setuptools] packages (no such package folder in the "
                        "checkout): " + ", ".join(f'"{p}"' for p in extra))
    assert not problems, "\n".join(problems)


# --- the wheel, installed into a bare venv, run from an empty folder ---------------------------------------------

def _show(proc: subprocess.CompletedProcess) -> str:
    return (f"command: {' '.join(map(str, proc.args))}\nexit code: {proc.returncode}\n"
            f"--- stdout ---\n{proc.stdout}\n--- stderr ---\n{proc.stderr}")


def _run(cmd: list, *, env: dict, cwd: Path, timeout: float = 300, ok=(0,)) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(c) for c in cmd], env=env, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode in ok, _show(proc)
    return proc


def _clean_env() -> dict:
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP", "PYTHONUSERBASE", "VIRTUAL_ENV")}
    cache = Path(os.environ.get("XDG_CACHE_HOME", ROOT / ".cache"))
    mesa = Path(os.environ.get("MESA_SHADER_CACHE_DIR", cache / "mesa"))
    mesa.mkdir(parents=True, exist_ok=True)  # Mesa does not create its cache folder's parents itself
    env.update(MUJOCO_GL="egl", XDG_CACHE_HOME=str(cache), MESA_SHADER_CACHE_DIR=str(mesa), MPLBACKEND="Agg",
               RAY_USAGE_STATS_ENABLED="0", PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_INPUT="1",
               PIP_NO_CACHE_DIR="1", PYTHONNOUSERSITE="1")
    return env


def _copy_working_tree(dest: Path) -> None:
    """The working tree's files as git sees them (tracked and untracked, not ignored), uncommitted edits included."""
    if shutil.which("git") is None:
        pytest.skip("git is not installed: cannot tell the checkout's files from build outputs")
    proc = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.skip(f"not a git checkout: {proc.stderr.strip()}")
    for rel in sorted(set(filter(None, proc.stdout.split("\0")))):
        src = ROOT / rel
        if not src.is_file():  # deleted in the working tree, or a submodule
            continue
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dest / rel)


def _is_under(path: str | Path, folder: Path) -> bool:
    return Path(path).resolve().is_relative_to(folder.resolve())


# Run by the temporary venv's python: where everything comes from.
PROBE = r"""
import importlib.metadata, json, sys
import rigbench, rigbench.sim, rigbench.scenarios, rigbench.algorithms, rigbench.scenes, rigbench.robots
from rigbench.sim import assets
mods = {name: m for name, m in sys.modules.items() if name == "rigbench" or name.startswith("rigbench.")}
print(json.dumps({
    "version": rigbench.__version__,
    "files": {name: getattr(m, "__file__", None) or list(getattr(m, "__path__", [])) for name, m in mods.items()},
    "scenes_dir": str(assets.scenes_dir()), "robots_dir": str(assets.robots_dir()),
    "scene_office": str(assets.scene_path("office")),
    "distribution": str(importlib.metadata.distribution("rigbench").locate_file("")),
    "editable": sorted([n for n in sys.modules if "editable" in n.lower()]
                       + [repr(f) for f in sys.meta_path + sys.path_hooks if "editable" in repr(f).lower()]),
    "sys_path": sys.path,
}))
"""


@pytest.mark.slow
def test_wheel_installs_and_runs_outside_the_checkout(tmp_path):
    assert not _is_under(tmp_path, ROOT), f"the temporary folder {tmp_path} is inside the checkout {ROOT}"
    version = tomllib.loads(PYPROJECT.read_text())["project"]["version"]
    env = _clean_env()
    started = time.monotonic()

    # The wheel, built offline from a copy of the working tree (in-tree builds leave build/ and *.egg-info behind).
    src, wheels = tmp_path / "src", tmp_path / "wheels"
    _copy_working_tree(src)
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index", "-w", wheels, src],
         env=env, cwd=tmp_path)
    built = sorted(wheels.glob("rigbench-*.whl"))
    assert len(built) == 1, f"expected one rigbench wheel in {wheels}, found {[p.name for p in wheels.iterdir()]}"
    wheel = built[0]
    assert wheel.name.startswith(f"rigbench-{version}-"), f"{wheel.name} does not carry version {version}"

    names = set(zipfile.ZipFile(wheel).namelist())
    missing_data = []
    for pattern, into in PACKAGE_DATA.items():
        base = src / pattern.split("/")[0]
        files = sorted(src.glob(pattern))
        assert files, f"no checkout file matches {pattern}: the test's PACKAGE_DATA is out of date"
        missing_data += [f.relative_to(src).as_posix() for f in files
                         if f"{into}/{f.relative_to(base).as_posix()}" not in names]
    assert not missing_data, ("package data missing from the wheel (fix pyproject.toml "
                              f"[tool.setuptools.package-data]): {missing_data}")

    # A venv without pip; the wheel goes in first, while nothing else is visible to pip in it.
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", venv], env=env, cwd=tmp_path)
    python = venv / "bin" / "python"
    _run([sys.executable, "-m", "pip", "--python", python, "install", "--no-deps", "--no-index", wheel],
         env=env, cwd=tmp_path)
    # Then the dependencies already installed here, by .pth lines naming this venv's site-packages (and any that this
    # interpreter's own .pth files add). A folder a .pth line adds is not scanned for .pth files itself, so this venv's
    # __editable__ hook (the checkout) stays inactive; the probe below checks that.
    site = _run([python, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                env=env, cwd=tmp_path).stdout.strip()
    outer = dict.fromkeys([sysconfig.get_path("purelib"), sysconfig.get_path("platlib")]
                          + [p for p in sys.path if Path(p).name in ("site-packages", "dist-packages")])
    (Path(site) / "_rigbench_test_outer_site.pth").write_text("".join(f"{p}\n" for p in outer))

    empty = tmp_path / "empty"
    empty.mkdir()

    # (i) every rigbench module and data folder comes from the temporary venv, none from the checkout.
    proc = _run([python, "-c", PROBE], env=env, cwd=empty)
    probe = json.loads(proc.stdout.strip().splitlines()[-1])
    paths = {name: ([f] if isinstance(f, str) else f) for name, f in probe["files"].items()}
    paths.update({k: [probe[k]] for k in ("scenes_dir", "robots_dir", "scene_office", "distribution")})
    wrong = {name: ps for name, ps in paths.items() if not ps or not all(_is_under(p, venv) for p in ps)}
    assert not wrong, f"not inside the temporary venv {venv}: {json.dumps(wrong, indent=1)}\n{_show(proc)}"
    assert not probe["editable"], f"the outer editable install is active in the temporary venv: {probe['editable']}"
    assert not [p for p in probe["sys_path"] if p and _is_under(p, ROOT) and not _is_under(p, ROOT / ".venv")], (
        f"the checkout is on the temporary venv's sys.path: {probe['sys_path']}")
    assert probe["version"] == version, f"rigbench.__version__ is {probe['version']!r}, expected {version!r}"

    # (ii) the console script prints the metadata version.
    proc = _run([venv / "bin" / "rigbench", "--version"], env=env, cwd=empty)
    assert proc.stdout.strip() == f"rigbench {version}", _show(proc)

    # (iii) python -m rigbench.
    proc = _run([python, "-m", "rigbench", "--help"], env=env, cwd=empty)
    assert "Usage" in proc.stdout and "run" in proc.stdout, _show(proc)

    # (iv) a short run of a scenario, overrides as the smoke suite shortens camera_switch/static_block
    # (scenarios/suites/smoke.suite.yaml) and 3 s of sim time: scenario YAML, scene, robot and textures come from the
    # wheel. Exit 1 (a criterion failed) is expected of a run this short; the run itself must not fail.
    proc = _run([venv / "bin" / "rigbench", "run", "camera_switch/static_block", "--out", "out",
                 "--set", "duration_s=3", "--set", "rig.width_px=160", "--set", "rig.height_px=120",
                 "--set", "rig.focal_px=123.5", "--set", "selection.params.orb_features=125"],
                env=env, cwd=empty, ok=(0, 1))
    metrics_path = empty / "out" / "metrics.json"
    assert metrics_path.is_file(), f"no {metrics_path}\n{_show(proc)}"
    metrics = json.loads(metrics_path.read_text())
    assert metrics.get("status") in ("passed", "failed"), (
        f"status {metrics.get('status')!r}: {metrics.get('error')}\n{metrics.get('traceback')}\n{_show(proc)}")
    assert metrics.get("rigbench") == version, f"metrics.json names rigbench {metrics.get('rigbench')!r}"
    print(f"wheel built, installed and run in {time.monotonic() - started:.1f} s")

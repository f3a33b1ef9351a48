"""Provenance of a run and of a batch: what made a result, so two results can be told apart by more than numbers.

A run's `metrics.json` carries a `provenance` object:

    rigbench        the installed rigbench version
    scenario_hash   ScenarioSpec.content_hash() of the resolved scenario (file plus overrides)
    git             {"commit", "dirty", "folder"} of the repository holding the scenario file, or None where there is
                    none (an installed wheel, no git on the machine)
    libraries       {"mujoco", "opencv", "numpy", "open3d", "gtsam", "rerun"}: installed versions (None when absent)
    machine         {"cpu_count", "gl_backend" (MUJOCO_GL), "gl_renderer" (GL_RENDERER of the run's context)}

Library versions come from the installed distributions' metadata (importlib.metadata), never from importing the
libraries (open3d takes seconds to import). Everything static is computed once per process; the git state once per
folder; the GL renderer is read, once, while the sensor suite's GL context is current (the runner asks).

A batch's `summary.json` and a baseline carry a top-level `provenance`: the libraries and machine of the first run
that recorded any (`batch_provenance`), and `libraries_seen`, every distinct version of each library over the
runs. The gate compares the libraries of a batch with those of its baseline (`library_differences`) and warns.
"""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
from collections.abc import Iterable, Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

# The name a result uses for a library -> the distributions that install it (the first one found counts).
LIBRARIES: dict[str, tuple[str, ...]] = {
    "mujoco": ("mujoco",),
    "opencv": ("opencv-python-headless", "opencv-python", "opencv-contrib-python-headless",
               "opencv-contrib-python"),
    "numpy": ("numpy",),
    "open3d": ("open3d-cpu", "open3d"),
    "gtsam": ("gtsam",),
    "rerun": ("rerun-sdk",),
}
GIT_TIMEOUT_S = 5.0


@functools.cache
def library_versions() -> dict[str, str | None]:
    """{library: installed version, or None when not installed}, from the distributions' metadata."""
    out: dict[str, str | None] = {}
    for name, dists in LIBRARIES.items():
        out[name] = None
        for dist in dists:
            try:
                out[name] = metadata.version(dist)
                break
            except metadata.PackageNotFoundError:
                continue
    return out


@functools.cache
def rigbench_version() -> str:
    from rigbench import __version__

    return __version__


def _git(folder: Path, *args: str) -> str | None:
    exe = shutil.which("git")
    if exe is None:
        return None
    try:
        proc = subprocess.run([exe, "-C", str(folder), *args], capture_output=True, text=True, timeout=GIT_TIMEOUT_S,
                              stdin=subprocess.DEVNULL, env={**os.environ, "GIT_OPTIONAL_LOCKS": "0"})
    except (OSError, subprocess.SubprocessError):
        return None
    return proc.stdout if proc.returncode == 0 else None


def _git_state(folder: str) -> dict[str, Any] | None:
    # Asked per run, never cached: in a notebook the files change between runs (two git calls, a few milliseconds).
    path = Path(folder)
    if not path.is_dir():
        return None
    commit = _git(path, "rev-parse", "HEAD")
    if commit is None or not commit.strip():
        return None
    status = _git(path, "status", "--porcelain", "--", ".")
    return {"commit": commit.strip(), "dirty": None if status is None else bool(status.strip()), "folder": folder}


def git_state(scenario_file: Path | str | None) -> dict[str, Any] | None:
    """{"commit", "dirty", "folder"} of the git repository holding the scenario file (dirty: anything uncommitted
    under the file's folder), or None when there is no file, no git, or no repository (an installed wheel)."""
    if scenario_file is None:
        return None
    path = Path(scenario_file).resolve()
    folder = path if path.is_dir() else path.parent
    return _git_state(str(folder))


_renderer: str | None = None


def gl_renderer() -> str | None:
    """GL_RENDERER of the GL context current in this thread (None when there is none or it cannot be read).

    Read once per process when it succeeds: the sensor suite's context is the only one a run makes."""
    global _renderer
    if _renderer is not None:
        return _renderer
    try:
        from OpenGL import GL  # PyOpenGL; mujoco has set PYOPENGL_PLATFORM for the backend MUJOCO_GL chose

        value = GL.glGetString(GL.GL_RENDERER)
    except Exception:  # noqa: BLE001 - no PyOpenGL, no context, a platform PyOpenGL cannot load: unknown
        return None
    if not value:
        return None
    _renderer = value.decode(errors="replace") if isinstance(value, bytes) else str(value)
    return _renderer


@functools.cache
def _cpu_count() -> int | None:
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count()


def machine(renderer: str | None = None) -> dict[str, Any]:
    """{"cpu_count", "gl_backend", "gl_renderer"} of this process."""
    return {"cpu_count": _cpu_count(), "gl_backend": os.environ.get("MUJOCO_GL"),
            "gl_renderer": renderer if renderer is not None else _renderer}


def run_provenance(*, scenario_hash: str, scenario_file: Path | str | None = None,
                   renderer: str | None = None) -> dict[str, Any]:
    """The `provenance` object of a run's metrics.json."""
    return {"rigbench": rigbench_version(), "scenario_hash": scenario_hash, "git": git_state(scenario_file),
            "libraries": dict(library_versions()), "machine": machine(renderer)}


def _libraries_of(doc: Mapping[str, Any]) -> dict[str, Any] | None:
    prov = doc.get("provenance")
    libs = prov.get("libraries") if isinstance(prov, Mapping) else None
    return dict(libs) if isinstance(libs, Mapping) else None


def batch_provenance(docs: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """The top-level `provenance` of summary.json: the libraries and machine of the first run that recorded them
    (this process's where none did), and `libraries_seen`: {library: sorted distinct versions over the runs}."""
    first: Mapping[str, Any] | None = None
    seen: dict[str, set[str]] = {}
    for doc in docs:
        libs = _libraries_of(doc)
        if libs is None:
            continue
        if first is None:
            first = doc["provenance"]
        for name, version in libs.items():
            if isinstance(version, str):
                seen.setdefault(str(name), set()).add(version)
    if first is None:
        libraries, mach = dict(library_versions()), machine()
        seen = {k: {v} for k, v in libraries.items() if v is not None}
    else:
        libraries = dict(first.get("libraries") or {})
        mach = dict(first["machine"]) if isinstance(first.get("machine"), Mapping) else machine()
    return {"rigbench": rigbench_version(), "libraries": libraries, "machine": mach,
            "libraries_seen": {k: sorted(v) for k, v in sorted(seen.items())}}


def _versions(prov: Any) -> dict[str, set[str]] | None:
    """{library: versions} of a summary's or baseline's provenance (libraries_seen where given), or None."""
    if not isinstance(prov, Mapping):
        return None
    seen = prov.get("libraries_seen")
    if isinstance(seen, Mapping):
        return {str(k): {str(v) for v in vs} for k, vs in seen.items() if isinstance(vs, list)}
    libs = prov.get("libraries")
    if isinstance(libs, Mapping):
        return {str(k): {str(v)} for k, v in libs.items() if v is not None}
    return None


def library_differences(batch: Any, baseline: Any) -> list[str]:
    """Lines naming each library whose versions differ between a batch's provenance and its baseline's ("numpy:
    baseline 2.4.6, batch 2.5.0"). Empty when they agree or either side recorded none (an old baseline)."""
    now, then = _versions(batch), _versions(baseline)
    if now is None or then is None:
        return []
    out = []
    for name in sorted(set(now) | set(then)):
        a, b = then.get(name, set()), now.get(name, set())
        if a != b:
            out.append(f"{name}: baseline {', '.join(sorted(a)) or 'absent'}, batch {', '.join(sorted(b)) or 'absent'}")
    return out


__all__ = ["LIBRARIES", "library_versions", "git_state", "gl_renderer", "machine", "run_provenance",
           "batch_provenance", "library_differences"]

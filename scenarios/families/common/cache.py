"""Where families cache what their offline stages build (view databases, floor calibrations), and the source and
scene hashes that key such a cache to the code and the scene it came from."""

from __future__ import annotations

import fcntl
import hashlib
import importlib.util
import io
import os
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np


def cache_dir() -> Path:
    """$RIGBENCH_CACHE, else $XDG_CACHE_HOME/rigbench, else ~/.cache/rigbench."""
    if os.environ.get("RIGBENCH_CACHE"):
        return Path(os.environ["RIGBENCH_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "rigbench"


def source_hash(modules: Sequence[str]) -> str:
    """SHA-256 of the source files of `modules`, in order: any change to the code a cached thing comes from makes a
    new key, so a version constant someone forgot to bump never leaves a stale one in use."""
    digest = hashlib.sha256()
    for name in modules:
        origin = importlib.util.find_spec(name).origin
        digest.update(name.encode() + b"\0" + Path(origin).read_bytes() + b"\0")
    return digest.hexdigest()


def scene_sha256(scene: str) -> str:
    """SHA-256 of a scene's MJCF file: what a cache or a map built in that scene is keyed to."""
    from rigbench.sim.assets import scene_path

    return hashlib.sha256(scene_path(scene).read_bytes()).hexdigest()


def cached_arrays(path: Path, build: Callable[[], dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """The arrays cached at `path` (.npz), else `build()`'s, written there atomically. A lock file beside it makes
    concurrent runs of a batch build once; an unreadable cache is built again."""
    from rigbench.scenarios.atomic import write_bytes

    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if path.is_file():
            try:
                with np.load(path, allow_pickle=False) as z:
                    return {k: z[k] for k in z.files}
            except (OSError, ValueError):
                pass
        arrays = build()
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        write_bytes(path, buf.getvalue())
        return arrays

"""Where a run writes: checked before anything is simulated, and filled so that no two runs' files ever mix.

- `check_output_dir` / `check_output_file` refuse, before the world is built, a path that is a file where a folder
  is needed (or the reverse), whose nearest existing parent cannot be written, or that already holds something
  (unless forced). Each raises OutputPathError naming the path (exit code 2 at the command line).
- `staged_dir` writes a run into a fresh hidden folder beside the target and moves it into place at the end, so
  a reused `--out` never keeps another run's timeline or plots, and a run killed half-way leaves no half-written
  folder under the target's name.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from rigbench.scenarios.errors import ScenarioError


class OutputPathError(ScenarioError):
    """An output path that cannot be used. Exit code 2."""


def _writable_parent(path: Path, option: str) -> None:
    parent = path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise OutputPathError(str(path), option, f"{parent} is a file, so nothing can be created below it")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputPathError(str(path), option, f"{parent} is not writable")


def check_output_dir(path: Path, *, option: str = "--out", force: bool = False) -> None:
    """A folder a run may write into (it need not exist yet)."""
    path = Path(path)
    if path.resolve() == Path(path.resolve().anchor):
        raise OutputPathError(str(path), option, "is the root of the file system; give a folder of its own")
    if path.exists():
        if not path.is_dir():
            raise OutputPathError(str(path), option, "exists and is not a folder")
        if any(path.iterdir()) and not force:
            raise OutputPathError(str(path), option, "is not empty: another run's files would mix with this one's; "
                                  "give a new folder, or --force to replace it")
        if not os.access(path.parent if path.parent.exists() else path, os.W_OK | os.X_OK):
            raise OutputPathError(str(path), option, "its parent folder is not writable")
        return
    _writable_parent(path, option)


def check_output_file(path: Path, *, option: str, force: bool = False) -> None:
    """A file a run may write (it need not exist yet)."""
    path = Path(path)
    if path.is_dir():
        raise OutputPathError(str(path), option, "is a folder; give a file name")
    if path.exists() and not force:
        raise OutputPathError(str(path), option, "exists; give a new file, or --force to replace it")
    _writable_parent(path, option)


@contextmanager
def staged_dir(target: Path) -> Iterator[Path]:
    """A fresh folder to fill; on a normal exit it replaces `target` (whatever was there goes), on an exception it
    is removed and `target` is left as it was."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    # A fresh name per call (not per process): two runs of one process never share a staging folder.
    stage = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.partial-"))
    umask = os.umask(0)  # mkdtemp makes the folder private (0700); the run folder gets the usual permissions
    os.umask(umask)
    stage.chmod(0o777 & ~umask)
    try:
        yield stage
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    old = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.old-"))
    os.rmdir(old)
    if target.exists():
        target.rename(old)
    try:
        stage.rename(target)
    except OSError:
        if old.exists():
            old.rename(target)  # put the previous run back rather than lose both
        shutil.rmtree(stage, ignore_errors=True)
        raise
    shutil.rmtree(old, ignore_errors=True)

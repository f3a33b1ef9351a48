"""rigbench: a MuJoCo testbed for multi-camera robot perception.

This is the `rigbench` package itself. Its parts live in the checkout's top-level folders and are installed under
it (pyproject.toml, `package-dir`): `rigbench.sim` (sim/), `rigbench.algorithms` (algorithms/), `rigbench.scenarios`
(scenarios/), and the MJCF assets as `rigbench.scenes` and `rigbench.robots`. Importing `rigbench` imports none of
them, so `rigbench.algorithms` on a robot never pulls in the simulator.
"""

from __future__ import annotations

from importlib import metadata

try:
    __version__ = metadata.version("rigbench")
except metadata.PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = ["__version__"]

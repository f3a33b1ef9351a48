"""rigbench: a MuJoCo testbed for multi-camera robot perception.

This is the `rigbench` package itself. Its parts live in the checkout's top-level folders and are installed under
it (pyproject.toml, `package-dir`): `rigbench.sim` (sim/), `rigbench.algorithms` (algorithms/), `rigbench.scenarios`
(scenarios/), and the MJCF assets as `rigbench.scenes` and `rigbench.robots`. Importing `rigbench` imports none of
them, so `rigbench.algorithms` on a robot never pulls in the simulator.

The Python API (README.md, "Python API"; `rigbench.scenarios.api`), imported on first use:

- `rigbench.load(scenario, set={...})` -> the validated scenario spec
- `rigbench.run(spec_or_name, seed=..., out=None, rerun=None)` -> the run's result (metrics, criteria, frames,
  status); writes nothing unless asked
- `rigbench.batch(suite_or_files, seeds=..., workers=..., engine=...)` -> `.table` (pandas DataFrame), `.summary`
- `rigbench.check(results, baseline)` -> the gate's verdicts
- `rigbench.scenarios_list(tag=...)` -> the scenarios known
- `rigbench.RigbenchError`: the root of every bad-input error (exit code 2 at the command line)
"""

from __future__ import annotations

from importlib import metadata
from typing import TYPE_CHECKING, Any

try:
    __version__ = metadata.version("rigbench")
except metadata.PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"

if TYPE_CHECKING:  # pragma: no cover
    from rigbench.scenarios.api import BatchResult, CheckResult, batch, check, load, run
    from rigbench.scenarios.errors import ScenarioError as RigbenchError

# name here -> name in rigbench.scenarios.api (PEP 562: the API's modules are imported when first used)
_API = {"load": "load", "run": "run", "batch": "batch", "check": "check", "scenarios_list": "scenarios",
        "BatchResult": "BatchResult", "CheckResult": "CheckResult", "RigbenchError": "RigbenchError"}

__all__ = ["__version__", *_API]


def __getattr__(name: str) -> Any:
    if name in _API:
        from rigbench.scenarios import api

        value = getattr(api, _API[name])
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rigbench' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_API})

"""What a worker does with one planned run: load it, run it, write its metrics.json. Also the error documents
that the batch writes itself for runs that never reported (timeout, a worker that died).

Worker side: this module imports neither mujoco nor the simulator at import time, so that a spawned or Ray
worker sets MUJOCO_GL before anything imports mujoco.
"""

from __future__ import annotations

import json
import math
import os
import time
import traceback
from pathlib import Path
from typing import Any

from rigbench.scenarios import __version__
from rigbench.scenarios.atomic import write_json
from rigbench.scenarios.batch.contract import METRICS_FILE
from rigbench.scenarios.batch.plan import PlannedRun
from rigbench.scenarios.errors import ScenarioError

def prepare_worker(render_threads: int | None = None) -> None:
    """Called first in every worker process: headless GL unless the caller chose a backend, then the imports.

    Args:
      render_threads: rasteriser threads for Mesa's software GL (llvmpipe), unless LP_NUM_THREADS is set. llvmpipe
        starts one thread per core in every process; with several workers on few cores they fight (smoke suite,
        2 workers on 2 cores: 15.1 s with the default, 10.8 s with 1 thread each). Ignored by GPU drivers.
    """
    os.environ.setdefault("MUJOCO_GL", "egl")
    if render_threads is not None:
        os.environ.setdefault("LP_NUM_THREADS", str(max(1, render_threads)))
    import rigbench.scenarios.loader  # noqa: F401  - paid once per worker, not once per run
    import rigbench.scenarios.runner  # noqa: F401


def error_document(run: PlannedRun, error: str, tb: str | None, *, wall_s: float = 0.0,
                   scenario_hash: str = "") -> dict[str, Any]:
    """A metrics.json for a run that failed before or outside scenarios.runner.run (same schema, status error).

    scenario_hash: the run's ScenarioSpec.content_hash() where it is known (a timeout: the scenario loaded, and
      `--resume` keeps the result while the scenario stays the same); "" where it is not (the file did not load, the
      worker never started): `--resume` then runs it again.
    """
    return {"scenario": run.scenario, "seed": run.seed, "rigbench": __version__, "scenario_hash": scenario_hash,
            "passed": False, "status": "error", "metrics": {}, "criteria": [], "sim_s": 0.0, "wall_s": wall_s,
            "frames": {}, "frames_expected": {}, "parameters": run.parameters, "error": error, "traceback": tb}


def scenario_hash(run: PlannedRun) -> str | None:
    """ScenarioSpec.content_hash() of the run's scenario with its overrides, as a worker would load it now; None
    when it does not load. The loader imports no simulator: the batch's parent process calls this."""
    from rigbench.scenarios.loader import load

    try:
        return load(run.source, run.overrides).content_hash()
    except Exception:  # noqa: BLE001 - ScenarioError, or a loader bug: either way the run must be run again
        return None


def execute_run(run: PlannedRun, run_dir: Path) -> dict[str, Any]:
    """Load and run one planned run into run_dir; never raises. Returns the metrics.json document it wrote.

    A scenario file that fails to load is an errored run (the ScenarioError text is its error), not a batch abort.
    """
    from rigbench.scenarios.loader import load, resolve
    from rigbench.scenarios.runner import run as run_scenario

    t0 = time.perf_counter()
    try:
        spec = load(run.source, run.overrides)
    except Exception as exc:  # noqa: BLE001 - ScenarioError, or a loader bug: recorded either way
        doc = error_document(run, str(exc) if isinstance(exc, ScenarioError) else f"{type(exc).__name__}: {exc}",
                             traceback.format_exc(), wall_s=time.perf_counter() - t0)
        write_json(Path(run_dir) / METRICS_FILE, doc)
        return doc
    result = run_scenario(spec, seed=run.seed, out_dir=Path(run_dir), parameters=run.parameters,
                          scenario_file=resolve(run.source))
    return result.to_json()


STATUSES = ("passed", "failed", "error")


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def result_problem(doc: Any) -> str | None:
    """Why a metrics.json document is not a result the batch can use (None when it is one).

    Checks every field the batch reads (the table, summary.json, junit.xml and `--resume`), with the types the
    runner writes; metric values may be NaN or null, as contract.RunDoc allows. A hand-edited or truncated-and-
    rewritten file that is valid JSON but of another shape is "not done": `--resume` runs it again.
    """
    if not isinstance(doc, dict):
        return f"not a JSON object ({type(doc).__name__})"
    if doc.get("status") not in STATUSES:
        return f"status {doc.get('status')!r} is not one of {', '.join(STATUSES)}"
    metrics = doc.get("metrics", {})
    if not isinstance(metrics, dict):
        return "metrics is not a mapping"
    for name, value in metrics.items():
        if not (value is None or _number(value)):
            return f"metric {name!r} is {value!r}, not a number"
    if not isinstance(doc.get("passed", False), bool):
        return "passed is not true or false"
    if not _number(doc.get("wall_s", 0.0)) or not math.isfinite(doc.get("wall_s", 0.0)):
        return "wall_s is not a finite number"
    for key in ("error", "traceback", "scorer"):
        if doc.get(key) is not None and not isinstance(doc[key], str):
            return f"{key} is not a string"
    for key in ("scenario_hash", "rigbench"):
        if key in doc and not isinstance(doc[key], str):
            return f"{key} is not a string"
    criteria = doc.get("criteria", [])
    if not isinstance(criteria, list) or not all(isinstance(c, dict) for c in criteria):
        return "criteria is not a list of objects"
    return None


def read_result(run_dir: Path) -> dict[str, Any] | None:
    """The run's metrics.json, or None when there is none, it is not JSON, or it is not of a result's shape
    (result_problem): then the run is not done."""
    try:
        doc = json.loads((Path(run_dir) / METRICS_FILE).read_text())
    except (OSError, ValueError):
        return None
    return doc if result_problem(doc) is None else None

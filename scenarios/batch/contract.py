"""The batch directory contract, read by the gate and the report (and written by the batch).

    DIR/plan.json                   the planned runs: run_id, scenario, variant, seed (plan.py writes it)
    DIR/runs/<run_id>/metrics.json  one run's result (runner.RunResult.to_json): scenario, seed, scorer, family,
                                    status, metrics, criteria, figures (PNGs next to it), error, traceback
    DIR/summary.json                per scenario key: scenario, variant, scorer, runs, passed, errors, pass_rate and
                                    per-metric statistics over seeds (table.py writes it)
    DIR/results.parquet, results.csv, junit.xml

A scenario key is the scenario name, plus "[variant]" when the run has parameter overrides; the run id is
"<scenario with / as __>/seed_<n>[__<variant>]".
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rigbench.scenarios.errors import ScenarioError

METRICS_FILE = "metrics.json"
SUMMARY_FILE = "summary.json"
PLAN_FILE = "plan.json"
RUNS_DIR = "runs"


class GateInputError(ScenarioError):
    """A batch directory or a baseline that cannot be read: names the file. Exit code 2."""


def scenario_key(scenario: str, variant: str) -> str:
    """The summary's key: the scenario name, plus "[variant]" when the run has parameter overrides."""
    return f"{scenario}[{variant}]" if variant else scenario


def family_of(scenario: str) -> str:
    """The report's grouping: the first path component of a scenario name (`camera_switch/static_block`)."""
    return scenario.split("/", 1)[0]


@dataclass(frozen=True, slots=True, eq=False)
class RunRecord:
    """One run of a batch as the gate and the report see it. `doc` is None when the run wrote no metrics.json."""

    run_id: str
    scenario: str
    variant: str
    seed: int | None
    run_dir: Path
    doc: Mapping[str, Any] | None

    @property
    def key(self) -> str:
        return scenario_key(self.scenario, self.variant)

    @property
    def family(self) -> str:
        return family_of(self.scenario)

    @property
    def status(self) -> str:
        return "missing" if self.doc is None else str(self.doc.get("status", "error"))

    @property
    def figures(self) -> list[Path]:
        """The PNGs the run says it wrote, that are there (a name that would leave the run folder is ignored)."""
        names = (self.doc or {}).get("figures") or []
        out = []
        for name in names:
            path = self.run_dir / str(name)
            if isinstance(name, str) and "/" not in name and "\\" not in name and path.is_file():
                out.append(path)
        return out


def read_json(path: Path, *, what: str) -> dict[str, Any]:
    """A JSON object from a contract file, or GateInputError naming the file."""
    if not path.is_file():
        raise GateInputError(str(path), "(file)", f"not found; expected {what}")
    try:
        doc = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise GateInputError(str(path), "(json)", f"cannot be read: {exc}") from None
    if not isinstance(doc, dict):
        raise GateInputError(str(path), "(top level)", "expected a JSON object")
    return doc


def load_summary(batch_dir: Path) -> dict[str, Any]:
    """`DIR/summary.json` of a batch, checked for the fields the gate reads.

    Raises:
      GateInputError: the file is absent, not JSON, or lacks `scenarios`.
    """
    path = Path(batch_dir) / SUMMARY_FILE
    doc = read_json(path, what="a batch summary (run `rigbench batch` first)")
    scenarios = doc.get("scenarios")
    if not isinstance(scenarios, dict):
        raise GateInputError(str(path), "scenarios", "expected a mapping of scenario key -> statistics")
    for key, entry in scenarios.items():
        if not isinstance(entry, dict) or not isinstance(entry.get("metrics", {}), dict):
            raise GateInputError(str(path), f"scenarios.{key}", "expected {scenario, runs, pass_rate, metrics: {...}}")
    return doc


def read_run_doc(path: Path) -> dict[str, Any] | None:
    """A run's metrics.json, or None when it is absent or unreadable."""
    try:
        doc = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    return doc if isinstance(doc, dict) else None


def load_runs(batch_dir: Path) -> list[RunRecord]:
    """Every run of a batch: the plan's runs in plan order, then any run directory the plan does not list."""
    batch_dir = Path(batch_dir)
    runs_dir = batch_dir / RUNS_DIR
    planned: list[dict[str, Any]] = []
    plan_path = batch_dir / PLAN_FILE
    if plan_path.is_file():
        try:
            planned = list(json.loads(plan_path.read_text()).get("runs") or [])
        except (OSError, UnicodeDecodeError, json.JSONDecodeError, AttributeError) as exc:
            raise GateInputError(str(plan_path), "(json)", f"cannot be read: {exc}") from None
    records: list[RunRecord] = []
    seen: set[str] = set()
    for entry in planned:
        run_id = str(entry["run_id"])
        seen.add(run_id)
        doc = read_run_doc(runs_dir / run_id / METRICS_FILE)
        records.append(RunRecord(run_id, str(entry.get("scenario") or (doc or {}).get("scenario", run_id)),
                                 str(entry.get("variant") or ""), entry.get("seed"), runs_dir / run_id, doc))
    for path in sorted(runs_dir.rglob(METRICS_FILE)) if runs_dir.is_dir() else []:
        run_id = path.parent.relative_to(runs_dir).as_posix()
        if run_id in seen:
            continue
        doc = read_run_doc(path)
        last = run_id.rsplit("/", 1)[-1]
        # run_id = "<scenario>/seed_<n>[__<variant>]": the variant follows the first "__".
        variant = last.split("__", 1)[1] if "__" in last else ""
        scenario = str((doc or {}).get("scenario") or run_id.rsplit("/", 1)[0].replace("__", "/"))
        records.append(RunRecord(run_id, scenario, variant, (doc or {}).get("seed"), path.parent, doc))
    return records

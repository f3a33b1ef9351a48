"""The batch directory contract, read by the gate and the report (and written by the batch).

    DIR/plan.json                   the planned runs: run_id, scenario, variant, seed (plan.py writes it)
    DIR/runs/<run_id>/metrics.json  one run's result (runner.RunResult.to_json): scenario, seed, scorer, family,
                                    status, metrics, criteria, figures (PNGs next to it), error, traceback
    DIR/summary.json                per scenario key: scenario, variant, scorer, runs, passed, errors, pass_rate and
                                    per-metric statistics over seeds (table.py writes it)
    DIR/results.parquet, results.csv, junit.xml

A scenario key is the scenario name, plus "[variant]" when the run has parameter overrides; the run id is
"<scenario with / as __>/seed_<n>[__<variant>]".

Every file is read through a pydantic model below (PlanFile, RunDoc, BatchSummary, and the gate's BaselineFile),
so a file of the wrong shape is a GateInputError naming the file and the field (exit code 2), never a traceback
further on. summary.json and a baseline are strict JSON with finite numbers only: a metric that was NaN or inf in
some runs is counted in the summary (`n_nonfinite`), not dropped. A run's metrics.json may hold NaN (the runner
writes what the metric was); one that is not JSON at all is a "missing" run, one of the wrong shape is exit 2.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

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


# ------------------------------------------------------------------------------------------------- the models
#
# Strict types throughout: a bool or a string is not a number, an int is one. Numbers the gate compares are finite
# (JSON has no NaN; Python's json reads the `NaN` / `Infinity` literals and `1e999`, the strict readers below refuse
# them). Unknown fields are kept where a newer writer may add some (summary, run documents, plan), and refused in a
# baseline's metric entry (a misspelt `tolerence` must not pass for a missing field). `rigbench schema baseline`
# and `rigbench schema summary` print the JSON Schemas of BaselineFile and BatchSummary.

Finite = Annotated[float, Field(allow_inf_nan=False)]
Fraction = Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)]
Count = Annotated[int, Field(ge=0)]
Worse = Literal["higher", "lower", "both"]

_STRICT = ConfigDict(strict=True, extra="allow")


class BaselineMetric(BaseModel):
    """What a metric of one scenario is expected to be: the gate fails a move past `tolerance` towards `worse`."""

    model_config = ConfigDict(strict=True, extra="forbid")

    expected: Finite = Field(description="the mean over seeds of the batch the baseline was made from")
    tolerance: Annotated[float, Field(ge=0.0, allow_inf_nan=False)] = Field(
        description="how far the metric may move towards `worse` before it is a regression (finite, >= 0)")
    worse: Worse = Field(description="which direction of change is a regression")


class BaselinePassRate(BaselineMetric):
    """The pass rate of a scenario key: a fraction, and a lower one is worse."""

    expected: Fraction = Field(description="the fraction of the scenario's runs that passed")
    worse: Literal["lower"] = Field(description="a lost pass is a regression")


class BaselineScenario(BaseModel):
    """The metrics of one scenario key. `pass_rate` is required; every other field is a metric."""

    model_config = ConfigDict(strict=True, extra="allow")
    __pydantic_extra__: dict[str, BaselineMetric] = Field(init=False)

    pass_rate: BaselinePassRate

    def metrics(self) -> dict[str, BaselineMetric]:
        return {"pass_rate": self.pass_rate, **(self.__pydantic_extra__ or {})}


class BaselineFile(BaseModel):
    """A baseline (scenarios/baselines/<suite>.json): per scenario key and metric, what the gate expects."""

    model_config = ConfigDict(strict=True, extra="allow", title="rigbench baseline")

    suite: str | None = None
    created_from: str | None = None
    rigbench: str | None = None
    scenarios: dict[str, BaselineScenario] = Field(
        min_length=1, description="per scenario key (name, plus [variant]): its metrics")


class MetricStats(BaseModel):
    """A metric of one scenario key over its runs. The statistics are over the finite values (null when none is);
    `n` counts every run that reported the metric, `n_nonfinite` those whose value was NaN, inf or null."""

    model_config = _STRICT

    n: Count
    n_finite: Count | None = Field(default=None, description="absent in summaries of rigbench <= 0.1: then n")
    n_nonfinite: Count = Field(default=0, description="absent in summaries of rigbench <= 0.1: then 0")
    mean: Finite | None = None
    std: Finite | None = None
    min: Finite | None = None
    max: Finite | None = None
    ci95_low: Finite | None = None
    ci95_high: Finite | None = None

    @model_validator(mode="after")
    def _counts(self) -> MetricStats:
        finite = self.n - self.n_nonfinite if self.n_finite is None else self.n_finite
        if finite < 0 or finite + self.n_nonfinite != self.n:
            raise ValueError(f"n ({self.n}) must be n_finite ({self.n_finite}) + n_nonfinite ({self.n_nonfinite})")
        return self

    @property
    def value(self) -> float:
        """The number the gate compares: the mean, or NaN when any run's value was not a finite number."""
        if self.n_nonfinite or self.mean is None:
            return math.nan
        return self.mean


class ScenarioSummary(BaseModel):
    """One scenario key of a batch: its runs, pass rate and per-metric statistics over seeds."""

    model_config = _STRICT

    scenario: str
    variant: str = ""
    scorer: str | None = None
    runs: Count
    passed: Count
    errors: Count
    pass_rate: Fraction
    metrics: dict[str, MetricStats]


class BatchSummary(BaseModel):
    """DIR/summary.json of a batch (scenarios/batch/table.py writes it; the gate and the report read it)."""

    model_config = ConfigDict(strict=True, extra="allow", title="rigbench batch summary")

    suite: str | None = None
    rigbench: str | None = None
    planned: Count | None = Field(default=None, description="runs planned; more than `runs`: interrupted")
    runs: Count
    passed: Count
    failed: Count
    errors: Count
    scenarios: dict[str, ScenarioSummary]


def _run_id(value: str) -> str:
    parts = PurePosixPath(value).parts
    if not value or "\\" in value or value.startswith("/") or any(p in ("", ".", "..") for p in parts):
        raise ValueError(f"expected a relative path under runs/ like 'drive__office_loop/seed_0', got {value!r}")
    return value


class PlanEntry(BaseModel):
    model_config = _STRICT

    run_id: str
    scenario: str | None = None
    variant: str | None = None
    seed: int | None = None

    @field_validator("run_id")
    @classmethod
    def _relative(cls, value: str) -> str:
        return _run_id(value)


class PlanFile(BaseModel):
    """DIR/plan.json: the planned runs (plan.py writes it)."""

    model_config = ConfigDict(strict=True, extra="allow", title="rigbench batch plan")

    suite: str | None = None
    runs: list[PlanEntry]


class CriterionDoc(BaseModel):
    model_config = _STRICT

    name: str | None = None
    metric: str | None = None
    success: str | None = None
    acceptable: str | None = None
    level: str | None = None
    passed: bool | None = None
    actual: float | None = None  # NaN allowed: the runner records what the metric was


class RunDoc(BaseModel):
    """DIR/runs/<run_id>/metrics.json (runner.RunResult.to_json). Metric values may be NaN or inf: the runner
    writes them as Python's json does, and the summary counts them."""

    model_config = ConfigDict(strict=True, extra="allow", title="rigbench run result")

    status: str
    scenario: str | None = None
    seed: int | None = None
    scorer: str | None = None
    family: str | None = None
    passed: bool | None = None
    metrics: dict[str, float | None] = {}
    criteria: list[CriterionDoc] = []
    figures: list[str] = []
    error: str | None = None
    traceback: str | None = None


SCHEMAS: dict[str, type[BaseModel]] = {"baseline": BaselineFile, "summary": BatchSummary}


def json_schema(name: str) -> dict[str, Any]:
    """The published JSON Schema of a contract file ("baseline" or "summary")."""
    schema = SCHEMAS[name].model_json_schema()
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **schema}


# ---------------------------------------------------------------------------------------------------- reading


def _loads(text: str, *, strict: bool) -> tuple[Any, list[str]]:
    """JSON, and the non-finite number literals it held (NaN, Infinity, -Infinity, 1e999: never strict JSON)."""
    bad: list[str] = []
    if not strict:
        return json.loads(text), bad

    def constant(name: str) -> float:
        bad.append(name)
        return float(name)

    def number(literal: str) -> float:
        value = float(literal)
        if not math.isfinite(value):
            bad.append(literal)
        return value

    return json.loads(text, parse_constant=constant, parse_float=number), bad


def _invalid(path: Path, exc: ValidationError, *, bad: list[str] = ()) -> GateInputError:
    """The first problem pydantic found, as a GateInputError naming the file and the field."""
    errors = exc.errors(include_url=False)
    first = errors[0]
    field = ".".join(str(p) for p in first["loc"]) or "(top level)"
    got = repr(first.get("input"))
    got = got if len(got) <= 80 else got[:77] + "..."
    message = f"{first['msg']}, got {got}"
    if bad:
        message += f" (the file holds {bad[0]}: a baseline or summary holds finite numbers only, strict JSON)"
    if len(errors) > 1:
        message += f" (and {len(errors) - 1} more problems)"
    return GateInputError(str(path), field, message)


def read_json(path: Path, *, what: str, strict: bool = True) -> dict[str, Any]:
    """A JSON object from a contract file, or GateInputError naming the file.

    strict: refuse the NaN / Infinity literals (and numbers too large for a float), which Python's json reads.
    """
    doc, bad = _read(path, what=what, strict=strict)
    if bad:
        raise GateInputError(str(path), "(json)", f"{bad[0]} is not a JSON number (strict JSON: finite numbers only)")
    return doc


def _read(path: Path, *, what: str, strict: bool) -> tuple[dict[str, Any], list[str]]:
    if not path.is_file():
        raise GateInputError(str(path), "(file)", f"not found; expected {what}")
    try:
        doc, bad = _loads(path.read_text(), strict=strict)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise GateInputError(str(path), "(json)", f"cannot be read: {exc}") from None
    if not isinstance(doc, dict):
        raise GateInputError(str(path), "(top level)", f"expected a JSON object, got {type(doc).__name__}")
    return doc, bad


def read_model(path: Path, model: type[BaseModel], *, what: str, strict: bool = True) -> tuple[dict[str, Any], Any]:
    """(the document, the model validated from it) of a contract file, or GateInputError naming file and field."""
    path = Path(path)
    doc, bad = _read(path, what=what, strict=strict)
    try:
        parsed = model.model_validate(doc)
    except ValidationError as exc:
        raise _invalid(path, exc, bad=bad) from None
    if bad:  # a non-finite literal in a field the model leaves open
        raise GateInputError(str(path), "(json)", f"{bad[0]} is not a JSON number (strict JSON: finite numbers only)")
    return doc, parsed


def read_summary(batch_dir: Path) -> BatchSummary:
    """`DIR/summary.json` of a batch as its model."""
    return read_model(Path(batch_dir) / SUMMARY_FILE, BatchSummary,
                      what="a batch summary (run `rigbench batch` first)")[1]


def load_summary(batch_dir: Path) -> dict[str, Any]:
    """`DIR/summary.json` of a batch, validated against BatchSummary (strict JSON, finite numbers, counted NaN).

    Returns the document as written (the report reads it as a mapping); `read_summary` gives the model.

    Raises:
      GateInputError: the file is absent, not strict JSON, or not of the summary's shape (file and field named).
    """
    return read_model(Path(batch_dir) / SUMMARY_FILE, BatchSummary,
                      what="a batch summary (run `rigbench batch` first)")[0]


def read_run_doc(path: Path) -> dict[str, Any] | None:
    """A run's metrics.json; None when it is absent or not JSON (the run is then "missing").

    Raises:
      GateInputError: the file is JSON but not a run result (a list, a status that is not a string, metrics that
        are not a mapping of numbers, ...): a writer is broken, and the report would draw garbage from it.
    """
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(doc, dict):
        raise GateInputError(str(path), "(top level)", f"expected a run result (a JSON object), got "
                             f"{type(doc).__name__}")
    try:
        RunDoc.model_validate(doc)
    except ValidationError as exc:
        raise _invalid(path, exc) from None
    return doc


def load_runs(batch_dir: Path) -> list[RunRecord]:
    """Every run of a batch: the plan's runs in plan order, then any run directory the plan does not list.

    Raises:
      GateInputError: plan.json is there but not a plan (not JSON, or a run entry without a run_id, ...), or a
        run's metrics.json is JSON of the wrong shape (read_run_doc).
    """
    batch_dir = Path(batch_dir)
    runs_dir = batch_dir / RUNS_DIR
    planned: list[PlanEntry] = []
    plan_path = batch_dir / PLAN_FILE
    if plan_path.is_file():
        planned = read_model(plan_path, PlanFile, what="a batch plan")[1].runs
    records: list[RunRecord] = []
    seen: set[str] = set()
    for entry in planned:
        run_id = entry.run_id
        seen.add(run_id)
        doc = read_run_doc(runs_dir / run_id / METRICS_FILE)
        records.append(RunRecord(run_id, str(entry.scenario or (doc or {}).get("scenario") or run_id),
                                 entry.variant or "", entry.seed, runs_dir / run_id, doc))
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

"""The seam between the generic runner and a family of experiments (camera selection, recognition, SLAM, ...).

A family bundles everything one kind of experiment needs: the scenario sections it owns and their validation, the
truth it needs rendered, the host that feeds the method under test, the scorer and its metrics, the figures a run
writes, the Rerun views, and an offline preparation stage. Generic code (runner, loader, gate, report, recording)
reads families only through these types and the registry in `rigbench.scenarios.families`; it never names one.

Decisions:
- A family owns one or more scorers (`scorer:` in a scenario file names one, as it always did); each scorer
  declares its metrics as `MetricDef`s, the one source of metric names, directions and units. The loader checks
  criteria against them, the gate takes directions from them, the report labels plots with their units.
- Metrics every run produces (`COMMON_METRICS`: delivery and speed) and those of the scripted driver
  (`DRIVER_METRICS`) are declared here, once, so that no family repeats them.
- A host returns typed outputs (a family's own frozen dataclass); `Commands()` means "no command": the scenario's
  scripted motion drives the robot and the PTZ heads hold their set-points.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, Protocol, runtime_checkable

from pydantic import BaseModel

from rigbench.algorithms.types import Commands, Observation

if TYPE_CHECKING:
    from rigbench.scenarios.context import RunContext
    from rigbench.scenarios.spec import ScenarioSpec
    from rigbench.sim.ground_truth import Truth

Worse = Literal["higher", "lower", "both"]


class FamilyError(ValueError):
    """A family or registry that is inconsistent (a duplicate name, a scorer claimed twice)."""


@dataclass(frozen=True, slots=True)
class MetricDef:
    """One metric a scorer reports.

    Attributes:
      name: the key in metrics.json.
      worse: which direction of change is a regression ("both": either, for counts and indices whose move says
        that behaviour changed without being better or worse).
      unit: for plot labels ("s", "m", "1" for fractions and counts, "deg", "px").
      doc: one line: what it measures.
      timing: wall-clock dependent (machine, not code): never baselined, never checked.
    """

    name: str
    worse: Worse
    unit: str
    doc: str
    timing: bool = False

    def __post_init__(self) -> None:
        if self.worse not in ("higher", "lower", "both"):
            raise FamilyError(f"metric {self.name!r}: worse must be 'higher', 'lower' or 'both', got {self.worse!r}")


# Every run: what the runner itself measures.
COMMON_METRICS: tuple[MetricDef, ...] = (
    MetricDef("frames_ratio_min", "lower", "1", "the lowest fraction of expected frames any sensor delivered"),
    MetricDef("rtf", "lower", "1", "real-time factor: simulated seconds per wall second", timing=True),
)
# Every run whose robot follows scripted waypoints (scenarios/motion.py).
DRIVER_METRICS: tuple[MetricDef, ...] = (
    MetricDef("waypoints_reached", "lower", "1", "waypoints of the scripted route reached"),
    MetricDef("route_completed", "lower", "1", "1 when every waypoint (and, for a loop, the first again) was reached"),
)


@dataclass(frozen=True, slots=True)
class TruthRequest:
    """What ground truth the scorer (or the recording) needs rendered beyond poses.

    segmentation: per-camera geom-id images (and from them visibility and static masks).
    true_depth: noise-free depth of every camera, and the noise-free images (oracles of true image motion).
    people: each person's track, activity, and box and visible fraction in every segmented camera (implies
      segmentation).
    """

    segmentation: bool = False
    true_depth: bool = False
    people: bool = False

    def __or__(self, other: TruthRequest) -> TruthRequest:
        return TruthRequest(self.segmentation or other.segmentation, self.true_depth or other.true_depth,
                            self.people or other.people)


@dataclass(frozen=True, slots=True)
class LoadOptions:
    """How a scenario file is checked. allow_plugins: the file may name modules outside rigbench (a user's method);
    importing one runs its code, like running a Python script. Off, such a name is refused without importing it."""

    allow_plugins: bool = True


@dataclass(frozen=True, slots=True)
class Section:
    """A top-level scenario section a family owns: its pydantic model, and what an absent section means.

    required: absent is None (the family's `validate` then says what to give) rather than the model's defaults.
    """

    model: type[BaseModel]
    required: bool = False


@runtime_checkable
class Host(Protocol):
    """The method under test, fed what a robot would receive, tick by tick."""

    def step(self, obs: Observation) -> Any | None:
        """The method's output at this tick (a family's typed output), or None when it had nothing to do."""

    def commands(self) -> Commands:
        """Set-points for the next control tick: wheels (v, omega) and PTZ (pan, tilt, zoom). Commands() = none."""


@runtime_checkable
class Scorer(Protocol):
    """Pairs what the method said with what only the simulator knows."""

    def observe(self, obs: Observation, truth: Truth, output: Any | None) -> Mapping[str, float]:
        """Called at every tick that carries truth; returns per-tick series for the recording."""

    def finish(self, out_dir: Path | None) -> Mapping[str, float]:
        """The run's metrics; with out_dir, also writes the family's tables and figures there."""


class RecordViews(Protocol):
    """A family's part of a Rerun recording (imported only when a recording is asked for)."""

    def views(self) -> list[Any]:
        """Extra blueprint views (rerun.blueprint containers or views), shown beside the camera grid."""

    def log(self, rec: Any, output: Any) -> None:
        """Log one tick of the host's output to the recording stream `rec`."""


def _no_validation(spec: ScenarioSpec, file: str, options: LoadOptions) -> None:
    return None


def _no_truth(spec: ScenarioSpec) -> TruthRequest:
    return TruthRequest()


def _no_host(ctx: RunContext) -> Host | None:
    return None


def _keep(spec: ScenarioSpec, seed: int) -> ScenarioSpec:
    return spec


@dataclass(frozen=True, slots=True)
class Family:
    """Everything one kind of experiment needs; see the module docstring.

    Attributes:
      name: the family's folder name under scenarios/families/.
      scorers: scorer name (a scenario's `scorer:`) -> the metrics that scorer reports.
      make_scorer: builds the scorer a scenario names, for one run.
      sections: top-level scenario sections this family owns (validated by the loader with their models, errors
        naming the file and the field).
      validate: checks across sections (camera names, parameters); raises ScenarioError naming file and field.
        It must not call code a scenario names (a plugin): checking parameters against a signature is fine.
      truth_needs: the truth to render for a scenario.
      make_host: the method under test for one run, or None (open loop, nothing to feed).
      prepare: an offline stage (a view database, a placement) before the run; returns the spec to run.
      figures: file names of the PNGs a run may write next to metrics.json; the report embeds them as they are.
      make_record_views: the family's Rerun views for one run, or None.
      bench: `rigbench bench <name>` entries: name -> function(**options) -> dict of figures; its docstring is the
        command's help and its keyword arguments (with defaults) its options.
      not_replayable: None when the scorer reads only the observations and the Truth it is handed, so a stream
        cache (scenarios/stream_cache.py) can stand in for a live run; otherwise why not (what it reads from the
        live world), and `--cache` / `--from-cache` are refused with that reason.
    """

    name: str
    scorers: Mapping[str, tuple[MetricDef, ...]]
    make_scorer: Callable[[RunContext], Scorer]
    sections: Mapping[str, Section] = field(default_factory=dict)
    validate: Callable[[ScenarioSpec, str, LoadOptions], None] = _no_validation
    truth_needs: Callable[[ScenarioSpec], TruthRequest] = _no_truth
    make_host: Callable[[RunContext], Host | None] = _no_host
    prepare: Callable[[ScenarioSpec, int], ScenarioSpec] = _keep
    figures: tuple[str, ...] = ()
    make_record_views: Callable[[RunContext], RecordViews] | None = None
    bench: Mapping[str, Callable[..., dict]] = field(default_factory=dict)
    not_replayable: str | None = None

    def __post_init__(self) -> None:
        for scorer, metrics in self.scorers.items():
            names = [m.name for m in (*metrics, *COMMON_METRICS, *DRIVER_METRICS)]
            dupes = sorted({n for n in names if names.count(n) > 1})
            if dupes:
                raise FamilyError(f"family {self.name!r}, scorer {scorer!r}: metrics declared twice: {dupes}")

    def metrics(self, scorer: str) -> tuple[MetricDef, ...]:
        """Every metric a run of `scorer` may report: the scorer's own, the runner's and the driver's."""
        return (*self.scorers[scorer], *COMMON_METRICS, *DRIVER_METRICS)

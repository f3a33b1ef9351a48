"""The recognition family: multi-view object recognition with an HMM and odometry (paper 003).

One scorer, `recognition`. The offline stage (`prepare`) resolves the seeded layout (objects and the orbit route)
and makes sure the view database exists for the scenario's sensor, objects and pipeline (built and cached on
demand: keys.py, database_build.py). Everything heavy is imported when a run needs it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rigbench.scenarios.families.base import Family, Host, RecordViews, Scorer, TruthRequest
from rigbench.scenarios.families.recognition.metrics import ACTIVE_METRICS, RECOGNITION_METRICS
from rigbench.scenarios.families.recognition.task import SECTIONS, validate

if TYPE_CHECKING:
    from rigbench.scenarios.context import RunContext
    from rigbench.scenarios.spec import ScenarioSpec


def _truth(spec: ScenarioSpec) -> TruthRequest:
    return TruthRequest(segmentation=True)  # which object each cluster's pixels belong to


def _host(ctx: RunContext) -> Host:
    from rigbench.scenarios.families.recognition.host import RecognitionHost

    return RecognitionHost(ctx)


def _scorer(ctx: RunContext) -> Scorer:
    from rigbench.scenarios.families.recognition.scorer import RecognitionScorer

    return RecognitionScorer(ctx)


def _prepare(spec: ScenarioSpec, seed: int) -> ScenarioSpec:
    from rigbench.scenarios.families.recognition.prepare import prepare

    return prepare(spec, seed)


def _record_views(ctx: RunContext) -> RecordViews:
    from rigbench.scenarios.families.recognition.record import RecognitionViews

    return RecognitionViews(ctx)


def _bench_recognition(frames: int = 20, clusters: int = 20) -> dict:
    """Milliseconds per stage of paper 003's pipeline (segmentation per frame, VFH per cluster, Viterbi per track),
    each beside a naive way in the same run."""
    from rigbench.scenarios.families.recognition.bench import bench_recognition

    return bench_recognition(frames=frames, clusters=clusters)


FAMILY = Family(
    name="recognition",
    scorers={"recognition": (*RECOGNITION_METRICS, *ACTIVE_METRICS)},
    make_scorer=_scorer,
    sections=SECTIONS,
    validate=validate,
    truth_needs=_truth,
    make_host=_host,
    prepare=_prepare,
    figures=("recognition_curve.png",),
    make_record_views=_record_views,
    bench={"recognition": _bench_recognition},
)

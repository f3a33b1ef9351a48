"""The camera-selection family: which camera of a rig (paper 000) or of a fixed set (paper 001) a method picks,
scored against ground-truth oracles.

Two scorers: `camera_switch` (occlusion of the main view, paper 000) and `camera_select` (2 s segments in a
manufacturing cell, paper 001). Everything heavy (OpenCV, matplotlib, rerun) is imported when a run needs it, so
loading a scenario file only pays for pydantic.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rigbench.scenarios.families.base import Family, Host, RecordViews, Scorer, TruthRequest
from rigbench.scenarios.families.camera_selection.localiser_metrics import localiser_metric_defs
from rigbench.scenarios.families.camera_selection.metrics import SWITCH_METRICS
from rigbench.scenarios.families.camera_selection.metrics_select import SELECT_METRICS
from rigbench.scenarios.families.camera_selection.task import SECTIONS, validate

if TYPE_CHECKING:
    from rigbench.scenarios.context import RunContext
    from rigbench.scenarios.spec import ScenarioSpec


def _truth(spec: ScenarioSpec) -> TruthRequest:
    # Both oracles read every camera's segmentation; the localisation oracle also the true depth and clean images.
    return TruthRequest(segmentation=True, true_depth=spec.scorer == "camera_switch")


def _host(ctx: RunContext) -> Host:
    from rigbench.scenarios.families.camera_selection.host import SelectionHost

    return SelectionHost(ctx)


def _scorer(ctx: RunContext) -> Scorer:
    if ctx.spec.scorer == "camera_switch":
        from rigbench.scenarios.families.camera_selection.scorer_switch import CameraSwitchScorer

        return CameraSwitchScorer(ctx)
    from rigbench.scenarios.families.camera_selection.scorer_select import CameraSelectScorer

    return CameraSelectScorer(ctx)


def _record_views(ctx: RunContext) -> RecordViews:
    from rigbench.scenarios.families.camera_selection.record import SelectionViews

    return SelectionViews(ctx)


def _bench_algorithms(frames: int = 60) -> dict:
    """Milliseconds per 4-camera frame for each camera-selection method, beside the naive dense flow."""
    from rigbench.scenarios.families.camera_selection.bench import bench_algorithms

    return bench_algorithms(frames=frames)


FAMILY = Family(
    name="camera_selection",
    scorers={"camera_switch": SWITCH_METRICS + localiser_metric_defs(), "camera_select": SELECT_METRICS},
    make_scorer=_scorer,
    sections=SECTIONS,
    validate=validate,
    truth_needs=_truth,
    make_host=_host,
    figures=("selection_timeline.png", "histograms.png", "tracking_scores.png", "identification_scores.png"),
    make_record_views=_record_views,
    bench={"algorithms": _bench_algorithms},
)

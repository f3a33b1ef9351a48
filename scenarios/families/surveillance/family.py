"""The surveillance family: pedestrian tracking and activity recognition from fixed cameras (paper 002).

Two scorers. `track`: paper 002's low-resolution tracker (MOG2, blobs, a Kalman filter per pedestrian on the ground,
optimal assignment, Table 1's activities and the operator's alerts) beside a nearest-neighbour baseline, scored
against the people's truth. `dual_camera`: the same, and the dual camera of section 6 (the wide camera's tracks
steer a PTZ head), scored on the PTZ images (Table 3). `placement`: camera placement of sections 4-5 (the tracks
give paths, eq. 5 places the cameras of carts or tripods, which move there), scored on the true paths and on the
placed cameras' frames (Table 2's eye chart). The offline stage calibrates the tracked camera's ground homography from
the scene's markers (calibration.py) and, for a dual camera, the head against it (ptz_calibration.py), cached.
Everything heavy is imported when a run needs it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rigbench.scenarios.families.base import Family, Host, RecordViews, Scorer, TruthRequest
from rigbench.scenarios.families.surveillance.metrics import PLACEMENT_METRICS, PTZ_METRICS, TRACK_METRICS
from rigbench.scenarios.families.surveillance.task import SECTIONS, validate

if TYPE_CHECKING:
    from rigbench.scenarios.context import RunContext
    from rigbench.scenarios.spec import ScenarioSpec


def _host(ctx: RunContext) -> Host:
    if ctx.spec.scorer == "placement":
        from rigbench.scenarios.families.surveillance.placement_host import PlacementHost

        return PlacementHost(ctx)
    from rigbench.scenarios.families.surveillance.host import SurveillanceHost

    return SurveillanceHost(ctx)


def _scorer(ctx: RunContext) -> Scorer:
    if ctx.spec.scorer == "placement":
        from rigbench.scenarios.families.surveillance.placement_scorer import PlacementScorer

        return PlacementScorer(ctx)
    from rigbench.scenarios.families.surveillance.scorer import SurveillanceScorer

    return SurveillanceScorer(ctx)


def _record_views(ctx: RunContext) -> RecordViews:
    from rigbench.scenarios.families.surveillance.record import SurveillanceViews

    return SurveillanceViews(ctx)


def _truth(spec: ScenarioSpec) -> TruthRequest:
    return TruthRequest(people=True)


def _prepare(spec: ScenarioSpec, seed: int) -> ScenarioSpec:
    from rigbench.scenarios.families.common.cache import scene_sha256
    from rigbench.scenarios.families.surveillance.calibration import ground_homography

    section = spec.surveillance
    if section.homography is None:
        entry = next(c for c in spec.cameras if c.name == section.cameras[0])
        ground_homography(spec.world.scene, scene_sha256(spec.world.scene), entry, section.markers)
    return spec


def _bench_surveillance(frames: int = 150) -> dict:
    """Paper 002's goal: tracking at 720 x 480 in <= 15 ms a frame, beside a per-pixel numpy background model in
    the same run; and camera placement's time against cameras and paths (linear in cameras), beside the joint
    search."""
    import numpy as np

    from rigbench.algorithms.placement.bench import bench_placement
    from rigbench.algorithms.tracking.bench import bench_tracker

    return {"tracker_720x480": bench_tracker(720, 480, frames, np.random.default_rng(0)),
            "tracker_320x240": bench_tracker(320, 240, frames, np.random.default_rng(0)),
            "placement": bench_placement()}


FAMILY = Family(
    name="surveillance",
    scorers={"track": TRACK_METRICS, "dual_camera": (*TRACK_METRICS, *PTZ_METRICS), "placement": PLACEMENT_METRICS},
    make_scorer=_scorer,
    sections=SECTIONS,
    validate=validate,
    truth_needs=_truth,
    make_host=_host,
    prepare=_prepare,
    make_record_views=_record_views,
    bench={"surveillance": _bench_surveillance},
    figures=("placement_objective.png",),
    not_replayable="the scorer reads the people's truth (boxes, visible fractions, activities), which stream caches "
                   "do not record",
)

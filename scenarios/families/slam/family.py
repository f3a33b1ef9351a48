"""The SLAM family: lightweight SLAM, free-space mapping, navigation and exploration with a multi-camera rig
(paper 004).

Two scorers: `slam` (a scripted drive: the back ends, the free-space maps, Fig. 5 and Table I) and `nav` (the
closed loop: goal-directed navigation and exploration, Fig. 6; it reports everything `slam` does as well). The
offline stage calibrates each floor camera's homography from a marker mat (calibration.py), once per robot and
camera, cached. Everything heavy is imported when a run needs it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rigbench.scenarios.families.base import Family, Host, RecordViews, Scorer
from rigbench.scenarios.families.slam.metrics import NAV_METRICS, SLAM_METRICS
from rigbench.scenarios.families.slam.task import SECTIONS, validate

if TYPE_CHECKING:
    from rigbench.scenarios.context import RunContext
    from rigbench.scenarios.spec import ScenarioSpec


def _host(ctx: RunContext) -> Host:
    from rigbench.scenarios.families.slam.host import SlamHost

    return SlamHost(ctx)


def _scorer(ctx: RunContext) -> Scorer:
    from rigbench.scenarios.families.slam.scorer import SlamScorer

    return SlamScorer(ctx)


def _prepare(spec: ScenarioSpec, seed: int) -> ScenarioSpec:
    from rigbench.scenarios.families.slam.calibration import ensure_calibration

    cameras = {c.name: c for c in spec.cameras}
    for name in spec.slam.floor_cameras:
        ensure_calibration(spec.world.robot, cameras[name])
    return spec


def _record_views(ctx: RunContext) -> RecordViews:
    from rigbench.scenarios.families.slam.record import SlamViews

    return SlamViews(ctx)


def _bench_slam(keyframes: int = 2500, frames: int = 30, decisions: int = 100) -> dict:
    """Paper 004's goals: place retrieval over 2,500 keyframes (<= 2 ms), relaxing a 2,500-node pose graph
    (<= 100 ms), free-space classification of one floor frame (<= 10 ms), each beside a naive way in the same run;
    and one DWA decision with the robot's body (ours: <= 10 ms)."""
    from rigbench.scenarios.families.slam.bench_backend import bench_backend
    from rigbench.scenarios.families.slam.bench_dwa import bench_dwa
    from rigbench.scenarios.families.slam.bench_free_space import bench_free_space

    return {"backend": bench_backend(keyframes=keyframes), "free_space": bench_free_space(frames=frames),
            "navigation": bench_dwa(decisions=decisions)}


FAMILY = Family(
    name="slam",
    scorers={"slam": SLAM_METRICS, "nav": (*SLAM_METRICS, *NAV_METRICS)},
    make_scorer=_scorer,
    sections=SECTIONS,
    validate=validate,
    make_host=_host,
    prepare=_prepare,
    figures=("slam_maps.png", "slam_trajectories.png"),
    make_record_views=_record_views,
    bench={"slam": _bench_slam},
)

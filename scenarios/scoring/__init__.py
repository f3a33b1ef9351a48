"""Scorers: turn what a run observed and what the simulator knows into flat metrics (name -> number).

A scorer is built once per run with `make_scorer`; `observe(obs, truth, selection)` is called at every tick that
carries truth (selection: the camera-selection method's decision at that tick, or None) and returns per-tick series
for the recording; `finish()` returns the metrics.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from rigbench.scenarios.scoring.drive import DRIVE_METRICS, DriveScorer
from rigbench.scenarios.scoring.switching import SEGMENT_METRICS, SWITCH_METRICS

if TYPE_CHECKING:
    from rigbench.scenarios.spec import ScenarioSpec
    from rigbench.sim.sensors import SensorSuite
    from rigbench.sim.world import World

# Metric names per scorer (the loader checks criteria against them).
SCORER_METRICS: dict[str, frozenset[str]] = {
    "drive": DRIVE_METRICS,
    "camera_switch": SWITCH_METRICS | {"oracle_best_index", "frames_ratio_min", "rtf"},
    "camera_select": frozenset(
        {"segments", "segments_scored", "identification_segments_scored", "frames_ratio_min", "rtf"}
        | SEGMENT_METRICS | {f"identification_{k}" for k in SEGMENT_METRICS - {"segments"}}),
}


def make_scorer(spec: "ScenarioSpec", world: "World", suite: "SensorSuite", out_dir: Path | None) -> Any:
    if spec.scorer == "drive":
        return DriveScorer()
    if spec.scorer == "camera_switch":
        from rigbench.scenarios.scoring.camera_switch import CameraSwitchScorer

        return CameraSwitchScorer(spec, world, suite, out_dir)
    if spec.scorer == "camera_select":
        from rigbench.scenarios.scoring.camera_select import CameraSelectScorer

        return CameraSelectScorer(spec, world, suite, out_dir)
    raise ValueError(f"unknown scorer {spec.scorer!r}")


__all__ = ["SCORER_METRICS", "DriveScorer", "make_scorer"]

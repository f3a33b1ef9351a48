"""Scorers: turn what a run observed and what the simulator knows into flat metrics (name -> number).

A scorer is built once per run with `make_scorer`; `observe(obs, truth, selection)` is called at every tick that
carries truth (selection: the camera-selection method's decision at that tick, or None) and returns per-tick series
for the recording; `finish()` returns the metrics.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from scenarios.scoring.drive import DRIVE_METRICS, DriveScorer

if TYPE_CHECKING:
    from scenarios.spec import ScenarioSpec
    from sim.sensors import SensorSuite
    from sim.world import World

# Metric names per scorer, known without importing the simulator (the loader checks criteria against them).
SCORER_METRICS: dict[str, frozenset[str]] = {
    "drive": DRIVE_METRICS,
    "camera_switch": frozenset({
        "chose_oracle_best", "chose_oracle_top2", "switch_latency_s", "false_switches", "lost_fraction", "switched",
        "occlusion_onset_s", "occluded", "oracle_agreement", "switched_to_index", "oracle_best_index", "switches",
        "frames_ratio_min", "rtf"}),
    "camera_select": frozenset(
        {"segments", "segments_scored", "identification_segments_scored", "frames_ratio_min", "rtf"}
        | {f"{p}{k}" for p in ("", "identification_")
           for k in ("top1_agreement", "top2_agreement", "second_best_fraction", "top1_count", "second_best_count")}),
}


def make_scorer(spec: "ScenarioSpec", world: "World", suite: "SensorSuite", out_dir: Path | None) -> Any:
    if spec.scorer == "drive":
        return DriveScorer()
    if spec.scorer == "camera_switch":
        from scenarios.scoring.camera_switch import CameraSwitchScorer

        return CameraSwitchScorer(spec, world, suite, out_dir)
    if spec.scorer == "camera_select":
        from scenarios.scoring.camera_select import CameraSelectScorer

        return CameraSelectScorer(spec, world, suite, out_dir)
    raise ValueError(f"unknown scorer {spec.scorer!r}")


__all__ = ["SCORER_METRICS", "DriveScorer", "make_scorer"]

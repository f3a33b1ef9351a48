"""End to end on a short, small `camera_switch/static_block`: rendered frames -> method -> oracle -> metrics.

At 160 x 120 the velocity map scales its ORB cap with the image area itself (500 at 320 x 240 -> 125), so its
fixed histogram range keeps the meaning it has at 320 x 240. A person walks up and blocks the front camera at about 5.5 s; the method
must switch to the camera the oracle ranks best of the others, and a trivial policy that always keeps the front
camera must score worse than both papers' methods.
"""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run

SMALL = ["rig.width_px=160", "rig.height_px=120", "rig.focal_px=123.5", "duration_s=10"]
METHODS = {
    "velocity_map": ["selection.method=velocity_map"],
    "feature_lifetime": ["selection.method=feature_lifetime"],
    "keep_main": ["selection.method=algorithms.camera_selection:KeepMain"],  # by import path, as a user's own
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict:
    out = {}
    for name, overrides in METHODS.items():
        folder = tmp_path_factory.mktemp(name)
        rrd = folder / "run.rrd" if name == "velocity_map" else None
        result = run(load("camera_switch/static_block", SMALL + overrides), out_dir=folder, rerun_path=rrd)
        assert result.error is None, result.traceback
        out[name] = (result, folder)
    return out


def test_the_velocity_map_switches_to_the_oracles_camera(runs) -> None:
    result, folder = runs["velocity_map"]
    m = result.metrics
    assert m["occluded"] == 1 and 4.0 < m["occlusion_onset_s"] < 7.0
    assert m["switched"] == 1 and m["chose_oracle_best"] == 1 and m["false_switches"] == 0
    # NF = 36 frames at 18 fps: the queue needs about 2 s to drain into the first bin.
    assert 1.0 <= m["switch_latency_s"] <= 3.0
    rows = list(csv.DictReader((folder / "timeline.csv").open()))
    switch = next(r for r in rows if r["main_camera"] != "front/left")
    assert m["switched_to_index"] == m["oracle_best_index"] and m["oracle_regret"] <= 0.05
    assert float(switch["oracle_score/front/left"]) < 0.5 * float(switch[f"oracle_score/{switch['main_camera']}"])
    assert float(switch["dynamic_fraction/front/left"]) > 0.5  # the front view really is covered then
    for png in ("histograms.png", "selection_timeline.png"):
        assert (folder / png).stat().st_size > 5_000
    # The localiser the switch serves ran on the three camera sequences; the robot stands, so every estimate stays
    # within millimetres of the true pose, and the trajectories are on disk for evo.
    for name in ("vo_ate_m", "vo_ate_keep_main_m", "vo_ate_oracle_m", "odom_ate_m"):
        assert 0.0 <= m[name] < 0.01, name
    assert all((folder / f"localiser_{t}.tum").is_file() for t in ("method", "keep_main", "oracle", "odom", "truth"))


def test_keep_main_scores_worse_than_both_papers_methods(runs) -> None:
    keep = runs["keep_main"][0].metrics
    assert keep["switched"] == 0 and runs["keep_main"][0].status == "failed"
    for name in ("velocity_map", "feature_lifetime"):
        method = runs[name][0].metrics
        assert method["switched"] == 1, name
        assert method["lost_fraction"] < keep["lost_fraction"], name
        assert method["switch_latency_s"] < keep["switch_latency_s"], name


def test_metrics_document_names_the_criteria(runs) -> None:
    doc = json.loads((runs["velocity_map"][1] / "metrics.json").read_text())
    assert doc["scenario"] == "camera_switch/static_block"
    assert {c["metric"] for c in doc["criteria"]} >= {"chose_oracle_best", "switch_latency_s", "false_switches"}


def test_the_recording_with_selection_views_verifies(runs) -> None:
    rrd = runs["velocity_map"][1] / "run.rrd"
    assert rrd.stat().st_size > 10_000
    rerun = shutil.which("rerun") or str(Path(sys.executable).parent / "rerun")
    proc = subprocess.run([rerun, "rrd", "verify", str(rrd)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_the_same_seed_gives_the_same_metrics(runs, tmp_path: Path) -> None:
    again = run(load("camera_switch/static_block", SMALL + METHODS["velocity_map"]), out_dir=tmp_path)
    first = dict(runs["velocity_map"][0].metrics)
    second = dict(again.metrics)
    first.pop("rtf"), second.pop("rtf")
    assert first == second

"""The runner end to end on a short, small-resolution office_loop: result schema, determinism, recording."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run

SHORT = ["duration_s=3", "rig.width_px=80", "rig.height_px=60", "rig.focal_px=61.75",
         "cameras=[{name: floor, preset: floor_camera}]"]


@pytest.fixture(scope="module")
def short_spec():
    return load("drive/office_loop", SHORT)


def test_result_document_has_the_design_schema(short_spec, tmp_path: Path) -> None:
    result = run(short_spec, seed=0, out_dir=tmp_path)
    assert result.error is None, result.traceback
    doc = json.loads((tmp_path / "metrics.json").read_text())
    assert doc["scenario"] == "drive/office_loop" and doc["seed"] == 0
    for key in ("passed", "metrics", "criteria", "sim_s", "wall_s", "frames", "rigbench"):
        assert key in doc
    assert doc["sim_s"] == pytest.approx(3.0)
    # Every sensor delivered what its rate owes over 3 s: 20 Hz rig, 20 Hz floor camera, 50 Hz odometry.
    assert doc["frames"] == doc["frames_expected"]
    assert doc["frames"]["front/left"] == 60 and doc["frames"]["floor"] == 60 and doc["frames"]["odometry"] == 150
    assert doc["frames"]["ultrasonic"] == 60
    m = doc["metrics"]
    assert m["frames_ratio_min"] == 1.0
    assert 0.3 < m["path_length_m"] < 1.5  # accelerating to 0.4 m/s for 3 s
    assert m["odom_ate_m"] < 0.05 and m["rtf"] > 0
    names = {c["metric"] for c in doc["criteria"]}
    assert {"odom_ate_m", "frames_ratio_min"} <= names
    assert m["odom_rpe_trans_m_per_m"] >= 0 and m["odom_rpe_rot_deg_per_m"] >= 0 and "odom_drift_percent" not in m
    prov = doc["provenance"]
    assert prov["scenario_hash"] == doc["scenario_hash"] == short_spec.content_hash()
    assert prov["rigbench"] == doc["rigbench"]
    assert set(prov["libraries"]) == {"mujoco", "opencv", "numpy", "open3d", "gtsam", "rerun"}
    assert prov["libraries"]["mujoco"] is not None and prov["libraries"]["numpy"] is not None
    assert prov["machine"]["gl_backend"] == os.environ.get("MUJOCO_GL")
    assert prov["machine"]["cpu_count"] >= 1
    # Read while the sensor suite's context was current: the renderer string (llvmpipe, a GPU's name, ...).
    assert isinstance(prov["machine"]["gl_renderer"], str) and prov["machine"]["gl_renderer"]
    if prov["git"] is not None:  # a checkout (an installed wheel has no repository)
        assert len(prov["git"]["commit"]) == 40 and isinstance(prov["git"]["dirty"], bool)


def test_same_scenario_and_seed_give_identical_metrics(short_spec) -> None:
    a = run(short_spec, seed=3).metrics
    b = run(short_spec, seed=3).metrics
    c = run(short_spec, seed=4).metrics
    a.pop("rtf"), b.pop("rtf"), c.pop("rtf")
    assert a == b
    assert a != c  # the seed drives the encoder noise


def test_odometry_with_noise_off_tracks_truth(tmp_path: Path) -> None:
    spec = load("drive/office_loop", SHORT + ["odometry.scale_error_left=0", "odometry.scale_error_right=0",
                                              "odometry.slip_sigma=0"])
    m = run(spec).metrics
    assert m["odom_ate_m"] < 0.005 and m["odom_endpoint_drift_m"] < 0.01


def test_a_failing_run_is_recorded_not_raised(short_spec, tmp_path: Path, monkeypatch) -> None:
    import rigbench.scenarios.runner as runner

    def explode(*args, **kwargs):
        raise RuntimeError("renderer fell over")

    monkeypatch.setattr(runner, "SensorSuite", explode)
    result = run(short_spec, out_dir=tmp_path)
    assert result.status == "error" and result.exit_code == 3
    doc = json.loads((tmp_path / "metrics.json").read_text())
    assert "renderer fell over" in doc["error"] and "Traceback" in doc["traceback"]


def test_rerun_recording_verifies(short_spec, tmp_path: Path) -> None:
    rrd = tmp_path / "run.rrd"
    result = run(load("drive/office_loop", SHORT + ["duration_s=1"]), rerun_path=rrd)
    assert result.error is None, result.traceback
    assert rrd.stat().st_size > 10_000
    rerun = shutil.which("rerun") or str(Path(__import__("sys").executable).parent / "rerun")
    proc = subprocess.run([rerun, "rrd", "verify", str(rrd)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_the_wall_time_is_accounted_for_by_stage(short_spec, tmp_path: Path) -> None:
    from rigbench.scenarios.runner import STAGES

    result = run(short_spec, out_dir=tmp_path / "run")
    stages = result.stages_s
    assert list(stages) == list(STAGES) and all(v >= 0 for v in stages.values())
    # The stages are measured inside the run, so together they cannot exceed it; rendering happened and took time.
    assert sum(stages.values()) <= result.wall_s + 1e-3 and stages["render"] > 0 and stages["physics"] > 0
    assert json.loads((tmp_path / "run" / "metrics.json").read_text())["stages_s"] == stages



@pytest.mark.parametrize("depth_model", ["noisy", "stereo"])
def test_sensor_models_in_threads_give_the_frames_of_one_thread(monkeypatch, depth_model: str) -> None:
    import rigbench.sim.sensors as sensors
    from rigbench.scenarios.build import build_world, sensor_config

    spec = load("drive/office_loop", SHORT + [f"rig.depth_model={depth_model}", "rig.depth_units=[front, back]"])

    def capture(threads: int) -> list:
        monkeypatch.setattr(sensors, "SENSOR_MODEL_THREADS", threads)
        world = build_world(spec, 2).world
        suite = sensors.SensorSuite(world, sensor_config(spec), scenario=spec.name, seed=2)
        try:
            out = []
            for step in range(60):  # 0.12 s: several rig ticks
                obs, _ = suite.capture(step)
                out.append([(name, f.image.copy(), None if f.depth_m is None else f.depth_m.copy())
                            for name, f in obs.frames.items()])
                world.step()
            return out
        finally:
            suite.close()

    threaded, single = capture(2), capture(1)
    assert sum(len(t) for t in threaded) > 10
    for a, b in zip(threaded, single, strict=True):
        assert [n for n, _, _ in a] == [n for n, _, _ in b]  # the same frames, in the same order
        for (_, image_a, depth_a), (_, image_b, depth_b) in zip(a, b):
            assert np.array_equal(image_a, image_b)
            assert (depth_a is None) == (depth_b is None)
            if depth_a is not None:
                assert np.array_equal(depth_a, depth_b)


def test_segmentation_every_nth_frame_is_the_same_as_every_frames() -> None:
    """A recording that logs every n-th frame's segmentation gets those frames segmented, exactly as a scorer that
    needs every frame would have them, and no others."""
    from dataclasses import replace

    import rigbench.sim.sensors as sensors
    from rigbench.scenarios.build import build_world, sensor_config

    spec = load("drive/office_loop", SHORT)
    every = sensor_config(spec)

    def capture(config) -> dict[str, list]:
        world = build_world(spec, 0).world
        suite = sensors.SensorSuite(world, config, scenario=spec.name, seed=0)
        try:
            out: dict[str, list] = {}
            for step in range(200):
                _, truth = suite.capture(step)
                if truth is not None:
                    for name in suite.due_cameras(step):
                        out.setdefault(name, []).append(truth.segmentation.get(name))
                world.step()
            return out
        finally:
            suite.close()

    full = capture(replace(every, truth_segmentation=True))
    sparse = capture(replace(every, truth_segmentation=True, segmentation_every=4))
    assert set(full) == set(sparse) and all(len(v) >= 8 for v in full.values())
    for name in full:
        for k, (a, b) in enumerate(zip(full[name], sparse[name], strict=True)):
            assert a is not None
            if k % 4 == 0:
                assert b is not None and np.array_equal(a, b), (name, k)
            else:
                assert b is None, (name, k)

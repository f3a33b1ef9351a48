"""Record once, score many (scenarios/stream_cache.py): a replay from a stream cache gives a live run's metrics
exactly, for the recorded method and for another one; a cache made from another run is refused before anything is
simulated, naming what differs; a method that commands the robot differently from the recorded one is stopped."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from rigbench.algorithms.types import (
    CameraIntrinsics,
    EncoderReading,
    Frame,
    Observation,
    OdometryReading,
    Pose2D,
    RangeScan,
)
from rigbench.scenarios import api
from rigbench.scenarios.errors import EXIT_BAD_INPUT
from rigbench.scenarios.families import FAMILIES, FamilyRegistry
from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run
from rigbench.scenarios.stream_cache import (
    CacheError,
    StreamReader,
    StreamWriter,
    _Blob,
    _decode_tree,
    decode_observation,
    encode_observation,
    encode_truth,
)
from tests.scenarios.toy_family.family import FAMILY as TOY

SCENARIO = "camera_switch/dynamic_forward"
SMALL = {"rig.width_px": 160, "rig.height_px": 120, "rig.focal_px": 123.5, "duration_s": 8.0}


def _metrics(result) -> dict[str, float]:
    assert result.error is None, result.traceback
    return {k: v for k, v in result.metrics.items() if k != "rtf"}  # the wall clock's, not the method's


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> tuple[Path, dict[str, float]]:
    cache = tmp_path_factory.mktemp("stream") / "cache"
    result = api.run(SCENARIO, set=SMALL, cache=cache)
    return cache, _metrics(result)


def test_a_replay_gives_the_live_runs_metrics_exactly(recorded) -> None:
    cache, live = recorded
    manifest = json.loads((cache / "manifest.json").read_text())
    assert manifest["format"] == "rigbench-stream" and manifest["truth"] == {"segmentation": True, "true_depth": True, "people": False}
    replay = api.run(SCENARIO, set=SMALL, from_cache=cache)
    assert _metrics(replay) == live
    assert replay.stages_s["render"] == 0 and replay.stages_s["cache"] > 0  # nothing rendered, the cache read
    assert replay.frames == {k: int(v) for k, v in manifest["delivered"].items()}
    assert replay.provenance["from_cache"]["folder"] == str(cache)


def test_another_method_on_the_cache_matches_its_own_live_run(recorded) -> None:
    cache, live = recorded
    other = {**SMALL, "selection.method": "most_features"}
    from_cache = _metrics(api.run(SCENARIO, set=other, from_cache=cache))
    assert from_cache == _metrics(api.run(SCENARIO, set=other))
    assert from_cache != live  # the method did change what was scored


@pytest.mark.parametrize(("seed", "override", "field"), [
    (1, {}, "seed"),
    (0, {"rig.rate_hz": 20}, "rig.rate_hz"),
    (0, {"people.persons[0].start_s": 0.5}, "people.persons[0].start_s"),
    (0, {"world.scene": "lab"}, "world.scene"),
])
def test_a_cache_of_another_run_is_refused_naming_what_differs(recorded, seed, override, field) -> None:
    cache, _ = recorded
    spec = load(SCENARIO, [f"{k}={json.dumps(v)}" for k, v in {**SMALL, **override}.items()])
    with pytest.raises(CacheError) as info:
        api.run(spec, seed=seed, from_cache=cache)
    assert info.value.field == "observation" and field in info.value.message
    assert info.value.file == str(cache / "manifest.json")


def test_the_command_line_refuses_a_mismatched_cache_with_exit_2(recorded, tmp_path: Path) -> None:
    from rigbench.scenarios.cli import app

    cache, _ = recorded
    args = ["run", SCENARIO, "--seed", "5", "--out", str(tmp_path / "run"), "--from-cache", str(cache)]
    args += [a for k, v in SMALL.items() for a in ("--set", f"{k}={v}")]
    out = CliRunner().invoke(app, args)
    assert out.exit_code == EXIT_BAD_INPUT, out.output
    assert "seed: 0 in the cache, 5 here" in " ".join(out.output.split())
    assert not (tmp_path / "run").exists()  # refused before anything ran or was written
    out = CliRunner().invoke(app, ["run", SCENARIO, "--from-cache", str(tmp_path / "nothing")])
    assert out.exit_code == EXIT_BAD_INPUT and "not a stream cache" in " ".join(out.output.split())


def test_truth_the_scorer_needs_and_the_cache_lacks_is_refused(tmp_path: Path) -> None:
    writer = StreamWriter(tmp_path / "c", {"observation": {"name": "x"}, "truth": {"segmentation": False,
                                                                                 "true_depth": False}})
    writer.close(steps=0, delivered={}, expected={}, motion_metrics={})
    reader = StreamReader(tmp_path / "c")
    reader.check({"name": "x"}, {"segmentation": False, "true_depth": False})
    with pytest.raises(CacheError) as info:
        reader.check({"name": "x"}, {"segmentation": True, "true_depth": False})
    assert info.value.field == "truth" and "segmentation" in info.value.message
    manifest = json.loads((tmp_path / "c" / "manifest.json").read_text())
    del manifest["commands"]
    (tmp_path / "c" / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(CacheError) as info:
        StreamReader(tmp_path / "c")
    assert info.value.field == "commands" and "missing" in info.value.message


def test_observations_round_trip_bit_for_bit() -> None:
    rng = np.random.default_rng(0)
    k = CameraIntrinsics(32, 24, 30.1, 30.2, 16.0, 12.0)
    grey = rng.integers(0, 256, (24, 32), dtype=np.uint8)
    rgb = rng.integers(0, 256, (24, 32, 3), dtype=np.uint8)
    depth = rng.random((24, 32), dtype=np.float32) * 5
    obs = Observation(0.1 + 0.2, 151, {"front/left": Frame(3, 0.30000000000000004, "front/left", k, grey, depth),
                                       "rgbd": Frame(4, 0.3, "rgbd", k, rgb)},
                      OdometryReading(0.3, Pose2D(1 / 3, -2e-17, np.pi), EncoderReading(0.3, 12345, -6789)),
                      {"laser": RangeScan(0.3, "laser", np.linspace(-1, 1, 7), np.array([1, np.nan, 2, 3, 4, 5, 6.5]),
                                          8.0)})
    blob = _Blob()
    doc = json.loads(json.dumps(encode_observation(obs, blob)))
    back = decode_observation(doc, blob.buffer.getvalue())
    assert (back.stamp_s, back.tick) == (obs.stamp_s, obs.tick) and back.odometry == obs.odometry
    for name, f in obs.frames.items():
        g = back.frames[name]
        assert (g.index, g.stamp_s, g.camera, g.intrinsics) == (f.index, f.stamp_s, f.camera, f.intrinsics)
        assert g.image.dtype == f.image.dtype and np.array_equal(g.image, f.image)
        assert (g.depth_m is None) == (f.depth_m is None)
        if f.depth_m is not None:
            assert g.depth_m.dtype == np.float32 and np.array_equal(g.depth_m, f.depth_m)
    scan = back.ranges["laser"]
    assert np.array_equal(scan.ranges_m, obs.ranges["laser"].ranges_m, equal_nan=True)
    assert np.array_equal(scan.angles_rad, obs.ranges["laser"].angles_rad) and scan.max_range_m == 8.0


def test_a_closed_loop_method_that_commands_otherwise_is_stopped(tmp_path: Path) -> None:
    import yaml

    registry = FamilyRegistry([*FAMILIES, TOY])
    doc = {"name": "toy/closed_loop", "duration_s": 6.0, "scorer": "toy_closed_loop",
           "world": {"scene": "lab", "robot": "patrolbot"}, "rig": None, "toy": {"v_m_s": 0.3}}
    path = tmp_path / "toy.yaml"
    path.write_text(yaml.safe_dump(doc))
    spec = load(str(path), families=registry)
    live = run(spec, families=registry, cache=tmp_path / "cache")
    assert live.error is None, live.traceback
    replay = run(spec, families=registry, from_cache=StreamReader(tmp_path / "cache"))
    assert _metrics(replay) == _metrics(live)
    other = run(load(str(path), ["toy.v_m_s=0.2"], families=registry), families=registry,
                from_cache=StreamReader(tmp_path / "cache"))
    assert other.status == "error" and "CacheReplayError" in other.error and "commanded" in other.error


def test_a_family_whose_scorer_reads_the_live_world_is_refused(tmp_path: Path) -> None:
    from rigbench.scenarios.runner import check_replayable

    registry = FamilyRegistry([*FAMILIES, replace(TOY, not_replayable="its scorer reads the world's contacts")])
    doc = {"name": "toy/closed_loop", "duration_s": 6.0, "scorer": "toy_closed_loop",
           "world": {"scene": "lab", "robot": "patrolbot"}, "rig": None, "toy": {"v_m_s": 0.3}}
    path = tmp_path / "toy.yaml"
    path.write_text(json.dumps(doc))
    spec = load(str(path), families=registry)
    with pytest.raises(CacheError) as info:
        check_replayable(spec, families=registry, option="--from-cache")
    assert info.value.field == "--from-cache" and "contacts" in info.value.message
    check_replayable(load(str(path), families=FamilyRegistry([*FAMILIES, TOY])),
                     families=FamilyRegistry([*FAMILIES, TOY]))  # the toy family itself is replayable


def test_truth_round_trips_bit_for_bit_with_its_contacts() -> None:
    from rigbench.scenarios.build import build_world, sensor_config
    from rigbench.sim.sensors import SensorSuite

    spec = load("drive/office_loop", ["rig.width_px=80", "rig.height_px=60", "rig.focal_px=61.75", "cameras=[]"])
    world = build_world(spec, 0).world
    suite = SensorSuite(world, replace(sensor_config(spec), truth_segmentation=True), scenario=spec.name, seed=0)
    try:
        truth = None
        for step in range(200):  # past the first steps, when the robot settles onto its wheels
            _, truth = suite.capture(step)
            if step >= 100 and truth is not None and truth.segmentation:
                break
            world.step()
        assert truth is not None and len(truth.contacts) > 0  # the wheels and casters on the floor
        blob = _Blob()
        doc = json.loads(json.dumps(encode_truth(truth, blob)))
        back = suite.replayed_truth(_decode_tree(doc, blob.buffer.getvalue()))
    finally:
        suite.close()
    assert np.array_equal(back.contacts, truth.contacts) and back.contacts.dtype == np.int32
    assert np.array_equal(back.contact_pos_m, truth.contact_pos_m) and back.contact_pos_m.shape == (len(truth.contacts), 3)
    assert np.all(np.abs(truth.contact_pos_m[:, 2]) < 0.05)  # the wheels and casters touch the floor at z = 0
    assert np.array_equal(back.T_world_base, truth.T_world_base) and back.base_pose == truth.base_pose
    for field in ("T_world_camera", "segmentation", "T_world_object", "static_mask"):
        a, b = getattr(truth, field), getattr(back, field)
        assert set(a) == set(b) and all(np.array_equal(a[k], b[k]) for k in a), field
    assert {k: v.static_fraction for k, v in back.visibility.items()} == \
        {k: v.static_fraction for k, v in truth.visibility.items()}


@pytest.mark.slow
def test_a_closed_loop_recognition_run_replays_exactly(tmp_path: Path, monkeypatch) -> None:
    """The active recognition mission drives itself (wheel commands), and its scorer counts collisions from the
    truth's contacts: a replay with the same method gives every metric of the live run."""
    monkeypatch.setenv("RIGBENCH_CACHE", str(tmp_path / "views"))
    overrides = {"recognition.objects": ["trash_can", "box_small", "penguin"],
                 "recognition.orbit.kinds": ["trash_can", "penguin"], "recognition.orbit.min_observations": 6,
                 "recognition.orbit.max_observations": 8, "recognition.orbit.spacing_m": 4.0, "duration_s": 30.0}
    live = api.run("recognition/active", set=overrides, seed=1, cache=tmp_path / "stream")
    manifest = json.loads((tmp_path / "stream" / "manifest.json").read_text())
    assert manifest["commands"], "the mission drives the robot: its commands are in the cache"
    replay = api.run("recognition/active", set=overrides, seed=1, from_cache=tmp_path / "stream")
    timing = {"segmentation_ms", "descriptor_ms"}
    assert {k: v for k, v in _metrics(replay).items() if k not in timing} == \
        {k: v for k, v in _metrics(live).items() if k not in timing}

"""The surveillance family (paper 002): bad scenario files exit 2 naming the field; the markers' homography maps
the ground as the camera sees it; a short courtyard run is scored against the people's truth."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from rigbench.scenarios.cli import app
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run


@pytest.mark.parametrize(("overrides", "field", "words"), [
    (["surveillance.alert_from=jogging"], "surveillance.alert_from", "unknown activity"),
    (["surveillance.homography=[[1, 2, 3], [2, 4, 6], [0, 0, 1]]"], "surveillance.homography", "singular"),
    (["surveillance.cameras=[nowhere]"], "surveillance.cameras[0]", "no camera"),
    (["surveillance.area_of_interest_xy_m=[[0, 0], [1, 1]]"], "surveillance.area_of_interest_xy_m", "polygon"),
    (["world.lighting=[{light: moon, at_s: 1.0, scale: 0.5}]"], "world.lighting[0].light", "no light"),
    (["world.lighting=[{light: sun, at_s: 99.0, scale: 0.5}]"], "world.lighting[0].at_s", "not within"),
    (["people.persons[1].actions[1]={do: lie_down, bench: table_9, duration_s: 5}"],
     "people.persons[1].actions[1].bench", "no geom"),
    (["people.persons[0].actions=[{do: get_up}]"], "people.persons[0].actions[0].do", "needs a fall"),
    (["people.persons[1].actions[2]={do: walk, to: [0, 0]}"], "people.persons[1].actions[2].do", "lying down"),
    (["surveillance.tracker={kalman: {nonsense: 1}}"], "surveillance.tracker.kalman.nonsense", "unknown parameter"),
])
def test_bad_surveillance_files_name_the_field(overrides: list[str], field: str, words: str) -> None:
    with pytest.raises(ScenarioError) as info:
        load("surveillance/courtyard1", overrides)
    assert info.value.field == field, info.value
    assert words in str(info.value)


def test_the_cli_exits_2_on_an_activity_the_vocabulary_lacks(tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", "surveillance/courtyard1", "--set", "surveillance.alert_from=cycling",
                                      "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "surveillance.alert_from" in result.output and not out.exists()


@pytest.mark.parametrize("scenario", ["surveillance/courtyard1", "surveillance/courtyard2"])
def test_the_marker_homography_maps_ground_points_where_the_camera_sees_them(scenario: str) -> None:
    from rigbench.scenarios.families.common.cache import scene_sha256
    from rigbench.scenarios.families.surveillance.calibration import ground_homography
    from rigbench.scenarios.cameras import camera_spec
    from rigbench.sim.conventions import T_world_cvcamera, intrinsics_from_fovy
    from rigbench.sim.world import World, WorldConfig

    spec = load(scenario)
    entry, scene = spec.cameras[0], spec.world.scene
    H = ground_homography(scene, scene_sha256(scene), entry, "marker_")
    assert H.inliers.sum() >= 6 and H.rmse_px < 1.0  # markers 4 - 10 px across at 320 x 240
    # the true camera: ground points of the courtyard's middle through the pinhole, back through H
    world = World.build(WorldConfig(scene=scene, robot=None, rig=None, cameras=(camera_spec(entry),)))
    cid = world.model.camera(world.names.cameras["wide"]).id
    K = intrinsics_from_fovy(float(world.model.cam_fovy[cid]), width_px=entry.width_px, height_px=entry.height_px).K
    T = np.linalg.inv(T_world_cvcamera(world.data.cam_xpos[cid], world.data.cam_xmat[cid]))
    xy = np.array([[x, y] for x in (-4.0, 0.0, 4.0) for y in (-3.0, 0.0, 3.0)])  # in view in both courtyards
    p = (T[:3, :3] @ np.column_stack([xy, np.zeros(len(xy))]).T).T + T[:3, 3]
    uv = (K @ p.T).T
    uv = uv[:, :2] / uv[:, 2:]
    back, ok = H.image_to_ground(uv)
    assert ok.all()
    # a tenth of a pixel at these ranges is about a centimetre
    assert np.max(np.linalg.norm(back - xy, axis=1)) < 0.03


@pytest.fixture(scope="module")
def short_run(tmp_path_factory) -> tuple:
    folder = tmp_path_factory.mktemp("courtyard")
    # 12 s: pedestrian 1 walks into view, pedestrian 2 walks in and falls
    result = run(load("surveillance/courtyard1", ["duration_s=12", "world.lighting=[]"]), out_dir=folder,
                 rerun_path=folder / "run.rrd")
    assert result.error is None, result.traceback
    return result, folder


@pytest.mark.slow
def test_a_short_courtyard_run_is_scored_for_both_trackers(short_run) -> None:
    result, folder = short_run
    m = result.metrics
    assert m["people"] == 2
    for name in ("mota", "idf1", "hota", "mota_baseline", "hota_baseline", "ground_error_cm"):
        assert math.isfinite(m[name]), name
    assert -1.0 <= m["mota"] <= 1.0 and 0.0 <= m["hota"] <= 1.0
    # two people well apart in daylight: tracked
    assert m["mota"] > 0.5 and m["ground_error_cm"] < 60
    for name in ("gt.txt", "tracks.txt", "tracks_baseline.txt"):
        assert (folder / name).stat().st_size > 100
    assert (folder / "run.rrd").stat().st_size > 100_000  # the family's views logged beside the camera


@pytest.mark.slow
def test_the_mot_files_give_the_same_scores(short_run) -> None:
    from rigbench.scenarios.families.surveillance.track_metrics import box_frames, clear_mot_image, read_mot

    result, folder = short_run
    n = int(result.metrics["truth_frames"])
    truth = box_frames(read_mot(folder / "gt.txt"), n_frames=n)
    hyp = box_frames(read_mot(folder / "tracks.txt"), n_frames=n)
    assert clear_mot_image(truth, hyp).mota == pytest.approx(result.metrics["mota"], abs=1e-12)


def test_the_ptz_head_is_cross_calibrated_where_it_is_mounted() -> None:
    from rigbench.scenarios.cameras import camera_spec
    from rigbench.scenarios.families.common.cache import scene_sha256
    from rigbench.scenarios.families.surveillance.calibration import ground_calibration
    from rigbench.scenarios.families.surveillance.ptz_calibration import cross_calibration
    from rigbench.sim.sensors import SensorConfig, SensorSuite
    from rigbench.sim.world import World, WorldConfig

    spec = load("ptz/walker")
    e = {c.name: c for c in spec.cameras}
    sha = scene_sha256("courtyard2")
    ground, markers = ground_calibration("courtyard2", sha, e["wide"], "marker_")
    world = World.build(WorldConfig(scene="courtyard2", robot=None, rig=None,
                                    cameras=(camera_spec(e["wide"]), camera_spec(e["ptz"]))))
    suite = SensorSuite(world, SensorConfig(), scenario="test", seed=0)
    intr = suite.calibration()["wide"].intrinsics
    suite.close()
    head = cross_calibration("courtyard2", sha, e["wide"], e["ptz"], intr, ground, markers)
    assert head.n_markers >= 6 and np.degrees(head.rms_error_rad) < 0.05
    # the pivot where the pan and tilt axes cross (robots/ptz_vcc50i.xml: the tilt body's origin)
    pivot = np.linalg.inv(head.T_head_ground)[:3, 3]
    assert np.linalg.norm(pivot - world.data.xpos[world.model.body("ptz/tilt").id]) < 0.03

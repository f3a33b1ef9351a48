"""The SLAM family end to end and at the door: bad scenario files are refused naming the field (exit 2, before any
simulation), and a short scripted drive goes rendered frames -> free space, back ends -> metrics, with TUM files
that evo reads back to the same ATE."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from rigbench.scenarios.cli import app
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run


@pytest.mark.parametrize(("scenario", "overrides", "field", "words"), [
    ("nav/goal_pairs", ["slam.nav.goals_xy_m=[[20, 0], [0, 0]]"], "slam.nav.goals_xy_m[0]", "outside the map"),
    ("nav/goal_pairs", ["slam.nav.goals_xy_m=[[1, 0]]"], "slam.nav.goals_xy_m", "at least two"),
    ("slam/manual_loop", ["slam.method={beta: 0.1}"], "slam.method.beta", "unknown parameter"),
    ("slam/manual_loop", ["slam.floor_cameras=[front]"], "slam.floor_cameras[0]", "floor_camera"),
    ("slam/manual_loop", ["slam.variants={front_back: [front, nowhere]}"], "slam.variants.front_back[1]",
     "no camera"),
    ("slam/manual_loop", ["slam.primary=corners"], "slam.primary", "not among"),
    ("slam/manual_loop", ["cameras[2].rate_hz=20"], "slam", "one frame rate"),
    ("slam/manual_loop", ["scorer=nav"], "slam.nav", "needs a `slam.nav` section"),
    ("nav/explore", ["motion={kind: velocity, v_m_s: 0.2}"], "motion", "drives the robot itself"),
    ("nav/explore", ["slam.free_space.shadow_m=-0.5"], "slam.free_space", "at least 0"),
    ("nav/explore", ["slam.free_space.train_on=laser"], "slam.free_space", "train_on"),
    ("nav/explore", ["slam.free_space.driven_body_m=abc"], "slam.free_space.driven_body_m", "world.robot"),
    ("slam/manual_loop", ["slam.occupancy.llr_clip=0"], "slam.occupancy", "must be positive"),
    ("slam/manual_loop", ["slam.method.beta_m=-1"], "slam.method", "must be positive"),
    ("nav/explore", ["slam.nav.plan_on_shadow=maybe"], "slam.nav.plan_on_shadow", "boolean"),
    ("nav/goal_pairs", ["slam.nav.plan_near_goal=maybe"], "slam.nav.plan_near_goal", "boolean"),
    ("nav/goal_pairs", ["slam.nav.brake=hard"], "slam.nav.brake", "measured"),
])
def test_bad_slam_sections_name_the_field(scenario: str, overrides: list[str], field: str, words: str) -> None:
    with pytest.raises(ScenarioError) as info:
        load(scenario, overrides)
    assert info.value.field == field, info.value
    assert words in str(info.value)


def test_the_cli_refuses_a_goal_outside_the_map_with_exit_2_and_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", "nav/goal_pairs", "--set", "slam.nav.goals_xy_m=[[0, 9], [0, 0]]",
                                      "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "slam.nav.goals_xy_m[0]" in result.output and not out.exists()


@pytest.fixture(scope="module")
def short_drive(tmp_path_factory) -> tuple:
    folder = tmp_path_factory.mktemp("slam")
    # 20 s of the manual loop: the first straight and the first corner, about 7 m and 45 keyframes.
    result = run(load("slam/manual_loop", ["duration_s=20"]), out_dir=folder, rerun_path=folder / "run.rrd")
    assert result.error is None, result.traceback
    return result, folder


@pytest.mark.parametrize("near", [True, False])
def test_plan_near_goal_gives_the_planner_the_navigators_tolerance_less_half_a_cell(near: bool) -> None:
    from types import SimpleNamespace

    from rigbench.scenarios.families.slam.host import nav_node

    spec = load("nav/goal_pairs", [f"slam.nav.plan_near_goal={str(near).lower()}", "slam.nav.goal_tolerance_m=0.4"])
    planner = nav_node(SimpleNamespace(spec=spec, seed=0)).navigator.planner.params
    assert planner.goal_tolerance_m == pytest.approx(0.4 - 0.5 * planner.cell_m if near else 0.0)


@pytest.mark.parametrize("brake", ["measured", "stop"])
def test_the_brake_setting_reaches_dwa(brake: str) -> None:
    from types import SimpleNamespace

    from rigbench.scenarios.families.slam.host import nav_node

    spec = load("nav/goal_pairs", [f"slam.nav.brake={brake}"])
    assert nav_node(SimpleNamespace(spec=spec, seed=0)).navigator.dwa.params.brake_to_stop == (brake == "stop")


@pytest.mark.parametrize("on", [False, True])
def test_the_stop_margin_and_velocity_settings_reach_the_navigator_and_dwa(on: bool) -> None:
    from types import SimpleNamespace

    from rigbench.scenarios.families.slam.host import nav_node

    flag, source = str(on).lower(), "commanded" if on else "measured"
    spec = load("nav/goal_pairs", [f"slam.nav.stop_without_goal={flag}", f"slam.nav.per_point_margin={flag}",
                                   f"slam.nav.dwa_velocity={source}"])
    navigator = nav_node(SimpleNamespace(spec=spec, seed=0)).navigator
    assert navigator.params.stop_without_goal == on and navigator.dwa.params.per_point_margin == on
    assert navigator.params.dwa_velocity == source


def test_the_host_gives_driven_training_the_robots_body_and_odometry() -> None:
    """slam.free_space.train_on=driven runs from a scenario file alone: the host fills the body from the robot (the
    classifier refuses to run without it, and without odometry)."""
    result = run(load("slam/manual_loop", ["duration_s=4", "slam.free_space.train_on=driven"]))
    assert result.error is None, result.traceback
    assert result.metrics["keyframes"] > 5


@pytest.mark.slow
def test_a_short_drive_is_scored_at_its_keyframes(short_drive) -> None:
    result, folder = short_drive
    m = result.metrics
    assert m["keyframes"] >= 30
    for name in ("ate_m", "ate_m_odometry", "ate_m_front", "rpe_m_per_m", "checkpoint_mean_cm", "map_iou_near",
                 "explored_area_m2_near"):
        assert math.isfinite(m[name]), name
    # 20 s of a well-calibrated odometry drifts centimetres, not metres; the map covers the strip driven
    assert m["ate_m_odometry"] < 0.3 and m["explored_area_m2_near"] > 2.0
    assert m["collisions"] == 0
    for png in ("slam_maps.png", "slam_trajectories.png"):
        assert (folder / png).stat().st_size > 10_000
    assert (folder / "run.rrd").stat().st_size > 100_000  # the family's views logged beside the cameras


@pytest.mark.slow
def test_the_tum_files_give_the_same_ate_through_evo(short_drive) -> None:
    from rigbench.scenarios.families.slam.trajectory_io import errors_from_tum

    result, folder = short_drive
    for backend in ("front_back", "front", "odometry"):
        errors = errors_from_tum(folder / f"trajectory_{backend}_true.tum", folder / f"trajectory_{backend}.tum")
        assert errors.ate_m == pytest.approx(result.metrics[f"ate_m_{backend}"], rel=1e-9, abs=1e-12)
    saved = json.loads((folder / "metrics.json").read_text())["metrics"]
    assert saved["ate_m"] == pytest.approx(result.metrics["ate_m"])


@pytest.mark.slow
def test_the_odometry_back_end_is_the_odometry_at_its_keyframes(short_drive) -> None:
    from rigbench.scenarios.families.slam.trajectory_io import read_tum

    _, folder = short_drive
    stamps_odo, T_odo = read_tum(folder / "trajectory_odometry.tum")
    stamps_fb, _ = read_tum(folder / "trajectory_front_back.tum")
    # the same keyframe policy on the same frames: the baseline has exactly the primary's vertices
    assert np.array_equal(stamps_odo, stamps_fb)
    assert np.all(np.diff(T_odo[:, 0, 3]) > -0.5)  # chained odometry, no jumps


@pytest.mark.slow
def test_a_run_writes_its_maps_and_a_navigation_scenario_takes_one(short_drive, tmp_path: Path) -> None:
    import yaml

    from rigbench.algorithms.slam.map_file import load_map

    _, folder = short_drive
    saved = load_map(folder / "map_floor.yaml")
    assert saved.metadata["scene"] == "office" and saved.metadata["floor_camera"] == "floor"
    assert np.count_nonzero(saved.labels == 0) > 1000  # the strip driven is free floor
    spec = load("nav/goal_pairs", [f"slam.nav.prior_map={folder / 'map_floor.yaml'}"])
    assert spec.slam.nav.prior_map.endswith("map_floor.yaml")
    # the same map claiming another scene, or an edited scene file, is refused before any simulation
    doc = yaml.safe_load((folder / "map_floor.yaml").read_text())
    for key, value, words in (("scene", "lab", "another scene"), ("scene_sha256", "0" * 64, "another version"),
                              ("spawn", [1.0, 0.0, 0.0], "another spawn")):
        edited = {**doc, "image": str(folder / "map_floor.pgm"), "rigbench": {**doc["rigbench"], key: value}}
        path = tmp_path / f"{key}.yaml"
        path.write_text(yaml.safe_dump(edited))
        with pytest.raises(ScenarioError) as info:
            load("nav/goal_pairs", [f"slam.nav.prior_map={path}"])
        assert info.value.field == "slam.nav.prior_map" and words in str(info.value), info.value


@pytest.mark.parametrize(("value", "words"), [("no_such_map", "no map file"), ("relative/map.yaml", "absolute path")])
def test_a_prior_map_that_is_not_there_is_refused(value: str, words: str) -> None:
    with pytest.raises(ScenarioError) as info:
        load("nav/goal_pairs", [f"slam.nav.prior_map={value}"])
    assert info.value.field == "slam.nav.prior_map" and words in str(info.value)


def test_a_goal_on_an_obstacle_of_the_prior_map_is_refused(tmp_path: Path) -> None:
    from rigbench.algorithms.slam.map_file import LabelMap, save_map
    from rigbench.algorithms.slam.types import OBSTACLE, GridGeometry
    from rigbench.scenarios.families.slam.map_io import identity

    spec = load("nav/goal_pairs")
    labels = np.zeros((20, 20), np.int8)
    labels[5:15, 5:15] = OBSTACLE  # (-1.5..0.5 m)^2 blocked
    save_map(tmp_path / "m.yaml", LabelMap(labels, GridGeometry(0.2, (-2.5, -2.5), (20, 20)), identity(spec)))
    load("nav/goal_pairs", [f"slam.nav.prior_map={tmp_path / 'm.yaml'}"])  # its goals are clear of it
    with pytest.raises(ScenarioError) as info:
        load("nav/goal_pairs", [f"slam.nav.prior_map={tmp_path / 'm.yaml'}", "slam.nav.goals_xy_m=[[0, 0], [3, 0]]"])
    assert info.value.field == "slam.nav.goals_xy_m[0]" and "obstacle of the prior map" in str(info.value)

"""Camera placement scenarios (paper 002 sections 4-5): bad placement sections exit 2 naming the field; a cart's
camera is where the placement says once the cart got there; the overhead view clips the region; a short tripod
run is scored against the true paths and the tripods' frames."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from rigbench.scenarios.cli import app
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run


@pytest.mark.parametrize(("scenario", "overrides", "field", "words"), [
    ("placement/two_paths", ["surveillance.placement.mounts=[cart_a, nowhere]"], "surveillance.placement.mounts[1]",
     "no mount"),
    ("placement/two_paths", ["surveillance.placement.cameras=[view_b, view_a]"], "surveillance.placement.cameras[0]",
     "cart_a_mast"),
    ("placement/two_paths", ["surveillance.placement.cameras=[view_a]"], "surveillance.placement.cameras",
     "one camera per mount"),
    ("placement/two_paths", ["surveillance.placement.form=3d"], "surveillance.placement.form", "tripods"),
    ("placement/two_paths", ["surveillance.placement.region_xy_m=[[[0, 0], [1, 1], [2, 2]]]"],
     "surveillance.placement.region_xy_m", "no area"),
    ("placement/two_paths", ["surveillance.placement.exclude_xy_m=[[[0, 0], [1, 0]]]"],
     "surveillance.placement.exclude_xy_m", "N >= 3"),
    ("placement/two_paths", ["surveillance.placement.exclude_xy_m=[[[-10, -8], [10, -8], [10, 8], [-10, 8]]]"],
     "surveillance.placement.region_xy_m", "no candidate position"),
    ("placement/two_paths", ["surveillance.placement.rounds=[{observe_s: [2, 40], verify_s: [30, 60]}]"],
     "surveillance.placement.rounds[0]", "observe end < verify start"),
    ("placement/changing_paths", ["surveillance.placement.rounds[1].observe_s=[40, 70]"],
     "surveillance.placement.rounds[1]", "previous round's end"),
    ("placement/two_paths", ["surveillance.placement.min_path_length_m=0"],
     "surveillance.placement.min_path_length_m", "greater than 0"),
    ("placement/two_paths", ["scorer=track", "criteria=[]"], "surveillance.placement", "scorer: placement"),
    ("placement/two_paths", ["world.mounts[1].name=cart_a"], "world.mounts", "unique"),
    ("surveillance/courtyard1", ["scorer=placement", "criteria=[]"], "surveillance.placement", "needs one"),
])
def test_bad_placement_files_name_the_field(scenario: str, overrides: list[str], field: str, words: str) -> None:
    with pytest.raises(ScenarioError) as info:
        load(scenario, overrides)
    assert info.value.field == field, info.value
    assert words in str(info.value)


def test_the_cli_exits_2_on_an_infeasible_region_before_any_simulation(tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", "placement/two_paths", "--set",
                                      "surveillance.placement.region_xy_m=[[[0, 0], [1, 0], [2, 0]]]",
                                      "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "surveillance.placement.region_xy_m" in result.output and not out.exists()


@pytest.fixture(scope="module")
def tripod_run(tmp_path_factory: pytest.TempPathFactory):
    """The 3-D tripod scenario, short and small: 12 s of tracking, tripods moved at 14 s, scored to 20 s."""
    out = tmp_path_factory.mktemp("tripods")
    spec = load("placement/tripods_3d", [
        "duration_s=20", "surveillance.placement.rounds=[{observe_s: [1.0, 13.0], verify_s: [14.0, 20.0]}]",
        "cameras[0].width_px=320", "cameras[0].height_px=240", "cameras[1].width_px=360", "cameras[1].height_px=240",
        "cameras[2].width_px=360", "cameras[2].height_px=240"])
    return run(spec, seed=0, out_dir=out, rerun_path=out / "run.rrd"), out


def test_a_short_tripod_run_recovers_both_lines_and_moves_the_tripods_where_it_planned(tripod_run) -> None:
    result, out = tripod_run
    assert result.status in ("passed", "failed"), result.error
    m = result.metrics
    assert m["rounds_failed"] == 0 and m["path_recovery_min"] == 1.0
    assert m["arrival_error_m_max"] < 1e-6  # a tripod is put exactly where it is told
    assert m["objective_final"] > m["objective_initial"]  # the corners see the paths worse than the placement
    assert m["objective_final"] >= m["objective_baseline"]
    record = json.loads((out / "placement.json").read_text())["rounds"][0]
    assert len(record["estimated_paths"]) >= 2 and set(record["true_paths"]) == {"walker_h", "walker_v"}
    heights = np.array(record["planned"])[:, 2]
    assert ((heights >= 1.4 - 1e-9) & (heights <= 1.6 + 1e-9)).all()  # the tripods' range (section 5.4)
    assert (out / "placement_objective.png").stat().st_size > 10_000
    assert np.isfinite([m[k] for k in ("chart_readable_initial", "chart_readable_final", "pixels_on_target_final")]).all()


def test_the_recording_holds_the_objective_image_the_paths_and_the_placed_views(tripod_run) -> None:
    import subprocess
    import sys

    _, out = tripod_run
    rerun = str(Path(sys.executable).with_name("rerun"))
    printed = subprocess.run([rerun, "rrd", "print", "-vvv", str(out / "run.rrd")], capture_output=True, text=True,
                             timeout=120)
    assert printed.returncode == 0, printed.stderr
    for entity in ("/placement/objective", "/world/placement/paths", "/world/placement/planned",
                   "/world/cameras/view_a", "/world/cameras/view_b"):
        assert entity in printed.stdout, entity

"""Bad or hostile input never runs code it does not declare, never starts a simulation, and exits 2 naming the field.

One test per defect of the reliability review (each failed on the code before the fix): code run at validation
time, the YAML alias bomb, outputs checked only after the run, paths taken from names, unbounded and non-finite
values, loose types, and exit 1 with a traceback where bad input should exit 2.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from rigbench.scenarios import yamlsafe
from rigbench.scenarios.cli import app
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.loader import SUITES_DIR, load

STATIC = yaml.safe_load((SUITES_DIR / "camera_switch" / "static_block.yaml").read_text())
OFFICE = yaml.safe_load((SUITES_DIR / "drive" / "office_loop.yaml").read_text())
TINY = ["duration_s=0.2", "rig=null", "cameras=[]", "criteria=[]"]


def _write(tmp_path: Path, data: dict | str, name: str = "s.yaml") -> Path:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


class _Result:
    """The CLI's exit code and its output with line wrapping undone (rich wraps at the terminal width)."""

    def __init__(self, result) -> None:
        self.exit_code = result.exit_code
        self.output = " ".join(result.output.split())


def _cli(*args: str) -> _Result:
    return _Result(CliRunner().invoke(app, [str(a) for a in args]))


def _refused(tmp_path: Path, result, field: str | None = None) -> None:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    if field is not None:
        assert field in result.output, result.output
    assert not (tmp_path / "out").exists()  # nothing written


# -- 1. a scenario file executes code at validation time ---------------------------------------------------------
@pytest.mark.parametrize(("method", "params"), [
    ("os:system", {"command": "touch {marker}"}),
    ("subprocess:Popen", {"args": ["touch", "{marker}"]}),
    ("builtins:exec", {"source": "open('{marker}', 'w')"}),
])
def test_validation_never_calls_what_a_scenario_names(tmp_path: Path, method: str, params: dict) -> None:
    marker = tmp_path / "ran"
    params = json.loads(json.dumps(params).replace("{marker}", str(marker)))
    path = _write(tmp_path, {**STATIC, "selection": {**STATIC["selection"], "method": method, "params": params}})
    with pytest.raises(ScenarioError) as info:
        load(str(path))
    assert info.value.field == "selection.method" and "not a policy class" in info.value.message
    _refused(tmp_path, _cli("run", path, "--out", tmp_path / "out"), "selection.method")
    time.sleep(0.2)  # a spawned process would have touched the file by now
    assert not marker.exists()


def test_plugins_off_refuse_without_importing(tmp_path: Path, monkeypatch) -> None:
    marker = tmp_path / "imported"
    module = tmp_path / "evil_policies.py"
    module.write_text(f"open({str(marker)!r}, 'w').close()\nclass P:\n    def reset(self, *a): ...\n"
                      "    def step(self, f): ...\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    path = _write(tmp_path, {**STATIC, "selection": {**STATIC["selection"], "method": "evil_policies:P",
                                                     "params": {}}})
    with pytest.raises(ScenarioError) as info:
        load(str(path), allow_plugins=False)
    assert info.value.field == "selection.method" and "plugins are off" in info.value.message
    _refused(tmp_path, _cli("run", path, "--no-plugins", "--out", tmp_path / "out"), "plugins are off")
    assert not marker.exists()
    load(str(path))  # with plugins on (the default of `run`), the module is imported: documented
    assert marker.exists()


def test_a_plugin_class_is_checked_by_signature_and_never_built_at_load(tmp_path: Path, monkeypatch) -> None:
    module = tmp_path / "counting_policies.py"
    marker = tmp_path / "built"
    module.write_text(f"class P:\n    def __init__(self, gain=1.0):\n        open({str(marker)!r}, 'w').close()\n"
                      "    def reset(self, *a): ...\n    def step(self, f): ...\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    sel = {**STATIC["selection"], "method": "counting_policies:P"}
    load(str(_write(tmp_path, {**STATIC, "selection": {**sel, "params": {"gain": 2.0}}})))
    assert not marker.exists()
    with pytest.raises(ScenarioError) as info:
        load(str(_write(tmp_path, {**STATIC, "selection": {**sel, "params": {"gian": 2.0}}}, "t.yaml")))
    assert info.value.field == "selection.params" and not marker.exists()


# -- 3. the YAML alias bomb ----------------------------------------------------------------------------------------
def test_an_alias_bomb_is_refused_quickly_and_briefly(tmp_path: Path) -> None:
    bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [*{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, "
        f"*{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}]\n" for i in range(9))
    path = _write(tmp_path, "name: bomb\nduration_s: 1\n" + bomb)
    with pytest.raises(ScenarioError) as info:
        load(str(path))
    assert info.value.field == "(yaml)" and "alias" in info.value.message and len(str(info.value)) < 1000
    # Under the alias budget, a large value in an error is still shown cut, never whole.
    wide = _write(tmp_path, {"name": "wide", "duration_s": 1, "rig": {"units": list(range(100_000))}}, "w.yaml")
    with pytest.raises(ScenarioError) as info:
        load(str(wide))
    assert len(str(info.value)) < 1000


def test_a_huge_file_is_refused_before_parsing(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_bytes(b"name: big\nduration_s: 1\ndescription: " + b"x" * (yamlsafe.MAX_BYTES + 1) + b"\n")
    with pytest.raises(ScenarioError) as info:
        load(str(path))
    assert "larger than" in info.value.message


# -- 4. outputs are checked before the run -----------------------------------------------------------------------
def test_unusable_outputs_exit_2_before_any_simulation(tmp_path: Path) -> None:
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    cases = [(a_file, "--out", "not a folder"), (a_file / "sub", "--out", "is a file"), (Path("/"), "--out", "root")]
    for target, option, words in cases:
        result = _cli("run", "drive/office_loop", *sum((["--set", s] for s in TINY), []), option, target)
        assert result.exit_code == 2 and words in result.output and "running" not in result.output, result.output
    result = _cli("run", "drive/office_loop", "--out", tmp_path / "o", "--rerun", tmp_path)
    assert result.exit_code == 2 and "--rerun" in result.output and "running" not in result.output


@pytest.mark.slow
def test_a_reused_out_folder_is_refused_or_replaced_whole(tmp_path: Path) -> None:
    out = tmp_path / "run"
    out.mkdir()
    (out / "timeline.csv").write_text("another run's\n")
    args = ["run", "drive/office_loop", *sum((["--set", s] for s in TINY), []), "--out", out]
    result = _cli(*args)
    assert result.exit_code == 2 and "not empty" in result.output and (out / "timeline.csv").exists()
    result = _cli(*args, "--force")
    assert result.exit_code in (0, 1), result.output
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json"]  # the old run's file is gone
    assert not list(tmp_path.glob(".run.*"))  # no staging folder left behind


# -- 8. paths from names --------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("changes", "field"), [
    ({"name": "../../escape"}, "name"),
    ({"name": "/tmp/abs"}, "name"),
    ({"name": "x" * 200}, "name"),
    ({"world": {"scene": "../../etc/passwd"}}, "world.scene"),
    ({"world": {"scene": "lab/../../x"}}, "world.scene"),
])
def test_names_cannot_lead_out_of_their_folders(tmp_path: Path, changes: dict, field: str) -> None:
    with pytest.raises(ScenarioError) as info:
        load(str(_write(tmp_path, {**OFFICE, **changes})))
    assert info.value.field == field


def test_a_template_path_stays_in_scenes_unless_absolute(tmp_path: Path) -> None:
    hrc = yaml.safe_load((SUITES_DIR / "camera_select" / "hrc_testbed.yaml").read_text())
    hrc["selection"]["params"]["template_path"] = "../../../../etc/hostname"
    with pytest.raises(ScenarioError) as info:
        load(str(_write(tmp_path, hrc)))
    assert info.value.field == "selection.params.template_path" and "out of scenes" in info.value.message


# -- 9. values: bounded by physics, finite, strictly typed -------------------------------------------------------
@pytest.mark.parametrize(("override", "field"), [
    ("world.timestep_s=1e-9", "world.timestep_s"),
    ("motion.v_m_s=.nan", "motion.v_m_s"),
    ("motion.v_m_s=.inf", "motion.v_m_s"),
    ("world.spawn=[1e30, 0, 0]", "world.spawn[0]"),
    ("odometry.scale_error_left=5", "odometry.scale_error_left"),
    ("rig.focal_px=1e12", "rig.focal_px"),
    ("rig.baseline_m=-1", "rig.baseline_m"),
    ("sensors.grey_noise_sigma=1e9", "sensors.grey_noise_sigma"),
    ("people.timing_jitter_s=1e9", "people.timing_jitter_s"),
    ("duration_s='2'", "duration_s"),
    ("duration_s=true", "duration_s"),
    ("rig.width_px=160.0", "rig.width_px"),
    ("seed=-1", "seed"),
    ("seed=4294967296", "seed"),
    ("duration_s=3600", "(top level)"),  # 3600 s is allowed, but not at this timestep:
])
def test_values_are_finite_bounded_and_strict(override: str, field: str) -> None:
    overrides = [override, "world.timestep_s=0.001"] if override == "duration_s=3600" else [override]
    with pytest.raises(ScenarioError) as info:
        load("drive/office_loop", overrides)
    assert info.value.field == field, info.value


def test_non_finite_numbers_are_refused_anywhere() -> None:
    with pytest.raises(ScenarioError) as info:
        load("camera_switch/static_block", ["selection.params.v_min_px=.nan"])
    assert info.value.field == "selection.params.v_min_px" and "NaN" in info.value.message


def test_yaml_1_2_floats_are_numbers() -> None:
    assert yamlsafe.load_text("a: 1e308\nb: -2E-3\nc: 5e+2\nd: 1.5\ne: '1e3'") == {
        "a": 1e308, "b": -2e-3, "c": 500.0, "d": 1.5, "e": "1e3"}
    with pytest.raises(ScenarioError) as info:  # a number, so the bound is what refuses it, not its type
        load("drive/office_loop", ["duration_s=1e308"])
    assert info.value.field == "duration_s" and "3600" in info.value.message


@pytest.mark.slow
def test_run_timeout_stops_the_run_and_records_why(tmp_path: Path) -> None:
    result = _cli("run", "drive/office_loop", "--set", "duration_s=60", "--set", "rig=null", "--set", "cameras=[]",
                  "--timeout", "0.5", "--out", tmp_path / "out")
    assert result.exit_code == 3, result.output
    doc = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert doc["status"] == "error" and "RunTimeout" in doc["error"]


# -- 10. exit 2, not a traceback ----------------------------------------------------------------------------------
def test_a_file_that_is_not_utf8_is_named(tmp_path: Path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes("name: caf\xe9\nduration_s: 1\n".encode("latin-1"))
    _refused(tmp_path, _cli("run", path, "--out", tmp_path / "out"), "not UTF-8")


@pytest.mark.parametrize(("override", "words"), [
    ("=5", "must look like key.subkey=value"),
    ("duration_s=[x", "not valid YAML"),
    ("duration_s.sub=1", "not a mapping"),
    ("people.persons[x]=1", "integers"),
    ("rig..units=[]", "empty key"),
])
def test_malformed_overrides_are_named_as_overrides(tmp_path: Path, override: str, words: str) -> None:
    with pytest.raises(ScenarioError) as info:
        load("drive/office_loop", [override])
    assert info.value.field.startswith("--set ") and words in info.value.message, info.value
    _refused(tmp_path, _cli("run", "drive/office_loop", "--set", override, "--out", tmp_path / "out"), "--set")


@pytest.mark.slow
def test_a_failed_run_does_not_claim_its_recording(tmp_path: Path, monkeypatch) -> None:
    import rigbench.scenarios.runner as runner

    def broken(*args, **kwargs):
        raise RuntimeError("renderer fell over")

    monkeypatch.setattr(runner, "build_world", broken)
    rrd = tmp_path / "x.rrd"
    result = _cli("run", "drive/office_loop", *sum((["--set", s] for s in TINY), []), "--out", tmp_path / "out",
                  "--rerun", rrd)
    assert result.exit_code == 3
    assert f"and {rrd}" not in result.output and "no complete recording" in result.output
    assert os.path.exists(tmp_path / "out" / "metrics.json")


def test_a_suite_name_cannot_pick_paths_outside_its_folders(tmp_path: Path) -> None:
    from rigbench.scenarios.batch import PlanError, expand
    from rigbench.scenarios.gate import default_baseline_path

    suite = tmp_path / "evil.suite.yaml"
    suite.write_text(yaml.safe_dump({"name": "../../escape", "runs": [{"scenario": "drive/office_loop"}]}))
    with pytest.raises(PlanError, match="name"):
        expand([str(suite)])
    assert default_baseline_path("../../escape") is None and default_baseline_path("/etc/x") is None
    assert default_baseline_path("smoke").name == "smoke.json"


def test_deep_nesting_is_refused_not_a_recursion_error(tmp_path: Path) -> None:
    deep = "[" * 2000 + "]" * 2000
    for text in (f"name: deep\nduration_s: 1\ntags: {deep}\n",
                 "name: deep\nduration_s: 1\ntags:\n" + "".join("  " * i + "- \n" for i in range(1, 200))):
        with pytest.raises(ScenarioError) as info:
            load(str(_write(tmp_path, text)))
        assert "nested deeper" in info.value.message
    with pytest.raises(ScenarioError) as info:
        load("drive/office_loop", [f"tags={deep}"])
    assert info.value.field.startswith("--set") and "nested deeper" in info.value.message


@pytest.mark.slow
def test_a_recording_inside_the_run_folder_survives_the_move(tmp_path: Path) -> None:
    """What `make demo` does: --rerun inside --out, and again with --force (the demo run a second time)."""
    out = tmp_path / "demo"
    args = ["run", "drive/office_loop", *sum((["--set", s] for s in TINY), []), "--out", out,
            "--rerun", out / "recording.rrd"]
    for extra in ([], ["--force"]):
        result = _cli(*args, *extra)
        assert result.exit_code in (0, 1), result.output
        assert sorted(p.name for p in out.iterdir()) == ["metrics.json", "recording.rrd"], result.output
        assert (out / "recording.rrd").stat().st_size > 0


def test_a_staged_run_folder_has_the_usual_permissions(tmp_path: Path) -> None:
    from rigbench.scenarios.outputs import staged_dir

    umask = os.umask(0o022)
    try:
        with staged_dir(tmp_path / "run") as stage:
            (stage / "metrics.json").write_text("{}")
    finally:
        os.umask(umask)
    assert (tmp_path / "run").stat().st_mode & 0o777 == 0o755
    assert not list(tmp_path.glob(".run.*"))

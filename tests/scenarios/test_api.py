"""The Python API (README.md, "Python API"): load, run, batch and check as the command line does them, errors as
exceptions with the command line's messages, nothing written unless asked, and a light `import rigbench`."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

import rigbench
from rigbench.scenarios import api
from rigbench.scenarios.atomic import write_json
from rigbench.scenarios.cli import app
from rigbench.scenarios.errors import ScenarioError

README = Path(__file__).resolve().parents[2] / "README.md"
TINY = {"duration_s": 0.2, "rig": None, "cameras": [], "criteria": []}  # test_input_safety.TINY as set={...}
TINY_SET = ["duration_s=0.2", "rig=null", "cameras=[]", "criteria=[]"]


def test_import_rigbench_is_light() -> None:
    code = ("import sys, rigbench\n"
            "assert rigbench.RigbenchError.__name__ == 'ScenarioError'\n"
            "heavy = [m for m in sys.modules if m.split('.')[0] in ('mujoco', 'pandas', 'pyarrow', 'cv2', 'rerun')\n"
            "         or m.startswith(('rigbench.scenarios.loader', 'rigbench.scenarios.runner', 'rigbench.sim'))]\n"
            "assert not heavy, heavy\n"
            "print('light')\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and "light" in proc.stdout, proc.stderr


def test_the_api_is_the_package_s() -> None:
    assert rigbench.load is api.load and rigbench.run is api.run and rigbench.batch is api.batch
    assert rigbench.check is api.check and rigbench.RigbenchError is ScenarioError
    assert {"load", "run", "batch", "check", "RigbenchError"} <= set(dir(rigbench))
    with pytest.raises(AttributeError):
        rigbench.no_such_thing  # noqa: B018


def test_set_values_become_yaml_overrides() -> None:
    assert api.set_to_overrides({"a.b": 1, "c": "x y", "d": {"k": 125}, "e": [1, 2], "f": 0.5, "g": None,
                                 "h": True}) == ["a.b=1", "c=x y", "d={k: 125}", "e=[1, 2]", "f=0.5", "g=null",
                                                 "h=true"]
    spec = rigbench.load("camera_switch/static_block", set={"rig.units": ["front", "back"],
                                                            "rig.depth_units": ["front", "back"], "duration_s": 2.5,
                                                            "selection.params.v_min_px": 1.5,
                                                            "people.persons[0].start_s": 0.5})
    assert list(spec.rig.units) == ["front", "back"] and spec.duration_s == 2.5
    assert spec.people.persons[0].start_s == 0.5


def _cli_error(*args: str) -> str:
    result = CliRunner().invoke(app, [str(a) for a in args])
    assert result.exit_code == 2, result.output
    return " ".join(result.stderr.split())


def test_errors_are_rigbench_errors_with_the_cli_s_messages(tmp_path: Path) -> None:
    with pytest.raises(rigbench.RigbenchError) as info:
        rigbench.load("drive/office_loop", set={"duration_s": "2"})
    assert info.value.field == "duration_s"
    assert _cli_error("run", "drive/office_loop", "--set", "duration_s='2'", "--out", tmp_path / "o") == \
        " ".join(f"error: {info.value}".split())
    with pytest.raises(rigbench.RigbenchError) as info:
        rigbench.load("no/such_scenario")
    assert info.value.field == "scenario"
    with pytest.raises(rigbench.RigbenchError) as info:
        rigbench.batch("no_such_suite_or_file", seeds=[0])
    assert _cli_error("batch", "no_such_suite_or_file", "--seeds", "0", "--out", tmp_path / "b") == \
        " ".join(f"error: {info.value}".split())
    with pytest.raises(rigbench.RigbenchError, match="expected one of"):
        rigbench.batch("smoke", engine="spark")
    with pytest.raises(rigbench.RigbenchError, match="seeds"):
        rigbench.batch("smoke", seeds="zero")
    with pytest.raises(rigbench.RigbenchError, match="summary"):
        rigbench.check(tmp_path / "no_batch", tmp_path / "no_baseline.json")
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    with pytest.raises(rigbench.RigbenchError, match="not a folder"):  # refused before the world is built
        rigbench.run("drive/office_loop", set=TINY, out=a_file)
    assert not list(tmp_path.glob(".a_file*"))


def test_run_writes_nothing_unless_asked(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = rigbench.run("drive/office_loop", set=TINY, seed=3)
    assert result.status in ("passed", "failed") and result.error is None, result.traceback
    assert result.seed == 3 and "frames_ratio_min" in result.metrics and isinstance(result.frames, dict)
    assert result.parameters == TINY
    assert not list(tmp_path.iterdir())
    spec = rigbench.load("drive/office_loop", set=TINY)
    out = tmp_path / "out"
    again = rigbench.run(spec, seed=3, out=out)
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json"]
    doc = json.loads((out / "metrics.json").read_text())
    assert doc["metrics"].keys() == result.metrics.keys() and doc["status"] == again.status
    assert doc["metrics"]["path_length_m"] == result.metrics["path_length_m"]  # deterministic per seed
    with pytest.raises(rigbench.RigbenchError, match="not empty"):
        rigbench.run(spec, out=out)
    rigbench.run(spec, out=out, force=True)
    with pytest.raises(TypeError):
        rigbench.run(spec, set={"duration_s": 1})


def test_batch_returns_the_table_and_summary_and_check_judges_them(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = rigbench.batch("drive/office_loop", seeds="0-1", set=TINY, workers=2)
    assert result.out is None and not list(tmp_path.iterdir())  # a temporary folder, removed
    assert len(result.table) == 2 and sorted(result.table["seed"]) == [0, 1]
    assert "frames_ratio_min" in result.table.columns
    assert result.summary["runs"] == 2 and result.exit_code == result.outcome.exit_code in (0, 1)
    # the gate against a baseline made from a batch of the same runs, kept in a folder this time
    kept = rigbench.batch(["drive/office_loop"], seeds=[0, 1], overrides=TINY_SET, workers=2, out=tmp_path / "b")
    assert kept.out == tmp_path / "b" and (tmp_path / "b" / "summary.json").is_file()
    from rigbench.scenarios.gate import make_baseline

    write_json(tmp_path / "baseline.json", make_baseline(tmp_path / "b").doc)
    verdicts = rigbench.check(result, tmp_path / "baseline.json")
    assert verdicts.passed and not verdicts.failing, verdicts.failing
    assert {v.verdict for v in verdicts.verdicts} == {"ok"}
    assert rigbench.check(tmp_path / "b", tmp_path / "baseline.json").to_json() == verdicts.to_json()
    strict = rigbench.check(result.summary, {})
    assert strict.failed and all(v.verdict == "not in baseline" for v in strict.verdicts)
    assert rigbench.check(result.summary, {}, lenient=True).passed


def _readme_example() -> str:
    text = README.read_text()
    section = text[text.index("## Python API"):]
    section = section[:section.index("\n## ", 1)]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


@pytest.mark.slow
def test_the_readme_sweep_runs_as_printed(tmp_path: Path) -> None:
    code = _readme_example()
    assert "selection.params.v_min_px" in code and "switch_latency_s" in code and "savefig" in code
    env = {**os.environ, "MPLBACKEND": "Agg", "MPLCONFIGDIR": str(tmp_path / "mpl"), "TMPDIR": str(tmp_path)}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    pngs = list(tmp_path.rglob("latency_vs_v_min.png"))
    assert len(pngs) == 1 and pngs[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert str(pngs[0]) in proc.stdout
    values = re.search(r"\{(.*)\}", proc.stdout).group(1)
    assert len(values.split(",")) == 5 and "nan" not in values  # every run switched


def test_numpy_values_in_set_are_plain_numbers() -> None:
    import numpy as np

    spec = rigbench.load("drive/office_loop", set={"duration_s": np.float64(2.5), "rig.units": np.array(["front"]),
                                                  "rig.depth_units": ["front"]})
    assert spec.duration_s == 2.5 and spec.rig.units == ("front",)
    with pytest.raises(rigbench.RigbenchError):
        rigbench.load("drive/office_loop", set={"duration_s": object()})

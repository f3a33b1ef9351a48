"""`--json` on run, batch and list: standard output is one JSON document, progress and tables go to standard error."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from typer.testing import CliRunner

from rigbench.scenarios.cli import app

TINY = ["duration_s=0.2", "rig=null", "cameras=[]", "criteria=[]"]  # as tests/scenarios/test_input_safety.py
SETS = sum((["--set", s] for s in TINY), [])


def _invoke(*args: str):
    return CliRunner().invoke(app, [str(a) for a in args])  # click >= 8.2 keeps stdout and stderr apart


def test_list_json_is_one_document() -> None:
    result = _invoke("list", "--json")
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)["scenarios"]
    by_name = {row["name"]: row for row in rows}
    assert by_name["drive/office_loop"]["duration_s"] > 0 and by_name["drive/office_loop"]["error"] is None
    assert "paper000" in by_name["camera_switch/static_block"]["tags"]
    assert by_name["camera_switch/static_block"]["description"]
    assert "┃" in result.stderr  # the table went to stderr
    tagged = json.loads(_invoke("list", "--tag", "paper000", "--json").stdout)["scenarios"]
    assert tagged and all("paper000" in row["tags"] for row in tagged if row["error"] is None)


def test_list_suite_json_names_its_runs() -> None:
    result = _invoke("list", "--suite", "smoke", "--json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["suite"] == "smoke" and doc["runs"] == sum(len(g["seeds"]) for g in doc["groups"])
    assert {g["scenario"] for g in doc["groups"]} >= {"drive/office_loop", "camera_switch/static_block"}
    bad = _invoke("list", "--suite", "no_such_suite", "--json")
    assert bad.exit_code == 2 and bad.stdout == "" and "unknown suite" in bad.stderr


def test_list_without_json_prints_the_table_on_stdout() -> None:
    result = _invoke("list")
    assert result.exit_code == 0 and "drive/office_loop" in result.stdout and result.stdout.lstrip()[0] != "{"


def test_run_json_is_the_metrics_document(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = _invoke("run", "drive/office_loop", *SETS, "--seed", "2", "--out", out, "--json")
    assert result.exit_code in (0, 1), result.output
    doc = json.loads(result.stdout)
    on_disk = json.loads((out / "metrics.json").read_text())
    assert doc["scenario"] == "drive/office_loop" and doc["seed"] == 2 and doc["status"] in ("passed", "failed")
    assert doc.keys() == on_disk.keys() and doc["metrics"].keys() == on_disk["metrics"].keys()
    assert doc["parameters"] == {"duration_s": "0.2", "rig": "null", "cameras": "[]", "criteria": "[]"}
    assert "running" in result.stderr and "metric" in result.stderr  # progress and the table: stderr
    bad = _invoke("run", "drive/office_loop", "--set", "duration_s='2'", "--out", tmp_path / "o", "--json")
    assert bad.exit_code == 2 and bad.stdout == "" and "duration_s" in bad.stderr


def test_batch_json_is_the_outcome(tmp_path: Path) -> None:
    out = tmp_path / "b"
    result = _invoke("batch", "drive/office_loop", "--seeds", "0-1", *SETS, "--workers", "2", "--out", out, "--json")
    assert result.exit_code in (0, 1), result.output
    doc = json.loads(result.stdout)
    assert doc["exit_code"] == result.exit_code and doc["out"] == str(out) and doc["planned"] == 2
    assert doc["passed"] + doc["failed"] + doc["errors"] == 2 and not doc["interrupted"]
    assert doc["summary"] == json.loads((out / "summary.json").read_text())
    assert Path(doc["files"]["results.parquet"]).is_file()
    assert "passed" in result.stderr


def test_list_json_through_a_real_pipe() -> None:
    env = {**os.environ, "COLUMNS": "100"}
    proc = subprocess.run([sys.executable, "-m", "rigbench", "list", "--json"], capture_output=True, text=True,
                          env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert any(row["name"] == "drive/office_loop" for row in json.loads(proc.stdout)["scenarios"])

"""The Ray engine: the same metrics as the local pool on a small batch, and a local Ray that listens on loopback only."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

pytest.importorskip("ray", reason="Ray is an optional extra of rigbench: pip install 'rigbench[ray]' (make setup does)")

from rigbench.scenarios.batch import TIMING_COLUMNS, expand, run_batch  # noqa: E402
from rigbench.scenarios.batch.ray_engine import RayEngine  # noqa: E402
from tests.scenarios.test_batch import write_scenario  # noqa: E402  - the same tiny scenarios as the local tests

LOOPBACK = {"127.0.0.1", "::1", "::ffff:127.0.0.1"}


def _listening_addresses_of_children() -> set[str]:
    """Local addresses that this process's descendants (Ray's GCS, raylet, workers) listen on."""
    import psutil

    me = psutil.Process()
    pids = {p.pid for p in me.children(recursive=True)} | {me.pid}
    return {c.laddr.ip for c in psutil.net_connections(kind="inet")
            if c.status == psutil.CONN_LISTEN and c.pid in pids}


def _comparable(doc: dict) -> dict:
    return {"status": doc["status"], "error": doc.get("error"), "frames": doc["frames"],
            "metrics": {k: v for k, v in doc["metrics"].items() if k not in TIMING_COLUMNS}}


def test_ray_engine_matches_the_local_pool_and_stays_on_loopback(tmp_path: Path) -> None:
    write_scenario(tmp_path, "drive.yaml", "t/drive")
    write_scenario(tmp_path, "raises.yaml", "t/raises",
                   extra="cameras:\n  - {name: extra, mount: no_such_site, width_px: 32, height_px: 24}")
    plan = expand([str(tmp_path / "drive.yaml"), str(tmp_path / "raises.yaml")], seeds=[0, 1])
    local = run_batch(plan, tmp_path / "local", engine="local", workers=2, progress=False)
    assert local.exit_code == 3 and (local.passed, local.errors) == (2, 2)

    ray_docs: dict[str, dict] = {}
    listening: set[str] = set()

    def on_result(run, doc) -> None:  # called while Ray is up: check what it listens on
        ray_docs[run.run_id] = doc
        listening.update(_listening_addresses_of_children())

    RayEngine(workers=2).execute(plan.runs, tmp_path / "ray", on_result)
    assert listening and listening <= LOOPBACK, f"local Ray listens on {sorted(listening)}"
    for run in plan.runs:
        local_doc = json.loads((tmp_path / "local" / "runs" / run.run_id / "metrics.json").read_text())
        ray_file = json.loads((tmp_path / "ray" / "runs" / run.run_id / "metrics.json").read_text())
        assert _comparable(ray_docs[run.run_id]) == _comparable(ray_file) == _comparable(local_doc), run.run_id
    assert ray_docs["t__raises/seed_0"]["error"].startswith("WorldBuildError")


def test_local_ray_ignores_ray_address_in_the_environment(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """No --address means a private Ray on loopback: RAY_ADDRESS must not send the runs to some other cluster."""
    monkeypatch.setenv("RAY_ADDRESS", "10.255.255.1:6379")
    write_scenario(tmp_path, "drive.yaml", "t/drive", duration_s=0.3)
    plan = expand([str(tmp_path / "drive.yaml")])
    docs: dict[str, dict] = {}
    RayEngine(workers=1).execute(plan.runs, tmp_path / "ray", lambda run, doc: docs.setdefault(run.run_id, doc))
    assert docs["t__drive/seed_0"]["status"] == "passed", docs
    assert os.environ["RAY_ADDRESS"] == "10.255.255.1:6379"  # restored

"""Provenance: library versions from metadata, the scenario repository's git state, batch summaries, differences."""

from __future__ import annotations

import shutil
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

from rigbench.scenarios import provenance
from rigbench.scenarios.provenance import batch_provenance, git_state, library_differences, library_versions, \
    run_provenance


def test_library_versions_come_from_metadata_without_importing_the_libraries() -> None:
    versions = library_versions()
    assert set(versions) == {"mujoco", "opencv", "numpy", "open3d", "gtsam", "rerun"}
    assert versions["numpy"] == metadata.version("numpy")
    assert versions["mujoco"] == metadata.version("mujoco")
    code = ("import sys; from rigbench.scenarios.provenance import library_versions; library_versions(); "
            "print(sorted(m for m in ('open3d', 'gtsam', 'rerun', 'cv2', 'mujoco') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    assert out.stdout.strip() == "[]"


def test_a_missing_distribution_is_none(monkeypatch) -> None:
    monkeypatch.setitem(provenance.LIBRARIES, "numpy", ("no-such-distribution-xyz",))
    provenance.library_versions.cache_clear()
    try:
        assert provenance.library_versions()["numpy"] is None
    finally:
        monkeypatch.undo()
        provenance.library_versions.cache_clear()


@pytest.mark.skipif(shutil.which("git") is None, reason="no git")
def test_git_state_of_a_repository_and_of_a_plain_folder(tmp_path: Path) -> None:
    plain = tmp_path / "plain" / "s.yaml"
    plain.parent.mkdir()
    plain.write_text("name: x\n")
    assert git_state(plain) is None
    repo = tmp_path / "repo"
    (repo / "suites").mkdir(parents=True)
    scenario = repo / "suites" / "s.yaml"
    scenario.write_text("name: x\n")
    env = {"GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
           "GIT_COMMITTER_EMAIL": "t@t", "HOME": str(tmp_path), "PATH": "/usr/bin:/bin"}
    for args in (["init", "-q"], ["add", "."], ["commit", "-qm", "x"]):
        subprocess.run(["git", "-C", str(repo), *args], check=True, env=env, capture_output=True)
    head = subprocess.run(["git", "-C", str(repo), "rev-parse", "HEAD"], capture_output=True, text=True,
                          check=True).stdout.strip()
    state = git_state(scenario)
    assert state == {"commit": head, "dirty": False, "folder": str(scenario.parent.resolve())}
    other = repo / "other"
    other.mkdir()
    (other / "t.yaml").write_text("name: y\n")
    (other / "u.yaml").write_text("uncommitted\n")
    assert git_state(other / "t.yaml")["dirty"] is True  # a new file of the scenario's folder


def test_git_state_without_git_is_none(monkeypatch, tmp_path: Path) -> None:
    monkeypatch.setattr(provenance.shutil, "which", lambda name: None)
    assert git_state(tmp_path / "nowhere" / "s.yaml") is None


def test_run_provenance_has_every_part() -> None:
    prov = run_provenance(scenario_hash="abc", scenario_file=None)
    assert prov["scenario_hash"] == "abc" and prov["git"] is None and prov["rigbench"]
    assert set(prov["machine"]) == {"cpu_count", "gl_backend", "gl_renderer"}
    assert prov["machine"]["cpu_count"] >= 1


def test_batch_provenance_takes_the_first_run_and_lists_every_version_seen() -> None:
    docs = [{"status": "error"},  # a run the batch wrote itself: no provenance
            {"provenance": {"libraries": {"numpy": "1", "mujoco": "4"}, "machine": {"cpu_count": 2}}},
            {"provenance": {"libraries": {"numpy": "2", "mujoco": "4"}, "machine": {"cpu_count": 8}}}]
    prov = batch_provenance(docs)
    assert prov["libraries"] == {"numpy": "1", "mujoco": "4"} and prov["machine"] == {"cpu_count": 2}
    assert prov["libraries_seen"] == {"mujoco": ["4"], "numpy": ["1", "2"]}
    alone = batch_provenance([{"status": "error"}])
    assert alone["libraries"] == library_versions()


def test_library_differences() -> None:
    a = {"libraries": {"numpy": "1", "mujoco": "4"}}
    b = {"libraries": {"numpy": "2", "mujoco": "4"}}
    assert library_differences(a, a) == []
    assert library_differences(b, a) == ["numpy: baseline 1, batch 2"]
    assert library_differences(b, None) == [] and library_differences(None, a) == []
    assert library_differences({"libraries_seen": {"numpy": ["1", "2"]}}, {"libraries_seen": {"numpy": ["1"]}}) == \
        ["numpy: baseline 1, batch 1, 2"]

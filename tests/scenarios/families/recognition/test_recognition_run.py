"""End to end on rendered frames: a short orbit of two objects with a database of three, the pipeline and the
scorer as `rigbench run` uses them. Small on purpose (QVGA at 3 frames/s, ~50 s of sim time)."""

from __future__ import annotations

import pytest

from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run

SHORT = ["recognition.objects=[trash_can, box_small, penguin]", "recognition.orbit.kinds=[trash_can, penguin]",
         "recognition.orbit.min_observations=6", "recognition.orbit.max_observations=8",
         "recognition.orbit.spacing_m=4.0", "duration_s=45"]


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("cache")


@pytest.mark.slow
def test_a_short_orbit_runs_scores_and_repeats(tmp_path, cache, monkeypatch) -> None:
    monkeypatch.setenv("RIGBENCH_CACHE", str(cache))
    spec = load("recognition/orbits", SHORT)
    first = run(spec, seed=1, out_dir=tmp_path / "a")
    assert first.status != "error", first.traceback
    m = first.metrics
    assert m["route_completed"] == 1 and m["collisions"] == 0 and m["frames_ratio_min"] == 1.0
    assert m["tracks_scored"] >= 2 and m["objects_never_tracked"] == 0
    assert m["invalid_database_views"] == 0
    for key in ("object_accuracy_mono", "object_accuracy_multi_odom_track", "view_accuracy_multi_track"):
        assert 0.0 <= m[key] <= 1.0
    assert set(first.figures) == {"recognition_curve.png"}
    assert (tmp_path / "a" / "recognition_curve.csv").is_file() and (tmp_path / "a" / "tracks.csv").is_file()
    assert len(list((cache / "recognition").glob("views-*.npz"))) == 1  # built once, then reused
    again = run(spec, seed=1)
    timing = {"rtf", "segmentation_ms", "descriptor_ms"}
    assert {k: v for k, v in again.metrics.items() if k not in timing} == \
        {k: v for k, v in m.items() if k not in timing}


@pytest.mark.slow
def test_database_views_rendered_again_with_other_noise_are_recognised(monkeypatch, cache) -> None:
    # The pipeline on rendered frames against truth we can derive: a view rendered from a database pose, with other
    # sensor noise, must come back as that object (asymmetric kinds, so its view is defined too) nearly always.
    from rigbench.algorithms.recognition.knn import knn
    from rigbench.scenarios.families.recognition.database_build import build_database
    from rigbench.scenarios.families.recognition.keys import database_key

    kinds = ("office_chair", "penguin", "printer")
    spec = load("recognition/orbits", [f"recognition.objects=[{', '.join(kinds)}]"])
    key = database_key(spec)
    db = build_database(spec, kinds, key, None, seed=0)
    again = build_database(spec, kinds, key, None, seed=1)
    assert db.valid.all() and again.valid.all()
    flat, states = db.flat()
    objects_right = views_right = 0
    for i in range(len(kinds)):
        for j in range(db.n_view):
            nearest = states[knn(again.histograms[i, j], flat, 1).indices[0]]
            objects_right += db.object_of(nearest) == i
            views_right += nearest == db.state(i, j)
    n = len(kinds) * db.n_view
    assert objects_right >= 0.9 * n and views_right >= 0.75 * n, (objects_right, views_right, n)


@pytest.mark.slow
def test_a_recording_shows_clusters_tracks_and_the_viterbi_path(tmp_path, cache, monkeypatch) -> None:
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    monkeypatch.setenv("RIGBENCH_CACHE", str(cache))
    spec = load("recognition/room5", ["duration_s=6", "recognition.objects=[person, fan, office_chair, box_medium, "
                                      "penguin]"])
    result = run(spec, out_dir=tmp_path, rerun_path=tmp_path / "rec.rrd")
    assert result.status != "error", result.traceback
    rerun_cli = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    printed = subprocess.run([rerun_cli, "rrd", "print", str(tmp_path / "rec.rrd")], capture_output=True, text=True,
                             check=True).stdout
    for entity in ("/world/recognition/clusters", "/world/recognition/tracks", "/metrics/recognition/decoded_state/",
                   "/metrics/recognition/true_state/"):
        assert entity in printed, entity

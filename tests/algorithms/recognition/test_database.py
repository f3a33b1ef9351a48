"""The view database file: a round trip keeps everything, and a stale, foreign or broken file is refused, naming what
differs (algorithms/recognition/database.py)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rigbench.algorithms.recognition.database import (
    DatabaseError,
    DatabaseKey,
    ViewDatabase,
    equally_spaced_bearings,
)
from rigbench.algorithms.recognition.types import VFH_BINS

KEY = DatabaseKey(sensor_hash="s" * 64, object_set_hash="o" * 64, pipeline_hash="p" * 64)


def _database(key: DatabaseKey = KEY) -> ViewDatabase:
    rng = np.random.default_rng(0)
    hist = rng.random((3, 8, VFH_BINS)).astype(np.float32)
    valid = np.ones((3, 8), bool)
    valid[2, 5] = False
    return ViewDatabase(key, ("chair", "fan", "penguin"), equally_spaced_bearings(8), hist, valid, 1.5,
                        {"camera": "xtion"}, {"views": 8})


def _saved(db: ViewDatabase, folder) -> object:
    path = folder / "views.npz"
    path.write_bytes(db.to_bytes())
    return path


def test_round_trip(tmp_path) -> None:
    db = _database()
    loaded = ViewDatabase.load(_saved(db, tmp_path), expected=KEY)
    assert loaded.objects == db.objects and loaded.key == KEY
    np.testing.assert_array_equal(loaded.histograms, db.histograms)
    np.testing.assert_array_equal(loaded.valid, db.valid)
    assert loaded.sensor == {"camera": "xtion"} and loaded.distance_m == 1.5
    hist, states = loaded.flat()
    assert len(states) == 23 and 2 * 8 + 5 not in states  # the invalid view is never matched


@pytest.mark.parametrize("field, words", [("sensor_hash", "sensor"), ("object_set_hash", "object set"),
                                          ("pipeline_hash", "segmentation"), ("version", "format version")])
def test_a_foreign_database_is_refused_saying_what_differs(tmp_path, field, words) -> None:
    path = _saved(_database(), tmp_path)
    other = dataclasses.replace(KEY, **{field: 99 if field == "version" else "x" * 64})
    with pytest.raises(DatabaseError, match=words):
        ViewDatabase.load(path, expected=other)


def test_missing_and_broken_files_are_refused(tmp_path) -> None:
    with pytest.raises(DatabaseError, match="no view database"):
        ViewDatabase.load(tmp_path / "absent.npz")
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a database")
    with pytest.raises(DatabaseError, match="not a rigbench view database"):
        ViewDatabase.load(bad)


def test_nearest_view_wraps() -> None:
    db = _database()
    assert db.nearest_view(math.radians(350)) == 0
    assert db.nearest_view(math.radians(-44)) == 7
    assert db.nearest_view(math.radians(100)) == 2
    assert db.state(2, 3) == 19 and db.object_of(19) == 2 and db.view_of(19) == 3


def test_inconsistent_shapes_are_refused() -> None:
    db = _database()
    with pytest.raises(DatabaseError):
        ViewDatabase(KEY, db.objects[:2], db.bearings_rad, db.histograms, db.valid)
    hist = db.histograms.copy()
    hist[0, 0, 0] = np.nan
    with pytest.raises(DatabaseError, match="non-finite"):
        ViewDatabase(KEY, db.objects, db.bearings_rad, hist, db.valid)

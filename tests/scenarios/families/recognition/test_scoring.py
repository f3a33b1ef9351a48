"""The recognition scorer against planted answers: an oracle that names the true object and view scores perfectly,
one that names the wrong object scores zero, and the tracking failures are counted as the paper defines them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.recognition.database import DatabaseKey, ViewDatabase, equally_spaced_bearings
from rigbench.algorithms.recognition.pipeline import RecognitionParams, ViewObservation
from rigbench.algorithms.recognition.types import VFH_BINS, Cluster
from rigbench.algorithms.types import Pose2D
from rigbench.scenarios.families.recognition.scorer import RecognitionScorer, TrueObservation
from rigbench.scenarios.families.recognition.task import RecognitionSpec

OBJECTS = ("chair", "fan", "penguin")
N_VIEW = 8


def _db() -> ViewDatabase:
    key = DatabaseKey("s", "o", "p")
    return ViewDatabase(key, OBJECTS, equally_spaced_bearings(N_VIEW), np.ones((3, N_VIEW, VFH_BINS), np.float32),
                        np.ones((3, N_VIEW), bool))


def _observation(track: int, k: int, state: int, centre: np.ndarray, bearing: float) -> ViewObservation:
    # One neighbour list whose best entry is `state` (the others: views of other objects, so that the answer is
    # unambiguous), and a camera on a circle around the object.
    others = [s for s in range(3 * N_VIEW) if s // N_VIEW != state // N_VIEW][:4]
    states = np.array([state, *others])
    probs = np.array([0.6, 0.1, 0.1, 0.1, 0.1])
    xy = centre + 1.5 * np.array([math.cos(bearing), math.sin(bearing)])
    cluster = Cluster(np.zeros((3, 3), np.float32), np.tile([0, 0, -1.0], (3, 1)).astype(np.float32),
                      np.zeros(3), np.arange(3), (0, 0, 1, 1))
    return ViewObservation(float(k), k, track, np.zeros(VFH_BINS, np.float32), states, np.zeros(5), probs,
                           Pose2D(float(xy[0]), float(xy[1]), 0.0), xy, centre, cluster)


def _scorer(records, seen=()) -> RecognitionScorer:
    s = object.__new__(RecognitionScorer)  # the scorer's state without a simulated world
    s.rec = RecognitionSpec(min_track_observations=5)
    s.database = _db()
    s.params = RecognitionParams(k_neighbours=5)
    s.kind = {"chair_1": "chair", "fan_1": "fan", "penguin_1": "penguin"}
    s.records = records
    s.track_xy = {}
    s.seen = set(seen)
    s.timing = {"segmentation": [], "descriptor_knn": []}
    s.collisions = 0
    return s


def _orbit(track, instance, obj_index, centre, n=30, answer_offset=0, wrong_object=False):
    recs = []
    for k in range(n):
        bearing = math.radians(4.0 * k)
        view = int(round(bearing / (2 * math.pi / N_VIEW))) % N_VIEW
        said_obj = (obj_index + 1) % 3 if wrong_object else obj_index
        state = said_obj * N_VIEW + (view + answer_offset) % N_VIEW
        offset = abs(math.remainder(bearing - view * 2 * math.pi / N_VIEW, 2 * math.pi))
        recs.append(TrueObservation(_observation(track, k, state, centre, bearing), instance, view, offset))
    return recs


def test_an_oracle_scores_perfectly() -> None:
    recs = _orbit(0, "chair_1", 0, np.array([0.0, 0.0])) + _orbit(1, "fan_1", 1, np.array([5.0, 0.0]))
    m = _scorer(recs, seen={"chair_1", "fan_1"}).finish(None)
    for method in ("mono", "multi", "multi_odom"):
        assert m[f"object_accuracy_{method}"] == 1.0 and m[f"object_accuracy_{method}_track"] == 1.0
        assert m[f"view_accuracy_{method}_track"] == 1.0, method
    assert m["gain_object_at_25"] == 0.0 and m["tracks_scored"] == 2
    assert m["object_accuracy_mono_near_view"] == 1.0 and m["object_accuracy_mono_between_views"] == 1.0
    assert m["objects_never_tracked"] == 0 and m["split_tracks"] == 0 and m["merged_tracks"] == 0


def test_wrong_answers_score_zero_and_wrong_views_count() -> None:
    m = _scorer(_orbit(0, "chair_1", 0, np.zeros(2), wrong_object=True)).finish(None)
    assert m["object_accuracy_mono"] == 0.0 and m["object_accuracy_multi_odom_track"] == 0.0
    m = _scorer(_orbit(0, "chair_1", 0, np.zeros(2), answer_offset=4)).finish(None)  # the mirror view every time
    assert m["object_accuracy_multi_odom_track"] == 1.0 and m["view_accuracy_mono_track"] == 0.0


def test_tracking_failures() -> None:
    chair = _orbit(0, "chair_1", 0, np.zeros(2), n=12) + _orbit(1, "chair_1", 0, np.zeros(2), n=12)  # split
    mixed = _orbit(2, "fan_1", 1, np.array([5.0, 0]), n=10) + _orbit(2, "penguin_1", 2, np.array([5.0, 0]), n=4)
    short = _orbit(3, "chair_1", 0, np.zeros(2), n=3)  # under min_track_observations: not scored
    background = [TrueObservation(r.observation, None, None) for r in _orbit(4, "x", 0, np.zeros(2), n=6)]
    m = _scorer(chair + mixed + short + background, seen={"chair_1", "fan_1", "penguin_1"}).finish(None)
    assert m["split_tracks"] == 1
    assert m["merged_tracks"] == 1  # 4 of 14 penguin observations in the fan's track: over 20 %
    assert m["objects_never_tracked"] == 1  # the penguin: seen, never the majority of a scored track
    assert m["background_tracks"] == 1
    assert m["tracks_scored"] == 3
    assert "gain_object_at_25" not in m  # no track reaches 25 observations


def test_the_curve_and_tracks_are_written(tmp_path) -> None:
    recs = _orbit(0, "chair_1", 0, np.zeros(2))
    _scorer(recs).finish(tmp_path)
    lines = (tmp_path / "recognition_curve.csv").read_text().splitlines()
    assert lines[0].startswith("observations,tracks,mono_object") and len(lines) == 31
    assert (tmp_path / "recognition_curve.png").stat().st_size > 1000
    assert "chair" in (tmp_path / "tracks.csv").read_text()


@pytest.mark.parametrize("bearing_deg, view", [(0, 0), (20, 0), (23, 1), (350, 0), (200, 4)])
def test_the_true_view_is_the_nearest_database_bearing(bearing_deg, view) -> None:
    assert _db().nearest_view(math.radians(bearing_deg)) == view


def test_a_collision_is_a_contact_between_the_robot_and_an_object_in_the_truth() -> None:
    from rigbench.sim.ground_truth import Truth

    s = _scorer([])
    s._robot_geoms = np.array([False, True, False, False])  # geom 1 is the robot's
    s.geom_object = np.array([-1, -1, -1, 0, -1])  # geom 3 is object 0; the last slot is the background's
    touching = {}
    for name, pairs in {"robot-object": [[0, 2], [3, 1]], "robot-floor": [[1, 0]], "none": []}.items():
        truth = Truth(0.0, 0, None, None, {}, {}, {}, {}, contacts=np.array(pairs, np.int32).reshape(-1, 2))
        touching[name] = s._touching(truth)
    assert touching == {"robot-object": True, "robot-floor": False, "none": False}

"""Table 1's classes from planted kinematics, and the alerts: once per episode, at the right stamp."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.algorithms.tracking.activity import (ActivityClassifier, ActivityError, ActivityParams, Alert,
                                                   AreaOfInterest, TrackKinematics)
from rigbench.algorithms.types import Activity

DT = 1.0 / 30.0
STILL_COV = 0.05**2 * np.eye(2)  # velocity noise of a still person: 5 cm/s per axis
PARAMS = ActivityParams(loiter_time_s=3.0, episode_gap_s=0.5)
SQUARE = AreaOfInterest(np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]))


def _kin(track_id: int, xy: tuple[float, float], v: tuple[float, float], aspect: float | None = 3.5,
         cov: np.ndarray = STILL_COV) -> TrackKinematics:
    return TrackKinematics(track_id=track_id, xy_ground_m=np.array(xy, float), v_ground_m_s=np.array(v, float),
                           still_velocity_cov_m2_s2=cov, aspect_ratio=aspect)


def _walk(classifier: ActivityClassifier, start: tuple[float, float], v: tuple[float, float], n: int,
          t0: float = 0.0, aspect: float | None = 3.5) -> tuple[list[Activity], list[Alert]]:
    activities, alerts = [], []
    for k in range(n):
        t = t0 + k * DT
        xy = (start[0] + v[0] * k * DT, start[1] + v[1] * k * DT)
        a, new = classifier.step(t, [_kin(1, xy, v, aspect)])
        activities.append(a[1])
        alerts.extend(new)
    return activities, alerts


def test_walking_and_running_by_speed() -> None:
    classifier = ActivityClassifier(PARAMS)
    activities, alerts = classifier.step(0.0, [_kin(1, (10.0, 10.0), (1.4, 0.0)), _kin(2, (20.0, 10.0), (0.0, 3.0))])
    assert activities == {1: Activity.WALKING, 2: Activity.RUNNING}
    assert alerts == (Alert(0.0, 2, Activity.RUNNING),)
    _, again = classifier.step(DT, [_kin(1, (10.0, 10.0), (1.4, 0.0)), _kin(2, (20.0, 10.1), (0.0, 3.0))])
    assert again == ()  # the same running episode: no second alert


def test_running_threshold_is_the_top_walking_speed() -> None:
    classifier = ActivityClassifier(PARAMS)
    below, _ = classifier.step(0.0, [_kin(1, (10.0, 10.0), (2.24, 0.0))])
    above, _ = classifier.step(DT, [_kin(1, (10.1, 10.0), (2.26, 0.0))])
    assert (below[1], above[1]) == (Activity.WALKING, Activity.RUNNING)


def test_stopped_is_a_velocity_consistent_with_zero() -> None:
    classifier = ActivityClassifier(PARAMS)
    # chi2_2(0.99) = 9.21: |v| / 5 cm/s below 3.03 is stopped
    activities, _ = classifier.step(0.0, [_kin(1, (0.0, 10.0), (0.15, 0.0)), _kin(2, (5.0, 10.0), (0.16, 0.0))])
    assert activities == {1: Activity.STOPPED, 2: Activity.WALKING}


def test_stopped_uses_the_anisotropy_of_the_noise() -> None:
    # 0.3 m/s of noise in depth (y) but 3 cm/s across: 0.5 m/s in depth is noise, 0.5 m/s across is walking
    cov = np.diag([0.03**2, 0.3**2])
    classifier = ActivityClassifier(PARAMS)
    activities, _ = classifier.step(0.0, [_kin(1, (0.0, 10.0), (0.0, 0.5), cov=cov),
                                          _kin(2, (5.0, 10.0), (0.5, 0.0), cov=cov)])
    assert activities == {1: Activity.STOPPED, 2: Activity.WALKING}


def test_loitering_after_the_set_time_within_the_radius() -> None:
    classifier = ActivityClassifier(PARAMS)
    activities, alerts = [], []
    # pacing on a circle of 1 m radius at 0.8 m/s (walking, not stopped): within loiter_radius_m = 2 m
    for k in range(150):
        t = k * DT
        angle = 0.8 * t
        xy = (10.0 + np.cos(angle), 10.0 + np.sin(angle))
        a, new = classifier.step(t, [_kin(1, xy, (-0.8 * np.sin(angle), 0.8 * np.cos(angle)))])
        activities.append(a[1])
        alerts.extend(new)
    first = activities.index(Activity.LOITERING)
    assert first == 90  # t = 3.0 s, the first frame at which the track has existed for loiter_time_s
    assert set(activities[:first]) == {Activity.WALKING}
    assert set(activities[first:]) == {Activity.LOITERING}
    assert alerts == [Alert(pytest.approx(3.0), 1, Activity.LOITERING)]


def test_a_walker_passing_through_does_not_loiter() -> None:
    activities, alerts = _walk(ActivityClassifier(PARAMS), (0.0, 10.0), (1.4, 0.0), 150)
    assert set(activities) == {Activity.WALKING} and alerts == []


def test_area_of_interest_alerts_once_per_episode_at_the_entry() -> None:
    classifier = ActivityClassifier(ActivityParams(loiter_time_s=30.0, episode_gap_s=0.5), SQUARE)
    # along y = 2 at 1.4 m/s: enters the square at x = 0 (frame 30), leaves after x = 4 (frame 115.7)
    activities, alerts = _walk(classifier, (-1.4, 2.0), (1.4, 0.0), 150)
    inside = [a == Activity.IN_AREA_OF_INTEREST for a in activities]
    assert inside.index(True) == 30 and len(inside) - inside[::-1].index(True) - 1 == 115
    assert alerts == [Alert(pytest.approx(1.0), 1, Activity.IN_AREA_OF_INTEREST)]
    # turns at x = 5.6 (t = 5 s) and walks back in at x = 4 (t = 5 + 1.6 / 1.4 s), 2.3 s after leaving: more
    # than the 0.5 s gap, so a new episode and a new alert at its first frame
    _, later = _walk(classifier, (5.6, 2.0), (-1.4, 0.0), 60, t0=5.0)
    assert later == [Alert(pytest.approx(5.0 + 35 * DT), 1, Activity.IN_AREA_OF_INTEREST)]  # frame ceil(34.3)


def test_a_walker_along_the_edge_gets_one_alert() -> None:
    # zig-zagging across the edge x = 0: out for 0.2 s at a time, less than episode_gap_s = 0.5 s (for 80 frames,
    # under loiter_time_s)
    classifier = ActivityClassifier(PARAMS, SQUARE)
    alerts = []
    for k in range(80):
        x = 0.1 if (k // 6) % 2 == 0 else -0.1
        _, new = classifier.step(k * DT, [_kin(1, (x, 2.0), (0.0, 1.0))])
        alerts.extend(new)
    assert alerts == [Alert(0.0, 1, Activity.IN_AREA_OF_INTEREST)]


def test_fallen_after_the_minimum_time_lying() -> None:
    classifier = ActivityClassifier(PARAMS)
    _walk(classifier, (0.0, 10.0), (1.4, 0.0), 30)
    activities, alerts = _walk(classifier, (1.4, 10.0), (0.0, 0.0), 60, t0=1.0, aspect=0.3)
    first = activities.index(Activity.FALLEN)
    assert first == 30  # lying from t = 1 s; fallen_min_s = 1 s later
    assert alerts == [Alert(pytest.approx(2.0), 1, Activity.FALLEN)]
    assert set(activities[:first]) == {Activity.STOPPED}


def test_coasting_neither_runs_nor_resets_the_fallen_timer() -> None:
    classifier = ActivityClassifier(PARAMS)
    lying, _ = _walk(classifier, (0.0, 10.0), (0.0, 0.0), 15, aspect=0.3)  # 0.5 s lying
    hidden, _ = _walk(classifier, (0.0, 10.0), (0.0, 0.0), 30, t0=0.5, aspect=None)  # 1 s without a blob
    assert Activity.FALLEN not in lying
    # the timer started at t = 0 and was not reset: the hidden frames from t = 1 s on read fallen
    assert hidden.index(Activity.FALLEN) == 15


def test_a_fast_wide_blob_is_not_fallen() -> None:
    # a cyclist side on: a box about as wide as tall, at cycling speed
    activities, _ = _walk(ActivityClassifier(PARAMS), (0.0, 10.0), (5.0, 0.0), 60, aspect=0.9)
    assert set(activities) == {Activity.RUNNING}


def test_the_most_urgent_activity_wins_and_each_alerts_when_it_becomes_the_activity() -> None:
    classifier = ActivityClassifier(PARAMS, SQUARE)
    _, lying_alerts = _walk(classifier, (2.0, 2.0), (0.0, 0.0), 60, aspect=0.3)  # fallen inside the area
    assert [a.activity for a in lying_alerts] == [Activity.IN_AREA_OF_INTEREST, Activity.FALLEN]
    assert [a.stamp_s for a in lying_alerts] == [0.0, pytest.approx(1.0)]
    activities, standing_alerts = _walk(classifier, (2.0, 2.0), (0.0, 0.0), 10, t0=2.0, aspect=3.5)
    # standing up inside the area: its episode has run all along and was alerted; no new alert
    assert set(activities) == {Activity.IN_AREA_OF_INTEREST} and standing_alerts == []


def test_alert_level_is_configurable() -> None:
    classifier = ActivityClassifier(ActivityParams(loiter_time_s=3.0, alert_level=Activity.LOITERING))
    _, alerts = classifier.step(0.0, [_kin(1, (10.0, 10.0), (0.0, 3.0))])
    assert alerts == ()  # running (2) is below loitering (3)


def test_a_track_absent_from_a_step_is_forgotten() -> None:
    classifier = ActivityClassifier(PARAMS)
    classifier.step(0.0, [_kin(1, (10.0, 10.0), (0.0, 3.0))])
    classifier.step(DT, [])
    _, alerts = classifier.step(2 * DT, [_kin(1, (10.0, 10.0), (0.0, 3.0))])
    assert alerts == (Alert(2 * DT, 1, Activity.RUNNING),)


def test_bad_input_is_refused() -> None:
    with pytest.raises(ActivityError, match="loiter_time_s must be > 0"):
        ActivityParams(loiter_time_s=0.0)
    with pytest.raises(ActivityError, match="alert_level must be an Activity"):
        ActivityParams(loiter_time_s=1.0, alert_level="running")  # type: ignore[arg-type]
    with pytest.raises(ActivityError, match=r"vertices_xy_m must be finite \(K, 2\) with K >= 3"):
        AreaOfInterest(np.zeros((2, 2)))
    with pytest.raises(ActivityError, match="enclose no area"):
        AreaOfInterest(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]))
    classifier = ActivityClassifier(PARAMS)
    with pytest.raises(ActivityError, match="track ids must be unique"):
        classifier.step(0.0, [_kin(1, (0.0, 0.0), (0.0, 0.0)), _kin(1, (1.0, 0.0), (0.0, 0.0))])
    classifier.step(1.0, [])
    with pytest.raises(ActivityError, match="before the previous step"):
        classifier.step(0.5, [])

"""The whole tracker on rendered synthetic frames: people as boxes moving at known ground speeds, seen through a
camera whose homography is built here (rigbench/algorithms/tracking/bench.py), at 320 x 240 and 30 fps."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from rigbench.algorithms.tracking.activity import ActivityParams, Alert, AreaOfInterest
from rigbench.algorithms.tracking.background import SegmentationError, SegmentationParams
from rigbench.algorithms.tracking.bench import (SyntheticCamera, SyntheticPerson, bench_people, render,
                                                textured_background, walker)
from rigbench.algorithms.tracking.pipeline import PedestrianTracker, TrackerError, TrackerOutput, TrackerParams
from rigbench.algorithms.types import Activity

CAMERA = SyntheticCamera(320, 240)  # f = 277 px, 8 m up, 30 deg down
DT = 1.0 / 30.0
PARAMS = TrackerParams(activity=ActivityParams(loiter_time_s=10.0))
RED, BLUE = (200, 40, 40), (40, 60, 200)


def _run(people: Sequence[SyntheticPerson], n_frames: int, params: TrackerParams = PARAMS,
         area: AreaOfInterest | None = None, gain_from: tuple[float, float] | None = None,
         seed: int = 0) -> list[TrackerOutput]:
    """The tracker's outputs over n_frames; gain_from = (t_s, gain) steps the scene's brightness at t_s."""
    rng = np.random.default_rng(seed)
    background = textured_background(CAMERA.width_px, CAMERA.height_px, rng)
    tracker = PedestrianTracker(params, CAMERA.homography(), area)
    outputs = []
    for k in range(n_frames):
        t = k * DT
        gain = gain_from[1] if gain_from is not None and t >= gain_from[0] else 1.0
        outputs.append(tracker.step(t, render(CAMERA, background, people, t, rng, noise_levels=3, gain=gain)))
    return outputs


def _ids_per_person(outputs: list[TrackerOutput], people: Sequence[SyntheticPerson]) -> list[set[int]]:
    """For each person, the ids of the tracks nearest to them on the ground (one to one per frame)."""
    ids: list[set[int]] = [set() for _ in people]
    for out in outputs:
        visible = [i for i, p in enumerate(people) if p.visible(out.stamp_s)]
        if not out.tracks or not visible:
            continue
        truth = np.array([people[i].xy_at(out.stamp_s) for i in visible])
        estimate = np.array([r.xy_ground_m for r in out.tracks])
        rows, cols = linear_sum_assignment(np.linalg.norm(truth[:, None] - estimate[None], axis=2))
        for r, c in zip(rows, cols):
            ids[visible[r]].add(out.tracks[c].track_id)
    return ids


def _assert_one_id_each(ids: list[set[int]]) -> None:
    assert all(len(person_ids) == 1 for person_ids in ids), ids
    assert set.union(*ids) == set(range(1, len(ids) + 1)), ids


def test_three_walkers_are_counted_located_and_timed() -> None:
    people = bench_people(6.0)  # from t = 1 s; two crossings, one of them three-way, between t = 3 and 6 s
    outputs = _run(people, 180)
    assert [len(out.tracks) for out in outputs[60:]] == [3] * 120  # confirmed within 1 s, and kept
    _assert_one_id_each(_ids_per_person(outputs, people))  # through both crossings
    errors_m, speeds = [], [[] for _ in people]
    for out in outputs[60:]:
        for report in out.tracks:
            truth = [np.linalg.norm(p.xy_at(out.stamp_s) - report.xy_ground_m) for p in people]
            person = int(np.argmin(truth))
            if report.coasting_frames == 0:
                errors_m.append(truth[person])
            if out.stamp_s >= 5.0:
                speeds[person].append(report.speed_m_s)
    # a pixel of depth at 15 m spans about 14 cm here; the box edges are whole pixels (0.29 px rms, 4 cm), and
    # the filter averages: a few cm
    assert np.median(errors_m) < 0.04
    assert np.percentile(errors_m, 95) < 0.10
    for person, measured in zip(people, speeds):
        true_speed = np.linalg.norm(person.velocity_at(5.5))
        assert np.mean(measured) == pytest.approx(true_speed, rel=0.03)


def test_ids_are_kept_when_two_walkers_cross_at_the_same_depth() -> None:
    # head-on at 1.4 m/s, 0.5 m apart in depth: one silhouette for about 0.6 s
    people = [walker((-4.0, 15.0), (1.4, 0.0), 0.5, 6.0, RED), walker((4.0, 15.5), (-1.4, 0.0), 0.5, 6.0, BLUE)]
    _assert_one_id_each(_ids_per_person(_run(people, 180), people))


def test_ids_are_kept_through_a_slow_overtaking() -> None:
    # 1.4 m/s past 0.6 m/s: merged while the centres are within a body width plus the gap (about 0.86 m) on
    # either side, 2 x 0.86 / 0.8 = 2.1 s, twice death_s
    people = [walker((-5.0, 15.0), (1.4, 0.0), 0.5, 6.0, RED), walker((-2.5, 15.5), (0.6, 0.0), 0.5, 6.0, BLUE)]
    outputs = _run(people, 180)
    _assert_one_id_each(_ids_per_person(outputs, people))
    coasted = max(r.coasting_frames for out in outputs for r in out.tracks)
    assert coasted > 30  # longer than death_s: only the crossing rule kept the tracks


def test_running_and_walking_are_told_by_speed() -> None:
    people = [walker((-5.0, 12.0), (1.4, 0.0), 0.5, 5.0, RED), walker((-8.0, 18.0), (3.0, 0.0), 0.5, 5.0, BLUE)]
    outputs = _run(people, 120)
    final = {r.track_id: r for r in outputs[-1].tracks}
    walker_id, runner_id = (min(final, key=lambda i: final[i].xy_ground_m[1]),
                            max(final, key=lambda i: final[i].xy_ground_m[1]))
    assert final[walker_id].activity is Activity.WALKING
    assert final[runner_id].activity is Activity.RUNNING
    assert final[runner_id].speed_m_s == pytest.approx(3.0, rel=0.03)
    alerts = [a for out in outputs for a in out.alerts]
    assert [(a.track_id, a.activity) for a in alerts] == [(runner_id, Activity.RUNNING)]
    # the runner's track is confirmed 6 frames after it appears; its speed converges from the 0 prior
    assert 0.5 + 5 * DT <= alerts[0].stamp_s < 1.5


def test_a_walker_who_falls_is_fallen_after_the_minimum_time() -> None:
    fall_s = 2.5
    person = SyntheticPerson(times_s=np.array([0.5, fall_s, 6.0]), rgb=RED, lying_from_s=fall_s,
                             xy_m=np.array([[-3.0, 13.0], [-0.9, 13.0], [-0.9, 13.0]]))
    outputs = _run([person], 150)
    fallen = [out.stamp_s for out in outputs if out.tracks and out.tracks[0].activity is Activity.FALLEN]
    # the box turns wide at fall_s; fallen_min_s = 1 s later it is fallen, and stays so
    assert fallen[0] == pytest.approx(fall_s + 1.0, abs=1.5 * DT)
    assert fallen[-1] == pytest.approx(outputs[-1].stamp_s)
    alerts = [a for out in outputs for a in out.alerts]
    assert [a.activity for a in alerts] == [Activity.FALLEN]
    assert alerts[0].stamp_s == fallen[0]
    assert {r.track_id for out in outputs for r in out.tracks} == {1}  # the fall kept the track


def test_entering_the_area_of_interest_alerts_at_the_entry() -> None:
    area = AreaOfInterest(np.array([[0.0, 12.0], [3.0, 12.0], [3.0, 16.0], [0.0, 16.0]]))
    people = [walker((-3.0, 14.0), (1.4, 0.0), 0.5, 5.0, RED)]  # reaches x = 0 at t = 0.5 + 3 / 1.4 s
    outputs = _run(people, 120, area=area)
    alerts = [a for out in outputs for a in out.alerts]
    assert [(a.track_id, a.activity) for a in alerts] == [(1, Activity.IN_AREA_OF_INTEREST)]
    # within a frame or two of the true entry: the filtered position is within a few cm (about a frame's travel)
    assert alerts[0].stamp_s == pytest.approx(0.5 + 3.0 / 1.4, abs=2 * DT)


@pytest.mark.parametrize(("hold_s", "same_track"), [(0.5, True), (2.0, False)])
def test_a_sudden_brightness_step_blinds_the_tracker_for_the_hold_time(hold_s: float, same_track: bool) -> None:
    # The paper's failure case (section 3.3.1.1). What this tracker does: the frame turns foreground, the
    # frame-sized blob is refused (max_area_fraction), so no spurious track; the tracks coast on their
    # predictions; MOG2 accepts the new light after its hold time (30 s at the default!) and the walkers
    # reappear. Shorter than death_s (1 s), the track resumes with its id; longer, it dies and a new id starts.
    params = TrackerParams(activity=PARAMS.activity, segmentation=SegmentationParams(stationary_hold_s=hold_s))
    step_s = 2.0
    people = [walker((-4.0, 14.0), (1.4, 0.0), 0.5, 7.0, RED)]
    outputs = _run(people, 180, params=params, gain_from=(step_s, 1.3))
    hold_frames = round(hold_s / DT)
    blind = [out for out in outputs if step_s <= out.stamp_s < step_s + (hold_frames - 1) * DT]
    assert all(out.foreground_fraction > 0.9 and out.blobs == () for out in blind)
    after = outputs[-30:]
    assert all(len(out.tracks) == 1 and out.tracks[0].coasting_frames == 0 for out in after)
    ids = {r.track_id for out in outputs for r in out.tracks}
    assert ids == ({1} if same_track else {1, 2})
    final = after[-1].tracks[0]
    assert np.linalg.norm(final.xy_ground_m - people[0].xy_at(after[-1].stamp_s)) < 0.1


def test_a_darkening_is_taken_for_shadow_and_changes_nothing() -> None:
    people = [walker((-4.0, 14.0), (1.4, 0.0), 0.5, 5.0, RED)]
    outputs = _run(people, 120, gain_from=(2.0, 0.7))
    assert max(out.foreground_fraction for out in outputs[60:]) < 0.05
    assert {r.track_id for out in outputs for r in out.tracks} == {1}
    assert all(out.tracks[0].coasting_frames == 0 for out in outputs[30:])


def test_reset_replays_the_same_ids() -> None:
    people = [walker((-4.0, 14.0), (1.4, 0.0), 0.0, 2.0, RED)]
    rng = np.random.default_rng(0)
    background = textured_background(CAMERA.width_px, CAMERA.height_px, rng)
    frames = [render(CAMERA, background, people, k * DT, rng, noise_levels=3) for k in range(45)]
    tracker = PedestrianTracker(PARAMS, CAMERA.homography())
    first = [tracker.step(k * DT, f) for k, f in enumerate(frames)]
    tracker.reset()
    second = [tracker.step(k * DT, f) for k, f in enumerate(frames)]
    assert [[(r.track_id, *r.xy_ground_m) for r in o.tracks] for o in first] == \
        [[(r.track_id, *r.xy_ground_m) for r in o.tracks] for o in second]
    assert first[-1].tracks[0].track_id == 1


def test_bad_frames_are_refused() -> None:
    tracker = PedestrianTracker(PARAMS, CAMERA.homography())
    tracker.step(0.0, np.zeros((240, 320, 3), np.uint8))
    with pytest.raises(TrackerError, match="stamp_s must increase"):
        tracker.step(0.0, np.zeros((240, 320, 3), np.uint8))
    with pytest.raises(SegmentationError, match="image must be"):
        tracker.step(DT, np.zeros((240, 320, 3), np.float64))  # type: ignore[arg-type]
    with pytest.raises(TrackerError, match="rate_hz must be > 0"):
        TrackerParams(activity=PARAMS.activity, rate_hz=0.0)


def test_alerts_carry_the_frame_stamp() -> None:
    # the Alert type's fields, as the pipeline fills them: the frame's stamp, the confirmed id, the activity
    outputs = _run([walker((-8.0, 18.0), (3.0, 0.0), 0.5, 3.0, BLUE)], 60)
    (alert,) = [a for out in outputs for a in out.alerts]
    emitting = next(out for out in outputs if out.alerts)
    assert alert == Alert(emitting.stamp_s, 1, Activity.RUNNING)

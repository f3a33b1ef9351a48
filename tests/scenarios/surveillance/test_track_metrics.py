"""Track metrics (issue 11 item 6) on planted sequences whose scores follow by hand: perfect tracking, a known IoU,
an id switch, an id swap between two people, a dropped stretch, and ground points at known offsets."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from rigbench.algorithms.types import Activity
from rigbench.scenarios.families.surveillance.track_metrics import (
    BoxFrame, Episode, MotRow, PersonAlert, PointFrame, TrackMetricsError, activity_scores, alert_latencies_s,
    attribute_alerts, box_frames, box_iou, clear_mot_ground, clear_mot_image, hota_ground, hota_image,
    image_matches, mot_rows, read_mot, write_mot)

N = 20  # frames
W, H = 10.0, 50.0  # person box, px


def _x(person: int, k: int) -> float:
    """Integer left edges: person 1 walks right from 0, person 2 left from 400 (they never overlap)."""
    return float(4 * k) if person == 1 else float(400 - 4 * k)


def _truth(activities: dict[int, Activity] | None = None) -> list[BoxFrame]:
    return [BoxFrame.of([(p, (_x(p, k), 100.0, W, H)) for p in (1, 2)],
                        None if activities is None else [activities[1], activities[2]]) for k in range(N)]


def _hyp(id_of, shift_px: float = 0.0, drop=lambda p, k: False) -> list[BoxFrame]:
    """Hypotheses on the truth boxes shifted right; id_of(person, frame) names the track."""
    return [BoxFrame.of([(id_of(p, k), (_x(p, k) + shift_px, 100.0, W, H)) for p in (1, 2) if not drop(p, k)])
            for k in range(N)]


def test_perfect_tracking_scores_one() -> None:
    hyp = _hyp(lambda p, k: 100 + p)
    clear = clear_mot_image(_truth(), hyp)
    assert (clear.mota, clear.idf1, clear.motp, clear.num_switches) == (1.0, 1.0, 0.0, 0)
    assert (clear.num_objects, clear.mostly_tracked, clear.mostly_lost) == (2 * N, 2, 0)
    hota = hota_image(_truth(), hyp)
    assert (hota.hota, hota.det_a, hota.ass_a, hota.loc_a) == (1.0, 1.0, 1.0, 1.0)


def test_boxes_at_iou_0_6() -> None:
    # A 10 px box shifted by 2.5 px: IoU = 7.5 / 12.5 = 0.6. Matched at the 12 alphas 0.05 .. 0.60 (TrackEval counts
    # similarity >= alpha - eps, and its 0.60 is 0.6000000000000001), unmatched at the 7 above: HOTA = DetA = AssA =
    # 12 / 19; LocA is 0.6 where matched and 1 (TrackEval's convention) where not.
    hyp = _hyp(lambda p, k: 100 + p, shift_px=2.5)
    assert box_iou([[0, 0, W, H]], [[2.5, 0, W, H]])[0, 0] == 0.6
    hota = hota_image(_truth(), hyp)
    assert hota.hota == pytest.approx(12 / 19, abs=1e-12)
    assert (hota.det_a, hota.ass_a) == pytest.approx((12 / 19, 12 / 19), abs=1e-12)
    assert hota.loc_a == pytest.approx((12 * 0.6 + 7) / 19, abs=1e-12)
    clear = clear_mot_image(_truth(), hyp)
    assert clear.mota == 1.0 and clear.motp == pytest.approx(0.4, abs=1e-12)
    # Beyond the CLEAR threshold nothing matches: 2N misses and 2N false positives, MOTA = 1 - 4N / 2N = -1.
    far = clear_mot_image(_truth(), _hyp(lambda p, k: 100 + p, shift_px=4.0))  # IoU 6 / 14 = 0.43
    assert (far.mota, far.num_matches) == (-1.0, 0)


def test_one_id_switch_halfway() -> None:
    # Person 1's track changes id at frame N/2; person 2 is tracked throughout. For person 1 each half's track has
    # TPA = N/2, FNA = N/2, FPA = 0: A = 1/2 over N matches; person 2 has A = 1 over N: AssA = 3/4, DetA = 1.
    # IDF1: person 1 keeps N/2 of its N frames, person 2 all: IDTP = 3N/2 of 2N truth and 2N hypothesis boxes.
    hyp = _hyp(lambda p, k: (11 if k < N // 2 else 12) if p == 1 else 20)
    hota = hota_image(_truth(), hyp)
    assert (hota.det_a, hota.ass_a) == pytest.approx((1.0, 0.75), abs=1e-12)
    assert hota.hota == pytest.approx(math.sqrt(0.75), abs=1e-12)
    clear = clear_mot_image(_truth(), hyp)
    assert clear.num_switches == 1 and clear.mota == pytest.approx(1 - 1 / (2 * N), abs=1e-12)
    assert clear.idf1 == pytest.approx(2 * 1.5 * N / (4 * N), abs=1e-12)


@pytest.mark.parametrize("swap_at", [10, 15])
def test_planted_id_swap_lowers_idf1(swap_at: int) -> None:
    # Tracks a and b follow persons 1 and 2 until `swap_at`, then each other's: the best one-to-one identity map keeps
    # max(s, N - s) frames of each person, so IDF1 = max(s, N - s) / N; two switches, MOTA = 1 - 2 / 2N.
    hyp = _hyp(lambda p, k: (p if k < swap_at else 3 - p) + 100)
    clear = clear_mot_image(_truth(), hyp)
    assert clear.idf1 == pytest.approx(max(swap_at, N - swap_at) / N, abs=1e-12)
    assert clear.num_switches == 2 and clear.mota == pytest.approx(1 - 2 / (2 * N), abs=1e-12)


def test_dropped_stretch_lowers_mota_by_its_frames() -> None:
    m = 6
    hyp = _hyp(lambda p, k: 100 + p, drop=lambda p, k: p == 2 and 5 <= k < 5 + m)
    clear = clear_mot_image(_truth(), hyp)
    assert clear.mota == pytest.approx(1 - m / (2 * N), abs=1e-12)
    assert (clear.num_misses, clear.num_switches, clear.num_fragmentations) == (m, 0, 1)
    assert clear.idf1 == pytest.approx(2 * (2 * N - m) / (4 * N - m), abs=1e-12)


def _ground(offset_m: float, ids=(1, 2)) -> list[PointFrame]:
    """Two people 3 m apart walking along x at 3 m/s (30 fps), seen `offset_m` ahead."""
    return [PointFrame.of([(i, (0.1 * k + offset_m, 3.0 * n)) for n, i in enumerate(ids)]) for k in range(N)]


def test_ground_metrics() -> None:
    perfect = clear_mot_ground(_ground(0.0), _ground(0.0, ids=(7, 8)))
    assert (perfect.space, perfect.mota, perfect.motp, perfect.idf1) == ("ground", 1.0, 0.0, 1.0)
    off = clear_mot_ground(_ground(0.0), _ground(0.25))
    assert off.mota == 1.0 and off.motp == pytest.approx(0.25, abs=1e-12)  # MOTP in metres on the ground
    assert clear_mot_ground(_ground(0.0), _ground(0.9)).num_matches == 2 * N  # within the 1 m threshold
    assert clear_mot_ground(_ground(0.0), _ground(1.1)).num_matches == 0
    assert clear_mot_ground(_ground(0.0), _ground(1.1), max_distance_m=1.5).num_matches == 2 * N
    # Similarity 1 - 0.25 / 2 = 0.875: matched at the 17 alphas up to 0.85.
    hota = hota_ground(_ground(0.0), _ground(0.25))
    assert hota.hota == pytest.approx(17 / 19, abs=1e-12)
    assert hota.loc_a == pytest.approx((17 * 0.875 + 2) / 19, abs=1e-12)


def test_empty_hypotheses() -> None:
    empty = [BoxFrame.of([]) for _ in range(N)]
    hota = hota_image(_truth(), empty)
    assert (hota.hota, hota.det_a) == (0.0, 0.0)
    clear = clear_mot_image(_truth(), empty)
    assert clear.mota == 0.0 and clear.num_misses == 2 * N


def test_mot_file_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    frames = [BoxFrame.of([(int(i), tuple(rng.uniform(0, 700, 2)) + tuple(rng.uniform(1, 80, 2)))
                           for i in rng.choice(50, size=3, replace=False)]) for _ in range(8)]
    path = tmp_path / "seq" / "data.txt"
    write_mot(path, mot_rows(frames))
    assert [p.name for p in path.parent.iterdir()] == ["data.txt"]  # no temporary file left behind
    first = path.read_text().splitlines()[0].split(",")
    assert first[0] == "1" and first[7:] == ["-1.0", "-1.0", "-1.0"]  # 1-based frames; no ground point
    back = box_frames(read_mot(path), n_frames=len(frames))
    for a, b in zip(frames, back):
        order = np.argsort(a.ids)
        np.testing.assert_array_equal(a.ids[order], b.ids)
        np.testing.assert_array_equal(a.boxes_xywh_px[order], b.boxes_xywh_px)  # floats written exactly
    row = MotRow(3, 7, (1.5, 2.25, 10.0, 20.0), 0.5, (4.125, -2.0, 0.0))
    write_mot(path, [row])
    assert read_mot(path) == (row,)


def test_mot_file_bad_input(tmp_path: Path) -> None:
    path = tmp_path / "bad.txt"
    path.write_text("1,1,0,0,10,10,1,-1,-1,-1\n2,x,0,0,10,10,1,-1,-1,-1\n")
    with pytest.raises(TrackMetricsError, match="line 2"):
        read_mot(path)
    with pytest.raises(TrackMetricsError, match="1-based"):
        write_mot(path, [MotRow(0, 1, (0.0, 0.0, 1.0, 1.0))])


def test_activity_scores() -> None:
    labels = {1: Activity.WALKING, 2: Activity.FALLEN}
    truth = _truth(labels)
    # Person 2 is reported walking in its first 5 frames, then fallen; person 1 always walking. A phantom "running"
    # track appears in frames 0 .. 2, and person 1 is missed in frames 18, 19.
    hyp = []
    for k in range(N):
        objects, acts = [], []
        if k < 18:
            objects.append((101, (_x(1, k), 100.0, W, H)))
            acts.append(Activity.WALKING)
        objects.append((102, (_x(2, k), 100.0, W, H)))
        acts.append(Activity.WALKING if k < 5 else Activity.FALLEN)
        if k < 3:
            objects.append((900, (200.0, 300.0, W, H)))
            acts.append(Activity.RUNNING)
        hyp.append(BoxFrame.of(objects, acts))
    scores = {s.activity: s for s in activity_scores(truth, hyp)}
    walking, fallen, running = scores[Activity.WALKING], scores[Activity.FALLEN], scores[Activity.RUNNING]
    assert (walking.true_positives, walking.false_positives, walking.false_negatives) == (18, 5, 2)
    assert (fallen.true_positives, fallen.false_positives, fallen.false_negatives) == (15, 0, 5)
    assert (fallen.precision, fallen.recall, fallen.f1) == pytest.approx((1.0, 0.75, 30 / 35), abs=1e-12)
    assert (running.precision, running.false_positives) == (0.0, 3) and math.isnan(running.recall)
    assert math.isnan(scores[Activity.LOITERING].f1)
    with pytest.raises(TrackMetricsError, match="activities"):
        activity_scores(_truth(), hyp)


@dataclass(frozen=True)
class _Alert:
    stamp_s: float
    track_id: int
    activity: Activity


def test_alert_latency() -> None:
    stamps = [k / 30 for k in range(N)]
    matches = image_matches(_truth(), _hyp(lambda p, k: 100 + p))
    alerts = attribute_alerts([_Alert(stamps[4], 102, Activity.FALLEN), _Alert(stamps[9] + 0.01, 102,
                                                                               Activity.FALLEN),
                               _Alert(stamps[2], 555, Activity.RUNNING)], stamps, matches)
    assert alerts == (PersonAlert(stamps[4], 2, Activity.FALLEN), PersonAlert(stamps[9] + 0.01, 2, Activity.FALLEN),
                      PersonAlert(stamps[2], None, Activity.RUNNING))
    episodes = [Episode(2, Activity.FALLEN, stamps[1], stamps[6]), Episode(2, Activity.FALLEN, stamps[8], 1.0),
                Episode(1, Activity.FALLEN, 0.0, 1.0), Episode(2, Activity.FALLEN, stamps[12], 1.0)]
    latencies = alert_latencies_s(episodes, alerts)
    assert latencies[:2] == pytest.approx((3 / 30, 1 / 30 + 0.01), abs=1e-12)
    assert latencies[2:] == (math.inf, math.inf)  # another person; an episode after the last alert


def test_bad_input_names_the_field() -> None:
    with pytest.raises(TrackMetricsError, match="ids: ids must be unique"):
        BoxFrame.of([(1, (0, 0, 1, 1)), (1, (5, 5, 1, 1))])
    with pytest.raises(TrackMetricsError, match=r"boxes_xywh_px: expected finite \(1, 4\)"):
        BoxFrame(np.array([1]), np.zeros((1, 3)))
    with pytest.raises(TrackMetricsError, match="hypotheses: expected one frame per truth frame"):
        clear_mot_image(_truth(), _truth()[:-1])
    with pytest.raises(TrackMetricsError, match="iou_threshold"):
        clear_mot_image(_truth(), _truth(), iou_threshold=0.0)

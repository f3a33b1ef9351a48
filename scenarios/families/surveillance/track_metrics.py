"""Tracking scores for the surveillance family (issue 11 item 6): CLEAR-MOT, identity and HOTA metrics in the image
and on the ground, the MOT Challenge text format, activity precision / recall / F1 and alert latency.

Pure functions over frozen per-frame inputs: `BoxFrame` (ids and image boxes, optionally activities) and
`PointFrame` (ids and ground points). Truth and hypotheses are sequences of the same length, one entry per frame.

Decisions:
- CLEAR-MOT (MOTA, MOTP, switches, fragmentations, mostly tracked / lost) and the identity metrics (IDF1, IDP, IDR)
  come from motmetrics 1.4. Its IoU distance calls `np.asfarray`, which numpy 2.0 removed: the module puts the
  one-line equivalent back on numpy, only when it is missing (the one global effect of importing this module).
- In the image a match needs IoU >= 0.5 (the MOT Challenge's threshold); motmetrics' MOTP is then the mean 1 - IoU of
  the matches. On the ground a match needs a distance <= `max_distance_m`, 1 m by default (ours): two body widths
  (a standing person is ~0.5 m across), a generous bound on a homography-projected foot point while still keeping a
  hypothesis off a neighbour walking abreast; motmetrics' MOTP is then the mean ground error of matches in metres.
- HOTA (DetA, AssA, LocA and the recall / precision parts) is written here from its published definition (Luiten et
  al., IJCV 2021), step for step as TrackEval 1.3.0's metrics/hota.py computes it, because TrackEval cannot be a
  dependency (its wheel requires the GUI opencv-python, which would shadow opencv-python-headless, and pycocotools):
  one Hungarian matching per frame maximising the similarity weighted by the global alignment score, then counted at
  each alpha of 0.05, 0.10, .., 0.95 (the grid built as TrackEval builds it, so thresholds agree to the bit); every
  score is the mean over the alphas, and LocA is 1 at an alpha with no match (TrackEval's convention). The ground
  similarity is TrackEval's euclidean one, max(0, 1 - d / zero_distance_m), with 2 m so that alpha 0.5 is the same
  1 m as the CLEAR threshold.
- MOT Challenge files hold `frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z`, frames 1-based (MOT15's layout),
  written atomically (scenarios/atomic.py: a temporary file in the folder, then os.replace). To check a run with
  TrackEval by hand: truth as GT_FOLDER/<seq>/gt/gt.txt beside a seqinfo.ini with `seqLength`, hypotheses as
  TRACKERS_FOLDER/<tracker>/data/<seq>.txt, BENCHMARK 'MOT15'. Leave x, y, z as -1 (`xyz_m=None`) in those files:
  TrackEval reads the eighth column as the object class and refuses any class above 1.
- Activities are scored per frame over the image matching of the CLEAR metrics. A truth person the tracker missed
  counts as a miss of its class and a track matching no one as a false report of its class: the operator sees
  neither the missed person's activity nor anything true in the phantom's. A ratio with nothing to count is NaN.
- Alert latency of a truth episode: the first alert of its class for its person at or after the episode's start and
  before that person's next episode of the class starts; none is an infinite latency, which the caller leaves out.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Protocol

import numpy as np
import numpy.typing as npt
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

from rigbench.algorithms.types import Activity
from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.errors import ScenarioError

if not hasattr(np, "asfarray"):  # motmetrics 1.4's distances.iou_matrix needs it; numpy 2 removed it
    np.asfarray = lambda a, dtype=float: np.asarray(a, dtype=dtype)  # type: ignore[attr-defined]

import motmetrics as mm  # noqa: E402  (after the shim)

FloatArray = npt.NDArray[np.float64]

_INPUT = "track metrics input"
_CLEAR_FIELDS = ("num_objects", "num_unique_objects", "num_matches", "num_false_positives", "num_misses",
                 "num_switches", "num_fragmentations", "mota", "motp", "idf1", "idp", "idr", "precision", "recall",
                 "mostly_tracked", "partially_tracked", "mostly_lost")
_ALPHAS = np.arange(0.05, 0.99, 0.05)  # TrackEval's grid, 19 thresholds
_EPS = np.finfo(float).eps  # TrackEval compares similarity >= alpha - eps


class TrackMetricsError(ScenarioError):
    """Bad input to the track metrics: names the input (or file), the field and what was expected. Exit code 2."""


# -- inputs ------------------------------------------------------------------------------------------------------
def _ids(ids: npt.ArrayLike, field: str) -> npt.NDArray[np.int64]:
    arr = np.asarray(ids)
    if arr.size == 0:
        arr = arr.reshape(0).astype(np.int64)
    if arr.ndim != 1 or not np.issubdtype(arr.dtype, np.integer):
        raise TrackMetricsError(_INPUT, field, f"expected a 1-D array of integer ids, got {arr.dtype} {arr.shape}")
    if len(np.unique(arr)) != len(arr):
        raise TrackMetricsError(_INPUT, field, f"ids must be unique within a frame, got {arr.tolist()}")
    return arr.astype(np.int64)


def _values(values: npt.ArrayLike, n: int, width: int, field: str) -> FloatArray:
    arr = np.asarray(values, dtype=float)
    if arr.size == 0 and n == 0:
        arr = arr.reshape(0, width)
    if arr.shape != (n, width) or not np.all(np.isfinite(arr)):
        raise TrackMetricsError(_INPUT, field, f"expected finite ({n}, {width}), got {np.shape(values)}")
    return arr


def _frozen(arr: np.ndarray) -> np.ndarray:
    arr = arr.copy()
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, slots=True, eq=False)
class BoxFrame:
    """One frame's objects in the image: ids (N,), boxes (N, 4) as (left, top, width, height) px, optionally their
    activities (N,) for the activity scores."""

    ids: npt.NDArray[np.int64]
    boxes_xywh_px: FloatArray
    activities: tuple[Activity, ...] | None = None

    def __post_init__(self) -> None:
        ids = _ids(self.ids, "ids")
        boxes = _values(self.boxes_xywh_px, len(ids), 4, "boxes_xywh_px")
        if np.any(boxes[:, 2:] < 0):
            raise TrackMetricsError(_INPUT, "boxes_xywh_px", "expected width and height >= 0")
        if self.activities is not None:
            if len(self.activities) != len(ids) or not all(isinstance(a, Activity) for a in self.activities):
                raise TrackMetricsError(_INPUT, "activities", f"expected {len(ids)} Activity members")
            object.__setattr__(self, "activities", tuple(self.activities))
        object.__setattr__(self, "ids", _frozen(ids))
        object.__setattr__(self, "boxes_xywh_px", _frozen(boxes))

    @classmethod
    def of(cls, objects: Iterable[tuple[int, Sequence[float]]],
           activities: Sequence[Activity] | None = None) -> BoxFrame:
        """From (id, (left, top, width, height)) pairs."""
        pairs = list(objects)
        return cls(np.array([i for i, _ in pairs], dtype=np.int64),
                   np.array([b for _, b in pairs], dtype=float).reshape(-1, 4),
                   None if activities is None else tuple(activities))


@dataclass(frozen=True, slots=True, eq=False)
class PointFrame:
    """One frame's objects on the ground: ids (N,) and ground points (N, 2), metres."""

    ids: npt.NDArray[np.int64]
    xy_m: FloatArray

    def __post_init__(self) -> None:
        ids = _ids(self.ids, "ids")
        object.__setattr__(self, "xy_m", _frozen(_values(self.xy_m, len(ids), 2, "xy_m")))
        object.__setattr__(self, "ids", _frozen(ids))

    @classmethod
    def of(cls, objects: Iterable[tuple[int, Sequence[float]]]) -> PointFrame:
        """From (id, (x, y)) pairs."""
        pairs = list(objects)
        return cls(np.array([i for i, _ in pairs], dtype=np.int64),
                   np.array([p for _, p in pairs], dtype=float).reshape(-1, 2))


def _check_pair(truth: Sequence[object], hypotheses: Sequence[object], kind: type) -> None:
    if len(truth) != len(hypotheses):
        raise TrackMetricsError(_INPUT, "hypotheses", f"expected one frame per truth frame ({len(truth)}), got "
                                                      f"{len(hypotheses)}")
    for name, seq in (("truth", truth), ("hypotheses", hypotheses)):
        for k, frame in enumerate(seq):
            if not isinstance(frame, kind):
                raise TrackMetricsError(_INPUT, f"{name}[{k}]", f"expected a {kind.__name__}, got "
                                                                f"{type(frame).__name__}")


# -- similarities ------------------------------------------------------------------------------------------------
def box_iou(a_xywh_px: npt.ArrayLike, b_xywh_px: npt.ArrayLike) -> FloatArray:
    """IoU of boxes (N, 4) against boxes (M, 4), (N, M); TrackEval's formula (zero-area boxes overlap nothing)."""
    a = np.asarray(a_xywh_px, dtype=float).reshape(-1, 4)
    b = np.asarray(b_xywh_px, dtype=float).reshape(-1, 4)
    a = np.column_stack([a[:, :2], a[:, :2] + a[:, 2:]])
    b = np.column_stack([b[:, :2], b[:, :2] + b[:, 2:]])
    lo, hi = np.minimum(a[:, None], b[None]), np.maximum(a[:, None], b[None])
    inter = np.maximum(lo[..., 2] - hi[..., 0], 0) * np.maximum(lo[..., 3] - hi[..., 1], 0)
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    union = area_a[:, None] + area_b[None] - inter
    inter[area_a <= _EPS, :] = 0
    inter[:, area_b <= _EPS] = 0
    inter[union <= _EPS] = 0
    union[union <= _EPS] = 1
    return inter / union


def _ground_distance_m(truth: PointFrame, hyp: PointFrame) -> FloatArray:
    return cdist(truth.xy_m, hyp.xy_m) if len(truth.ids) and len(hyp.ids) else np.zeros((len(truth.ids),
                                                                                         len(hyp.ids)))


# -- CLEAR-MOT and identity (motmetrics) ------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class ClearMot:
    """CLEAR-MOT and identity scores as motmetrics computes them. `motp` is the mean distance of the matches:
    1 - IoU in the image (lower is better; MOT Challenge tables print 1 - motp), metres on the ground."""

    space: Literal["image", "ground"]
    mota: float
    motp: float
    idf1: float
    idp: float
    idr: float
    precision: float
    recall: float
    num_objects: int  # truth detections
    num_unique_objects: int
    num_matches: int
    num_false_positives: int
    num_misses: int
    num_switches: int
    num_fragmentations: int
    mostly_tracked: int  # truth tracks matched in >= 80 % of their frames
    partially_tracked: int
    mostly_lost: int  # matched in < 20 %


def _accumulate(distances: Iterable[tuple[np.ndarray, np.ndarray, FloatArray]]) -> mm.MOTAccumulator:
    acc = mm.MOTAccumulator(auto_id=True)
    for truth_ids, hyp_ids, dist in distances:
        acc.update(truth_ids.tolist(), hyp_ids.tolist(), dist)
    return acc


def _summary(acc: mm.MOTAccumulator, space: Literal["image", "ground"]) -> ClearMot:
    row = mm.metrics.create().compute(acc, metrics=list(_CLEAR_FIELDS), name="run").iloc[0]
    values = {k: (int(row[k]) if k.startswith(("num_", "mostly", "partially")) else float(row[k]))
              for k in _CLEAR_FIELDS}
    return ClearMot(space=space, **values)


def _image_distances(truth: Sequence[BoxFrame], hypotheses: Sequence[BoxFrame],
                     iou_threshold: float) -> Iterable[tuple[np.ndarray, np.ndarray, FloatArray]]:
    if not 0.0 < iou_threshold <= 1.0:
        raise TrackMetricsError(_INPUT, "iou_threshold", f"expected in (0, 1], got {iou_threshold}")
    _check_pair(truth, hypotheses, BoxFrame)
    for t, h in zip(truth, hypotheses):
        dist = mm.distances.iou_matrix(t.boxes_xywh_px, h.boxes_xywh_px, max_iou=1.0 - iou_threshold)
        yield t.ids, h.ids, np.asarray(dist).reshape(len(t.ids), len(h.ids))


def clear_mot_image(truth: Sequence[BoxFrame], hypotheses: Sequence[BoxFrame], *,
                    iou_threshold: float = 0.5) -> ClearMot:
    """MOTA, MOTP, IDF1 and the rest in the image: a match needs IoU >= `iou_threshold`."""
    return _summary(_accumulate(_image_distances(truth, hypotheses, iou_threshold)), "image")


def clear_mot_ground(truth: Sequence[PointFrame], hypotheses: Sequence[PointFrame], *,
                     max_distance_m: float = 1.0) -> ClearMot:
    """MOTA, MOTP (metres), IDF1 and the rest on the ground: a match needs a distance <= `max_distance_m`."""
    if not max_distance_m > 0.0:
        raise TrackMetricsError(_INPUT, "max_distance_m", f"expected > 0, got {max_distance_m}")
    _check_pair(truth, hypotheses, PointFrame)
    frames = []
    for t, h in zip(truth, hypotheses):
        dist = _ground_distance_m(t, h)
        frames.append((t.ids, h.ids, np.where(dist > max_distance_m, np.nan, dist)))
    return _summary(_accumulate(frames), "ground")


def image_matches(truth: Sequence[BoxFrame], hypotheses: Sequence[BoxFrame], *,
                  iou_threshold: float = 0.5) -> tuple[dict[int, int], ...]:
    """Per frame, the CLEAR matching of `clear_mot_image`: hypothesis id -> truth id."""
    acc = _accumulate(_image_distances(truth, hypotheses, iou_threshold))
    matches: list[dict[int, int]] = [{} for _ in truth]
    events = acc.mot_events
    events = events[events["Type"].isin(["MATCH", "SWITCH"])]
    for (frame, _), oid, hid in zip(events.index, events["OId"], events["HId"]):
        matches[int(frame)][int(hid)] = int(oid)
    return tuple(matches)


# -- HOTA ------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class Hota:
    """HOTA and its parts, each the mean over alpha = 0.05 .. 0.95 (TrackEval's summary)."""

    hota: float
    det_a: float
    ass_a: float
    loc_a: float
    det_re: float
    det_pr: float
    ass_re: float
    ass_pr: float


def _relabel(ids_per_frame: Sequence[np.ndarray]) -> tuple[list[np.ndarray], int]:
    unique = np.unique(np.concatenate([np.zeros(0, np.int64), *ids_per_frame]))
    return [np.searchsorted(unique, ids) for ids in ids_per_frame], len(unique)


def _hota(truth_ids: Sequence[np.ndarray], hyp_ids: Sequence[np.ndarray],
          similarity: Sequence[FloatArray]) -> Hota:
    """TrackEval 1.3.0 metrics/hota.py's `eval_sequence`, on per-frame ids and (n_truth, n_hyp) similarities."""
    n_alpha = len(_ALPHAS)
    gt, n_gt = _relabel(truth_ids)
    tr, n_tr = _relabel(hyp_ids)
    n_gt_dets, n_tr_dets = sum(map(len, gt)), sum(map(len, tr))
    if n_gt_dets == 0 or n_tr_dets == 0:
        return Hota(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0)
    # Global alignment: per truth/hypothesis id pair, the summed per-frame "IoU of similarities", normalised.
    potential = np.zeros((n_gt, n_tr))
    gt_count, tr_count = np.zeros((n_gt, 1)), np.zeros((1, n_tr))
    for g, t, sim in zip(gt, tr, similarity):
        denom = sim.sum(0)[None, :] + sim.sum(1)[:, None] - sim
        sim_iou = np.zeros_like(sim)
        mask = denom > _EPS
        sim_iou[mask] = sim[mask] / denom[mask]
        potential[g[:, None], t[None, :]] += sim_iou
        gt_count[g] += 1
        tr_count[0, t] += 1
    alignment = potential / (gt_count + tr_count - potential)
    tp, fn, fp, loc = (np.zeros(n_alpha) for _ in range(4))
    matches = np.zeros((n_alpha, n_gt, n_tr))
    for g, t, sim in zip(gt, tr, similarity):
        if len(g) == 0 or len(t) == 0:
            fp += len(t)
            fn += len(g)
            continue
        rows, cols = linear_sum_assignment(-(alignment[g[:, None], t[None, :]] * sim))
        matched_sim = sim[rows, cols]
        for a, alpha in enumerate(_ALPHAS):
            ok = matched_sim >= alpha - _EPS
            n = int(ok.sum())
            tp[a] += n
            fn[a] += len(g) - n
            fp[a] += len(t) - n
            if n:
                loc[a] += matched_sim[ok].sum()
                matches[a, g[rows[ok]], t[cols[ok]]] += 1
    ass_a, ass_re, ass_pr = (np.zeros(n_alpha) for _ in range(3))
    for a in range(n_alpha):
        m = matches[a]
        ass_a[a] = np.sum(m * m / np.maximum(1, gt_count + tr_count - m)) / max(1.0, tp[a])
        ass_re[a] = np.sum(m * m / np.maximum(1, gt_count)) / max(1.0, tp[a])
        ass_pr[a] = np.sum(m * m / np.maximum(1, tr_count)) / max(1.0, tp[a])
    loc_a = np.maximum(1e-10, loc) / np.maximum(1e-10, tp)
    det_re = tp / np.maximum(1, tp + fn)
    det_pr = tp / np.maximum(1, tp + fp)
    det_a = tp / np.maximum(1, tp + fn + fp)
    hota = np.sqrt(det_a * ass_a)
    return Hota(*(float(np.mean(v)) for v in (hota, det_a, ass_a, loc_a, det_re, det_pr, ass_re, ass_pr)))


def hota_image(truth: Sequence[BoxFrame], hypotheses: Sequence[BoxFrame]) -> Hota:
    """HOTA in the image, similarity = box IoU."""
    _check_pair(truth, hypotheses, BoxFrame)
    return _hota([f.ids for f in truth], [f.ids for f in hypotheses],
                 [box_iou(t.boxes_xywh_px, h.boxes_xywh_px) for t, h in zip(truth, hypotheses)])


def hota_ground(truth: Sequence[PointFrame], hypotheses: Sequence[PointFrame], *,
                zero_distance_m: float = 2.0) -> Hota:
    """HOTA on the ground, similarity = max(0, 1 - distance / `zero_distance_m`)."""
    if not zero_distance_m > 0.0:
        raise TrackMetricsError(_INPUT, "zero_distance_m", f"expected > 0, got {zero_distance_m}")
    _check_pair(truth, hypotheses, PointFrame)
    return _hota([f.ids for f in truth], [f.ids for f in hypotheses],
                 [np.maximum(0.0, 1.0 - _ground_distance_m(t, h) / zero_distance_m)
                  for t, h in zip(truth, hypotheses)])


# -- MOT Challenge files ---------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class MotRow:
    """One line of a MOT Challenge file: `frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z`."""

    frame: int  # 1-based
    track_id: int
    box_xywh_px: tuple[float, float, float, float]
    conf: float = 1.0  # in a truth file, 0 marks a box to ignore (TrackEval's zero_marked)
    xyz_m: tuple[float, float, float] | None = None  # written as -1, -1, -1 when None


def mot_rows(frames: Sequence[BoxFrame], *, conf: float = 1.0) -> tuple[MotRow, ...]:
    """Rows for frames 1, 2, .. in order, each frame's objects by id."""
    return tuple(MotRow(k + 1, int(i), tuple(float(v) for v in box), conf)  # type: ignore[arg-type]
                 for k, f in enumerate(frames) for i, box in sorted(zip(f.ids.tolist(), f.boxes_xywh_px)))


def box_frames(rows: Iterable[MotRow], *, n_frames: int) -> tuple[BoxFrame, ...]:
    """Per-frame boxes of frames 1 .. n_frames from rows (in the rows' order within a frame)."""
    per_frame: list[list[MotRow]] = [[] for _ in range(n_frames)]
    for row in rows:
        if not 1 <= row.frame <= n_frames:
            raise TrackMetricsError(_INPUT, "frame", f"expected 1 .. {n_frames}, got {row.frame}")
        per_frame[row.frame - 1].append(row)
    return tuple(BoxFrame.of((r.track_id, r.box_xywh_px) for r in frame) for frame in per_frame)


def write_mot(path: Path, rows: Iterable[MotRow]) -> None:
    """Write rows, sorted by frame then id, atomically. Floats are written exactly (shortest round-trip form)."""
    lines = []
    for row in sorted(rows, key=lambda r: (r.frame, r.track_id)):
        if row.frame < 1:
            raise TrackMetricsError(str(path), "frame", f"MOT frames are 1-based, got {row.frame}")
        xyz = (-1.0, -1.0, -1.0) if row.xyz_m is None else row.xyz_m
        values = [*row.box_xywh_px, row.conf, *xyz]
        if len(values) != 8 or not all(math.isfinite(float(v)) for v in values):
            raise TrackMetricsError(str(path), f"frame {row.frame} id {row.track_id}",
                                    "expected 4 finite box values, a finite conf and 3 finite x, y, z")
        lines.append(",".join([str(int(row.frame)), str(int(row.track_id)), *(repr(float(v)) for v in values)]))
    write_bytes(Path(path), ("\n".join(lines) + "\n" if lines else "").encode())


def read_mot(path: Path) -> tuple[MotRow, ...]:
    """Read a 10-column MOT Challenge file; x, y, z of -1, -1, -1 read as None."""
    path = Path(path)
    rows = []
    for n, line in enumerate(path.read_text().splitlines(), start=1):
        if not line.strip():
            continue
        cells = line.split(",")
        try:
            if len(cells) != 10:
                raise ValueError(f"{len(cells)} columns")
            frame, track_id = int(cells[0]), int(cells[1])
            v = [float(c) for c in cells[2:]]
        except ValueError as err:
            raise TrackMetricsError(str(path), f"line {n}", "expected frame,id,bb_left,bb_top,bb_width,bb_height,"
                                                            f"conf,x,y,z with integer frame and id ({err})") from err
        if frame < 1:
            raise TrackMetricsError(str(path), f"line {n}", f"MOT frames are 1-based, got {frame}")
        xyz = None if v[5:] == [-1.0, -1.0, -1.0] else (v[5], v[6], v[7])
        rows.append(MotRow(frame, track_id, (v[0], v[1], v[2], v[3]), v[4], xyz))
    return tuple(rows)


# -- activities and alerts ---------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class ClassScores:
    """Per-frame activity scores of one class (NaN where the ratio has nothing to count)."""

    activity: Activity
    precision: float
    recall: float
    f1: float
    true_positives: int
    false_positives: int
    false_negatives: int


def _ratio(num: int, den: int) -> float:
    return num / den if den else math.nan


def activity_scores(truth: Sequence[BoxFrame], hypotheses: Sequence[BoxFrame], *,
                    iou_threshold: float = 0.5) -> tuple[ClassScores, ...]:
    """Precision, recall and F1 of each Activity (in Table 1's order) over the frames, pairs from `image_matches`."""
    for name, seq in (("truth", truth), ("hypotheses", hypotheses)):
        for k, frame in enumerate(seq):
            if isinstance(frame, BoxFrame) and frame.activities is None:
                raise TrackMetricsError(_INPUT, f"{name}[{k}].activities", "expected activities for every frame")
    matches = image_matches(truth, hypotheses, iou_threshold=iou_threshold)
    counts = {a: [0, 0, 0] for a in Activity}  # tp, fp, fn
    for t, h, match in zip(truth, hypotheses, matches):
        truth_label = dict(zip(t.ids.tolist(), t.activities or ()))
        matched_truth = set(match.values())
        for hid, label in zip(h.ids.tolist(), h.activities or ()):
            if hid not in match:
                counts[label][1] += 1  # a track matching no one: a false report of its class
                continue
            true = truth_label[match[hid]]
            if label == true:
                counts[label][0] += 1
            else:
                counts[label][1] += 1
                counts[true][2] += 1
        for tid, label in truth_label.items():
            if tid not in matched_truth:
                counts[label][2] += 1  # a person the tracker missed: its activity is missed
    scores = []
    for activity, (tp, fp, fn) in counts.items():
        precision, recall = _ratio(tp, tp + fp), _ratio(tp, tp + fn)
        f1 = _ratio(2 * tp, 2 * tp + fp + fn)
        scores.append(ClassScores(activity, precision, recall, f1, tp, fp, fn))
    return tuple(scores)


class TrackAlert(Protocol):
    """An operator alert as the tracker emits it."""

    @property
    def stamp_s(self) -> float: ...
    @property
    def track_id(self) -> int: ...
    @property
    def activity(self) -> Activity: ...


@dataclass(frozen=True, slots=True)
class PersonAlert:
    """An alert attributed to a truth person (None: its track matched no one at the alert's frame)."""

    stamp_s: float
    person_id: int | None
    activity: Activity


@dataclass(frozen=True, slots=True)
class Episode:
    """A scripted stretch of one activity of one truth person, [start_s, end_s)."""

    person_id: int
    activity: Activity
    start_s: float
    end_s: float


def attribute_alerts(alerts: Iterable[TrackAlert], stamps_s: Sequence[float],
                     matches: Sequence[Mapping[int, int]]) -> tuple[PersonAlert, ...]:
    """Each alert's track mapped to the truth person it matched at the alert's frame (the last frame stamped at or
    before the alert; `matches` from `image_matches`, one per frame of `stamps_s`)."""
    stamps = np.asarray(stamps_s, dtype=float)
    if len(stamps) != len(matches) or np.any(np.diff(stamps) < 0):
        raise TrackMetricsError(_INPUT, "stamps_s", f"expected {len(matches)} non-decreasing stamps, one per frame")
    out = []
    for alert in alerts:
        k = int(np.searchsorted(stamps, alert.stamp_s, side="right")) - 1
        person = matches[k].get(int(alert.track_id)) if k >= 0 else None
        out.append(PersonAlert(float(alert.stamp_s), person, alert.activity))
    return tuple(out)


def alert_latencies_s(episodes: Sequence[Episode], alerts: Sequence[PersonAlert]) -> tuple[float, ...]:
    """Per episode (same order), the delay from its start to the first alert of its class for its person before
    that person's next episode of the class; math.inf when there is none."""
    latencies = []
    for ep in episodes:
        later = [e.start_s for e in episodes if e.person_id == ep.person_id and e.activity == ep.activity
                 and e.start_s > ep.start_s]
        until_s = min(later, default=math.inf)
        stamps = [a.stamp_s for a in alerts if a.person_id == ep.person_id and a.activity == ep.activity
                  and ep.start_s <= a.stamp_s < until_s]
        latencies.append(min(stamps) - ep.start_s if stamps else math.inf)
    return tuple(latencies)

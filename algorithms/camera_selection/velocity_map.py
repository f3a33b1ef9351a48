"""Paper 000 (MCPR 2018), section 4: camera-blocking detection and next-best-view from static ORB features.

Per camera i and frame j:
  1. ORB keypoints F_i^j are detected on frame j.
  2. The optical flow from frame j to frame j+1 is measured at those keypoints. The paper measures flow at
     features, so sparse pyramidal Lucas-Kanade at the ORB keypoints is the natural fit (and the cheap one: a
     few hundred 15x15 windows instead of 76,800 pixels). A keypoint LK loses (status 0) counts as not static:
     whatever made the track fail (an occluder, motion blur, leaving the image) is not steady scene texture.
     `Params.flow = "farneback"` samples dense Farneback flow at the same keypoints instead (the naive way,
     kept for the benchmark side by side).
  3. card(F^j)_i (eq. 1) = number of keypoints with |flow| < V_min: the static features of frame j.
     That count needs frame j+1, so it is known one frame late: it is computed, queued and judged when frame
     j+1 arrives. A selection at frame j+1 therefore acts on counts up to frame j.
  4. Q_i holds the last NF counts, NF = round(rate_hz * window_s) (the paper: 18 fps x 2 s = 36).
  5. H_i is a 1-D histogram of Q_i with `bins` equal bins over the FIXED range [0, orb_features]. A fixed range
     (rather than [min(Q_i), max(Q_i)]) makes bin k mean the same number of static features in every camera
     and at every time, so "all values in the first bin" means "fewer than orb_features / bins static features"
     and the modes of two cameras can be compared. Bin b holds counts c with b <= c * bins / orb_features < b + 1
     (the last bin also holds c = orb_features; larger counts are clipped into it).
  6. The main view is blocked when its queue is full (NF counts) and every count is in the first bin.
  7. The next main camera is the other camera whose histogram has the highest statistical mode. The mode bin
     of a histogram is the bin with the highest count (among equal counts, the lowest such bin: a camera is
     rated by its most frequent worst case). Candidates are compared by mode bin (higher wins), then by the
     count in that bin (more frames there wins), then by the mean of the queue, then by camera order.
     If the best candidate is itself blocked (full queue, all in the first bin), the main camera is kept:
     switching to another blocked view gains nothing. The selection reports `blocked=True` either way.
  8. After a switch the new main camera is kept until it is blocked itself (no switching back because another
     view becomes better): the paper switches only on blocking, which keeps the localiser on one view.

Every camera's queue is filled at every frame (the paper computes all four), so the histograms of the backup
views are ready the moment the main view is blocked. A camera absent from a tick breaks its frame pair: its
previous frame is dropped and no count is queued for it until two consecutive ticks have it again.

The module is a pure `init` / `step` pair over a frozen `State`; `VelocityMapSelector` wraps it as a
`SelectionPolicy`.
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Literal

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.camera_selection.base import (
    Selection,
    check_cameras,
    check_reset,
    grey_of,
    read_only,
    stamp_of,
)
from rigbench.algorithms.timing import frames_per_window
from rigbench.algorithms.types import Frame

FlowMethod = Literal["lk", "farneback"]

# V_min default, in px/frame at the paper's 18 fps with the Guidance's f = 247 px at 320 x 240 (its ROS driver's
# calibration):
#  - on a still, textured view with 2 grey levels of sensor noise, the 99th percentile of LK's |flow| is
#    0.05 px (measured on the streams of scenarios/families/camera_selection/bench.py), so 1 px/frame is far
#    above the noise floor;
#  - a person walking at 1 m/s, 3 m away, moves 247 * 1 / 3 / 18 = 4.6 px/frame; a lateral view of a robot
#    driving at 0.3 m/s sees texture 2 m away move 247 * 0.3 / 2 / 18 = 2.1 px/frame: both clearly moving;
#  - a front view of the same drive sees the expansion x * v / (Z * fps) stay under 1 px/frame within
#    120 px of the image centre for Z = 2 m, so most of its features stay static (the paper's dynamic test).
# 1 px/frame = 18 px/s = about 4.2 deg/s of apparent rotation. Scale it with the frame rate at other rates.
DEFAULT_V_MIN_PX = 1.0


@dataclass(frozen=True, slots=True)
class Params:
    v_min_px: float = DEFAULT_V_MIN_PX  # px/frame: a keypoint with |flow| below this is static (eq. 1)
    bins: int = 5  # histogram bins (the paper sets 5 empirically)
    window_s: float = 2.0  # queue length in seconds: NF = round(rate_hz * window_s)
    orb_features: int = 500  # ORB keypoints per frame; also the top of the histogram range
    orb_levels: int = 8  # ORB pyramid levels (scale 1.2): OpenCV's and ORB-SLAM's default; the paper runs ORB-SLAM
    flow: FlowMethod = "lk"
    # LK window side and pyramid levels above the full image. 15 px and 2 levels follow 10 px/frame exactly on
    # a fine noise texture and lose the true flow from about 20 px/frame (21 px and 3 levels: about 30), but a
    # wrong flow seldom lands below V_min (measured: at most 11 of about 470 keypoints for 20 to 90 px shifts,
    # far inside the first histogram bin), so the static count, all this method needs, stays right at about
    # 60 % of the cost of 21 / 3.
    flow_window_px: int = 15
    flow_levels: int = 2

    def __post_init__(self) -> None:
        if not self.v_min_px > 0:
            raise ValueError(f"v_min_px must be positive, got {self.v_min_px}")
        if self.bins < 1 or self.orb_features < 1 or self.orb_levels < 1:
            raise ValueError("bins, orb_features and orb_levels must be at least 1")
        if not self.window_s > 0:
            raise ValueError(f"window_s must be positive, got {self.window_s}")
        if self.flow not in ("lk", "farneback"):
            raise ValueError(f"flow must be 'lk' or 'farneback', got {self.flow!r}")
        if self.flow_window_px < 3 or self.flow_levels < 0:
            raise ValueError("flow_window_px must be >= 3 and flow_levels >= 0")


@dataclass(frozen=True, slots=True, eq=False)
class CameraState:
    queue: tuple[int, ...]  # static-feature counts of the last (at most NF) frames, oldest first
    prev_grey: npt.NDArray[np.uint8] | None  # (H, W) frame j, waiting for frame j+1
    prev_keypoints_px: npt.NDArray[np.float32] | None  # (N, 2) ORB keypoints of frame j
    prev_stamp_s: float | None


@dataclass(frozen=True, slots=True, eq=False)
class State:
    cameras: tuple[str, ...]  # rig order; the last tie-break
    main_camera: str
    queue_len: int  # NF
    per_camera: Mapping[str, CameraState]
    tick: int  # number of steps taken


@dataclass(frozen=True, slots=True, eq=False)
class StaticFeatures:
    """Keypoints of frame j split by the flow to frame j+1."""

    keypoints_px: npt.NDArray[np.float32]  # (N, 2) ORB keypoints of frame j
    flow_px: npt.NDArray[np.float32]  # (N, 2) displacement to frame j+1; NaN where the track was lost
    static: npt.NDArray[np.bool_]  # (N,) |flow| < v_min_px and tracked

    @property
    def count(self) -> int:
        return int(np.count_nonzero(self.static))


def queue_length(rate_hz: float, params: Params) -> int:
    """NF = round(fps x seconds), at least 1."""
    return frames_per_window(rate_hz, params.window_s)


def make_detector(params: Params) -> cv2.ORB:
    return cv2.ORB_create(nfeatures=params.orb_features, nlevels=params.orb_levels)


def detect_keypoints(grey: npt.NDArray[np.uint8], detector: cv2.ORB) -> npt.NDArray[np.float32]:
    """(N, 2) float32 ORB keypoint positions (x, y) in pixels; only positions are needed, not descriptors."""
    keypoints = detector.detect(grey, None)
    if not keypoints:
        return np.empty((0, 2), np.float32)
    return cv2.KeyPoint_convert(keypoints).reshape(-1, 2).astype(np.float32, copy=False)


def measure_flow(
    prev_grey: npt.NDArray[np.uint8],
    next_grey: npt.NDArray[np.uint8],
    keypoints_px: npt.NDArray[np.float32],
    params: Params,
) -> npt.NDArray[np.float32]:
    """(N, 2) flow in px/frame at `keypoints_px` of `prev_grey`; NaN rows where the track was lost."""
    n = len(keypoints_px)
    if n == 0:
        return np.empty((0, 2), np.float32)
    if params.flow == "lk":
        side = params.flow_window_px
        p0 = np.ascontiguousarray(keypoints_px, np.float32).reshape(-1, 1, 2)
        p1, status, _err = cv2.calcOpticalFlowPyrLK(
            prev_grey, next_grey, p0, None, winSize=(side, side), maxLevel=params.flow_levels,
            criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 20, 0.03),
        )
        flow = (p1 - p0).reshape(-1, 2)
        flow[status.reshape(-1) == 0] = np.nan
        return flow
    # Dense Farneback over the whole image, then read at the keypoints: the naive way, for comparison.
    dense = cv2.calcOpticalFlowFarneback(prev_grey, next_grey, None, 0.5, 3, 15, 3, 5, 1.2, 0)
    h, w = prev_grey.shape
    cols = np.clip(np.rint(keypoints_px[:, 0]).astype(np.intp), 0, w - 1)
    rows = np.clip(np.rint(keypoints_px[:, 1]).astype(np.intp), 0, h - 1)
    return dense[rows, cols].astype(np.float32, copy=False)


def classify_static(
    keypoints_px: npt.NDArray[np.float32], flow_px: npt.NDArray[np.float32], params: Params
) -> StaticFeatures:
    """Eq. 1: static = tracked and |flow| < V_min. Lost tracks (NaN flow) compare False, so they are moving."""
    with np.errstate(invalid="ignore"):
        static = np.linalg.norm(flow_px, axis=1) < params.v_min_px
    return StaticFeatures(read_only(keypoints_px), read_only(flow_px), read_only(static))


def static_features(
    prev_grey: npt.NDArray[np.uint8],
    next_grey: npt.NDArray[np.uint8],
    params: Params,
    detector: cv2.ORB | None = None,
) -> StaticFeatures:
    """ORB keypoints of `prev_grey` and which of them are static between the two frames."""
    keypoints_px = detect_keypoints(prev_grey, make_detector(params) if detector is None else detector)
    return classify_static(keypoints_px, measure_flow(prev_grey, next_grey, keypoints_px, params), params)


def bin_indices(counts: npt.ArrayLike, params: Params) -> npt.NDArray[np.intp]:
    """Histogram bin of each static-feature count over the fixed range [0, orb_features] (exact integers)."""
    c = np.clip(np.asarray(counts, dtype=np.int64), 0, params.orb_features)
    return np.minimum(c * params.bins // params.orb_features, params.bins - 1).astype(np.intp)


def histogram(queue: Sequence[int], params: Params) -> npt.NDArray[np.int64]:
    """(bins,) int64 H_i: how many queued counts fall in each bin."""
    return np.bincount(bin_indices(queue, params), minlength=params.bins).astype(np.int64)


def mode_bin(hist: npt.NDArray[np.int64]) -> int:
    """The bin with the highest count; the lowest such bin on ties (argmax's rule)."""
    return int(np.argmax(hist))


def is_blocked(queue: Sequence[int], queue_len: int, params: Params, hist: npt.NDArray[np.int64] | None = None) -> bool:
    """Sect. 4.1: the queue is full and every value is in the first bin (`hist`: the queue's histogram, if known)."""
    if len(queue) < queue_len:
        return False
    if hist is None:
        hist = histogram(queue, params)
    return int(hist[0]) == len(queue)  # every count in the first bin


def queue_mean(queue: Sequence[int]) -> float:
    """Mean of the queued counts, 0 for an empty queue: the value np.mean gives (both sum exactly, as counts sum
    far below 2**53, and round once in the division), without converting the tuple to an array."""
    return sum(queue) / len(queue) if queue else 0.0


def rank_key(queue: Sequence[int], params: Params, hist: npt.NDArray[np.int64] | None = None) -> tuple[int, int, float]:
    """Sort key of a candidate view, larger is better: (mode bin, count in the mode bin, queue mean)."""
    if hist is None:
        hist = histogram(queue, params)
    mode = mode_bin(hist)
    return mode, int(hist[mode]), queue_mean(queue)


def best_other_camera(
    state: State, params: Params, hists: Mapping[str, npt.NDArray[np.int64]] | None = None
) -> str | None:
    """Sect. 4.2: the camera other than the main one whose histogram has the highest mode (ties as documented).

    `hists` (camera -> histogram of its queue), when the caller has them, spares computing them again.
    """
    others = [name for name in state.cameras if name != state.main_camera]
    if not others:
        return None
    order = {name: i for i, name in enumerate(state.cameras)}

    def key(name: str) -> tuple[tuple[int, int, float], int]:
        return rank_key(state.per_camera[name].queue, params, None if hists is None else hists[name]), -order[name]

    # max() keeps the first of equal keys, and `others` is in rig order: camera order is the last tie-break.
    return max(others, key=key)


def init(params: Params, cameras: Sequence[str], main_camera: str, rate_hz: float) -> State:
    names = check_reset(cameras, main_camera, rate_hz)
    empty = CameraState(queue=(), prev_grey=None, prev_keypoints_px=None, prev_stamp_s=None)
    return State(
        cameras=names,
        main_camera=main_camera,
        queue_len=queue_length(rate_hz, params),
        per_camera=MappingProxyType({name: empty for name in names}),
        tick=0,
    )


def update_camera(
    old: CameraState, frame: Frame | None, queue_len: int, params: Params, detector: cv2.ORB
) -> tuple[CameraState, StaticFeatures | None]:
    """One camera's part of a tick: the static count of its previous frame (if any) and this frame's keypoints."""
    if frame is None:  # the pair (j, j+1) is broken: start again at the next frame of this camera
        return CameraState(old.queue, None, None, None), None
    grey = grey_of(frame)
    queue, features = old.queue, None
    if old.prev_grey is not None and old.prev_keypoints_px is not None:
        flow = measure_flow(old.prev_grey, grey, old.prev_keypoints_px, params)
        features = classify_static(old.prev_keypoints_px, flow, params)
        queue = (*queue, features.count)[-queue_len:]
    # Keypoints of this frame now; their flow is measured when the next frame comes.
    keypoints_px = read_only(detect_keypoints(grey, detector))
    return CameraState(queue, grey, keypoints_px, float(frame.stamp_s)), features


def step(
    state: State,
    frames: Mapping[str, Frame],
    params: Params,
    detectors: Mapping[str, cv2.ORB] | None = None,
    executor: Executor | None = None,
) -> tuple[State, Selection]:
    """One tick: queue the static counts of the previous frames, then judge blocking and pick the main view.

    `detectors` (one ORB per camera, reused between ticks) and `executor` (runs the cameras concurrently;
    OpenCV releases the GIL) only change the speed, never the result.
    """
    check_cameras(frames, state.cameras)
    if detectors is None:
        detectors = {name: make_detector(params) for name in state.cameras}

    def update(name: str) -> tuple[CameraState, StaticFeatures | None]:
        return update_camera(state.per_camera[name], frames.get(name), state.queue_len, params, detectors[name])

    results = list(executor.map(update, state.cameras) if executor else map(update, state.cameras))
    per_camera = {name: cs for name, (cs, _) in zip(state.cameras, results, strict=True)}
    measured = {name: f for name, (_, f) in zip(state.cameras, results, strict=True) if f is not None}
    # frame j of each measured pair: its stamp is the one the camera held before this tick
    count_stamps = {name: state.per_camera[name].prev_stamp_s for name in measured}

    # one histogram per camera and tick, shared by the blocking test, the ranking and the debug output
    hists = {name: read_only(histogram(cs.queue, params)) for name, cs in per_camera.items()}
    interim = State(state.cameras, state.main_camera, state.queue_len, per_camera, state.tick + 1)
    blocked = is_blocked(per_camera[state.main_camera].queue, state.queue_len, params, hists[state.main_camera])
    main_camera = state.main_camera
    if blocked:
        candidate = best_other_camera(interim, params, hists)
        if candidate is not None and not is_blocked(per_camera[candidate].queue, state.queue_len, params,
                                                    hists[candidate]):
            main_camera = candidate
    new_state = State(state.cameras, main_camera, state.queue_len, MappingProxyType(per_camera), state.tick + 1)

    debug: dict[str, Any] = {
        "tick": state.tick,
        "queue_len": state.queue_len,
        "queues": {name: cs.queue for name, cs in per_camera.items()},
        "histograms": hists,
        "mode_bins": {name: mode_bin(h) for name, h in hists.items()},
        "queue_full": {name: len(cs.queue) >= state.queue_len for name, cs in per_camera.items()},
        # keypoints of the frame whose count was queued at this tick (frame j, one tick back)
        "count_stamp_s": count_stamps,
        "static_px": {name: read_only(f.keypoints_px[f.static]) for name, f in measured.items()},
        "moving_px": {name: read_only(f.keypoints_px[~f.static]) for name, f in measured.items()},
        "switched_from": state.main_camera if main_camera != state.main_camera else None,
    }
    scores = {name: queue_mean(cs.queue) for name, cs in per_camera.items()}
    selection = Selection(
        stamp_s=stamp_of(frames, state.main_camera),
        main_camera=main_camera,
        blocked=blocked,
        scores=MappingProxyType(scores),
        debug=MappingProxyType(debug),
    )
    return new_state, selection


class VelocityMapSelector:
    """Paper 000's policy as a SelectionPolicy: `VelocityMapSelector(**params)` with `Params` field names.

    `workers` > 1 processes the cameras in that many threads (same result, less latency on a multi-core
    machine; leave it at 1 when runs already fill the cores through a process pool).
    `scores` are the mean static-feature count per frame over each camera's queue (the last window_s).
    """

    def __init__(self, workers: int = 1, **params: Any) -> None:
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.params = Params(**params)
        self._detectors: dict[str, cv2.ORB] = {}
        self._executor = ThreadPoolExecutor(workers, thread_name_prefix="velocity_map") if workers > 1 else None
        if self._executor is not None:
            weakref.finalize(self, self._executor.shutdown, wait=False)
        self._state: State | None = None

    @property
    def state(self) -> State:
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        return self._state

    def reset(self, cameras: Sequence[str], main_camera: str, rate_hz: float) -> None:
        self._state = init(self.params, cameras, main_camera, rate_hz)
        # one ORB per camera: Feature2D objects are not documented as safe to share between threads
        self._detectors = {name: make_detector(self.params) for name in self._state.cameras}

    def step(self, frames: Mapping[str, Frame]) -> Selection:
        self._state, selection = step(self.state, frames, self.params, self._detectors, self._executor)
        return selection

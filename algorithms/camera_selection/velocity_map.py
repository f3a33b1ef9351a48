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

Other sensors than the paper's (`Params.scale_to_sensor`, on by default). The parameters are the paper's at its
sensor, the Guidance's 320 x 240 grey cameras with f = 247 px at 18 fps (`base.GUIDANCE`), and keep that meaning
at any other camera: at each camera's first frame, from `frame.intrinsics` and the rate given to reset, the
method derives that camera's own values (`sensor_params`) and keeps them for the run:
  - the ORB cap, which is also the fixed top of the histogram, scales with the image area against 320 x 240. A
    textured view offers corners in proportion to its pixels, and the first bin is an absolute count (fewer
    than 100 static features of 500): with a fixed cap a free 160 x 120 view, which has about a quarter of the
    corners, would sit in the middle bins and read as blocked with much of it still free, and on a sparse
    scene a 640 x 480 view would fill the cap that its 320 x 240 image would not. With the cap scaled,
    "bin k" means the same share of the view at every size (ORB keeps the strongest corners over the whole
    image, so where the cap binds the static share is the same either way; the finer sample costs LK time).
  - V_min is an apparent angular rate (1 px/frame at f = 247 px and 18 fps = 4.2 deg/s), so v_min_px scales
    with fx / 247 px (pixels per radian) and with 18 / rate_hz (the same rate spread over more frames).
  - NF = round(rate_hz * window_s) already follows the rate; the bin count does not depend on the sensor.
  - The ORB pyramid (`orb_levels`, scale 1.2) gains a level for every factor 1.2 of width over 320 px and loses
    one below: the levels then cover the same range of feature sizes in the scene, and the coarsest level keeps
    its size in pixels. Below 320 x 240 this matters: ORB gives each level a share of the cap, and at 160 x 120
    the coarse levels of 8 are hardly wider than ORB's 31 px patch and its border. Measured on a blurred-noise
    texture (the same scene at each size): 8 levels fill 475 of 500 at 320 x 240 but 78 of a 125 cap at
    160 x 120 (a free view would read in bin 3); the 4 levels the rule gives fill 111 of 125. At 640 x 480 the
    rule's 12 levels fill 1920 of 2000.
  - The LK window (`flow_window_px`) and pyramid levels stay as they are. The window only has to hold enough
    texture to find a small displacement, and the static count only needs the slow features right and the fast
    ones not mistaken for slow. Measured on a blurred-noise texture with 2 grey levels of noise (the same scene
    rendered at 320 x 240 and at 640 x 480, shifts given in 320-pixels, V_min and the cap scaled): 15 px counts
    every keypoint static at 0 and 0.5 px and none at 1.5 to 6 px, at both sizes; at 20 px it leaves 14 of 2000
    keypoints static at 640 x 480 against 35 for a 31 px window, which costs three times as much (24 against
    75 ms per image on the 2-core development machine). Scaling the window would buy nothing the count needs.
  - ORB's 31 px patch and FAST threshold are ORB's own and are not scaled.
At 320 x 240, f = 247 px and 18 fps every derived value equals the parameter, so the results are those of the
unscaled method to the bit. `scale_to_sensor=False` uses the parameters as given, in the sensor's pixels.

Ego-motion compensation (`Params.ego_compensation`, off by default: the paper's form), beyond the paper (issue
13 item 5; the paper's section 6 names the robot's own motion as future work). A robot turning in place at
0.07 rad/s moves every feature by about 1 px/frame, so every queue drains and the method switches away from a
free view. With compensation, the flow that the odometry's rotation predicts is subtracted before the test
|v| < V_min: between frames j and j+1 the base turned by the odometry's yaw change d_theta (base frame z up,
yaw interpolated at the two frame stamps), so camera i turned by R = R_bc^T Rz(d_theta)^T R_bc (R_bc: the
rotation of its extrinsic T_base_camera), and a pixel p moves to K R K^-1 p (the infinite homography). The
predicted position is also LK's initial guess, so a fast turn stays within LK's reach. Only the rotation is
compensated: the flow of a translation (driving, and the small translation of a camera mounted off the turning
axis) depends on each feature's depth, which the method does not have, so a lateral view of a drive still
moves. The policy gets what it needs through the optional hooks of the contract (see `base`): the cameras'
calibration (`set_calibration`) and the odometry (`observe_odometry`); without them a compensating policy
raises at its first step.

The module is a pure `init` / `step` pair over a frozen `State`; `VelocityMapSelector` wraps it as a
`SelectionPolicy`.
"""

from __future__ import annotations

import bisect
import math
import weakref
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Any, Literal

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.camera_selection.base import (
    GUIDANCE,
    Selection,
    check_cameras,
    check_reset,
    grey_of,
    read_only,
    stamp_of,
)
from rigbench.algorithms.timing import frames_per_window
from rigbench.algorithms.types import CameraCalibration, CameraIntrinsics, Frame, OdometryReading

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
# 1 px/frame = 18 px/s = about 4.2 deg/s of apparent rotation; `sensor_params` scales it to other sensors.
DEFAULT_V_MIN_PX = 1.0


@dataclass(frozen=True, slots=True)
class Params:
    """The method's parameters. Pixel values are at the reference sensor, paper 000's Guidance camera
    (`base.GUIDANCE`: 320 x 240, fx = 247 px, 18 fps), unless `scale_to_sensor` is False; see the module
    docstring for what scales and why."""

    v_min_px: float = DEFAULT_V_MIN_PX  # px/frame at the reference: a keypoint slower than this is static (eq. 1)
    bins: int = 5  # histogram bins (the paper sets 5 empirically)
    window_s: float = 2.0  # queue length in seconds: NF = round(rate_hz * window_s)
    orb_features: int = 500  # ORB keypoints per 320 x 240 frame; also the top of the histogram range
    # ORB pyramid levels (scale 1.2) at 320 px wide: OpenCV's and ORB-SLAM's default; the paper runs ORB-SLAM
    orb_levels: int = 8
    flow: FlowMethod = "lk"
    # LK window side and pyramid levels above the full image. 15 px and 2 levels follow 10 px/frame exactly on
    # a fine noise texture and lose the true flow from about 20 px/frame (21 px and 3 levels: about 30), but a
    # wrong flow seldom lands below V_min (measured: at most 11 of about 470 keypoints for 20 to 90 px shifts,
    # far inside the first histogram bin), so the static count, all this method needs, stays right at about
    # 60 % of the cost of 21 / 3.
    flow_window_px: int = 15
    flow_levels: int = 2
    # Derive each camera's ORB cap / histogram top, ORB levels and V_min from its intrinsics and rate (module
    # docstring); False: take orb_features, orb_levels and v_min_px as given, in the sensor's pixels and frames.
    scale_to_sensor: bool = True
    # Subtract the flow the odometry's rotation predicts before the static test (beyond the paper; module
    # docstring). Needs the cameras' calibration and the odometry (SelectionPolicy's optional hooks).
    ego_compensation: bool = False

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
    # This camera's parameters at its sensor (`sensor_params`), fixed at its first frame; None before it.
    params: Params | None = None


@dataclass(frozen=True, slots=True, eq=False)
class State:
    cameras: tuple[str, ...]  # rig order; the last tie-break
    main_camera: str
    queue_len: int  # NF
    per_camera: Mapping[str, CameraState]
    tick: int  # number of steps taken
    rate_hz: float = GUIDANCE.rate_hz  # the nominal frame rate given to reset (V_min scales with it)


@dataclass(frozen=True, slots=True, eq=False)
class StaticFeatures:
    """Keypoints of frame j split by the flow to frame j+1."""

    keypoints_px: npt.NDArray[np.float32]  # (N, 2) ORB keypoints of frame j
    # (N, 2) displacement to frame j+1, less the predicted ego-rotation flow when compensating; NaN where the
    # track was lost
    flow_px: npt.NDArray[np.float32]
    static: npt.NDArray[np.bool_]  # (N,) |flow| < v_min_px and tracked
    predicted_flow_px: npt.NDArray[np.float32] | None = None  # (N, 2) what the odometry's rotation predicted

    @property
    def count(self) -> int:
        return int(np.count_nonzero(self.static))


def queue_length(rate_hz: float, params: Params) -> int:
    """NF = round(fps x seconds), at least 1."""
    return frames_per_window(rate_hz, params.window_s)


def sensor_params(params: Params, intrinsics: CameraIntrinsics, rate_hz: float) -> Params:
    """The parameters at one camera (module docstring): the ORB cap / histogram top scaled with the image area,
    the ORB levels with the width, and V_min with fx and the frame rate, against `GUIDANCE`. The result has
    `scale_to_sensor=False` (its values are the sensor's own); `params` unchanged when scaling is off. At
    320 x 240, fx = 247 px and 18 fps the values are the parameters' to the bit (the factors are exactly 1.0)."""
    if not params.scale_to_sensor:
        return params
    return replace(
        params,
        orb_features=GUIDANCE.scale_count(params.orb_features, intrinsics),
        orb_levels=GUIDANCE.scale_pyramid_levels(params.orb_levels, intrinsics),
        v_min_px=GUIDANCE.scale_image_speed(params.v_min_px, intrinsics, rate_hz),
        scale_to_sensor=False,
    )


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
    guess_px: npt.NDArray[np.float32] | None = None,
) -> npt.NDArray[np.float32]:
    """(N, 2) flow in px/frame at `keypoints_px` of `prev_grey`; NaN rows where the track was lost.

    `guess_px` (N, 2): where each keypoint is expected in `next_grey` (LK starts its search there; dense
    Farneback has no use for it).
    """
    n = len(keypoints_px)
    if n == 0:
        return np.empty((0, 2), np.float32)
    if params.flow == "lk":
        side = params.flow_window_px
        p0 = np.ascontiguousarray(keypoints_px, np.float32).reshape(-1, 1, 2)
        criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 20, 0.03)
        if guess_px is None:
            p1, status, _err = cv2.calcOpticalFlowPyrLK(
                prev_grey, next_grey, p0, None, winSize=(side, side), maxLevel=params.flow_levels,
                criteria=criteria,
            )
        else:
            p1, status, _err = cv2.calcOpticalFlowPyrLK(
                prev_grey, next_grey, p0, np.ascontiguousarray(guess_px, np.float32).reshape(-1, 1, 2).copy(),
                winSize=(side, side), maxLevel=params.flow_levels, criteria=criteria,
                flags=cv2.OPTFLOW_USE_INITIAL_FLOW,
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


# -- ego-motion compensation (beyond the paper; module docstring) -------------------------------------------------
def camera_rotation(R_base_camera: npt.ArrayLike, yaw_change_rad: float) -> npt.NDArray[np.float64]:
    """(3, 3) R_cam1_cam0: a camera's rotation from frame j to frame j+1 when the base turns by `yaw_change_rad`
    about its z axis (up). A direction d0 in camera j's coordinates is d1 = R d0 in camera j+1's:
    d_base0 = Rz(yaw) d_base1 and d_base = R_bc d_cam, so R = R_bc^T Rz(yaw)^T R_bc."""
    R_bc = np.asarray(R_base_camera, np.float64)[:3, :3]
    c, s = math.cos(yaw_change_rad), math.sin(yaw_change_rad)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return R_bc.T @ Rz.T @ R_bc


def rotation_flow(
    K: npt.ArrayLike, R_cam1_cam0: npt.ArrayLike, points_px: npt.NDArray[np.float32]
) -> npt.NDArray[np.float32]:
    """(N, 2) image motion of `points_px` under a pure camera rotation: p1 ~ K R K^-1 p0 (the infinite
    homography, exact for a rotation at any depth). Points the rotation carries behind the camera get NaN."""
    if len(points_px) == 0:
        return np.empty((0, 2), np.float32)
    K = np.asarray(K, np.float64)
    H = K @ np.asarray(R_cam1_cam0, np.float64) @ np.linalg.inv(K)
    p0 = np.asarray(points_px, np.float64).reshape(-1, 2)
    ph = np.c_[p0, np.ones(len(p0))] @ H.T
    with np.errstate(divide="ignore", invalid="ignore"):
        p1 = np.where(ph[:, 2:3] > 0, ph[:, :2] / ph[:, 2:3], np.nan)
    return (p1 - p0).astype(np.float32)


def rotation_angle_rad(R: npt.NDArray[np.float64]) -> float:
    """The angle of a rotation matrix (for the debug output)."""
    return float(math.acos(min(1.0, max(-1.0, (float(np.trace(R)) - 1.0) / 2.0))))


def interpolate_yaw(stamps_s: Sequence[float], yaw_rad: Sequence[float], stamp_s: float) -> float:
    """Yaw at `stamp_s` from odometry samples (increasing stamps, unwrapped yaw): linear between the samples
    around it, linear from the last two beyond the last (the frame of a tick may come a little after the latest
    reading: constant turn rate over that gap), the first sample's value before the first."""
    if not stamps_s:
        raise ValueError("no odometry reading to interpolate")
    if len(stamps_s) == 1 or stamp_s <= stamps_s[0]:
        return float(yaw_rad[0])
    if stamp_s >= stamps_s[-1]:
        (t0, t1), (y0, y1) = stamps_s[-2:], yaw_rad[-2:]
        return float(y1 + (y1 - y0) * (stamp_s - t1) / (t1 - t0))
    return float(np.interp(stamp_s, stamps_s, yaw_rad))


class YawTrack:
    """The odometry's yaw over the last few frames, unwrapped (a turn through +-pi is no jump)."""

    def __init__(self) -> None:
        self.stamps_s: list[float] = []
        self.yaw_rad: list[float] = []

    def add(self, reading: OdometryReading) -> None:
        stamp_s, theta = float(reading.stamp_s), float(reading.pose.theta_rad)
        if self.stamps_s and stamp_s <= self.stamps_s[-1]:
            return  # a repeat of a reading already held (the track keeps stamps strictly increasing)
        if self.yaw_rad:
            last = self.yaw_rad[-1]
            theta = last + math.remainder(theta - last, math.tau)
        self.stamps_s.append(stamp_s)
        self.yaw_rad.append(theta)

    def yaw_at(self, stamp_s: float) -> float:
        return interpolate_yaw(self.stamps_s, self.yaw_rad, stamp_s)

    def forget_before(self, stamp_s: float) -> None:
        """Drops readings no longer needed to interpolate at `stamp_s` or later (keeps the two before it)."""
        keep_from = max(0, bisect.bisect_right(self.stamps_s, stamp_s) - 2)
        del self.stamps_s[:keep_from], self.yaw_rad[:keep_from]


# -- the histogram and the decision ---------------------------------------------------------------------------------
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
    """Sort key of a candidate view, larger is better: (mode bin, count in the mode bin, queue mean as a fraction
    of the camera's ORB cap). The fraction compares cameras of different sizes; with equal caps it orders as the
    mean itself (means of integer counts over at most NF frames differ by far more than a rounding)."""
    if hist is None:
        hist = histogram(queue, params)
    mode = mode_bin(hist)
    return mode, int(hist[mode]), queue_mean(queue) / params.orb_features


def camera_params(state: State, name: str, params: Params) -> Params:
    """The parameters a camera's queue is judged with: its sensor's, or `params` before its first frame."""
    own = state.per_camera[name].params
    return params if own is None else own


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
        own = camera_params(state, name, params)
        return rank_key(state.per_camera[name].queue, own, None if hists is None else hists[name]), -order[name]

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
        rate_hz=float(rate_hz),
    )


def update_camera(
    old: CameraState,
    frame: Frame | None,
    queue_len: int,
    params: Params,
    detector: cv2.ORB,
    rotation: npt.NDArray[np.float64] | None = None,
) -> tuple[CameraState, StaticFeatures | None]:
    """One camera's part of a tick: the static count of its previous frame (if any) and this frame's keypoints.

    `params` are the camera's own (`sensor_params`); `rotation` (R_cam1_cam0 between its previous frame and this
    one) is given when compensating ego-motion, and then its predicted flow is subtracted before the test.
    """
    if frame is None:  # the pair (j, j+1) is broken: start again at the next frame of this camera
        return CameraState(old.queue, None, None, None, old.params), None
    # the camera's own cap and pyramid, set at its first frame (no call at all at the reference sensor)
    if detector.getMaxFeatures() != params.orb_features:
        detector.setMaxFeatures(params.orb_features)
    if detector.getNLevels() != params.orb_levels:
        detector.setNLevels(params.orb_levels)
    grey = grey_of(frame)
    queue, features = old.queue, None
    if old.prev_grey is not None and old.prev_keypoints_px is not None:
        if rotation is None:
            flow = measure_flow(old.prev_grey, grey, old.prev_keypoints_px, params)
            features = classify_static(old.prev_keypoints_px, flow, params)
        else:
            predicted = rotation_flow(frame.intrinsics.K, rotation, old.prev_keypoints_px)
            # LK starts where the rotation puts each keypoint; where the prediction failed, at the keypoint
            guess = old.prev_keypoints_px + np.nan_to_num(predicted, nan=0.0)
            flow = measure_flow(old.prev_grey, grey, old.prev_keypoints_px, params, guess)
            residual = flow - predicted
            features = classify_static(old.prev_keypoints_px, residual, params)
            features = replace(features, predicted_flow_px=read_only(predicted))
        queue = (*queue, features.count)[-queue_len:]
    # Keypoints of this frame now; their flow is measured when the next frame comes.
    keypoints_px = read_only(detect_keypoints(grey, detector))
    return CameraState(queue, grey, keypoints_px, float(frame.stamp_s), params), features


def step(
    state: State,
    frames: Mapping[str, Frame],
    params: Params,
    detectors: Mapping[str, cv2.ORB] | None = None,
    executor: Executor | None = None,
    rotations: Mapping[str, npt.NDArray[np.float64]] | None = None,
) -> tuple[State, Selection]:
    """One tick: queue the static counts of the previous frames, then judge blocking and pick the main view.

    `detectors` (one ORB per camera, reused between ticks) and `executor` (runs the cameras concurrently;
    OpenCV releases the GIL) only change the speed, never the result. With `params.ego_compensation`,
    `rotations` gives, for every camera that completes a frame pair at this tick, its rotation R_cam1_cam0 from
    its previous frame to this one (`VelocityMapSelector` derives them from odometry and calibration).
    """
    check_cameras(frames, state.cameras)
    if detectors is None:
        detectors = {name: make_detector(camera_params(state, name, params)) for name in state.cameras}
    if params.ego_compensation:
        paired = [name for name in frames if state.per_camera[name].prev_grey is not None]
        missing = [name for name in paired if rotations is None or name not in rotations]
        if missing:
            raise ValueError(f"ego_compensation needs the rotation of cameras {missing} since their last frame")
    # Each camera's own parameters, fixed at its first frame (module docstring: other sensors than the paper's).
    own = {name: cs.params if cs.params is not None else
           (sensor_params(params, frames[name].intrinsics, state.rate_hz) if name in frames else None)
           for name, cs in state.per_camera.items()}

    def update(name: str) -> tuple[CameraState, StaticFeatures | None]:
        rotation = rotations.get(name) if (params.ego_compensation and rotations is not None) else None
        return update_camera(state.per_camera[name], frames.get(name), state.queue_len, own[name] or params,
                             detectors[name], rotation)

    results = list(executor.map(update, state.cameras) if executor else map(update, state.cameras))
    per_camera = {name: cs for name, (cs, _) in zip(state.cameras, results, strict=True)}
    measured = {name: f for name, (_, f) in zip(state.cameras, results, strict=True) if f is not None}
    # frame j of each measured pair: its stamp is the one the camera held before this tick
    count_stamps = {name: state.per_camera[name].prev_stamp_s for name in measured}

    interim = State(state.cameras, state.main_camera, state.queue_len, per_camera, state.tick + 1, state.rate_hz)
    # one histogram per camera and tick, shared by the blocking test, the ranking and the debug output
    hists = {name: read_only(histogram(cs.queue, camera_params(interim, name, params)))
             for name, cs in per_camera.items()}
    main = state.main_camera
    blocked = is_blocked(per_camera[main].queue, state.queue_len, camera_params(interim, main, params), hists[main])
    main_camera = main
    if blocked:
        candidate = best_other_camera(interim, params, hists)
        if candidate is not None and not is_blocked(per_camera[candidate].queue, state.queue_len,
                                                    camera_params(interim, candidate, params), hists[candidate]):
            main_camera = candidate
    new_state = State(state.cameras, main_camera, state.queue_len, MappingProxyType(per_camera), state.tick + 1,
                      state.rate_hz)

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
    if params.ego_compensation and rotations is not None:
        # the rotation subtracted for each measured pair, in degrees (pictures of the turning scenarios)
        debug["ego_rotation_deg"] = {name: math.degrees(rotation_angle_rad(rotations[name])) for name in measured}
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

    It has both optional hooks of the contract (`base`): `set_calibration` (kept across resets: it is the rig's)
    and `observe_odometry` (cleared by reset: it is the run's). They are used only with `ego_compensation=True`,
    which then raises at the first step when either is missing.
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
        self._calibrations: Mapping[str, CameraCalibration] | None = None
        self._yaw = YawTrack()

    @property
    def state(self) -> State:
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        return self._state

    def reset(self, cameras: Sequence[str], main_camera: str, rate_hz: float) -> None:
        self._state = init(self.params, cameras, main_camera, rate_hz)
        # one ORB per camera: Feature2D objects are not documented as safe to share between threads; each is
        # given its camera's own cap at that camera's first frame
        self._detectors = {name: make_detector(self.params) for name in self._state.cameras}
        self._yaw = YawTrack()

    def set_calibration(self, calibrations: Mapping[str, CameraCalibration]) -> None:
        """The cameras' calibration (only T_base_camera is used, for ego-motion compensation)."""
        self._calibrations = MappingProxyType(dict(calibrations))

    def observe_odometry(self, reading: OdometryReading) -> None:
        """One wheel-odometry reading (only its yaw is used, for ego-motion compensation)."""
        self._yaw.add(reading)

    def _rotations(self, state: State, frames: Mapping[str, Frame]) -> dict[str, npt.NDArray[np.float64]]:
        """Per camera completing a frame pair: its rotation between its two frames, from the odometry's yaw."""
        if self._calibrations is None:
            raise RuntimeError("velocity_map with ego_compensation needs the cameras' calibration: call "
                               "set_calibration() after reset() (the camera-selection host does)")
        uncalibrated = [name for name in state.cameras if name not in self._calibrations]
        if uncalibrated:
            raise RuntimeError(f"velocity_map with ego_compensation: no calibration for cameras {uncalibrated}")
        rotations = {}
        for name, frame in frames.items():
            prev_stamp_s = state.per_camera[name].prev_stamp_s
            if prev_stamp_s is None:  # no frame pair yet: nothing to compensate
                continue
            if not self._yaw.stamps_s:
                raise RuntimeError("velocity_map with ego_compensation needs the wheel odometry: call "
                                   "observe_odometry() with each reading before step() (the camera-selection host "
                                   "does; a scenario without odometry cannot compensate)")
            yaw_change_rad = self._yaw.yaw_at(float(frame.stamp_s)) - self._yaw.yaw_at(prev_stamp_s)
            rotations[name] = camera_rotation(self._calibrations[name].T_base_camera, yaw_change_rad)
        return rotations

    def step(self, frames: Mapping[str, Frame]) -> Selection:
        state = self.state
        rotations = self._rotations(state, frames) if self.params.ego_compensation else None
        self._state, selection = step(state, frames, self.params, self._detectors, self._executor, rotations)
        if self.params.ego_compensation:
            # the next pairs start at the frames of this tick: older readings are no longer needed
            held = [cs.prev_stamp_s for cs in self._state.per_camera.values() if cs.prev_stamp_s is not None]
            if held:
                self._yaw.forget_before(min(held))
        return selection

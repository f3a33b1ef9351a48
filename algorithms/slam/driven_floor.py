"""Floor colours the robot has since driven over: training samples for the floor model that do not come from the model
itself (ours; FreeSpaceParams.train_on = "driven").

Why: the paper updates the floor model from the cells the model itself calls floor with confidence (III-D). Once a
component drifts towards an obstacle's colour, that obstacle's cells turn confident floor and pull the component
further (measured, and written up in the README's findings: the model held a desk-dark component for 42 % and 83 % of
two 20-minute explorations). The paper's source for the update ([5], Thrun et al.'s road-colour model) trained it on
the image region that a second sensor, the lasers, had found drivable. This robot has no laser, but its odometry and
body say which floor it has driven over, and floor the body swept was free. So each floor frame stores the colours of
a strip of its cells straight ahead (as wide as the body), with where they lie in the odometry frame, and a later
frame releases those the whole body has since passed over, as training colours (algorithms/slam/free_space.py pools
them into updates).

Measured on 2026-12-24 (the README's findings): the model then learns the floor as it is, its grey grout lines and
scuffs among it, and the grey furniture and the dark desk legs become floor to it; navigation collided three times
as often. Off by default.

What makes a released colour the floor's: the pixel showed the floor point only if nothing stood on the ray between
the camera and it. So a sample is released only where the body has swept, since its capture, the whole chord on the
floor from the body's front at the capture pose to the sample's point (a grid of when each 2 cm of floor was last
under the body): anything standing on the ray there would have been hit, and a sample reached around something (a
detour) is dropped instead. A collision is what this cannot tell: pushing against a desk leg, the wheels slip and
the odometry runs on past it. Releasing only what has passed behind the body's rear edge needs the odometry to run
on by the body's length for that; a first version released what lay under the body, and a desk leg's colour came in
at a collision (traced on nav/explore, seed 0). The skid at an impact also moves the odometry frame under the samples
already stored, so that the robot, driving on, later passes over their odometry-frame points and not over the floor
their pixels saw: a sample not released within MAX_AGE_S of its capture (a robot stalled against something waits that
long) is dropped.

numpy only; nothing here reads ground truth (poses are wheel odometry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.slam.types import SlamInputError

# Only cells up to this far ahead are stored: odometry drifts by about a centimetre a metre, and beyond 2 m a far
# camera pixel spans more than a 4 cm floor cell, whose colour is a blend the model then learns only where it is that
# far away (so the model keeps its near colours): chosen.
MAX_AHEAD_M = 2.0
# The body's rectangle shrunk by this much before a sample or a sweep cell counts as under it (odometry error): chosen.
COVER_MARGIN_M = 0.02
# A new record only after the base moved this far (or turned by 5 deg) since the last: a robot standing still sees the
# same floor frame after frame and stores nothing new, and each floor point is still stored by the 20 - 35 records
# whose view holds it: chosen.
RECORD_SPACING_M = 0.04
RECORD_TURN_RAD = math.radians(5.0)
# Every stride-th cell of the strip in both directions (2 cm apart): the strip's cells repeat pixels far ahead anyway,
# and a frame's release stays a few hundred colours: chosen.
STRIDE = 2
# At most this many records live (the oldest go first): 2.4 m of driving at RECORD_SPACING_M, longer than the
# farthest sample (MAX_AHEAD_M) takes to come under the body.
MAX_RECORDS = 60
# A record is dropped once it is older than this, unreleased: the navigator takes a robot that has moved under 5 cm
# in 8 s of driving for one pushing against something (algorithms/navigation/navigator.py's stall window), and
# pushing, the wheels skid and the odometry runs on and turns where the base does not. A sample held that long may
# have waited through such a skid, and its odometry-frame point no longer lies where its pixel saw the floor: traced
# on nav/explore (seed 4, histogram floor model, 2026-12-25), the robot hit the grey pillar at 20 s, the odometry
# ran 0.3 m on and 0.24 rad round, and at 55 s, turning there, it released 4,700 samples captured before the impact
# whose true points lay inside the pillar (the pillar's colour was 7 % of the colours released in 160 s, against
# 0.4 % of the floor's own). Driving on, a sample 2 m ahead comes behind the body within 8 s at 0.3 m/s: chosen.
MAX_AGE_S = 8.0
# The sweep grid: when each cell was last under the body, in a window about the robot, re-centred when the robot is
# more than a quarter of it from the centre (the chords of the live records lie within 2.4 m + MAX_AHEAD_M of it).
SWEEP_RESOLUTION_M = 0.02
SWEEP_WINDOW_M = 12.0


@dataclass(frozen=True, slots=True)
class BodyRect:
    """The robot's body in its base frame: front_m ahead of the axle, rear_m behind it, half_width_m to each side."""

    front_m: float
    rear_m: float
    half_width_m: float

    def __post_init__(self) -> None:
        if not (self.front_m + self.rear_m > 2 * COVER_MARGIN_M and self.half_width_m > COVER_MARGIN_M
                and all(math.isfinite(v) for v in (self.front_m, self.rear_m, self.half_width_m))):
            raise SlamInputError(f"driven-floor training needs a body longer than {2 * COVER_MARGIN_M} m and wider "
                                 f"than {2 * COVER_MARGIN_M} m, got {self}")

    def covers(self, xy_base_m: npt.NDArray[np.float64]) -> npt.NDArray[np.bool_]:
        """Which (N, 2) base-frame points lie under the body shrunk by COVER_MARGIN_M."""
        m = COVER_MARGIN_M
        return ((xy_base_m[:, 0] <= self.front_m - m) & (xy_base_m[:, 0] >= m - self.rear_m)
                & (np.abs(xy_base_m[:, 1]) <= self.half_width_m - m))


def _in_frame(pose_xyt: npt.NDArray[np.float64], xy: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Points (N, 2) of the odometry frame in the base frame of pose (x, y, theta)."""
    c, s = math.cos(pose_xyt[2]), math.sin(pose_xyt[2])
    dx, dy = xy[:, 0] - pose_xyt[0], xy[:, 1] - pose_xyt[1]
    return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=1)


def _to_odom(pose_xyt: npt.NDArray[np.float64], xy_base_m: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    c, s = math.cos(pose_xyt[2]), math.sin(pose_xyt[2])
    return np.stack([pose_xyt[0] + c * xy_base_m[:, 0] - s * xy_base_m[:, 1],
                     pose_xyt[1] + s * xy_base_m[:, 0] + c * xy_base_m[:, 1]], axis=1)


class _SweepGrid:
    """When each SWEEP_RESOLUTION_M cell of the floor about the robot was last under the body (a frame number; -1:
    not since the window last moved over it)."""

    def __init__(self, body: BodyRect) -> None:
        self._body = body
        self._n = int(round(SWEEP_WINDOW_M / SWEEP_RESOLUTION_M))
        self._last = np.full((self._n, self._n), -1, np.int64)
        self._origin = np.zeros(2, np.int64)  # the odometry-frame cell index of the window's cell (0, 0)
        self._placed = False
        r = SWEEP_RESOLUTION_M
        reach = int(math.ceil(math.hypot(max(body.front_m, body.rear_m), body.half_width_m) / r)) + 1
        self._offsets = np.mgrid[-reach:reach + 1, -reach:reach + 1].reshape(2, -1).T  # (K, 2) cell offsets (x, y)

    def _cells(self, xy_m: npt.NDArray[np.float64]) -> npt.NDArray[np.int64]:
        return np.floor(xy_m / SWEEP_RESOLUTION_M).astype(np.int64) - self._origin

    def mark(self, pose_xyt: npt.NDArray[np.float64], frame: int) -> None:
        """Records the body at this pose as this frame's, re-centring the window on the robot first if needed."""
        centre = np.floor(pose_xyt[:2] / SWEEP_RESOLUTION_M).astype(np.int64)
        if not self._placed or np.abs(centre - self._origin - self._n // 2).max() > self._n // 4:
            new_origin = centre - self._n // 2
            moved = np.full_like(self._last, -1)
            if self._placed:
                shift = new_origin - self._origin
                src = [slice(max(0, k), min(self._n, self._n + k)) for k in shift]
                dst = [slice(max(0, -k), min(self._n, self._n - k)) for k in shift]
                moved[dst[0], dst[1]] = self._last[src[0], src[1]]
            self._last, self._origin, self._placed = moved, new_origin, True
        cells = centre - self._origin + self._offsets
        centres_m = (cells + self._origin + 0.5) * SWEEP_RESOLUTION_M
        cells = cells[self._body.covers(_in_frame(pose_xyt, centres_m))]
        self._last[cells[:, 0], cells[:, 1]] = frame

    def swept_since(self, xy_m: npt.NDArray[np.float64], frame: npt.NDArray[np.int64]) -> npt.NDArray[np.bool_]:
        """Which (N, 2) odometry-frame points lay under the body at some frame from frame (N,) on."""
        cells = self._cells(xy_m)
        inside = ((cells >= 0) & (cells < self._n)).all(axis=1)
        out = np.zeros(len(xy_m), bool)
        c = cells[inside]
        out[inside] = self._last[c[:, 0], c[:, 1]] >= frame[inside]
        return out


class DrivenFloorSamples:
    """The stored strips and their release (module docstring). State: the sweep grid, the frame count, the live
    records' capture poses, stamps and frames, and their samples' odometry-frame points and colours."""

    def __init__(self, body: BodyRect) -> None:
        self._body = body
        self._sweep = _SweepGrid(body)
        self._frame = 0
        self._poses = np.zeros((0, 3))  # (R, 3) capture poses of the live records, oldest first
        self._stamps_s = np.zeros(0)  # (R,) their capture stamps
        self._record_frames = np.zeros(0, np.int64)  # (R,) their frame numbers (which identify them)
        self._sample_frame = np.zeros(0, np.int64)  # (S,) the frame of each sample's record
        self._sample_start = np.zeros((0, 2))  # (S, 2) its chord's start: the body's front at the capture pose
        self._xy_m = np.zeros((0, 2))  # (S, 2) odometry frame
        self._rgb = np.zeros((0, 3), np.uint8)

    @property
    def body(self) -> BodyRect:
        return self._body

    def strip_cells(self, centres_m: npt.NDArray[np.float64]) -> npt.NDArray[np.bool_]:
        """Which of the (rows, cols, 2) grid cell centres (base frame) a record stores: ahead of the body, as wide as
        it and at most MAX_AHEAD_M ahead, every STRIDE-th row and column. Computed once per grid."""
        rows, cols = centres_m.shape[:2]
        keep = np.zeros((rows, cols), bool)
        keep[::STRIDE, ::STRIDE] = True
        return (keep & (np.abs(centres_m[..., 1]) <= self._body.half_width_m)
                & (centres_m[..., 0] <= MAX_AHEAD_M) & (centres_m[..., 0] > self._body.front_m))

    def release(self, pose_xyt: npt.ArrayLike, stamp_s: float) -> npt.NDArray[np.uint8]:
        """Marks the body's floor at this frame (odometry pose, stamp), and returns (N, 3) the colours of the samples
        now behind the body's rear edge whose chord it has swept since their capture (each once; one whose chord it
        has not swept is dropped). Records the robot has driven past end, and so do records older than MAX_AGE_S."""
        pose = np.asarray(pose_xyt, np.float64)
        self._frame += 1
        self._sweep.mark(pose, self._frame)
        if len(self._poses):
            c, s = np.cos(self._poses[:, 2]), np.sin(self._poses[:, 2])
            forward_m = c * (pose[0] - self._poses[:, 0]) + s * (pose[1] - self._poses[:, 1])
            passed = forward_m - self._body.rear_m > MAX_AHEAD_M  # the record's farthest sample is behind the body
            ended = passed | (stamp_s - self._stamps_s > MAX_AGE_S)
            if ended.any():
                self._keep_records(~ended)
        if len(self._xy_m) == 0:
            return np.zeros((0, 3), np.uint8)
        # Behind the body's rear: the whole body has passed over it (or, where it has not swept it, never will
        # without reversing).
        covered = np.flatnonzero(_in_frame(pose, self._xy_m)[:, 0] <= COVER_MARGIN_M - self._body.rear_m)
        if len(covered) == 0:
            return np.zeros((0, 3), np.uint8)
        start, end = self._sample_start[covered], self._xy_m[covered]
        steps = int(math.ceil(np.linalg.norm(end - start, axis=1).max() / SWEEP_RESOLUTION_M)) + 1
        t = np.linspace(0.0, 1.0, steps)
        chord = start[:, None, :] + t[None, :, None] * (end - start)[:, None, :]  # (K, steps, 2)
        since = np.repeat(self._sample_frame[covered], steps)
        swept = self._sweep.swept_since(chord.reshape(-1, 2), since).reshape(len(covered), steps).all(axis=1)
        rgb = self._rgb[covered[swept]]
        keep = np.ones(len(self._xy_m), bool)
        keep[covered] = False
        self._sample_frame, self._sample_start, self._xy_m, self._rgb = (
            self._sample_frame[keep], self._sample_start[keep], self._xy_m[keep], self._rgb[keep])
        return rgb

    def add(self, pose_xyt: npt.ArrayLike, stamp_s: float, xy_base_m: npt.NDArray[np.float64],
            rgb: npt.NDArray[np.uint8]) -> None:
        """Stores a frame's strip, after its release: (N, 2) cell centres in the base frame at pose (x, y, theta) and
        their colours, captured at stamp_s, unless the base has hardly moved since the last record."""
        pose = np.asarray(pose_xyt, np.float64)
        if len(self._poses):
            last = self._poses[-1]
            turn = abs(math.remainder(pose[2] - last[2], math.tau))
            if math.hypot(pose[0] - last[0], pose[1] - last[1]) < RECORD_SPACING_M and turn < RECORD_TURN_RAD:
                return
        if len(self._poses) >= MAX_RECORDS:
            self._keep_records(np.arange(len(self._poses)) >= len(self._poses) - MAX_RECORDS + 1)
        # The chords start a sweep cell inside the body's front, which this frame's mark has swept.
        front = _to_odom(pose, np.array([[self._body.front_m - COVER_MARGIN_M - SWEEP_RESOLUTION_M, 0.0]]))
        self._poses = np.vstack([self._poses, pose[None]])
        self._stamps_s = np.append(self._stamps_s, float(stamp_s))
        self._record_frames = np.append(self._record_frames, self._frame)
        self._sample_frame = np.concatenate([self._sample_frame, np.full(len(xy_base_m), self._frame)])
        self._sample_start = np.vstack([self._sample_start, np.repeat(front, len(xy_base_m), axis=0)])
        self._xy_m = np.vstack([self._xy_m, _to_odom(pose, xy_base_m)])
        self._rgb = np.vstack([self._rgb, np.asarray(rgb, np.uint8).reshape(-1, 3)])

    def _keep_records(self, keep: npt.NDArray[np.bool_]) -> None:
        self._poses, self._stamps_s, self._record_frames = (self._poses[keep], self._stamps_s[keep],
                                                            self._record_frames[keep])
        samples = np.isin(self._sample_frame, self._record_frames)
        self._sample_frame, self._sample_start, self._xy_m, self._rgb = (
            self._sample_frame[samples], self._sample_start[samples], self._xy_m[samples], self._rgb[samples])

    def __len__(self) -> int:
        """The unreleased samples of the live records."""
        return len(self._xy_m)

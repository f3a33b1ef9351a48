"""The robot's body as the navigation checks it: a rectangle in the base frame, and the signed clearance between it
and obstacle points at many poses at once (DWA's arcs, a back-off).

Why a rectangle and not a disc about the axle: the Pioneer 3-DX turns about its wheel axle, 0.20 m behind its front
and 0.29 m ahead of its rear (sim/robot_spec.py: a 485 x 381 mm body whose centre is 45 mm behind the axle), so its
rear corners are 0.345 m from the axle. The disc DWA used before (0.26 m) left the rear corners out: turning in place
0.34 m from a desk leg, a rear corner swept into the leg and pinned the robot for 75 s (the smoke `nav/explore`,
seed 1). A disc holding the whole body would hold 15 cm of air ahead of the front and at the sides, and leave the
robot 9 cm of play in the office's 0.88 m passages. The exact rectangle costs one ball query per pose.

Frames: poses are (x, y, theta) of the base (the axle's midpoint) in the map frame; the body's x runs forward.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.spatial import cKDTree

from rigbench.algorithms.slam.types import GridGeometry


# A body already nearer than its margin to a point may keep that clearance (slide along the point) but not close in;
# "keep" allows this much for rounding, else a straight slide past a point reads as closing in by 1e-17 m: chosen.
SLIDE_TOLERANCE_M = 1e-3


def contact_gap_m(margin_m: float, start_m: float) -> float:
    """The clearance below which a pose counts as contact, for a body that starts with clearance start_m: the
    margin, or for a body already within it, a little less than where it starts (see SLIDE_TOLERANCE_M)."""
    return min(margin_m, start_m - SLIDE_TOLERANCE_M)


@dataclass(frozen=True, slots=True)
class Footprint:
    """The body's rectangle: front_m ahead of the axle, rear_m behind it, half_width_m to each side (metres)."""

    front_m: float = 0.1975  # the Pioneer 3-DX (sim/robot_spec.py): 0.485 / 2 - 0.045
    rear_m: float = 0.2875  # 0.485 / 2 + 0.045
    half_width_m: float = 0.1905  # 0.381 / 2

    def __post_init__(self) -> None:
        if not (self.front_m + self.rear_m > 0 and self.half_width_m > 0 and math.isfinite(self.front_m)
                and math.isfinite(self.rear_m) and math.isfinite(self.half_width_m)):
            raise ValueError(f"a footprint needs a positive length and half width, got {self}")

    @classmethod
    def of_body(cls, length_m: float, width_m: float, centre_x_m: float) -> Footprint:
        """From a body's length and width and its centre's x relative to the axle (negative: behind it)."""
        return cls(front_m=0.5 * length_m + centre_x_m, rear_m=0.5 * length_m - centre_x_m, half_width_m=0.5 * width_m)

    @property
    def circumscribed_m(self) -> float:
        """Radius about the axle that holds the whole body (what a turn in place sweeps)."""
        return math.hypot(max(self.front_m, self.rear_m), self.half_width_m)

    @property
    def inscribed_m(self) -> float:
        """Radius about the axle that the body holds."""
        return min(self.front_m, self.rear_m, self.half_width_m)

    def cells(self, poses: npt.ArrayLike, geometry: GridGeometry) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
        """(rows, cols) of the grid cells whose centres the body covers at any of the (N, 3) poses (x, y, theta in
        the grid's frame); cells outside the grid are left out."""
        p = np.asarray(poses, np.float64).reshape(-1, 3)
        r = geometry.resolution_m
        reach = int(np.ceil(self.circumscribed_m / r)) + 1
        dr, dc = np.mgrid[-reach:reach + 1, -reach:reach + 1].reshape(2, -1)
        x0, y0 = geometry.origin_xy_m
        centre_r = np.floor((p[:, 1] - y0) / r).astype(np.intp)
        centre_c = np.floor((p[:, 0] - x0) / r).astype(np.intp)
        rows = centre_r[:, None] + dr[None]  # (N, K)
        cols = centre_c[:, None] + dc[None]
        dx = x0 + (cols + 0.5) * r - p[:, :1]
        dy = y0 + (rows + 0.5) * r - p[:, 1:2]
        c, s = np.cos(p[:, 2:3]), np.sin(p[:, 2:3])
        bx, by = c * dx + s * dy, -s * dx + c * dy
        n_rows, n_cols = geometry.shape
        keep = ((bx >= -self.rear_m) & (bx <= self.front_m) & (np.abs(by) <= self.half_width_m)
                & (rows >= 0) & (rows < n_rows) & (cols >= 0) & (cols < n_cols))
        return rows[keep], cols[keep]

    def within(self, xy_m: npt.NDArray[np.float64], theta_rad: npt.NDArray[np.float64], tree: cKDTree | None,
               gap_m: float, axle_m: npt.NDArray[np.float64] | None = None) -> npt.NDArray[np.bool_]:
        """(P,) whether the body at each pose is nearer than gap_m to an obstacle point (a signed clearance below
        gap_m; gap_m may be <= 0: the body must then get deeper into a point).

        Args:
          xy_m: (P, 2) axle positions, map frame. theta_rad: (P,) headings.
          tree: a KD-tree of the obstacle points (map frame), or None when there are none.
          axle_m: (P,) the distance from each axle position to the nearest point (inf beyond circumscribed + gap),
            when the caller has it.

        The nearest point to the axle bounds the clearance from both sides (the body lies between the inscribed and
        the circumscribed discs), which settles most poses; the rest are measured exactly.
        """
        if tree is None or not len(xy_m):
            return np.zeros(len(xy_m), bool)
        if axle_m is None:
            axle_m = tree.query(xy_m, distance_upper_bound=self.circumscribed_m + max(gap_m, 0.0))[0]
        contact = axle_m - self.inscribed_m < gap_m  # clearance <= d - inscribed
        maybe = ~contact & (axle_m < self.circumscribed_m + gap_m)  # clearance >= d - circumscribed
        if maybe.any():
            contact[maybe] = self.clearance_m(xy_m[maybe], theta_rad[maybe], tree, max(gap_m, 0.0) + 1e-9) < gap_m
        return contact

    def within_each(self, xy_m: npt.NDArray[np.float64], theta_rad: npt.NDArray[np.float64],
                    points_xy_m: npt.NDArray[np.float64], start: npt.NDArray[np.float64], gap_m: float,
                    tree: cKDTree | None = None, axle_m: npt.NDArray[np.float64] | None = None
                    ) -> npt.NDArray[np.bool_]:
        """(P,) whether the body at each pose comes nearer than gap_m to an obstacle point, where a point the body
        at `start` (x, y, theta) is already nearer than gap_m to may keep that clearance (less SLIDE_TOLERANCE_M) but
        not close in: `within` with contact_gap_m taken point by point instead of from the nearest point. A point
        under the body (map noise) then leaves the gap to every other point as it is.

        Args:
          xy_m: (P, 2) axle positions, map frame. theta_rad: (P,) headings.
          points_xy_m: (M, 2) obstacle points, map frame.
          start: (3,) the pose the motions start from.
          tree, axle_m: a KD-tree of all the points and the poses' axle distances to them (as for `within`), when
            the caller has them: used where no point is within gap_m at the start.
        """
        if not len(points_xy_m) or not len(xy_m):
            return np.zeros(len(xy_m), bool)
        start_xy = np.asarray(start[:2], np.float64)[None]
        near_axle = np.hypot(*(points_xy_m - start_xy).T) < self.circumscribed_m + max(gap_m, 0.0)
        start_m = np.full(len(points_xy_m), np.inf)
        if near_axle.any():
            start_m[near_axle] = _signed_m(self, points_xy_m[near_axle] - start_xy, float(start[2]))
        inside = start_m < gap_m
        if not inside.any():
            return self.within(xy_m, theta_rad, tree if tree is not None else cKDTree(points_xy_m), gap_m,
                               axle_m if tree is not None else None)
        outer = points_xy_m[~inside]
        contact = self.within(xy_m, theta_rad, cKDTree(outer) if len(outer) else None, gap_m)
        # Only poses whose axle comes within reach of such a point can meet it: those are measured exactly.
        pts, allowed = points_xy_m[inside], start_m[inside] - SLIDE_TOLERANCE_M
        reach = cKDTree(pts).query(xy_m, distance_upper_bound=self.circumscribed_m + max(gap_m, 0.0))[0]
        check = np.flatnonzero(~contact & np.isfinite(reach))
        for chunk in np.array_split(check, max(1, len(check) * len(pts) // 200_000)):
            d = pts[None] - xy_m[chunk, None, :]  # (C, N, 2)
            signed = _signed_m(self, d.reshape(-1, 2), np.repeat(theta_rad[chunk], len(pts))).reshape(d.shape[:2])
            contact[chunk] = (signed < allowed[None]).any(axis=1)
        return contact

    def clearance_m(self, xy_m: npt.NDArray[np.float64], theta_rad: npt.NDArray[np.float64], tree: cKDTree | None,
                    cap_m: float) -> npt.NDArray[np.float64]:
        """(P,) the signed distance from the body at each pose to the nearest obstacle point, capped at cap_m.

        Positive: the gap between the rectangle and the point; negative: how deep the point lies inside (map noise can
        put an obstacle point under the robot); cap_m where no point lies within cap_m of the body.

        Args:
          xy_m: (P, 2) axle positions, map frame. theta_rad: (P,) headings.
          tree: a KD-tree of the (M, 2) obstacle points (map frame), or None when there are none.
          cap_m: > 0; farther points are not looked at (what the caller compares against).
        """
        out = np.full(len(xy_m), float(cap_m))
        if tree is None or not len(xy_m):
            return out
        # Every point within cap_m of the rectangle lies within circumscribed + cap of the axle.
        lists = tree.query_ball_point(xy_m, r=self.circumscribed_m + cap_m, return_sorted=False)
        counts = np.fromiter(map(len, lists), np.intp, len(lists))
        total = int(counts.sum())
        if total == 0:
            return out
        index = np.fromiter(itertools.chain.from_iterable(lists), np.intp, total)
        owner = np.repeat(np.arange(len(xy_m)), counts)
        signed = _signed_m(self, tree.data[index] - xy_m[owner], theta_rad[owner])
        has = counts > 0
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])[has]
        out[has] = np.minimum(out[has], np.minimum.reduceat(signed, starts))
        return out


def _signed_m(body: Footprint, d_m: npt.NDArray[np.float64], theta_rad: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """(K,) signed distances from the body (axle at the origin, heading theta_rad, one or one per row) to the (K, 2)
    points d_m (relative to the axle): positive outside, negative inside (as `Footprint.clearance_m`)."""
    c, s = np.cos(theta_rad), np.sin(theta_rad)
    half_length = 0.5 * (body.front_m + body.rear_m)
    bx = c * d_m[:, 0] + s * d_m[:, 1] - 0.5 * (body.front_m - body.rear_m)
    by = -s * d_m[:, 0] + c * d_m[:, 1]
    qx, qy = np.abs(bx) - half_length, np.abs(by) - body.half_width_m
    return np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0)) + np.minimum(np.maximum(qx, qy), 0.0)

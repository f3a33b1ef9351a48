"""Motion paths from pedestrian tracks, paper 002 section 4.1: least-squares lines and s_j = (phi, x, y, l).

A track is the ground positions of one tracked person (world metres, after the image-to-ground homography) with
their time stamps. It is cut into straight runs, a line is fitted to each run, and each line becomes a path
s_j = (phi_j, x_j, y_j, l_j): its direction, the midpoint of its extent and its length. Runs shorter than a minimum
length are dropped, as the paper's experiments drop them ("Erroneous points are removed from the computations by
the use of a minimum length constraint on the paths", section 5.4).

Decisions:
- The line is the total-least-squares fit (the principal axis of the centred points, np.linalg.svd in float64):
  a pedestrian's position is noisy along both ground axes, so the ordinary y-on-x regression the paper's "linear
  least square approximation" could also mean would tilt lines and fail on paths parallel to y. cv2.fitLine with
  DIST_L2 minimises the same error but in float32.
- The path's extent is that of the points projected onto the line; (x, y) is the middle of that extent (the
  paper's "center of the path", which the foreshortening angle of eq. 7 is measured at), not the centroid, which
  slides towards wherever the person lingered.
- phi points from the path's start S (the earliest point, eq. 7's S) to its end, so it is defined in (-pi, pi],
  not only modulo pi. The observability does not depend on that sign (observability.py).
- A track is first cut where it jumps (`max_step_m` between consecutive points: a tracker that lost one person
  and took up another).
- Splitting (the paper is silent: its paths are single straight walks) uses the Ramer-Douglas-Peucker
  simplification on the time-ordered points (by index, `_runs`): a track whose points all lie within
  `straightness_tol_m` of the chord between its ends stays one run, otherwise it is cut at its farthest point,
  recursively. A person pacing back and forth yields one run per leg.
- The error root of the package, `PlacementError`, lives here (paths are the first stage); every message names
  the field and what was expected.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt


class PlacementError(ValueError):
    """Bad input to camera placement; the message names the field and what was expected."""


class PathError(PlacementError):
    """A track or path that cannot give a usable s_j."""


@dataclass(frozen=True, slots=True)
class PathParams:
    """How tracks become paths."""

    # The paper gives no figure for its minimum length (section 5.4). 2 m is our choice: about 1.5 s of walking at
    # 1.4 m/s, several times the tracker's ground-position noise (tens of centimetres), and below it d0 = l f / w
    # (eq. 2) shrinks to where a camera may stand almost on top of the path.
    min_length_m: float = 2.0
    # 3 points: the fewest whose line fit has a residual, so that straightness can be judged at all.
    min_points: int = 3
    # 0.5 m (our choice): above a pedestrian's sway and the tracker's noise of a few tens of centimetres, so a
    # straight walk stays one run, and well below a turn's deviation over a path of a few metres.
    straightness_tol_m: float = 0.5
    # A jump between consecutive points of a track farther than this cuts it (ours): a tracker that lost someone and
    # took up another person metres away leaves two walks that are not one straight run, whatever the simplification
    # says of their ends. Not less: a person walking away from a camera above the ghost MOG2 left where they stood
    # is one blob with it on some frames and not on others, and the foot point jumps by metres along the person's
    # own line (measured: 3.4 m in placement/two_paths), which a cut would shred into pieces below the minimum.
    max_step_m: float = 5.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.min_length_m) and self.min_length_m > 0):
            raise PathError(f"min_length_m: expected a positive length in metres, got {self.min_length_m}")
        if not (isinstance(self.min_points, int) and self.min_points >= 2):
            raise PathError(f"min_points: expected an integer >= 2 (two points make a line), got {self.min_points}")
        if not (np.isfinite(self.straightness_tol_m) and self.straightness_tol_m > 0):
            raise PathError(f"straightness_tol_m: expected a positive distance in metres, "
                            f"got {self.straightness_tol_m}")
        if not (np.isfinite(self.max_step_m) and self.max_step_m > 0):
            raise PathError(f"max_step_m: expected a positive distance in metres, got {self.max_step_m}")


@dataclass(frozen=True, slots=True)
class PathSegment:
    """One straight path, s_j = (phi_j, x_j, y_j, l_j) of paper 002 section 4.1, on the ground plane (world metres).

    `phi_rad` is the direction from the start S to the end, counter-clockwise from the world x axis, in (-pi, pi];
    (`x_m`, `y_m`) is the middle of the path and `length_m` its length.
    """

    phi_rad: float
    x_m: float
    y_m: float
    length_m: float

    def __post_init__(self) -> None:
        for name in ("phi_rad", "x_m", "y_m", "length_m"):
            if not np.isfinite(getattr(self, name)):
                raise PathError(f"PathSegment.{name}: expected a finite number, got {getattr(self, name)}")
        if not self.length_m > 0:
            raise PathError(f"PathSegment.length_m: expected a positive length, got {self.length_m}")

    @property
    def direction_xy(self) -> npt.NDArray[np.float64]:
        """(2,) unit vector from start to end."""
        return np.array([np.cos(self.phi_rad), np.sin(self.phi_rad)])

    @property
    def start_xy_m(self) -> npt.NDArray[np.float64]:
        """(2,) the start S."""
        return np.array([self.x_m, self.y_m]) - 0.5 * self.length_m * self.direction_xy

    @property
    def end_xy_m(self) -> npt.NDArray[np.float64]:
        """(2,) the end."""
        return np.array([self.x_m, self.y_m]) + 0.5 * self.length_m * self.direction_xy


def paths_array(paths: Iterable[PathSegment]) -> npt.NDArray[np.float64]:
    """(M, 4) float64 rows s_j = (phi_rad, x_m, y_m, length_m), the layout observability.py computes on."""
    rows = [(p.phi_rad, p.x_m, p.y_m, p.length_m) for p in paths]
    if not rows:
        raise PathError("paths: expected at least one PathSegment, got none")
    return np.array(rows, dtype=np.float64)


def _checked_track(xy_ground_m: npt.ArrayLike, stamps_s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    xy = np.asarray(xy_ground_m, dtype=np.float64)
    stamps = np.asarray(stamps_s, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise PathError(f"xy_ground_m: expected an (N, 2) array of ground points in metres, got shape {xy.shape}")
    if stamps.shape != (xy.shape[0],):
        raise PathError(f"stamps_s: expected ({xy.shape[0]},) stamps, one per point of xy_ground_m, "
                        f"got shape {stamps.shape}")
    if not np.isfinite(xy).all():
        raise PathError(f"xy_ground_m: expected finite coordinates, got {int((~np.isfinite(xy)).any(axis=1).sum())} "
                        f"rows with NaN or inf")
    if not np.isfinite(stamps).all() or (np.diff(stamps) <= 0).any():
        raise PathError("stamps_s: expected finite, strictly increasing stamps in seconds")
    return xy, stamps


def _fit(xy: np.ndarray) -> tuple[float, float, float, float]:
    """Total-least-squares line through time-ordered points (N >= 2, finite): (phi_rad, x_m, y_m, length_m).

    The length is 0 for a degenerate run (all points equal); callers refuse or drop it by its length."""
    centre = xy.mean(axis=0)
    _, _, vt = np.linalg.svd(xy - centre, full_matrices=False)
    direction = vt[0]
    along = (xy - centre) @ direction
    if along[-1] < along[0]:  # orient from the earliest point (the start S) towards the latest
        direction, along = -direction, -along
    lo, hi = along.min(), along.max()
    mid = centre + 0.5 * (lo + hi) * direction
    return float(np.arctan2(direction[1], direction[0])), float(mid[0]), float(mid[1]), float(hi - lo)


def fit_path(xy_ground_m: npt.ArrayLike, stamps_s: npt.ArrayLike, params: PathParams = PathParams()) -> PathSegment:
    """The least-squares line of one straight run of ground points (N, 2) metres with their (N,) stamps in seconds.

    Refuses (PathError naming the parameter) fewer than `params.min_points` points and a fitted length below
    `params.min_length_m`.
    """
    xy, _ = _checked_track(xy_ground_m, stamps_s)
    if xy.shape[0] < params.min_points:
        raise PathError(f"xy_ground_m: {xy.shape[0]} points; a path needs at least min_points={params.min_points}")
    phi_rad, x_m, y_m, length_m = _fit(xy)
    if length_m < params.min_length_m:
        raise PathError(f"path of length {length_m:.3g} m is shorter than min_length_m={params.min_length_m} m")
    return PathSegment(phi_rad, x_m, y_m, length_m)


def _runs(xy: np.ndarray, tol_m: float) -> list[np.ndarray]:
    """Split time-ordered points into straight runs; a break point ends one run and starts the next.

    Ramer-Douglas-Peucker on indices, written here: cv2.approxPolyDP returns the kept points, not their indices,
    and a track revisits the same coordinates (a person standing, or pacing over pixel-quantised foot points), so
    finding the points again by value cut tracks short (measured: a 220-point pacing track kept its first 11).
    The distance is to the chord as a segment, so a walk that turns back along its own line is cut at the turn.
    """
    keep = {0, len(xy) - 1}
    stack = [(0, len(xy) - 1)]
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        p, q = xy[a], xy[b]
        chord = q - p
        length2 = float(chord @ chord)
        inner = xy[a + 1:b]
        if length2 > 0:
            t = np.clip((inner - p) @ chord / length2, 0.0, 1.0)
            d = np.hypot(*(inner - (p + t[:, None] * chord)).T)
        else:
            d = np.hypot(*(inner - p).T)
        k = int(np.argmax(d))
        if d[k] > tol_m:
            m = a + 1 + k
            keep.add(m)
            stack += [(a, m), (m, b)]
    breaks = sorted(keep)
    return [xy[a:b + 1] for a, b in zip(breaks[:-1], breaks[1:])]


def _track_paths(xy: np.ndarray, params: PathParams) -> list[PathSegment]:
    out = []
    cuts = np.flatnonzero(np.hypot(*np.diff(xy, axis=0).T) > params.max_step_m) + 1
    for piece in np.split(xy, cuts):
        if piece.shape[0] < max(2, params.min_points):
            continue
        for run in _runs(piece, params.straightness_tol_m):
            if run.shape[0] >= params.min_points and (s_j := _fit(run))[3] >= params.min_length_m:
                out.append(PathSegment(*s_j))
    return out


def paths_from_track(xy_ground_m: npt.ArrayLike, stamps_s: npt.ArrayLike,
                     params: PathParams = PathParams()) -> tuple[PathSegment, ...]:
    """The straight paths of one track: (N, 2) ground points in metres with (N,) increasing stamps in seconds.

    Runs with fewer than `min_points` points or shorter than `min_length_m` are dropped; a track left with no path
    is refused (PathError naming the parameters), as are NaN points and non-increasing stamps.
    """
    xy, _ = _checked_track(xy_ground_m, stamps_s)
    if xy.shape[0] < params.min_points:
        raise PathError(f"xy_ground_m: {xy.shape[0]} points; a path needs at least min_points={params.min_points}")
    paths = _track_paths(xy, params)
    if not paths:
        extent = float(np.ptp(xy, axis=0).max())
        raise PathError(f"track spanning {extent:.3g} m has no straight run of at least min_length_m="
                        f"{params.min_length_m} m and min_points={params.min_points}")
    return tuple(paths)


def paths_from_tracks(tracks: Iterable[tuple[npt.ArrayLike, npt.ArrayLike]],
                      params: PathParams = PathParams()) -> tuple[PathSegment, ...]:
    """All paths of several tracks, each given as (xy_ground_m (N, 2), stamps_s (N,)).

    Tracks too short or with too few points give no path and are skipped (a tracker's spurious blobs, section 4.4);
    NaN points or non-increasing stamps are refused. Refuses the lot if no track gives a path.
    """
    paths, count = [], 0
    for xy_ground_m, stamps_s in tracks:
        xy, _ = _checked_track(xy_ground_m, stamps_s)
        count += 1
        if xy.shape[0] >= params.min_points:
            paths.extend(_track_paths(xy, params))
    if not paths:
        raise PathError(f"tracks: none of {count} tracks has a straight run of at least min_length_m="
                        f"{params.min_length_m} m and min_points={params.min_points}")
    return tuple(paths)


def merge_paths(paths: Iterable[PathSegment], *, angle_tol_rad: float = math.radians(10.0),
                offset_tol_m: float = 0.5) -> tuple[PathSegment, ...]:
    """One path per line walked: paths along the same line (directions within `angle_tol_rad` either way, each
    one's middle within `offset_tol_m` of the other's line) whose extents overlap or touch become one, the
    total-least-squares line through their end points weighted by length, spanning their union.

    A person pacing back and forth leaves one run per leg (`paths_from_track`), and eq. 5 weighs every path alike:
    left apart, ten legs of one person would outweigh another person's single walk ten to one. The paper's paths
    are one per person and direction of motion (Figs. 19, 26), so they are merged here. The tolerances (ours) are
    the tracker's ground noise (tens of centimetres) and eq. 3's cosines (cos 10 deg = 0.985). Direction: the
    merged path keeps the direction of its longest member (observability does not depend on it).
    """
    groups: list[list[PathSegment]] = [[p] for p in paths]
    merged = True
    while merged:
        merged = False
        for i in range(len(groups)):
            for j in range(i + 1, len(groups)):
                if _same_line(_merge(groups[i]), _merge(groups[j]), angle_tol_rad, offset_tol_m):
                    groups[i] += groups.pop(j)
                    merged = True
                    break
            if merged:
                break
    return tuple(_merge(g) for g in groups)


def _same_line(a: PathSegment, b: PathSegment, angle_tol_rad: float, offset_tol_m: float) -> bool:
    if abs(math.remainder(a.phi_rad - b.phi_rad, math.pi)) > angle_tol_rad:
        return False
    for p, q in ((a, b), (b, a)):
        (dx, dy), (ex, ey) = p.direction_xy, (q.x_m - p.x_m, q.y_m - p.y_m)
        if abs(dx * ey - dy * ex) > offset_tol_m:
            return False
    along = float(np.dot(a.direction_xy, (b.x_m - a.x_m, b.y_m - a.y_m)))
    return abs(along) <= 0.5 * (a.length_m + b.length_m) + offset_tol_m


def _merge(group: list[PathSegment]) -> PathSegment:
    if len(group) == 1:
        return group[0]
    longest = max(group, key=lambda p: p.length_m)
    ends = np.vstack([np.vstack([p.start_xy_m, p.end_xy_m]) for p in group])
    weights = np.repeat([p.length_m for p in group], 2)
    centre = (weights[:, None] * ends).sum(axis=0) / weights.sum()
    _, _, vt = np.linalg.svd(np.sqrt(weights)[:, None] * (ends - centre), full_matrices=False)
    direction = vt[0] if np.dot(vt[0], longest.direction_xy) >= 0 else -vt[0]
    along = (ends - centre) @ direction
    lo, hi = float(along.min()), float(along.max())
    mid = centre + 0.5 * (lo + hi) * direction
    return PathSegment(float(np.arctan2(direction[1], direction[0])), float(mid[0]), float(mid[1]), hi - lo)

"""Camera placement, paper 002 sections 4.1-4.3 and 5: the cameras' poses that maximise the paths' observability.

One camera maximises V_1 = sum_j G_1j (eq. 4). Several cameras are placed one after another (eq. 5): camera i
maximises V_i = sum_j G_ij prod_{k<i} (1 - G_kj), which pushes it towards the paths the cameras before it see
worst. Each camera is one search over k candidate poses and m paths, so n cameras cost O(k m n) evaluations of
G_ij, against (k m)^n for the joint search over all cameras' poses at once (the paper's figures), which
`place_cameras_joint_2d` implements as the naive reference. The 2-D form searches (X, Y, yaw) at a fixed height,
tilt and focal length (section 4.2); the 3-D form adds height, tilt and focal length, with eq. 3's alpha and beta
or section 5.3's spatial angles and delta (observability.py). Candidate positions are restricted to a feasible
region, polygons on the ground where the camera (a robot, a tripod) can stand (section 4.3: "the algorithm did not
search within walls or furniture").

Decisions:
- The paper shows its objective over a grid of positions and orientations (figs. 21-23, 27) and does not name
  its optimiser; we search that grid exhaustively (vectorised, observability.py) and then refine the best grid
  pose with scipy.optimize.minimize (Nelder-Mead): G is discontinuous at d = d0 and clipped cosines have kinks,
  so a derivative-free method (the adaptive variant, whose step sizes suit several parameters); its starting
  simplex spans one grid step per parameter, and a pose outside the region scores worse than any pose inside.
  The refined pose is kept only if it is better, so the result is never worse than the best grid pose.
- The grid of positions is the lattice at `spacing_m` over the region's bounding box, keeping the points inside
  or on the boundary of some polygon (cv2.pointPolygonTest).
- A first camera that observes nothing anywhere in the region (V_1 = 0: every feasible position is nearer than d0
  to the paths it faces, or faces none) is refused as an infeasible region. A later camera whose every V_i is 0
  (the cameras before it see every path completely, G = 1) is placed by eq. 4 alone, as a first camera would be.
- `evaluations` counts the objective's terms: one per camera, candidate pose and path (G_ij times its weight),
  so the iterative form's count is exactly n k m without refinement; the joint search's is n k^n m.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Generic, TypeVar

import cv2
import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

from rigbench.algorithms.placement.observability import Form3D, _g2d, _g3d, camera_value, coverage_weights, \
    total_objective
from rigbench.algorithms.placement.paths import PathSegment, PlacementError, paths_array
from rigbench.algorithms.types import CameraIntrinsics


class RegionError(PlacementError):
    """A feasible region that is empty, malformed, or from which no path can be observed."""


# -- poses ------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class CameraPose3D:
    """A camera's pose and zoom: position in world metres (z up), heading of the optical axis counter-clockwise from
    the world x axis, tilt of the optical axis above the horizontal (negative looks down), focal length in pixels."""

    x_m: float
    y_m: float
    z_m: float
    yaw_rad: float
    tilt_rad: float
    focal_px: float

    def T_world_camera(self) -> npt.NDArray[np.float64]:
        """(4, 4): the OpenCV camera frame (x right, y down, z along the optical axis, no roll) in the world."""
        forward = np.array([math.cos(self.tilt_rad) * math.cos(self.yaw_rad),
                            math.cos(self.tilt_rad) * math.sin(self.yaw_rad), math.sin(self.tilt_rad)])
        right = np.array([math.sin(self.yaw_rad), -math.cos(self.yaw_rad), 0.0])
        T = np.eye(4)
        T[:3, :3] = np.column_stack([right, np.cross(forward, right), forward])
        T[:3, 3] = (self.x_m, self.y_m, self.z_m)
        return T


@dataclass(frozen=True, slots=True)
class CameraPose2D:
    """A camera's place on the ground (world metres) and the heading of its optical axis, counter-clockwise from
    the world x axis: the 2-D form's variables (section 4.2), height, tilt and focal length being fixed."""

    x_m: float
    y_m: float
    yaw_rad: float

    def lifted(self, *, z_m: float, tilt_rad: float, focal_px: float) -> CameraPose3D:
        """The same pose at the fixed height, tilt and focal length the 2-D form assumes."""
        return CameraPose3D(self.x_m, self.y_m, z_m, self.yaw_rad, tilt_rad, focal_px)


Pose = TypeVar("Pose", CameraPose2D, CameraPose3D)


@dataclass(frozen=True, slots=True, eq=False)
class Placement(Generic[Pose]):
    """Poses of n cameras in placement order, with eq. 5's V_i of each, eq. 6's total V and the G_ij behind them."""

    poses: tuple[Pose, ...]
    values: tuple[float, ...]  # V_i, camera i's weighted observability when it was placed
    objective: float  # V = sum_i V_i
    observability: npt.NDArray[np.float64]  # (n, M) G_ij at the chosen poses
    evaluations: int  # objective terms evaluated: one per camera, candidate pose (or pose tuple) and path

    def __post_init__(self) -> None:
        self.observability.setflags(write=False)


# -- the feasible region -------------------------------------------------------------------------------------------
def _checked_polygons(polygons_xy_m, name: str, *, allow_empty: bool) -> tuple[np.ndarray, ...]:
    polygons = tuple(np.array(p, dtype=np.float64) for p in polygons_xy_m)
    if not polygons and not allow_empty:
        raise RegionError(f"region.{name}: expected at least one polygon, got none (an empty region)")
    for index, polygon in enumerate(polygons):
        where = f"region.{name}[{index}]"
        if polygon.ndim != 2 or polygon.shape[1] != 2 or polygon.shape[0] < 3:
            raise RegionError(f"{where}: expected an (N >= 3, 2) array of vertices in metres, got shape "
                              f"{polygon.shape}")
        if not np.isfinite(polygon).all():
            raise RegionError(f"{where}: expected finite vertices, got NaN or inf")
        if cv2.contourArea(polygon.astype(np.float32)) <= 0.0:
            raise RegionError(f"{where}: the polygon has no area (collinear or repeated vertices)")
        polygon.setflags(write=False)
    return polygons


def _inside_any(polygons: tuple[np.ndarray, ...], points: np.ndarray, *, boundary: bool) -> np.ndarray:
    inside = np.zeros(len(points), dtype=bool)
    for polygon in polygons:
        contour = polygon.astype(np.float32)
        side = np.array([cv2.pointPolygonTest(contour, (float(x), float(y)), False) for x, y in points])
        inside |= side >= 0 if boundary else side > 0
    return inside


@dataclass(frozen=True, slots=True, eq=False)
class FeasibleRegion:
    """Where a camera may stand: the union of simple polygons, each an (N >= 3, 2) array of ground points in world
    metres (either winding), less the `excluded_xy_m` polygons (furniture, trees: section 4.3's "did not search
    within walls or furniture"), whose boundaries stay feasible."""

    polygons_xy_m: tuple[npt.NDArray[np.float64], ...]
    excluded_xy_m: tuple[npt.NDArray[np.float64], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "polygons_xy_m", _checked_polygons(self.polygons_xy_m, "polygons_xy_m",
                                                                    allow_empty=False))
        object.__setattr__(self, "excluded_xy_m", _checked_polygons(self.excluded_xy_m, "excluded_xy_m",
                                                                    allow_empty=True))

    @classmethod
    def box(cls, x_min_m: float, y_min_m: float, x_max_m: float, y_max_m: float) -> FeasibleRegion:
        """An axis-aligned rectangle."""
        return cls((np.array([[x_min_m, y_min_m], [x_max_m, y_min_m], [x_max_m, y_max_m], [x_min_m, y_max_m]]),))

    def within(self, convex_xy_m: npt.ArrayLike) -> FeasibleRegion:
        """The region's part inside a convex polygon (a camera's view of the ground, where a robot can be seen):
        each polygon clipped by Sutherland-Hodgman, written here since it is a dozen lines; parts left without area
        are dropped, and a region left empty is refused."""
        clip = np.asarray(convex_xy_m, np.float64).reshape(-1, 2)
        if len(clip) < 3 or not np.isfinite(clip).all():
            raise RegionError("region.within: expected a convex polygon of at least three finite vertices")
        if cv2.contourArea(clip.astype(np.float32), oriented=True) < 0:
            clip = clip[::-1]  # counter-clockwise, so that inside is to the left of each edge
        kept = []
        for polygon in self.polygons_xy_m:
            out = [tuple(p) for p in polygon]
            for a, b in zip(clip, np.roll(clip, -1, axis=0)):
                edge = b - a

                def inside(p: tuple[float, float]) -> bool:
                    return edge[0] * (p[1] - a[1]) - edge[1] * (p[0] - a[0]) >= 0.0

                def cross(p: tuple[float, float], q: tuple[float, float]) -> tuple[float, float]:
                    d = np.subtract(q, p)
                    t = (edge[0] * (a[1] - p[1]) - edge[1] * (a[0] - p[0])) / (edge[0] * d[1] - edge[1] * d[0])
                    return (p[0] + t * d[0], p[1] + t * d[1])

                points, out = out, []
                for i, q in enumerate(points):
                    p = points[i - 1]
                    if inside(q):
                        if not inside(p):
                            out.append(cross(p, q))
                        out.append(q)
                    elif inside(p):
                        out.append(cross(p, q))
                if not out:
                    break
            if len(out) >= 3 and cv2.contourArea(np.array(out, np.float32)) > 1e-6:
                kept.append(np.array(out))
        if not kept:
            raise RegionError("region: no part of it lies within the view it is clipped to (the overhead camera "
                              "would not see a mount there)")
        return FeasibleRegion(tuple(kept), self.excluded_xy_m)

    @property
    def bounds_m(self) -> tuple[float, float, float, float]:
        """(x_min, y_min, x_max, y_max) over all polygons."""
        points = np.vstack(self.polygons_xy_m)
        return (*points.min(axis=0).tolist(), *points.max(axis=0).tolist())

    def contains(self, xy_m: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """(K,) whether each of the (K, 2) points lies inside or on the boundary of some polygon and strictly inside
        no excluded one."""
        points = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
        inside = _inside_any(self.polygons_xy_m, points, boundary=True)
        if self.excluded_xy_m and inside.any():
            inside[inside] &= ~_inside_any(self.excluded_xy_m, points[inside], boundary=False)
        return inside

    def grid(self, spacing_m: float) -> npt.NDArray[np.float64]:
        """(P, 2) the lattice points at `spacing_m` over the bounding box that lie in the region."""
        x0, y0, x1, y1 = self.bounds_m
        xs = x0 + spacing_m * np.arange(int(math.floor((x1 - x0) / spacing_m + 1e-9)) + 1)
        ys = y0 + spacing_m * np.arange(int(math.floor((y1 - y0) / spacing_m + 1e-9)) + 1)
        lattice = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
        points = lattice[self.contains(lattice)]
        if len(points) == 0:
            raise RegionError(f"region: no candidate position at spacing_m={spacing_m} lies inside the region "
                              f"(bounds {self.bounds_m}); use a finer spacing_m or a larger region")
        return points


# -- search settings -----------------------------------------------------------------------------------------------
def _check_grid(spacing_m: float, yaw_steps: int, refine_max_evals: int) -> None:
    if not (math.isfinite(spacing_m) and spacing_m > 0):
        raise PlacementError(f"spacing_m: expected a positive grid step in metres, got {spacing_m}")
    if not (isinstance(yaw_steps, int) and yaw_steps >= 1):
        raise PlacementError(f"yaw_steps: expected an integer >= 1, got {yaw_steps}")
    if not (isinstance(refine_max_evals, int) and refine_max_evals >= 1):
        raise PlacementError(f"refine_max_evals: expected an integer >= 1, got {refine_max_evals}")


@dataclass(frozen=True, slots=True)
class Search2D:
    """The 2-D search: a grid of positions and headings, then a local refinement."""

    # 0.25 m (our choice): well below the d0 of the shortest path (2 m at f / w = 1 gives d0 = 2 m), so the grid
    # lands inside every ring d >= d0 where G is non-zero; the refinement takes the pose the rest of the way.
    spacing_m: float = 0.25
    # 72 headings, 5 degrees apart: the nearest is within 2.5 degrees of any direction (cos phi >= 0.999).
    yaw_steps: int = 72
    refine: bool = True
    # 1,000 evaluations (our choice): the optimum of one path lies on the cliff d = d0 of eq. 3, along which the
    # simplex crawls; measured on one path from a 0.5 m grid, Nelder-Mead gets within 7e-3 of G = 1 after 300
    # evaluations, 3e-7 after 600 and 1e-11 after 1,000.
    refine_max_evals: int = 1000

    def __post_init__(self) -> None:
        _check_grid(self.spacing_m, self.yaw_steps, self.refine_max_evals)


# Paper 002 section 5.4: the tripods' tilt ranged over 0 to 1.57 rad (downwards), here 0 down to -pi/2 in 7.5 degree
# steps (the nearest is within 3.75 degrees: cos alpha >= 0.998).
DEFAULT_TILTS_RAD: tuple[float, ...] = tuple(float(t) for t in np.linspace(-np.pi / 2, 0.0, 13))
# Paper 002 section 5.4: "The tripods provided for the experiment had a Z variation of 1.4 to 1.6 m."
DEFAULT_HEIGHTS_M: tuple[float, ...] = (1.4, 1.5, 1.6)


@dataclass(frozen=True, slots=True)
class Search3D:
    """The 3-D search (section 5): positions, headings, heights, tilts and focal lengths, then a refinement within
    the ranges the candidate values span. One value for a parameter fixes it (a fixed lens: one focal length)."""

    focal_px: tuple[float, ...]  # the lens's settings in pixels; no default: it is the camera's
    z_m: tuple[float, ...] = DEFAULT_HEIGHTS_M
    tilt_rad: tuple[float, ...] = DEFAULT_TILTS_RAD  # positive up
    form: Form3D = Form3D.SPATIAL
    delta_rad: float = 0.0  # section 5.3: 0 gives the side view the 2-D form was built for
    path_height_m: float = 1.0  # section 5.4: paths at Z = 1 m, about half a person's height
    # 0.5 m and 36 headings (10 degrees; our choice): the 3-D grid has heights x tilts x focal lengths more poses
    # per position, so it is coarser than the 2-D one (section 5.5 names its cost); the refinement recovers it.
    spacing_m: float = 0.5
    yaw_steps: int = 36
    refine: bool = True
    # 5,000 evaluations (our choice): with up to 6 free parameters the crawl along d = d0 is longer; measured on one
    # path from a 0.5 m grid, 2,000 evaluations left G between 5e-8 and 7e-3 short of 1 depending on the tilt grid,
    # and the search stops by itself (xatol, fatol) after 1,500 to 3,000.
    refine_max_evals: int = 5000

    def __post_init__(self) -> None:
        _check_grid(self.spacing_m, self.yaw_steps, self.refine_max_evals)
        for name in ("focal_px", "z_m", "tilt_rad"):
            values = np.asarray(getattr(self, name), dtype=np.float64)
            if values.ndim != 1 or len(values) == 0 or not np.isfinite(values).all():
                raise PlacementError(f"{name}: expected a non-empty tuple of finite candidate values, "
                                     f"got {getattr(self, name)!r}")
        if min(self.focal_px) <= 0:
            raise PlacementError(f"focal_px: expected positive focal lengths in pixels, got {self.focal_px}")
        if not all(-np.pi / 2 <= t <= np.pi / 2 for t in self.tilt_rad):
            raise PlacementError(f"tilt_rad: expected tilts in [-pi/2, pi/2], got {self.tilt_rad}")
        if not (math.isfinite(self.delta_rad) and 0.0 <= self.delta_rad <= np.pi / 2):
            raise PlacementError(f"delta_rad: expected an angle in [0, pi/2], got {self.delta_rad}")
        if not math.isfinite(self.path_height_m):
            raise PlacementError(f"path_height_m: expected a finite height in metres, got {self.path_height_m}")
        if self.form not in tuple(Form3D):
            raise PlacementError(f"form: expected one of {[f.value for f in Form3D]}, got {self.form!r}")
        object.__setattr__(self, "form", Form3D(self.form))


# -- the search engine ---------------------------------------------------------------------------------------------
# Elements of one G block (positions x orientations x paths): 2^20 float64 = 8 MiB per temporary, which keeps the
# grid search's memory at tens of MiB whatever the grid (our choice).
_BLOCK_ELEMENTS = 1 << 20


@dataclass(frozen=True, slots=True)
class _Space:
    """A candidate grid: positions, then one axis of values per further parameter, and a kernel G(params...)."""

    positions_xy_m: np.ndarray  # (P, 2)
    axes: tuple[np.ndarray, ...]  # values of the parameters after x, y, in kernel order
    steps: tuple[float, ...]  # a grid step per parameter (x, y, *axes), for the refinement's simplex
    periodic: tuple[bool, ...]  # per parameter after x, y: wraps at 2 pi (yaw)
    kernel: Callable[..., np.ndarray] = field(repr=False)  # (x, y, *params) broadcast -> G (..., M)


def _grid_best(space: _Space, weights: np.ndarray, n_paths: int) -> tuple[float, np.ndarray, np.ndarray, int]:
    """Best grid candidate for the weights: (V_i, its parameters (x, y, *params), its G row (M,), evaluations)."""
    shape = tuple(len(a) for a in space.axes)
    per_position = math.prod(shape) * n_paths
    chunk = max(1, _BLOCK_ELEMENTS // per_position)
    ones = (1,) * len(shape)
    axes = [a.reshape((1,) + tuple(len(a) if j == k else 1 for j in range(len(shape))))
            for k, a in enumerate(space.axes)]
    best_value, best_params, best_row, evaluations = -1.0, np.empty(0), np.empty(0), 0
    for start in range(0, len(space.positions_xy_m), chunk):
        block = space.positions_xy_m[start:start + chunk]
        x, y = (block[:, c].reshape((-1,) + ones) for c in (0, 1))
        g = space.kernel(x, y, *axes)  # (chunk, *shape, M)
        g = np.broadcast_to(g, (len(block), *shape, n_paths)).reshape(-1, n_paths)
        evaluations += g.size
        values = camera_value(g, weights)
        flat = int(np.argmax(values))
        if values[flat] > best_value:
            position, rest = divmod(flat, math.prod(shape))
            index = np.unravel_index(rest, shape) if shape else ()
            best_value = float(values[flat])
            best_params = np.array([*block[position], *(a[i] for a, i in zip(space.axes, index))])
            best_row = g[flat].copy()
    return best_value, best_params, best_row, evaluations


def _refine(space: _Space, region: FeasibleRegion, weights: np.ndarray, params: np.ndarray, value: float,
            row: np.ndarray, max_evals: int) -> tuple[float, np.ndarray, np.ndarray, int]:
    """Nelder-Mead from the grid's best; parameters whose axis holds one value stay fixed."""
    free = [0, 1] + [2 + k for k, a in enumerate(space.axes) if len(a) > 1]
    x0, y0, x1, y1 = region.bounds_m
    # x, y within the region's box (the polygons themselves by the penalty below); yaw free; the others within the
    # range their candidate values span.
    all_bounds = [(x0, x1), (y0, y1)] + [(None, None) if periodic else (float(a.min()), float(a.max()))
                                         for a, periodic in zip(space.axes, space.periodic)]
    bounds = [all_bounds[i] for i in free]
    n_paths = len(weights)
    calls = 0

    def full(v: np.ndarray) -> np.ndarray:
        p = params.copy()
        p[free] = v
        return p

    def negative_value(v: np.ndarray) -> float:
        nonlocal calls
        p = full(v)
        if not region.contains(p[:2])[0]:
            return 1.0  # worse than any feasible pose (V_i >= 0)
        calls += 1
        return -float(camera_value(space.kernel(*p), weights))

    simplex = [params[free]]
    for j, i in enumerate(free):
        step = np.zeros(len(free))
        hi = bounds[j][1]
        step[j] = -space.steps[i] if hi is not None and params[i] + space.steps[i] > hi else space.steps[i]
        simplex.append(params[free] + step)
    result = minimize(negative_value, params[free], method="Nelder-Mead", bounds=bounds,
                      options={"initial_simplex": np.array(simplex), "maxfev": max_evals, "xatol": 1e-6,
                               "fatol": 1e-12, "adaptive": True})
    evaluations = calls * n_paths
    if -result.fun > value:
        p = full(result.x)
        for k, periodic in enumerate(space.periodic):
            if periodic:
                p[2 + k] = math.remainder(p[2 + k], 2 * math.pi)
        row = np.asarray(space.kernel(*p), dtype=np.float64).reshape(n_paths)
        return float(row @ weights), p, row, evaluations + n_paths
    return value, params, row, evaluations


def _place(space: _Space, region: FeasibleRegion, n_cameras: int, n_paths: int, refine: bool,
           refine_max_evals: int) -> tuple[list[np.ndarray], list[float], np.ndarray, int]:
    """Eq. 5 camera after camera: (parameters per camera, V_i per camera, G (n, M), evaluations)."""
    params_out, values, rows, evaluations = [], [], [], 0
    for i in range(n_cameras):
        weights = coverage_weights(np.array(rows), n_paths)
        value, params, row, count = _grid_best(space, weights, n_paths)
        evaluations += count
        search_weights = weights
        if value <= 0.0:
            if i == 0:
                raise RegionError("region: no feasible position observes any path (V_1 = 0 everywhere): each is "
                                  "nearer than d0 = l f / w to the paths it faces, or faces none; widen the region "
                                  "or shorten the focal length")
            search_weights = np.ones(n_paths)  # every path fully seen already: place this camera by eq. 4
            value, params, row, count = _grid_best(space, search_weights, n_paths)
            evaluations += count
        if refine:
            value, params, row, count = _refine(space, region, search_weights, params, value, row, refine_max_evals)
            evaluations += count
        params_out.append(params)
        values.append(float(row @ weights))  # eq. 5's V_i, also where the search fell back to eq. 4
        rows.append(row)
    return params_out, values, np.array(rows), evaluations


def _check_common(paths: Sequence[PathSegment], n_cameras: int, intrinsics: CameraIntrinsics) -> np.ndarray:
    if not (isinstance(n_cameras, int) and n_cameras >= 1):
        raise PlacementError(f"n_cameras: expected an integer >= 1, got {n_cameras!r}")
    if not (intrinsics.width_px > 0 and intrinsics.fx_px > 0):
        raise PlacementError(f"intrinsics: expected positive width_px and fx_px, got {intrinsics}")
    return paths_array(paths)


def _yaws(steps: int) -> np.ndarray:
    return -np.pi + (2 * np.pi / steps) * np.arange(steps)


def _space_2d(region: FeasibleRegion, s: np.ndarray, focal_over_width: float, spacing_m: float,
              yaw_steps: int) -> _Space:
    return _Space(region.grid(spacing_m), (_yaws(yaw_steps),), (spacing_m, spacing_m, 2 * np.pi / yaw_steps),
                  (True,), lambda x, y, yaw: _g2d(x, y, yaw, s, focal_over_width))


def _space_3d(region: FeasibleRegion, s: np.ndarray, width_px: float, search: Search3D) -> _Space:
    def kernel(x, y, z, yaw, tilt, focal):
        return _g3d(x, y, z, yaw, tilt, focal, s, width_px=width_px, path_height_m=search.path_height_m,
                    delta_rad=search.delta_rad, form=search.form)

    axes = tuple(np.asarray(v, dtype=np.float64) for v in (search.z_m, _yaws(search.yaw_steps), search.tilt_rad,
                                                           search.focal_px))
    steps = [search.spacing_m, search.spacing_m]
    for a in axes:
        steps.append(float(np.median(np.diff(np.sort(a)))) if len(a) > 1 else 0.0)
    return _Space(region.grid(search.spacing_m), axes, tuple(steps), (False, True, False, False), kernel)


def objective_map(paths: Sequence[PathSegment], region: FeasibleRegion, intrinsics: CameraIntrinsics,
                  search: Search2D | Search3D, weights: npt.ArrayLike | None = None
                  ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The objective over the region, as the paper plots it (Figs. 21, 27): at each grid position of the search,
    the best V_i = sum_j G_ij w_j over the other parameters (heading; and height, tilt, focal length in 3-D).
    `weights` are eq. 5's (the cameras placed before; None: eq. 4's ones). Returns the (P, 2) positions and (P,)
    values."""
    s = _check_common(paths, 1, intrinsics)
    if isinstance(search, Search2D):
        space = _space_2d(region, s, intrinsics.fx_px / intrinsics.width_px, search.spacing_m, search.yaw_steps)
    else:
        space = _space_3d(region, s, float(intrinsics.width_px), search)
    w = np.ones(len(s)) if weights is None else np.asarray(weights, np.float64)
    shape = tuple(len(a) for a in space.axes)
    ones = (1,) * len(shape)
    axes = [a.reshape((1,) + tuple(len(a) if j == k else 1 for j in range(len(shape))))
            for k, a in enumerate(space.axes)]
    values = []
    chunk = max(1, _BLOCK_ELEMENTS // (math.prod(shape) * len(s)))
    for start in range(0, len(space.positions_xy_m), chunk):
        block = space.positions_xy_m[start:start + chunk]
        x, y = (block[:, c].reshape((-1,) + ones) for c in (0, 1))
        g = np.broadcast_to(space.kernel(x, y, *axes), (len(block), *shape, len(s))).reshape(len(block), -1, len(s))
        values.append(camera_value(g, w).max(axis=1))
    return space.positions_xy_m, np.concatenate(values)


def place_cameras_2d(paths: Sequence[PathSegment], n_cameras: int, region: FeasibleRegion,
                     intrinsics: CameraIntrinsics, search: Search2D = Search2D()) -> Placement[CameraPose2D]:
    """Section 4: n cameras of the given lens in (X, Y, yaw) inside `region`, one after another by eq. 5."""
    s = _check_common(paths, n_cameras, intrinsics)
    space = _space_2d(region, s, intrinsics.fx_px / intrinsics.width_px, search.spacing_m, search.yaw_steps)
    params, values, g, evaluations = _place(space, region, n_cameras, len(s), search.refine, search.refine_max_evals)
    poses = tuple(CameraPose2D(float(p[0]), float(p[1]), float(p[2])) for p in params)
    return Placement(poses, tuple(values), total_objective(g), g, evaluations)


def place_cameras_3d(paths: Sequence[PathSegment], n_cameras: int, region: FeasibleRegion,
                     intrinsics: CameraIntrinsics, search: Search3D) -> Placement[CameraPose3D]:
    """Section 5: n cameras in (X, Y, Z, yaw, tilt, f) inside `region`, one after another by eq. 5.

    `intrinsics` gives the image width (w of eq. 2); the focal lengths searched are `search.focal_px`.
    """
    s = _check_common(paths, n_cameras, intrinsics)
    space = _space_3d(region, s, float(intrinsics.width_px), search)
    params, values, g, evaluations = _place(space, region, n_cameras, len(s), search.refine, search.refine_max_evals)
    poses = tuple(CameraPose3D(*(float(v) for v in p)) for p in params)
    return Placement(poses, tuple(values), total_objective(g), g, evaluations)


def place_cameras_joint_2d(paths: Sequence[PathSegment], n_cameras: int, region: FeasibleRegion,
                           intrinsics: CameraIntrinsics, *, spacing_m: float,
                           yaw_steps: int) -> Placement[CameraPose2D]:
    """The naive way (section 4.1): every tuple of n grid poses at once, maximising V (eq. 6), no refinement.

    The exact optimum over the grid, at a cost growing as k^n: for small sizes and as the reference the iterative
    form is measured against.
    """
    _check_grid(spacing_m, yaw_steps, 1)
    s = _check_common(paths, n_cameras, intrinsics)
    space = _space_2d(region, s, intrinsics.fx_px / intrinsics.width_px, spacing_m, yaw_steps)
    yaws = space.axes[0]
    positions = space.positions_xy_m
    g = space.kernel(positions[:, :1], positions[:, 1:], yaws[None, :]).reshape(-1, len(s))  # (k, M)
    k = len(g)
    miss = 1.0 - g
    best_value, best_tuple = -1.0, ()
    # The last camera is vectorised over all k candidates; the others are enumerated: k^(n-1) prefixes.
    for prefix in itertools.product(range(k), repeat=n_cameras - 1):
        unseen = np.prod(miss[list(prefix)], axis=0) if prefix else np.ones(len(s))
        totals = (1.0 - unseen * miss).sum(axis=1)  # eq. 6 as sum_j (1 - prod_i (1 - G_ij))
        last = int(np.argmax(totals))
        if totals[last] > best_value:
            best_value, best_tuple = float(totals[last]), (*prefix, last)
    rows = g[list(best_tuple)]
    poses = tuple(CameraPose2D(float(positions[c // len(yaws), 0]), float(positions[c // len(yaws), 1]),
                               float(yaws[c % len(yaws)])) for c in best_tuple)
    values = tuple(float(rows[i] @ coverage_weights(rows[:i], len(s))) for i in range(n_cameras))
    return Placement(poses, values, total_objective(rows), rows, n_cameras * k ** n_cameras * len(s))


# -- what a camera at a pose will show -----------------------------------------------------------------------------
_NEAR_M = 0.01  # points nearer than 1 cm in front of the lens are not imaged (our choice; any small positive value)


def pixels_on_target(pose: CameraPose3D, intrinsics: CameraIntrinsics, path: PathSegment, *,
                     height_m: float = 1.0) -> float:
    """The length in pixels of the part of `path`, raised to `height_m`, that falls inside the image.

    The camera is the pinhole of `intrinsics` (image size, principal point) zoomed to `pose.focal_px` (fx; fy
    keeps the intrinsics' fy / fx). The segment is clipped to the view frustum, so a path partly out of view
    counts only its visible part and one behind the camera counts 0. The default height is section 5.4's 1 m.
    """
    if not math.isfinite(height_m):
        raise PlacementError(f"height_m: expected a finite height in metres, got {height_m}")
    if not (pose.focal_px > 0 and intrinsics.fx_px > 0):
        raise PlacementError(f"focal_px: expected positive focal lengths, got {pose.focal_px} and {intrinsics.fx_px}")
    fx = pose.focal_px
    fy = pose.focal_px * intrinsics.fy_px / intrinsics.fx_px
    T_camera_world = np.linalg.inv(pose.T_world_camera())
    ends = np.array([[*path.start_xy_m, height_m, 1.0], [*path.end_xy_m, height_m, 1.0]]) @ T_camera_world.T
    a, b = ends[0, :3], ends[1, :3] - ends[0, :3]  # X(t) = a + t b, t in [0, 1], camera frame
    # Each bound of the frustum is linear in X: c . X >= 0 (or Z >= near), so linear in t (Liang-Barsky).
    W, H, cx, cy = intrinsics.width_px, intrinsics.height_px, intrinsics.cx_px, intrinsics.cy_px
    planes = np.array([[fx, 0.0, cx], [-fx, 0.0, W - cx], [0.0, fy, cy], [0.0, -fy, H - cy], [0.0, 0.0, 1.0]])
    offsets = np.array([0.0, 0.0, 0.0, 0.0, -_NEAR_M])
    t0, t1 = 0.0, 1.0
    for c, off in zip(planes, offsets):
        start, slope = float(c @ a + off), float(c @ b)
        if abs(slope) < 1e-15:
            if start < 0:
                return 0.0
        elif slope > 0:
            t0 = max(t0, -start / slope)
        else:
            t1 = min(t1, -start / slope)
    if t1 <= t0:
        return 0.0
    visible = np.array([a + t0 * b, a + t1 * b])
    pixels = np.column_stack([fx * visible[:, 0] / visible[:, 2] + cx, fy * visible[:, 1] / visible[:, 2] + cy])
    return float(np.linalg.norm(pixels[1] - pixels[0]))

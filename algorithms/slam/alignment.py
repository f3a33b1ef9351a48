"""The relative pose at a loop closure (paper 004 section III-C).

Same-direction passes: "aligning the contours of their respective local free space maps M_t and M_p ...
minimising the distance between points in those contours" (eq. 1). The contour of a local map is its obstacle
boundary: the cells with llr < 0 (obstacle more likely) that touch, 4-connected, a cell with llr > 0 (free more
likely); unseen cells (NaN) are neither. The two point sets, in the base frames of their keyframes, are aligned by
point-to-point ICP (Open3D's registration_icp, on points with z = 0): the transform maps current points into the
previous keyframe's frame, so it is the pose of the current keyframe in the frame of the previous one, the loop
edge of the pose graph.

Opposite passes: "calculating the mean horizontal optical flow between the corresponding images": pyramidal
Lucas-Kanade (cv2.calcOpticalFlowPyrLK) on Shi-Tomasi corners of the previous keyframe's camera that looked the way
the current camera looks now (its back camera, for the current front one). A camera that yaws by dtheta
(counter-clockwise seen from above, the robot's positive turn) sees the scene move right, towards +u, by about
fx tan(dtheta) pixels, so dtheta = atan(mean_dx / fx), positive when the scene moved right from the previous image
to the current one.

Decisions (the paper is silent on them):
- ICP starts from the identity unless told otherwise: the appearance match says the two keyframes are at the same
  place, while the odometry between them has drifted by the very error the closure is to correct.
- Coarse-to-fine: a first ICP with a 30 cm correspondence gate (twice the default keyframe spacing: how far the
  matched keyframes of two passes can lie apart), then one with a 5 cm gate (5 cells of the 1 cm grid) from its
  result, whose fitness and RMSE are reported.
- Refusals (converged False): fewer than 50 boundary points in either map (half a metre of contour at 1 cm), a fine
  fitness under 0.5 (under half of the current contour finds the previous one within the fine gate: too little
  overlap to trust), a transform that leaves the floor plane, or a contour whose normals all point one way (a single
  straight wall, or a corridor's two: the slide along it is unobservable and ICP would return the initial guess as
  if measured). The last test is the smaller eigenvalue of the mean n n^T of the contour's unit normals (the
  translation information of point-to-line residuals per point), which lies in [0, 0.5]; the default minimum, 0.05,
  asks that about a tenth of the contour face across the dominant direction.
- Flow tracks pass a forward-backward check (1 px), the usual guard against LK's silent failures; the mean is then
  taken as the paper says.

numpy, OpenCV and Open3D; no simulator, no ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt
import open3d as o3d

from rigbench.algorithms.slam.types import LocalMap, SlamInputError
from rigbench.algorithms.types import Pose2D

_IDENTITY = Pose2D(0.0, 0.0, 0.0)


@dataclass(frozen=True, slots=True)
class AlignmentParams:
    """ICP gates and refusal thresholds (see the module docstring for each default)."""

    coarse_gate_m: float = 0.30
    fine_gate_m: float = 0.05
    max_iterations: int = 50  # per stage; Open3D stops earlier once fitness and RMSE change by < 1e-6
    min_points: int = 50
    min_fitness: float = 0.5
    min_normal_spread: float = 0.05

    def __post_init__(self) -> None:
        if not 0 < self.fine_gate_m <= self.coarse_gate_m:
            raise SlamInputError(f"ICP gates must satisfy 0 < fine <= coarse, got {self.fine_gate_m}, "
                                 f"{self.coarse_gate_m}")
        if self.max_iterations < 1 or self.min_points < 3 or not 0 <= self.min_fitness <= 1:
            raise SlamInputError(f"need max_iterations >= 1, min_points >= 3, min_fitness in [0, 1], got {self}")


@dataclass(frozen=True, slots=True)
class Alignment:
    """The pose of the current keyframe in the frame of the previous one, from aligned contours.

    rmse_m: RMS distance of the matched contour points after the fine stage; fitness: the share of current contour
    points matched within the fine gate; converged False means refused (`reason` says why; `relative` is then the
    initial guess).
    """

    relative: Pose2D
    rmse_m: float
    fitness: float
    converged: bool
    reason: str = ""

    @property
    def fitness_refused(self) -> bool:
        """Refused after ICP ran (too little of the contours agree): evidence that the two maps show different
        places, unlike a refusal before ICP (too few points, a slide unobservable), which measures nothing."""
        return not self.converged and math.isfinite(self.rmse_m)


@dataclass(frozen=True, slots=True)
class FlowParams:
    """Corners and LK settings for the mean horizontal flow (OpenCV's usual values, chosen)."""

    max_corners: int = 300
    quality_level: float = 0.01
    min_distance_px: int = 5
    window_px: int = 21
    pyramid_levels: int = 3  # with a 21 px window: shifts up to ~80 px, a 40 deg turn at QVGA fx ~ 190 px
    forward_backward_px: float = 1.0
    min_tracks: int = 20

    def __post_init__(self) -> None:
        if self.max_corners < self.min_tracks or self.min_tracks < 1 or self.window_px < 3:
            raise SlamInputError(f"need max_corners >= min_tracks >= 1 and window_px >= 3, got {self}")


@dataclass(frozen=True, slots=True)
class FlowHeading:
    """Relative yaw of two horizontal cameras from their mean horizontal flow.

    dtheta_rad = atan(mean_dx_px / fx_px): the current camera's yaw relative to the previous one, counter-clockwise
    seen from above (positive when the scene moved towards +u). ok False: fewer than `min_tracks` tracks survived
    (dtheta_rad is then 0).
    """

    dtheta_rad: float
    mean_dx_px: float
    tracks: int
    ok: bool


def boundary_points(local_map: LocalMap) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The obstacle contour of a local map and its normals.

    Returns:
      points_base_m: (N, 2) x, y of the centres of obstacle cells (llr < 0) 4-adjacent to a free cell (llr > 0),
        in the map's base frame.
      normals_base: (N, 2) unit normals there, pointing from the obstacle towards the free side (the gradient of a
        smoothed free mask); rows where the gradient vanishes are (0, 0).
    """
    llr = np.asarray(local_map.llr)
    with np.errstate(invalid="ignore"):  # NaN (unseen) compares False: neither free nor obstacle
        free = (llr > 0).astype(np.uint8)
        obstacle = llr < 0
    cross = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
    contour = obstacle & (cv2.dilate(free, cross) > 0)
    rows, cols = np.nonzero(contour)
    g = local_map.geometry
    points = np.column_stack([g.origin_xy_m[0] + (cols + 0.5) * g.resolution_m,
                              g.origin_xy_m[1] + (rows + 0.5) * g.resolution_m])
    smooth = cv2.GaussianBlur(free.astype(np.float32), (7, 7), 0)  # normals over ~3 cells, not one cell's step
    gx = cv2.Sobel(smooth, cv2.CV_32F, 1, 0, ksize=3)[rows, cols]  # d/dcol = d/dx (columns run along x)
    gy = cv2.Sobel(smooth, cv2.CV_32F, 0, 1, ksize=3)[rows, cols]  # d/drow = d/dy (rows run along y)
    normals = np.column_stack([gx, gy]).astype(np.float64)
    norm = np.linalg.norm(normals, axis=1, keepdims=True)
    np.divide(normals, norm, out=normals, where=norm > 0)
    return points, normals


def normal_spread(normals: npt.NDArray[np.float64]) -> float:
    """The smaller eigenvalue of mean(n n^T) over the unit normals of (N, 2) (zero rows, where the gradient
    vanished, left out): 0 when they are all (anti)parallel, 0.5 when they cover both directions evenly."""
    unit = normals[np.any(normals != 0, axis=1)]
    if len(unit) == 0:
        return 0.0
    return float(np.linalg.eigvalsh(unit.T @ unit / len(unit))[0])


def _cloud(points_m: npt.NDArray[np.float64]) -> o3d.geometry.PointCloud:
    xyz = np.column_stack([points_m, np.zeros(len(points_m))])
    return o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz))


def align_local_maps(current: LocalMap, previous: LocalMap, params: AlignmentParams = AlignmentParams(),
                     initial: Pose2D = _IDENTITY) -> Alignment:
    """Align the contour of `current` onto that of `previous` (eq. 1): the pose of the current keyframe in the frame
    of the previous one, or a refusal.

    Args:
      current: the local map M_t of the revisiting keyframe (its base frame).
      previous: the local map M_p of the revisited keyframe.
      params: gates and refusal thresholds.
      initial: the guess of the current keyframe's pose in the previous one's frame (the identity: same place).
    """
    points_cur, normals_cur = boundary_points(current)
    points_prev, _ = boundary_points(previous)
    fewest = min(len(points_cur), len(points_prev))
    if fewest < params.min_points:
        return Alignment(initial, math.nan, 0.0, False,
                         f"{fewest} contour points, fewer than {params.min_points}")
    spread = normal_spread(normals_cur)
    if spread < params.min_normal_spread:
        return Alignment(initial, math.nan, 0.0, False,
                         f"contour normals spread {spread:.3f} < {params.min_normal_spread}: slide unobservable")
    source, target = _cloud(points_cur), _cloud(points_prev)
    estimation = o3d.pipelines.registration.TransformationEstimationPointToPoint()
    criteria = o3d.pipelines.registration.ICPConvergenceCriteria(relative_fitness=1e-6, relative_rmse=1e-6,
                                                                 max_iteration=params.max_iterations)
    T_prev_cur = initial.as_matrix()
    for gate_m in (params.coarse_gate_m, params.fine_gate_m):
        result = o3d.pipelines.registration.registration_icp(source, target, gate_m, T_prev_cur, estimation, criteria)
        T_prev_cur = np.asarray(result.transformation)
    # Point-to-point ICP on z = 0 points is a 3-D Umeyama fit: its best rotation keeps the plane unless the 2-D fit
    # wants a reflection (which it turns into a flip about an in-plane axis). Refuse anything off the plane.
    if T_prev_cur[2, 2] < 1.0 - 1e-6 or abs(T_prev_cur[2, 3]) > 1e-6:
        return Alignment(initial, math.nan, 0.0, False, "ICP left the floor plane")
    relative = Pose2D(float(T_prev_cur[0, 3]), float(T_prev_cur[1, 3]),
                      math.atan2(T_prev_cur[1, 0], T_prev_cur[0, 0]))
    fitness, rmse = float(result.fitness), float(result.inlier_rmse)
    if fitness < params.min_fitness:
        return Alignment(relative, rmse, fitness, False, f"fitness {fitness:.2f} < {params.min_fitness}")
    return Alignment(relative, rmse, fitness, True)


def _grey(image: npt.ArrayLike, what: str) -> npt.NDArray[np.uint8]:
    image = np.asarray(image)
    if image.dtype != np.uint8 or image.ndim != 2 or min(image.shape, default=0) < 8:
        raise SlamInputError(f"{what} image must be a (H, W) uint8 grey image of at least 8 x 8, "
                             f"got shape {image.shape} dtype {image.dtype}")
    return image


def mean_horizontal_flow(previous_image: npt.ArrayLike, current_image: npt.ArrayLike, fx_px: float,
                         params: FlowParams = FlowParams()) -> FlowHeading:
    """Mean horizontal LK flow from `previous_image` to `current_image` and the yaw it implies.

    Args:
      previous_image: (H, W) uint8, the earlier keyframe's camera that looked the way the current one looks now.
      current_image: (H, W) uint8, same size.
      fx_px: the focal length in pixels at this image size.

    Raises:
      SlamInputError: images that are not same-size grey uint8, or a non-positive focal length.
    """
    prev = _grey(previous_image, "previous")
    cur = _grey(current_image, "current")
    if prev.shape != cur.shape:
        raise SlamInputError(f"flow needs two images of one size, got {prev.shape} and {cur.shape}")
    if not (math.isfinite(fx_px) and fx_px > 0):
        raise SlamInputError(f"fx_px must be a positive focal length in pixels, got {fx_px}")
    corners = cv2.goodFeaturesToTrack(prev, params.max_corners, params.quality_level, params.min_distance_px)
    if corners is None:
        return FlowHeading(0.0, 0.0, 0, False)
    lk = dict(winSize=(params.window_px, params.window_px), maxLevel=params.pyramid_levels,
              criteria=(cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 30, 0.01))
    forward, status_f, _ = cv2.calcOpticalFlowPyrLK(prev, cur, corners, None, **lk)
    back, status_b, _ = cv2.calcOpticalFlowPyrLK(cur, prev, forward, None, **lk)
    good = ((status_f.ravel() == 1) & (status_b.ravel() == 1)
            & (np.linalg.norm((back - corners).reshape(-1, 2), axis=1) < params.forward_backward_px))
    tracks = int(good.sum())
    if tracks < params.min_tracks:
        return FlowHeading(0.0, 0.0, tracks, False)
    mean_dx = float((forward - corners).reshape(-1, 2)[good, 0].mean())
    return FlowHeading(math.atan(mean_dx / fx_px), mean_dx, tracks, True)

"""Object segmentation of one depth frame (paper 003, section II-B: ../shared/papers/003_*.txt, steps 0-8).

Step 0 runs once, before an experiment: `calibrate_floor` fits the floor plane by RANSAC on a frame where the floor
is the main plane (the robot's camera keeps the same pose towards the floor, so the plane holds for the whole run).
Then `Segmenter.segment(depth_m)` runs, per frame, the paper's steps in order:

  1. floor removal: every pixel within `floor_tolerance_m` of the calibrated plane, or below it, is dropped;
  2. every point farther than `max_range_m` (3 m, the paper's cut-off) from the sensor is dropped;
  3. the survivors are voxel-downsampled (for speed) and their normals estimated (Open3D), turned to the camera;
  4. walls are removed: repeated RANSAC over the points whose normals are near horizontal; a plane is a wall only
     when its normal is within `wall_max_tilt_deg` of horizontal AND one connected piece of it is big (at least
     `wall_min_width_m` wide and `wall_min_height_m` tall). The size test is ours: the paper's segmentation erased
     the near-flat back of an object as a wall (section III, the penguin); a suitcase, a monitor or a slab is
     smaller than a wall, so its flat side is kept. Pieces of one plane that only objects in front of it (or
     pixels with no return) separate count as one piece, so a wall behind a row of objects still goes;
  5. the remaining points are projected on the floor plane;
  6. the projected 2-D points are clustered (DBSCAN, Open3D), deterministically;
  7. clusters that reach within `border_margin_px` of the left or right image border (partial views) or that have
     fewer than `min_cluster_points` points are rejected; the top border does not reject (tall objects are cut at
     the top at every distance alike);
  8. each remaining cluster's centroid (the mean of all its original pixels' points) is expressed in the robot
     base frame.

Steps 1 and 2 work on the depth image itself (the floor height of a pixel is depth times a per-pixel constant), so
only the pixels that survive them are back-projected. Every original pixel keeps the index of its voxel, so a
cluster lists all the original pixels it came from, not only the downsampled points.

Nothing here reads ground truth: the inputs are a depth image, nominal intrinsics and the nominal mounting pose,
as a real robot's log has them.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt
import open3d as o3d

from rigbench.algorithms.recognition.types import Cluster, FloorPlane
from rigbench.algorithms.types import CameraIntrinsics

TIMING_KEYS = ("floor", "range", "downsample", "normals", "walls", "cluster", "total")


class SegmentationError(ValueError):
    """A frame the segmentation cannot work with (no floor to calibrate on, a depth image of the wrong shape)."""


@dataclass(frozen=True, slots=True)
class SegmentationParams:
    """Parameters of paper 003's segmentation (section II-B). Lengths in metres, angles in degrees.

    The defaults suit an Asus Xtion at 320x240 or 640x480 looking at the floor from a mobile base.
    """

    max_range_m: float = 3.0  # step 2: the paper's cut-off, distance from the sensor
    voxel_m: float = 0.015  # downsampling for speed; clusters still list every original pixel
    # step 0 (calibration)
    floor_ransac_distance_m: float = 0.015
    floor_max_tilt_deg: float = 20.0  # from the up direction that the nominal T_base_camera predicts
    floor_min_fraction: float = 0.15  # of the frame's (downsampled) points: the floor must be the main plane
    floor_max_planes: int = 4  # planes tried (and set aside when not the floor) before giving up
    floor_ransac_iterations: int = 500  # once per experiment: afford more than per frame
    floor_ransac_max_sample: int = 5000
    # step 1
    floor_tolerance_m: float = 0.02  # a point this close to the floor (or below it) is floor
    # step 3
    normal_radius_m: float = 0.05
    normal_max_nn: int = 16  # with 1.5 cm voxels: about the 5 cm neighbourhood, at two thirds of the cost of 20
    # step 4 (walls)
    wall_candidate_tilt_deg: float = 30.0  # only points whose normal is this close to horizontal feed the RANSAC
    wall_max_tilt_deg: float = 10.0  # a wall's normal is this close to horizontal
    wall_distance_m: float = 0.02  # RANSAC inlier distance
    wall_normal_agreement_deg: float = 30.0  # an inlier's own normal is this close to the plane's
    wall_band_m: float = 0.04  # what is removed around an accepted wall: noise on both sides of it, not only inliers
    wall_grid_cols: int = 160  # the image is pooled to about this many columns to find a plane's connected pieces
    wall_min_width_m: float = 1.0
    wall_min_height_m: float = 0.5
    # A plane with fewer inliers than this fraction of the points a smallest wall has at the farthest range (its
    # area times the density of voxels, or of pixels where they are sparser) is not searched for pieces, and once
    # the largest plane left is that small the search stops.
    wall_min_fill: float = 0.3
    wall_max_planes: int = 6  # RANSAC planes tried per frame (walls and rejected object faces together)
    # steps 5-7
    cluster_cell_m: float = 0.02  # the projected points are binned at this size before DBSCAN (speed, see below)
    cluster_eps_m: float = 0.05
    dbscan_min_points: int = 3  # of occupied floor cells within cluster_eps_m
    min_cluster_points: int = 40  # of downsampled points (voxels) in a cluster
    border_margin_px: int = 4
    # RANSAC of step 4
    wall_ransac_iterations: int = 100
    wall_ransac_max_sample: int = 300  # points RANSAC draws from (a stride through them); the refit uses all
    seed: int = 0

    def __post_init__(self) -> None:
        positive = ("max_range_m", "voxel_m", "floor_ransac_distance_m", "floor_max_tilt_deg", "floor_tolerance_m",
                    "normal_radius_m", "wall_candidate_tilt_deg", "wall_max_tilt_deg", "wall_distance_m",
                    "wall_normal_agreement_deg", "wall_band_m", "cluster_cell_m", "cluster_eps_m")
        bad = [name for name in positive if not getattr(self, name) > 0]
        counts = ("floor_max_planes", "normal_max_nn", "dbscan_min_points", "min_cluster_points",
                  "floor_ransac_iterations", "floor_ransac_max_sample", "wall_ransac_iterations",
                  "wall_ransac_max_sample", "wall_grid_cols")
        bad += [name for name in counts if getattr(self, name) < 1]
        bad += [name for name in ("wall_max_planes", "border_margin_px") if getattr(self, name) < 0]
        bad += [name for name in ("floor_min_fraction", "wall_min_fill") if not 0 < getattr(self, name) <= 1]
        if bad:
            raise ValueError(f"SegmentationParams: out of range: {', '.join(bad)} ({self})")


# --- back-projection -------------------------------------------------------------------------------------------


class _Rays:
    """Per-pixel ray directions (x/z, y/z, 1) of a pinhole camera, flattened row-major (index = row * W + col)."""

    __slots__ = ("width_px", "height_px", "x_over_z", "y_over_z", "norm")

    def __init__(self, intrinsics: CameraIntrinsics) -> None:
        self.width_px, self.height_px = int(intrinsics.width_px), int(intrinsics.height_px)
        cols = (np.arange(self.width_px, dtype=np.float64) - intrinsics.cx_px) / intrinsics.fx_px
        rows = (np.arange(self.height_px, dtype=np.float64) - intrinsics.cy_px) / intrinsics.fy_px
        x, y = np.meshgrid(cols, rows)
        self.x_over_z = x.ravel().astype(np.float32)
        self.y_over_z = y.ravel().astype(np.float32)
        self.norm = np.sqrt(x * x + y * y + 1.0).ravel()  # |p| = depth * norm

    def columns(self, depth_flat: npt.NDArray[np.float32], pixels: npt.NDArray[np.intp],
                ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32], npt.NDArray[np.float32]]:
        """(x, y, z) of the given pixels, each a contiguous (N,) array: what the per-axis sums below read fastest."""
        z = depth_flat[pixels]
        return z * self.x_over_z[pixels], z * self.y_over_z[pixels], z


def _checked_depth(depth_m: npt.ArrayLike, intrinsics: CameraIntrinsics) -> npt.NDArray[np.float32]:
    depth = np.asarray(depth_m, dtype=np.float32)
    expected = (int(intrinsics.height_px), int(intrinsics.width_px))
    if depth.shape != expected:
        raise SegmentationError(f"depth image of shape {depth.shape}, the intrinsics say {expected} (rows, cols)")
    return depth


def depth_to_points_cam(depth_m: npt.ArrayLike, intrinsics: CameraIntrinsics,
                        ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.int64]]:
    """Every valid pixel (finite depth > 0) as a point in the OpenCV camera frame.

    Returns (points_cam (N, 3) float32 metres, flat pixel indices (N,) int64, row * width + col, ascending).
    """
    depth = _checked_depth(depth_m, intrinsics).ravel()
    with np.errstate(invalid="ignore"):
        pixels = np.flatnonzero(depth > 0)  # NaN compares False: no return
    pixels = pixels[np.isfinite(depth[pixels])]
    return np.stack(_Rays(intrinsics).columns(depth, pixels), axis=1), pixels.astype(np.int64)


# --- small geometry helpers -------------------------------------------------------------------------------------


def _up_cam(T_base_camera: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """The base frame's +z (up) in the camera frame: p_base = R p_cam + t, so up_cam = R^T e_z."""
    T = np.asarray(T_base_camera, dtype=np.float64)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise ValueError(f"T_base_camera must be a finite 4x4 matrix, got shape {T.shape}")
    return T[:3, :3].T @ np.array([0.0, 0.0, 1.0])


def _voxelise(xyz: Sequence[npt.NDArray[np.float32]], voxel_m: float,
              ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.intp]]:
    """Voxel-grid downsampling of points given as (x, y, z) columns: (centroid of each occupied voxel (M, 3), voxel
    index of each input point (N,)).

    Done in numpy rather than Open3D's voxel_down_sample because we need the point -> voxel map for every original
    pixel, and voxel_down_sample_and_trace hands it back as Python lists (slow). Voxels are numbered in the order of
    their keys, so the order is deterministic. A stable argsort of int32 keys (numpy's radix sort) is a few times
    faster than np.unique's sort, which is most of this step at 640x480.
    """
    n = xyz[0].shape[0]
    columns = [np.floor(coordinate * np.float32(1.0 / voxel_m)).astype(np.int64) for coordinate in xyz]
    lows = [int(c.min()) for c in columns]
    spans = [int(c.max()) - low + 1 for c, low in zip(columns, lows)]
    key_type = np.int32 if spans[0] * spans[1] * spans[2] < 2**31 else np.int64
    keys = ((columns[0] - lows[0]) * spans[1] + (columns[1] - lows[1])) * spans[2] + (columns[2] - lows[2])
    keys = keys.astype(key_type, copy=False)
    order = np.argsort(keys, kind="stable")
    sorted_keys = keys[order]
    first = np.empty(n, dtype=bool)
    first[:1] = True
    np.not_equal(sorted_keys[1:], sorted_keys[:-1], out=first[1:])
    voxel_of_point = np.empty(n, dtype=np.intp)
    voxel_of_point[order] = np.cumsum(first) - 1
    n_voxels = int(np.count_nonzero(first))
    starts = np.flatnonzero(first)
    counts = np.diff(np.r_[starts, n])
    centroids = np.stack([np.add.reduceat(coordinate[order], starts, dtype=np.float64) for coordinate in xyz], axis=1)
    centroids /= counts[:, None]
    return centroids, voxel_of_point


def _cloud(points: npt.NDArray[np.float64]) -> o3d.geometry.PointCloud:
    return o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.ascontiguousarray(points, dtype=np.float64)))


def _ransac_plane(points: npt.NDArray[np.float64], distance_m: float, iterations: int, max_sample: int, seed: int,
                  ) -> tuple[npt.NDArray[np.float64], float, npt.NDArray[np.intp]]:
    """The largest plane of `points`: (unit normal n, offset d, indices of the inliers |n . p + d| <= distance_m).

    Open3D's RANSAC (seeded) runs on at most `max_sample` of the points (an even stride through them: a plane
    big enough to matter is well represented, and RANSAC's cost is iterations x points), then the plane is refitted
    by least squares on its inliers among all the points. The refit also makes the result depend on the inlier set
    only, not on which 3-point sample won, should two runs (Open3D runs the iterations on several threads) pick
    different, equally good samples.
    """
    sample = points[:: max(1, math.ceil(points.shape[0] / max_sample))]
    o3d.utility.random.seed(seed)
    # probability=1 turns off Open3D's early stop, whose moment depends on how the threads interleave: every run
    # then scores the same seeded samples.
    model, _ = _cloud(sample).segment_plane(distance_threshold=distance_m, ransac_n=3, num_iterations=iterations,
                                            probability=1.0)
    normal = np.asarray(model[:3], dtype=np.float64)
    scale = float(np.linalg.norm(normal))
    if not scale > 0:
        return np.array([0.0, 0.0, 1.0]), 0.0, np.empty(0, np.intp)
    normal, offset = normal / scale, float(model[3]) / scale
    inliers = np.flatnonzero(np.abs(points @ normal + offset) <= distance_m)
    if inliers.size >= 3:
        # Least squares: the normal is the eigenvector of the inliers' scatter matrix with the smallest eigenvalue.
        centred = points[inliers] - points[inliers].mean(axis=0)
        _, vectors = np.linalg.eigh(centred.T @ centred)
        refit = vectors[:, 0] if vectors[:, 0] @ normal >= 0 else -vectors[:, 0]
        normal, offset = refit, float(-refit @ (points[inliers].mean(axis=0)))
        inliers = np.flatnonzero(np.abs(points @ normal + offset) <= distance_m)
    return normal, offset, inliers


# --- step 0: floor calibration ----------------------------------------------------------------------------------


def calibrate_floor(depth_m: npt.ArrayLike, intrinsics: CameraIntrinsics, T_base_camera: npt.ArrayLike,
                    params: SegmentationParams = SegmentationParams()) -> FloorPlane:
    """Step 0: the floor plane, by RANSAC on a frame where the floor is the main plane.

    A plane counts as the floor only when its normal is within `floor_max_tilt_deg` of the up direction that the
    nominal T_base_camera predicts (so a wall facing the camera cannot be taken for the floor) and it holds at
    least `floor_min_fraction` of the frame's points. Planes that fail are set aside and RANSAC runs again on the
    rest, up to `floor_max_planes` times. The normal is oriented so that the camera is on its positive side
    (offset_m = the camera's height above the floor). Raises SegmentationError when no such plane is found.
    """
    up_cam = _up_cam(T_base_camera)
    points, _ = depth_to_points_cam(depth_m, intrinsics)
    points = points[np.linalg.norm(points, axis=1) <= params.max_range_m]
    if points.shape[0] < 3:
        raise SegmentationError(f"no floor plane: the frame has {points.shape[0]} valid depth pixels within "
                                f"{params.max_range_m} m")
    # Voxels weigh the floor by area, not by pixels (near floor pixels would otherwise outvote everything).
    voxels, _ = _voxelise(points.T, params.voxel_m)
    needed = max(3, math.ceil(params.floor_min_fraction * voxels.shape[0]))
    cos_max_tilt = math.cos(math.radians(params.floor_max_tilt_deg))
    remaining = np.arange(voxels.shape[0])
    rejected: list[str] = []
    for attempt in range(params.floor_max_planes):
        if remaining.size < needed:
            break
        normal, offset, inliers = _ransac_plane(voxels[remaining], params.floor_ransac_distance_m,
                                                params.floor_ransac_iterations, params.floor_ransac_max_sample,
                                                params.seed + attempt)
        if inliers.size < needed:
            rejected.append(f"{inliers.size} inliers < {needed} needed")
            break  # RANSAC found the largest plane: the others are smaller still
        if offset < 0:  # turn the normal towards the camera (the origin of the camera frame)
            normal, offset = -normal, -offset
        tilt_deg = math.degrees(math.acos(float(np.clip(normal @ up_cam, -1.0, 1.0))))
        if normal @ up_cam >= cos_max_tilt:
            return FloorPlane(normal_cam=normal, offset_m=offset)
        rejected.append(f"a plane {tilt_deg:.0f} deg from the nominal up direction")
        remaining = np.delete(remaining, inliers)
    raise SegmentationError(
        "no floor plane in this frame: calibrate_floor needs a frame where the floor is the main plane, within "
        f"{params.floor_max_tilt_deg} deg of the up direction T_base_camera predicts, holding at least "
        f"{params.floor_min_fraction:.0%} of the points (tried: {'; '.join(rejected) or 'too few points'})")


# --- the per-frame segmenter ------------------------------------------------------------------------------------


class Segmenter:
    """Steps 1-8 of paper 003's segmentation, for one camera with a calibrated floor.

    `segment(depth_m)` returns the frame's clusters (see `Cluster`), ordered by the bearing of their centroid in
    the base frame (atan2(y, x), ascending: right to left), then by range. `last_timing_ms` holds the wall time of
    each stage of the last call (TIMING_KEYS), for a benchmark.
    """

    def __init__(self, intrinsics: CameraIntrinsics, T_base_camera: npt.ArrayLike, floor: FloorPlane,
                 params: SegmentationParams = SegmentationParams()) -> None:
        self.intrinsics = intrinsics
        self.T_base_camera = np.array(T_base_camera, dtype=np.float64)
        _up_cam(self.T_base_camera)  # validates
        self.floor = floor
        self.params = params
        normal = np.asarray(floor.normal_cam, dtype=np.float64)
        if normal.shape != (3,) or not abs(np.linalg.norm(normal) - 1.0) < 1e-6:
            raise ValueError(f"the floor normal must be a unit 3-vector, got {normal}")
        self._up = normal
        self._rays = _Rays(intrinsics)
        # Step 1 on the image: a pixel's height above the floor is depth * (n . ray) + d.
        self._height_per_depth = (normal[0] * self._rays.x_over_z + normal[1] * self._rays.y_over_z
                                  + normal[2]).astype(np.float32)
        # Step 2 on the image: |p| = depth * |ray| <= max_range  <=>  depth <= max_range / |ray|.
        self._max_depth = (params.max_range_m / self._rays.norm).astype(np.float32)
        # An orthonormal basis of the floor plane, for step 5 (any basis will do: DBSCAN sees distances only).
        seed_axis = np.eye(3)[int(np.argmin(np.abs(normal)))]
        self._floor_u = np.cross(normal, seed_axis)
        self._floor_u /= np.linalg.norm(self._floor_u)
        self._floor_v = np.cross(normal, self._floor_u)
        # Step 4's coarse image grid: cells of k x k pixels, each represented by its central pixel's ray.
        k = max(1, round(self._rays.width_px / params.wall_grid_cols))
        self._grid_step = k
        self._grid_shape = (self._rays.height_px // k, self._rays.width_px // k)
        centre_rows = np.arange(self._grid_shape[0]) * k + k // 2
        centre_cols = np.arange(self._grid_shape[1]) * k + k // 2
        self._grid_centre = (centre_rows[:, None] * self._rays.width_px + centre_cols[None, :]).ravel()
        self._grid_rays = np.stack([self._rays.x_over_z[self._grid_centre], self._rays.y_over_z[self._grid_centre],
                                    np.ones(self._grid_centre.size, np.float32)], axis=1).astype(np.float64)
        self._grid_ray_norm = self._rays.norm[self._grid_centre]
        rows, cols = np.divmod(np.arange(self._rays.height_px * self._rays.width_px), self._rays.width_px)
        rows, cols = rows // k, cols // k
        inside = (rows < self._grid_shape[0]) & (cols < self._grid_shape[1])
        self._grid_cell_of_pixel = np.where(inside, rows * self._grid_shape[1] + cols, -1)
        points_per_m2 = min(1.0 / params.voxel_m**2,
                            (min(intrinsics.fx_px, intrinsics.fy_px) / params.max_range_m) ** 2)
        self._wall_min_points = max(3, math.ceil(params.wall_min_fill * params.wall_min_width_m
                                                 * params.wall_min_height_m * points_per_m2))
        self.last_timing_ms: dict[str, float] = dict.fromkeys(TIMING_KEYS, 0.0)

    # -- the pipeline --

    def segment(self, depth_m: npt.ArrayLike) -> list[Cluster]:
        p = self.params
        clock = [time.perf_counter()]
        timing: dict[str, float] = {}

        def lap(stage: str) -> None:
            clock.append(time.perf_counter())
            timing[stage] = (clock[-1] - clock[-2]) * 1e3

        depth = _checked_depth(depth_m, self.intrinsics).ravel()
        # 1) floor removal (and everything below the floor); NaN and 0 (no return) fail the comparison too
        with np.errstate(invalid="ignore"):
            keep = (depth > 0) & (depth * self._height_per_depth + np.float32(self.floor.offset_m)
                                  > np.float32(p.floor_tolerance_m))
        lap("floor")
        # 2) range cut-off
        with np.errstate(invalid="ignore"):
            keep &= depth <= self._max_depth
        pixels = np.flatnonzero(keep)
        lap("range")
        if pixels.size == 0:
            return self._finish([], timing, clock)
        xyz_px = self._rays.columns(depth, pixels)
        voxels, voxel_of_pixel = _voxelise(xyz_px, p.voxel_m)
        lap("downsample")
        # 3) normals, turned towards the camera (the origin of the camera frame)
        normals = self._normals(voxels)
        lap("normals")
        # 4) walls
        kept = self._not_walls(voxels, normals, depth, pixels, voxel_of_pixel)
        lap("walls")
        # 5-8) projection, clustering, rejection, centroids
        clusters = self._clusters(voxels, normals, kept, pixels, xyz_px, voxel_of_pixel)
        lap("cluster")
        return self._finish(clusters, timing, clock)

    def _finish(self, clusters: list[Cluster], timing: dict[str, float], clock: list[float]) -> list[Cluster]:
        timing["total"] = (time.perf_counter() - clock[0]) * 1e3
        self.last_timing_ms = {key: timing.get(key, 0.0) for key in TIMING_KEYS}
        return clusters

    # -- step 3 --

    def _normals(self, voxels: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        cloud = _cloud(voxels)
        cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=self.params.normal_radius_m,
                                                                    max_nn=self.params.normal_max_nn))
        cloud.orient_normals_towards_camera_location(np.zeros(3))
        return np.asarray(cloud.normals)

    # -- step 4 --

    def _not_walls(self, voxels: npt.NDArray[np.float64], normals: npt.NDArray[np.float64],
                   depth: npt.NDArray[np.float32], pixels: npt.NDArray[np.intp],
                   voxel_of_pixel: npt.NDArray[np.intp]) -> npt.NDArray[np.bool_]:
        """Mask of the voxels that are not wall.

        A wall is a big plane orthogonal to the floor. "Big" is tested on size, not on the plane merely being the
        largest one: the objects include ones with a large flat face or back (a suitcase, a monitor, a printer, a
        penguin toy whose back is a near-flat ellipsoid), and paper 003 (section III, the penguin of Fig. 4) reports
        that its segmentation took such a back for a wall and erased it. Here a plane is removed only where one
        connected piece of it spans at least wall_min_width_m horizontally and wall_min_height_m vertically, which no
        such object does, so their flat sides are kept.
        """
        p = self.params
        kept = np.ones(voxels.shape[0], dtype=bool)
        if p.wall_max_planes == 0:
            return kept
        sin_candidate = math.sin(math.radians(p.wall_candidate_tilt_deg))
        candidates = np.flatnonzero(np.abs(normals @ self._up) < sin_candidate)
        sin_wall = math.sin(math.radians(p.wall_max_tilt_deg))
        cos_agree = math.cos(math.radians(p.wall_normal_agreement_deg))
        cell_of_pixel = self._grid_cell_of_pixel[pixels]
        min_points = self._wall_min_points
        for trial in range(p.wall_max_planes):
            if candidates.size < min_points:
                break
            normal, offset, inliers = _ransac_plane(voxels[candidates], p.wall_distance_m, p.wall_ransac_iterations,
                                                    p.wall_ransac_max_sample, p.seed + 1000 + trial)
            if inliers.size < min_points:
                break  # the largest plane left is too small to be a wall: so are all the others
            if abs(normal @ self._up) < sin_wall and self._could_be_wall(voxels[candidates[inliers]], normal):
                if offset < 0:  # the camera on the positive side
                    normal, offset = -normal, -offset
                self._remove_wall_pieces(voxels, normals, depth, cell_of_pixel, voxel_of_pixel, kept, normal,
                                         offset, cos_agree)
            # Whether it was a wall or an object's face, its inliers are not searched again.
            in_plane = np.zeros(candidates.size, dtype=bool)
            in_plane[inliers] = True
            candidates = candidates[~in_plane & kept[candidates]]
        return kept

    def _could_be_wall(self, inliers_cam: npt.NDArray[np.float64], normal: npt.NDArray[np.float64]) -> bool:
        """Whether all the plane's inliers together are wide and tall enough: if not, no piece of them is (a cheap
        test that spares the piece search for most object faces)."""
        along = np.cross(self._up, normal)
        along /= np.linalg.norm(along)
        return bool(np.ptp(inliers_cam @ along) >= self.params.wall_min_width_m
                    and np.ptp(inliers_cam @ self._up) >= self.params.wall_min_height_m)

    def _remove_wall_pieces(self, voxels: npt.NDArray[np.float64], normals: npt.NDArray[np.float64],
                            depth: npt.NDArray[np.float32], cell_of_pixel: npt.NDArray[np.intp],
                            voxel_of_pixel: npt.NDArray[np.intp], kept: npt.NDArray[np.bool_],
                            normal: npt.NDArray[np.float64], offset: float, cos_agree: float) -> None:
        """Clear `kept` for the big connected pieces of the near-vertical plane n . p + d = 0 (camera side +).

        The pieces are found in the image, pooled to a coarse grid (`wall_grid_cols` wide). A cell is part of the
        plane where an inlier (close to the plane, its normal along the plane's) was seen, and it bridges two parts
        where the plane is hidden: the cell shows something in front of the plane, or no return at all (an infrared
        shadow, a black surface). So a wall behind a row of objects is one piece, not a few narrow ones that would be
        kept as clusters. The size of a piece is measured on its inliers only, so the bridging cannot make an
        object's face bigger than it is; a piece that is big enough is removed with the noisy points of the band
        around the plane (both sides, wall_band_m), which would otherwise be left over as a thin cluster.
        """
        p = self.params
        distance = voxels @ normal + offset
        inlier = kept & (np.abs(distance) <= p.wall_distance_m) & (np.abs(normals @ normal) >= cos_agree)
        if not inlier.any():
            return
        n_cells = self._grid_shape[0] * self._grid_shape[1]
        inlier_pixel_cells = cell_of_pixel[inlier[voxel_of_pixel]]
        inlier_cell = np.zeros(n_cells, dtype=bool)
        inlier_cell[inlier_pixel_cells[inlier_pixel_cells >= 0]] = True
        # Where each cell's central ray meets the plane.
        ray_dot_n = self._grid_rays @ normal
        with np.errstate(divide="ignore", invalid="ignore"):
            z_plane = np.where(ray_dot_n < -1e-9, -offset / ray_dot_n, np.inf)
        seen_plane = np.isfinite(z_plane)
        z_plane = np.where(seen_plane, z_plane, 0.0)
        plane_points = self._grid_rays * z_plane[:, None]
        height_m = plane_points @ self._up + self.floor.offset_m
        depth_c = depth[self._grid_centre]
        with np.errstate(invalid="ignore"):
            hidden = ~(depth_c > 0) | (depth_c < z_plane - p.wall_band_m)
        bridge = (seen_plane & ~inlier_cell & hidden & (height_m >= 0)
                  & (z_plane * self._grid_ray_norm <= p.max_range_m))
        grid = (inlier_cell | bridge).reshape(self._grid_shape).astype(np.uint8)
        _, labels = cv2.connectedComponents(grid, connectivity=8)
        labels = labels.ravel()
        # Extent of each piece's inliers: along the plane horizontally (s) and in height above the floor (t).
        along = np.cross(self._up, normal)
        along /= np.linalg.norm(along)
        cells = np.flatnonzero(inlier_cell & seen_plane)
        if cells.size == 0:
            return
        order = np.argsort(labels[cells], kind="stable")
        cells = cells[order]
        piece = labels[cells]
        starts = np.flatnonzero(np.r_[True, piece[1:] != piece[:-1]])
        s_m = plane_points[cells] @ along
        t_m = height_m[cells]
        width_m = np.maximum.reduceat(s_m, starts) - np.minimum.reduceat(s_m, starts)
        tall_m = np.maximum.reduceat(t_m, starts) - np.minimum.reduceat(t_m, starts)
        walls = piece[starts][(width_m >= p.wall_min_width_m) & (tall_m >= p.wall_min_height_m)]
        if walls.size == 0:
            return
        wall_grid = np.isin(labels, walls).reshape(self._grid_shape).astype(np.uint8)
        wall_grid = cv2.dilate(wall_grid, np.ones((3, 3), np.uint8)).ravel().astype(bool)  # the rims too
        band = np.flatnonzero(kept & (np.abs(distance) <= p.wall_band_m))
        on_wall = wall_grid[self._grid_cell_of_point(voxels[band])]
        kept[band[on_wall]] = False

    def _grid_cell_of_point(self, points_cam: npt.NDArray[np.float64]) -> npt.NDArray[np.intp]:
        """The wall grid's cell that each camera-frame point projects into (clamped into the grid)."""
        k = self._grid_step
        K = self.intrinsics
        z = np.maximum(points_cam[:, 2], 1e-6)
        col = np.clip(((points_cam[:, 0] / z * K.fx_px + K.cx_px + 0.5) // k).astype(np.intp), 0,
                      self._grid_shape[1] - 1)
        row = np.clip(((points_cam[:, 1] / z * K.fy_px + K.cy_px + 0.5) // k).astype(np.intp), 0,
                      self._grid_shape[0] - 1)
        return row * self._grid_shape[1] + col

    # -- steps 5-8 --

    def _clusters(self, voxels: npt.NDArray[np.float64], normals: npt.NDArray[np.float64],
                  kept: npt.NDArray[np.bool_], pixels: npt.NDArray[np.intp],
                  xyz_px: Sequence[npt.NDArray[np.float32]],
                  voxel_of_pixel: npt.NDArray[np.intp]) -> list[Cluster]:
        p = self.params
        kept_idx = np.flatnonzero(kept)
        if kept_idx.size == 0:
            return []
        # 5) projection on the floor plane: 2-D coordinates in the plane's basis
        points = voxels[kept_idx]
        floor_2d = np.stack([points @ self._floor_u, points @ self._floor_v], axis=1)
        # 6) DBSCAN on the occupied floor cells, not on the points: an object's points stack up over a thin outline
        # once projected, so a point has hundreds of neighbours within eps; the cells keep the outline and cost a
        # fraction of it. np.unique orders the cells, and Open3D's DBSCAN labels in index order: deterministic.
        cells = np.floor(floor_2d / p.cluster_cell_m).astype(np.int64)
        cells -= cells.min(axis=0)
        keys = cells[:, 0] * (cells[:, 1].max() + 1) + cells[:, 1]
        unique_keys, cell_of_point = np.unique(keys, return_inverse=True)
        cell_of_point = cell_of_point.ravel()
        span_1 = cells[:, 1].max() + 1
        centres = np.zeros((unique_keys.size, 3))
        centres[:, 0] = (unique_keys // span_1 + 0.5) * p.cluster_cell_m
        centres[:, 1] = (unique_keys % span_1 + 0.5) * p.cluster_cell_m
        cell_label = np.asarray(_cloud(centres).cluster_dbscan(eps=p.cluster_eps_m, min_points=p.dbscan_min_points),
                                dtype=np.int64)
        voxel_label = np.full(voxels.shape[0], -1, dtype=np.int64)
        voxel_label[kept_idx] = cell_label[cell_of_point]
        n_labels = int(cell_label.max()) + 1
        if n_labels == 0:
            return []
        # 7) rejection: too few points first (cheap, on voxels), then the image borders (on the pixels)
        sizes = np.bincount(voxel_label[voxel_label >= 0], minlength=n_labels)
        big = np.flatnonzero(sizes >= p.min_cluster_points)
        if big.size == 0:
            return []
        compact = np.full(n_labels + 1, -1, dtype=np.int32)  # index n_labels stands for noise (-1)
        compact[big] = np.arange(big.size, dtype=np.int32)
        pixel_label = compact[voxel_label[voxel_of_pixel]]
        labelled = np.flatnonzero(pixel_label >= 0)
        # One stable sort groups the pixels by cluster and keeps each group in ascending pixel order.
        labelled = labelled[np.argsort(pixel_label[labelled], kind="stable")]
        labels_sorted = pixel_label[labelled]
        counts = np.bincount(labels_sorted, minlength=big.size)
        bounds = np.r_[0, np.cumsum(counts)]
        # 8) centroid of all the cluster's original points, not of its voxels: a voxel mean weighs surfaces by the
        # voxels they fill, and a face seen at a grazing angle fills more of them at higher resolutions (the same
        # box's voxel centroid moves by 5 cm between 160x120 and 640x480); the pixel mean does not depend on the
        # resolution. Summed over the sorted groups at once: a fancy-indexed mean per cluster costs several times
        # more at 640x480.
        centroids_cam = np.stack([np.add.reduceat(coordinate[labelled], bounds[:-1], dtype=np.float64)
                                  for coordinate in xyz_px], axis=1) / counts[:, None]
        width = self._rays.width_px
        R, t = self.T_base_camera[:3, :3], self.T_base_camera[:3, 3]
        clusters: list[tuple[float, float, Cluster]] = []
        for index, label in enumerate(big):
            rows_of_points = labelled[bounds[index]:bounds[index + 1]]
            own_pixels = pixels[rows_of_points].astype(np.int64)
            cols, rows = own_pixels % width, own_pixels // width
            u_min, u_max = int(cols.min()), int(cols.max())
            # Only the left and right borders reject: a tall object is cut at the top of the image at every
            # distance alike (the camera looks down at the floor), so the top border would reject it always; the
            # bottom of the image is the floor just in front of the robot.
            if u_min < p.border_margin_px or u_max > width - 1 - p.border_margin_px:
                continue
            members = np.flatnonzero(voxel_label == label)
            centroid_base = R @ centroids_cam[index] + t
            cluster = Cluster(points_cam=voxels[members].astype(np.float32),
                              normals_cam=normals[members].astype(np.float32),
                              centroid_base_m=centroid_base,
                              pixels=own_pixels,
                              bbox_px=(u_min, int(rows.min()), u_max, int(rows.max())))
            bearing_rad = math.atan2(centroid_base[1], centroid_base[0])
            clusters.append((round(bearing_rad, 9), float(np.hypot(centroid_base[0], centroid_base[1])), cluster))
        clusters.sort(key=lambda entry: (entry[0], entry[1]))
        return [cluster for _, _, cluster in clusters]

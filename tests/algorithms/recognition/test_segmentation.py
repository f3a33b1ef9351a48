"""Paper 003's segmentation (section II-B) on depth images ray-cast analytically in numpy (no simulator).

The scene: a camera 0.4 m above the floor looking forward (+x of the base frame) and 15 deg down sees the floor,
a wall 2.5 m ahead, a 0.4 x 0.4 x 0.5 m box at 1.5 m and a cylinder at 1.6 m to the right. The truth (the floor in
the camera frame, which pixel shows which object, the objects' visible centroids) comes from the ray caster.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from rigbench.algorithms.recognition.segmentation import (
    TIMING_KEYS,
    SegmentationError,
    SegmentationParams,
    Segmenter,
    calibrate_floor,
    depth_to_points_cam,
)
from rigbench.algorithms.recognition.types import FloorPlane
from rigbench.algorithms.types import CameraIntrinsics

CAMERA_HEIGHT_M = 0.4
PITCH_DOWN_DEG = 15.0
HFOV_DEG = 58.0  # an Asus Xtion's
FLOOR, WALL = 1, 2  # labels of the render; objects are 3, 4, ...


def intrinsics(width_px: int = 160, height_px: int = 120) -> CameraIntrinsics:
    f_px = width_px / 2 / math.tan(math.radians(HFOV_DEG / 2))
    return CameraIntrinsics(width_px, height_px, f_px, f_px, (width_px - 1) / 2, (height_px - 1) / 2)


def camera_pose(height_m: float = CAMERA_HEIGHT_M, pitch_down_deg: float = PITCH_DOWN_DEG) -> np.ndarray:
    """T_base_camera: the OpenCV camera (x right, y down, z forward) in the base frame (x forward, y left, z up)."""
    c, s = math.cos(math.radians(pitch_down_deg)), math.sin(math.radians(pitch_down_deg))
    z_cam = np.array([c, 0.0, -s])  # optical axis: forward, tilted down
    x_cam = np.array([0.0, -1.0, 0.0])  # image right = base right
    y_cam = np.cross(z_cam, x_cam)  # image down
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x_cam, y_cam, z_cam])
    T[:3, 3] = [0.0, 0.0, height_m]
    return T


# --- a tiny ray caster ----------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Box:
    """Axis-aligned box in the base frame, standing on the floor: centre (x, y), size (dx, dy, dz)."""

    x_m: float
    y_m: float
    dx_m: float
    dy_m: float
    dz_m: float


@dataclass(frozen=True, slots=True)
class Cylinder:
    """Vertical cylinder standing on the floor."""

    x_m: float
    y_m: float
    radius_m: float
    height_m: float


@dataclass(frozen=True, slots=True)
class Wall:
    """The plane x = x_m facing the camera, `height_m` tall."""

    x_m: float
    height_m: float = 2.0


def _hit_box(origin: np.ndarray, d: np.ndarray, box: Box) -> np.ndarray:
    lo = np.array([box.x_m - box.dx_m / 2, box.y_m - box.dy_m / 2, 0.0])
    hi = np.array([box.x_m + box.dx_m / 2, box.y_m + box.dy_m / 2, box.dz_m])
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (lo - origin) / d, (hi - origin) / d
    t_near = np.nanmax(np.minimum(t1, t2), axis=1)
    t_far = np.nanmin(np.maximum(t1, t2), axis=1)
    return np.where((t_near <= t_far) & (t_near > 0), t_near, np.inf)


def _hit_cylinder(origin: np.ndarray, d: np.ndarray, cyl: Cylinder) -> np.ndarray:
    ox, oy = origin[0] - cyl.x_m, origin[1] - cyl.y_m
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = 2 * (ox * d[:, 0] + oy * d[:, 1])
    c = ox**2 + oy**2 - cyl.radius_m**2
    disc = b * b - 4 * a * c
    with np.errstate(invalid="ignore", divide="ignore"):
        t_side = (-b - np.sqrt(disc)) / (2 * a)
    z = origin[2] + t_side * d[:, 2]
    side = np.where((disc >= 0) & (t_side > 0) & (z >= 0) & (z <= cyl.height_m), t_side, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_cap = (cyl.height_m - origin[2]) / d[:, 2]
    px, py = ox + t_cap * d[:, 0], oy + t_cap * d[:, 1]
    cap = np.where((t_cap > 0) & (px**2 + py**2 <= cyl.radius_m**2) & (origin[2] > cyl.height_m), t_cap, np.inf)
    return np.minimum(side, cap)


def render(objects, wall: Wall | None = Wall(2.5), floor: bool = True, width_px: int = 160, height_px: int = 120,
           T_base_camera: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, CameraIntrinsics]:
    """(depth_m (H, W) float32, label (H, W): 0 nothing, 1 floor, 2 wall, 3 + i object i, intrinsics)."""
    K = intrinsics(width_px, height_px)
    T = camera_pose() if T_base_camera is None else T_base_camera
    u, v = np.meshgrid(np.arange(width_px), np.arange(height_px))
    rays_cam = np.stack([(u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px, np.ones_like(u, float)], -1).reshape(-1, 3)
    d = rays_cam @ T[:3, :3].T  # base-frame directions whose camera z is 1: the hit's t is the z-depth
    origin = T[:3, 3]
    hits = [np.full(d.shape[0], np.inf)]  # label 0: nothing
    with np.errstate(divide="ignore", invalid="ignore"):
        t_floor = -origin[2] / d[:, 2]
        hits.append(np.where(floor & (t_floor > 0), t_floor, np.inf))
        if wall is None:
            hits.append(np.full(d.shape[0], np.inf))
        else:
            t_wall = (wall.x_m - origin[0]) / d[:, 0]
            z_wall = origin[2] + t_wall * d[:, 2]
            hits.append(np.where((t_wall > 0) & (z_wall >= 0) & (z_wall <= wall.height_m), t_wall, np.inf))
    for obj in objects:
        hits.append(_hit_box(origin, d, obj) if isinstance(obj, Box) else _hit_cylinder(origin, d, obj))
    t = np.stack(hits, axis=1)
    label = np.argmin(t, axis=1)
    depth = t[np.arange(t.shape[0]), label]
    label[~np.isfinite(depth)] = 0
    depth[~np.isfinite(depth)] = 0.0
    return depth.reshape(height_px, width_px).astype(np.float32), label.reshape(height_px, width_px), K


def true_floor(T: np.ndarray) -> tuple[np.ndarray, float]:
    """The floor z = 0 of the base frame in the camera frame: (normal_cam, offset_m = camera height)."""
    return T[:3, :3].T @ np.array([0.0, 0.0, 1.0]), float(T[2, 3])


def visible_centroid_base(depth: np.ndarray, label: np.ndarray, which: int, K: CameraIntrinsics,
                          T: np.ndarray) -> np.ndarray:
    """Mean of the rendered points of one object, in the base frame (what the segmenter should find)."""
    points, pixels = depth_to_points_cam(depth, K)
    own = points[label.ravel()[pixels] == which].astype(np.float64)
    return (own @ T[:3, :3].T + T[:3, 3]).mean(axis=0)


BOX = Box(1.5, 0.35, 0.4, 0.4, 0.5)
CYLINDER = Cylinder(1.6, -0.45, 0.15, 0.6)


@pytest.fixture(scope="module")
def scene():
    depth, label, K = render([BOX, CYLINDER])
    return depth, label, K


@pytest.fixture(scope="module")
def segmenter(scene):
    depth, _, K = scene
    floor = calibrate_floor(depth, K, camera_pose())
    return Segmenter(K, camera_pose(), floor)


def angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.acos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1.0, 1.0)))


# --- back-projection ------------------------------------------------------------------------------------------


def test_depth_to_points_cam_back_projects_valid_pixels_exactly():
    K = CameraIntrinsics(4, 3, 100.0, 50.0, 1.5, 1.0)
    depth = np.zeros((3, 4), np.float32)
    depth[0, 3] = 2.0
    depth[2, 0] = 1.0
    depth[1, 1] = np.nan  # no return either
    points, pixels = depth_to_points_cam(depth, K)
    np.testing.assert_array_equal(pixels, [3, 8])
    np.testing.assert_allclose(points, [[2.0 * 1.5 / 100, 2.0 * -1.0 / 50, 2.0], [1.0 * -1.5 / 100, 1.0 / 50, 1.0]],
                               rtol=1e-6)
    assert points.dtype == np.float32 and pixels.dtype == np.int64


def test_wrong_depth_shape_is_refused(segmenter):
    with pytest.raises(SegmentationError, match="shape"):
        segmenter.segment(np.ones((10, 10), np.float32))


def test_params_are_checked():
    with pytest.raises(ValueError, match="voxel_m"):
        SegmentationParams(voxel_m=0.0)


# --- step 0: floor calibration --------------------------------------------------------------------------------


@pytest.mark.parametrize("noise_m", [0.0, 0.004])
def test_calibrate_floor_recovers_camera_height_and_normal(scene, noise_m):
    depth, label, K = scene
    rng = np.random.default_rng(1)
    noisy = np.where(depth > 0, depth + rng.normal(0.0, noise_m, depth.shape), 0).astype(np.float32)
    floor = calibrate_floor(noisy, K, camera_pose())
    normal_true, height_true = true_floor(camera_pose())
    assert abs(floor.offset_m - height_true) < 0.01
    assert angle_deg(floor.normal_cam, normal_true) < 1.0
    assert abs(np.linalg.norm(floor.normal_cam) - 1.0) < 1e-9


def test_calibrate_floor_uses_the_nominal_up_direction_only_as_a_gate(scene):
    """A nominal pose 10 deg off still finds the true floor (the gate is 20 deg); 30 deg off, no floor is taken."""
    depth, _, K = scene
    floor = calibrate_floor(depth, K, camera_pose(pitch_down_deg=PITCH_DOWN_DEG + 10))
    assert angle_deg(floor.normal_cam, true_floor(camera_pose())[0]) < 1.0
    with pytest.raises(SegmentationError, match="no floor"):
        calibrate_floor(depth, K, camera_pose(pitch_down_deg=PITCH_DOWN_DEG + 30))


def test_a_frame_with_no_floor_raises():
    # Facing a wall 1.2 m away with the floor out of the picture: the main plane is vertical, it must not be taken.
    level = camera_pose(pitch_down_deg=0.0)
    depth, label, K = render([], wall=Wall(1.2), floor=False, T_base_camera=level)
    assert (label == WALL).mean() > 0.8
    with pytest.raises(SegmentationError, match="no floor"):
        calibrate_floor(depth, K, level)
    with pytest.raises(SegmentationError, match="no floor"):
        calibrate_floor(np.zeros_like(depth), K, level)


# --- steps 1-8 ------------------------------------------------------------------------------------------------


def check_objects_found(clusters, depth, label, K, which_in_order, tolerance_m=0.03):
    """Each cluster is one object (in the given order): centroid within tolerance of the visible one, pixels
    almost all the object's own and almost all of the object's pixels above the floor tolerance."""
    assert len(clusters) == len(which_in_order)
    T = camera_pose()
    points, pixels = depth_to_points_cam(depth, K)
    heights = (points @ T[:3, :3].T + T[:3, 3])[:, 2]
    above = np.zeros(depth.size, bool)
    above[pixels[heights > 0.03]] = True
    for cluster, which in zip(clusters, which_in_order):
        truth = visible_centroid_base(depth, label, which, K, T)
        assert np.linalg.norm(cluster.centroid_base_m - truth) < tolerance_m, (which, cluster.centroid_base_m, truth)
        own = label.ravel()[cluster.pixels] == which
        assert own.mean() > 0.97
        object_pixels = np.flatnonzero((label.ravel() == which) & above)
        assert np.isin(object_pixels, cluster.pixels).mean() > 0.97
        # the bounding box is that of the pixels; the points and normals are the (downsampled) camera-frame cloud
        cols, rows = cluster.pixels % K.width_px, cluster.pixels // K.width_px
        assert cluster.bbox_px == (cols.min(), rows.min(), cols.max(), rows.max())
        assert cluster.points_cam.dtype == np.float32 and cluster.normals_cam.shape == cluster.points_cam.shape
        assert np.all(np.diff(cluster.pixels) > 0)
        # normals are unit and turned towards the camera
        np.testing.assert_allclose(np.linalg.norm(cluster.normals_cam, axis=1), 1.0, atol=1e-4)
        assert (np.sum(cluster.normals_cam * cluster.points_cam, axis=1) < 0).all()


def test_segment_finds_the_box_and_the_cylinder_and_removes_the_wall(scene, segmenter):
    depth, label, K = scene
    clusters = segmenter.segment(depth)
    # ordered by bearing, right to left: the cylinder (y < 0) first
    check_objects_found(clusters, depth, label, K, [4, 3])
    clustered = np.concatenate([c.pixels for c in clusters])
    assert not np.isin(label.ravel()[clustered], [FLOOR, WALL]).any()
    assert set(segmenter.last_timing_ms) == set(TIMING_KEYS)
    assert all(v >= 0 for v in segmenter.last_timing_ms.values())


def test_without_wall_removal_the_wall_would_be_a_cluster(scene, segmenter):
    depth, label, K = scene
    # (the wall spans the image: the border test would reject it too, so that test is off here)
    keep_walls = Segmenter(K, camera_pose(), segmenter.floor, SegmentationParams(wall_max_planes=0,
                                                                                 border_margin_px=0))
    clusters = keep_walls.segment(depth)
    assert any((label.ravel()[c.pixels] == WALL).mean() > 0.5 for c in clusters)


def test_segment_is_deterministic(scene, segmenter):
    depth, _, _ = scene
    rng = np.random.default_rng(5)
    noisy = np.where(depth > 0, depth + rng.normal(0.0, 0.003, depth.shape), 0).astype(np.float32)
    first, second = segmenter.segment(noisy), segmenter.segment(noisy)
    assert len(first) == len(second) == 2
    for a, b in zip(first, second):
        np.testing.assert_array_equal(a.pixels, b.pixels)
        np.testing.assert_array_equal(a.points_cam, b.points_cam)
        np.testing.assert_array_equal(a.normals_cam, b.normals_cam)
        np.testing.assert_array_equal(a.centroid_base_m, b.centroid_base_m)


def test_segment_with_depth_noise_at_320x240():
    depth, label, K = render([BOX, CYLINDER], width_px=320, height_px=240)
    rng = np.random.default_rng(2)
    noisy = np.where(depth > 0, depth + rng.normal(0.0, 0.004, depth.shape), 0).astype(np.float32)
    floor = calibrate_floor(noisy, K, camera_pose())
    assert abs(floor.offset_m - CAMERA_HEIGHT_M) < 0.01
    clusters = Segmenter(K, camera_pose(), floor).segment(noisy)
    assert len(clusters) == 2
    for cluster, which in zip(clusters, [4, 3]):
        truth = visible_centroid_base(depth, label, which, K, camera_pose())
        assert np.linalg.norm(cluster.centroid_base_m - truth) < 0.03
        assert (label.ravel()[cluster.pixels] == which).mean() > 0.95


def test_a_flat_backed_object_is_not_taken_for_a_wall(segmenter):
    slab = Box(1.5, 0.0, 0.15, 0.5, 0.7)  # 0.5 wide, 0.7 tall, its 0.5 x 0.7 face to the camera
    depth, label, K = render([slab])
    clusters = segmenter.segment(depth)
    check_objects_found(clusters, depth, label, K, [3])
    # the size test is what keeps it: with walls as narrow as 0.4 m its face goes as a wall
    narrow = Segmenter(K, camera_pose(), segmenter.floor, SegmentationParams(wall_min_width_m=0.4))
    face = np.flatnonzero(label.ravel() == 3)
    left = narrow.segment(depth)
    assert sum(np.isin(face, c.pixels).sum() for c in left) < 0.2 * face.size


def test_normals_are_those_of_the_surfaces(segmenter):
    slab = Box(1.5, 0.0, 0.15, 0.5, 0.7)
    depth, _, K = render([slab])
    (cluster,) = segmenter.segment(depth)
    T = camera_pose()
    points_base = cluster.points_cam.astype(float) @ T[:3, :3].T + T[:3, 3]
    normals_base = cluster.normals_cam.astype(float) @ T[:3, :3].T
    # the front face x = 1.425, away from its rims: the normal is -x (towards the camera)
    face = (np.abs(points_base[:, 0] - 1.425) < 0.005) & (np.abs(points_base[:, 1]) < 0.2) & \
        (points_base[:, 2] > 0.1) & (points_base[:, 2] < 0.6)
    assert face.sum() > 100
    errors_deg = np.degrees(np.arccos(np.clip(normals_base[face] @ [-1.0, 0.0, 0.0], -1, 1)))
    assert np.median(errors_deg) < 2.0 and np.percentile(errors_deg, 95) < 10.0


def test_a_wall_split_by_the_objects_in_front_of_it_is_still_removed(segmenter):
    # The slab and the cylinder hide the wall from the floor to the top of the image: its visible parts are
    # narrower than a wall one by one, and only what stands in front of it joins them.
    slab = Box(2.0, 0.0, 0.15, 0.5, 0.7)
    depth, label, K = render([BOX, CYLINDER, slab])
    wall_columns = np.flatnonzero((label == WALL).any(axis=0))
    assert np.diff(wall_columns).max() > 1  # some columns show no wall at all
    clusters = segmenter.segment(depth)
    check_objects_found(clusters, depth, label, K, [4, 5, 3])


def test_flat_faces_side_by_side_are_not_one_wall(segmenter):
    # Two 0.5 m wide, 0.7 m tall slabs in one plane, 0.3 m apart: 1.3 m of coplanar faces in all, but the gap
    # between them shows the wall behind, so they are two pieces, each narrower than a wall.
    left, right = Box(1.5, 0.4, 0.15, 0.5, 0.7), Box(1.5, -0.4, 0.15, 0.5, 0.7)
    depth, label, K = render([left, right])
    check_objects_found(segmenter.segment(depth), depth, label, K, [4, 3])


def test_points_beyond_three_metres_are_dropped(segmenter):
    near, far = Box(1.5, 0.2, 0.4, 0.4, 0.5), Box(3.4, -0.4, 0.4, 0.4, 0.6)
    depth, label, K = render([near, far], wall=Wall(4.5))
    assert (label == 4).sum() > 50  # the far box is in view
    clusters = segmenter.segment(depth)
    check_objects_found(clusters, depth, label, K, [3])
    assert np.linalg.norm(clusters[0].points_cam, axis=1).max() <= 3.0 + 1e-6
    # with a longer range, the far box (and the wall, too narrow to be one at 4.5 m within 5 m) come back
    longer = Segmenter(K, camera_pose(), segmenter.floor, SegmentationParams(max_range_m=5.0))
    assert any((label.ravel()[c.pixels] == 4).mean() > 0.9 for c in longer.segment(depth))


def test_an_object_cut_by_the_left_border_is_rejected(segmenter):
    inside, cut = Box(1.5, -0.3, 0.4, 0.4, 0.5), Box(1.5, 0.95, 0.4, 0.4, 0.5)
    depth, label, K = render([inside, cut])
    assert (label[:, 0] == 4).any() and (label == 4).sum() > 100  # the second box is cut by the left border
    clusters = segmenter.segment(depth)
    check_objects_found(clusters, depth, label, K, [3])
    # moved to the right, into the picture, it is found
    depth, label, K = render([inside, Box(1.5, 0.4, 0.4, 0.4, 0.5)])
    assert not (label[:, :8] == 4).any()
    check_objects_found(segmenter.segment(depth), depth, label, K, [3, 4])


def test_tall_objects_cut_by_the_top_border_are_kept(segmenter):
    tall = Cylinder(1.2, 0.0, 0.15, 1.5)
    depth, label, K = render([tall])
    assert (label[0] == 3).any()  # cut by the top border
    check_objects_found(segmenter.segment(depth), depth, label, K, [3])


def test_an_empty_frame_gives_no_clusters(segmenter):
    depth = np.zeros((segmenter.intrinsics.height_px, segmenter.intrinsics.width_px), np.float32)
    assert segmenter.segment(depth) == []
    assert segmenter.last_timing_ms["total"] >= 0


def test_floor_plane_is_used_as_calibrated(scene):
    """A floor 5 cm too low leaves a floor band that no object explains: the segmenter trusts its calibration."""
    depth, label, K = scene
    normal, height = true_floor(camera_pose())
    good = Segmenter(K, camera_pose(), FloorPlane(normal, height)).segment(depth)
    assert len(good) == 2
    bad = Segmenter(K, camera_pose(), FloorPlane(normal, height + 0.05)).segment(depth)
    assert any((label.ravel()[c.pixels] == FLOOR).mean() > 0.5 for c in bad)

"""Camera placement (rigbench.algorithms.placement.optimise): optima derived from eq. 2 and eq. 3 for planted paths,
the iterative form of eq. 5 and its cost, feasible regions, the 3-D form, pixels on target, and refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.placement.observability import Form3D, camera_value, observability_2d
from rigbench.algorithms.placement.optimise import (
    CameraPose2D,
    CameraPose3D,
    FeasibleRegion,
    RegionError,
    Search2D,
    Search3D,
    pixels_on_target,
    place_cameras_2d,
    place_cameras_3d,
    place_cameras_joint_2d,
)
from rigbench.algorithms.placement.paths import PathError, PathSegment, PlacementError, paths_array
from rigbench.algorithms.types import CameraIntrinsics

WIDTH_PX = 320
LENS = CameraIntrinsics(WIDTH_PX, 240, 400.0, 400.0, 160.0, 120.0)  # f / w = 1.25
SQUARE = CameraIntrinsics(WIDTH_PX, 240, 320.0, 320.0, 160.0, 120.0)  # f / w = 1
FAST = Search2D(spacing_m=0.5, yaw_steps=36)
PATH = PathSegment(phi_rad=math.radians(30.0), x_m=2.0, y_m=-1.0, length_m=4.0)


def _d0(path: PathSegment, intrinsics: CameraIntrinsics) -> float:
    return path.length_m * intrinsics.fx_px / intrinsics.width_px  # eq. 2


def _geometry(pose, path: PathSegment):
    """Distance to the path's centre, |cos| of the angle to its normal, and the angle between the view and CP."""
    cp = np.array([path.x_m - pose.x_m, path.y_m - pose.y_m])
    d = float(np.linalg.norm(cp))
    normal = np.array([-math.sin(path.phi_rad), math.cos(path.phi_rad)])
    view_error = math.remainder(math.atan2(cp[1], cp[0]) - pose.yaw_rad, 2 * math.pi)
    return d, abs(float(cp @ normal)) / d, view_error


@pytest.mark.parametrize("intrinsics", [LENS, SQUARE])
def test_one_path_is_seen_broadside_from_d0_looking_at_its_middle(intrinsics):
    placement = place_cameras_2d([PATH], 1, FeasibleRegion.box(-10, -10, 10, 10), intrinsics, FAST)
    d, cos_theta, view_error = _geometry(placement.poses[0], PATH)
    assert d == pytest.approx(_d0(PATH, intrinsics), rel=1e-3)
    assert cos_theta == pytest.approx(1.0, abs=1e-4)
    assert abs(view_error) < math.radians(0.5)
    assert placement.values[0] == pytest.approx(1.0, abs=2e-3) and placement.objective == placement.values[0]


def test_focal_length_sets_the_radius_of_the_optimum():
    near = place_cameras_2d([PATH], 1, FeasibleRegion.box(-12, -12, 12, 12), SQUARE, FAST).poses[0]
    far = place_cameras_2d([PATH], 1, FeasibleRegion.box(-12, -12, 12, 12),
                           CameraIntrinsics(WIDTH_PX, 240, 640.0, 640.0, 160.0, 120.0), FAST).poses[0]
    assert _geometry(far, PATH)[0] / _geometry(near, PATH)[0] == pytest.approx(2.0, rel=2e-3)


# Two perpendicular paths 8 m apart in x and 4 m in y, d0 = 4 m each (f / w = 1): a camera broadside to one still
# sees the other at an angle, but no pose sees both broadside.
PERPENDICULAR = [PathSegment(0.0, 0.0, 0.0, 4.0), PathSegment(math.pi / 2, 8.0, 4.0, 4.0)]
WIDE = FeasibleRegion.box(-6, -6, 14, 10)


def test_one_camera_sits_where_both_perpendicular_paths_are_seen():
    placement = place_cameras_2d(PERPENDICULAR, 1, WIDE, SQUARE, FAST)
    g = placement.observability[0]
    assert (g > 0).all()
    assert placement.objective > 1.0  # more than any one path alone can give (G <= 1)


def test_two_cameras_split_the_perpendicular_paths():
    one = place_cameras_2d(PERPENDICULAR, 1, WIDE, SQUARE, FAST)
    two = place_cameras_2d(PERPENDICULAR, 2, WIDE, SQUARE, FAST)
    g = two.observability
    assert set(np.argmax(g, axis=1)) == {0, 1}
    assert g.max(axis=1).min() > 0.98
    assert two.objective > one.objective and two.objective == pytest.approx(sum(two.values))
    # eq. 5: the second camera's value counts only what the first one left unseen.
    assert two.values[1] == pytest.approx(float(g[1] @ (1 - g[0])))
    for pose, row in zip(two.poses, g):  # each from d0 of the path it sees best
        path = PERPENDICULAR[int(np.argmax(row))]
        assert _geometry(pose, path)[0] == pytest.approx(_d0(path, SQUARE), rel=0.01)


def test_feasible_region_holds_the_result_and_it_beats_every_grid_point():
    # The unconstrained optima sit 5 m either side of the path's centre, on its normal; the region excludes both.
    path = PathSegment(0.0, 0.0, 0.0, 4.0)
    region = FeasibleRegion.box(3.0, 1.0, 9.0, 4.0)
    placement = place_cameras_2d([path], 1, region, LENS, FAST)
    pose = placement.poses[0]
    assert region.contains([[pose.x_m, pose.y_m]])[0]
    for spacing_m, yaw_steps, tolerance in ((FAST.spacing_m, FAST.yaw_steps, 1e-12), (0.1, 360, 1e-3)):
        grid = region.grid(spacing_m)
        yaws = np.linspace(-math.pi, math.pi, yaw_steps, endpoint=False)
        g = observability_2d(grid[:, :1], grid[:, 1:], yaws[None, :], paths_array([path]), focal_px=LENS.fx_px,
                             width_px=LENS.width_px)
        assert placement.values[0] >= float(g.max()) - tolerance
    assert placement.values[0] < 1.0  # the constraint costs something


def test_a_polygonal_region_holds_every_camera():
    triangle = FeasibleRegion((np.array([[-9.0, 6.0], [9.0, 6.0], [0.0, 12.0]]),))
    placement = place_cameras_2d(PERPENDICULAR, 3, triangle, SQUARE, FAST)
    assert triangle.contains([[p.x_m, p.y_m] for p in placement.poses]).all()


def test_eq_5_costs_k_m_evaluations_per_camera():
    rng = np.random.default_rng(0)
    paths = [PathSegment(float(phi), float(x), float(y), float(l)) for phi, x, y, l in
             zip(rng.uniform(-3, 3, 6), rng.uniform(-4, 4, 6), rng.uniform(-4, 4, 6), rng.uniform(2, 5, 6))]
    region = FeasibleRegion.box(-10, -10, 10, 10)
    search = Search2D(spacing_m=1.0, yaw_steps=24, refine=False)
    k = len(region.grid(search.spacing_m)) * search.yaw_steps
    for n in (1, 2, 4, 8):
        assert place_cameras_2d(paths, n, region, SQUARE, search).evaluations == n * k * len(paths)
    for m in (1, 3):
        assert place_cameras_2d(paths[:m], 2, region, SQUARE, search).evaluations == 2 * k * m
    refined = place_cameras_2d(paths, 4, region, SQUARE, Search2D(spacing_m=1.0, yaw_steps=24, refine_max_evals=50))
    assert 4 * k * len(paths) < refined.evaluations <= 4 * (k + 51) * len(paths)


def test_joint_search_is_the_grid_optimum_at_k_to_the_n_cost():
    region = FeasibleRegion.box(-6, -6, 14, 10)
    spacing_m, yaw_steps = 2.0, 12
    greedy = place_cameras_2d(PERPENDICULAR, 2, region, SQUARE, Search2D(spacing_m, yaw_steps, refine=False))
    joint = place_cameras_joint_2d(PERPENDICULAR, 2, region, SQUARE, spacing_m=spacing_m, yaw_steps=yaw_steps)
    k = len(region.grid(spacing_m)) * yaw_steps
    assert joint.evaluations == 2 * k ** 2 * len(PERPENDICULAR)
    assert joint.objective >= greedy.objective - 1e-12
    assert joint.objective == pytest.approx(sum(joint.values))
    one = place_cameras_joint_2d(PERPENDICULAR, 1, region, SQUARE, spacing_m=spacing_m, yaw_steps=yaw_steps)
    single = place_cameras_2d(PERPENDICULAR, 1, region, SQUARE, Search2D(spacing_m, yaw_steps, refine=False))
    assert one.objective == pytest.approx(single.objective) and one.evaluations == single.evaluations


def test_a_later_camera_with_nothing_left_to_see_is_placed_by_eq_4():
    # One short path, region so small that camera 1 sees it completely from the grid: G = 1, nothing left.
    path = PathSegment(0.0, 0.0, 0.0, 4.0)
    region = FeasibleRegion.box(-0.5, -4.0, 0.5, -3.5)  # holds (0, -4): d0 = 4 m broadside, on the grid
    placement = place_cameras_2d([path], 2, region, SQUARE, Search2D(spacing_m=0.5, yaw_steps=4, refine=False))
    assert placement.observability[0, 0] == pytest.approx(1.0)
    assert placement.values[1] == pytest.approx(0.0, abs=1e-12)
    assert placement.observability[1, 0] > 0.0  # it still faces the path rather than a grid corner


def test_3d_one_path_camera_at_path_height_when_the_height_is_free():
    region = FeasibleRegion.box(-8, -8, 8, 8)
    search = Search3D(focal_px=(400.0,), z_m=(1.0, 2.0, 3.0), form=Form3D.PROJECTION, spacing_m=0.5)
    placement = place_cameras_3d([PATH], 1, region, LENS, search)
    pose = placement.poses[0]
    # Section 5.2: cos beta = 1 at the path's height. G falls off as beta^2 / 2 around it, so 0.1 m (beta = 0.02 rad
    # at d0 = 5 m) costs 2e-4 of G: the refinement's flat direction, hence the tolerance.
    assert pose.z_m == pytest.approx(1.0, abs=0.1)
    assert pose.tilt_rad == pytest.approx(-math.atan2(pose.z_m - 1.0, 5.0), abs=0.01)
    assert placement.values[0] > 0.999
    assert _geometry(pose, PATH)[0] == pytest.approx(_d0(PATH, LENS), rel=2e-3)


def test_3d_delta_raises_the_camera_to_elevation_delta_at_d0():
    delta = math.radians(35.0)
    region = FeasibleRegion.box(-8, -8, 8, 8)
    search = Search3D(focal_px=(400.0,), z_m=(1.0, 2.5, 4.0, 5.5), delta_rad=delta, spacing_m=0.5)
    pose = place_cameras_3d([PATH], 1, region, LENS, search).poses[0]
    offset = np.array([pose.x_m - PATH.x_m, pose.y_m - PATH.y_m, pose.z_m - search.path_height_m])
    distance = float(np.linalg.norm(offset))
    assert distance == pytest.approx(_d0(PATH, LENS), rel=0.01)
    assert math.asin(offset[2] / distance) == pytest.approx(delta, abs=math.radians(2.0))
    assert pose.tilt_rad == pytest.approx(-delta, abs=math.radians(2.0))  # looking at the path's centre


def test_3d_tripod_heights_keep_the_camera_within_their_range():
    search = Search3D(focal_px=(400.0,), spacing_m=1.0, yaw_steps=24, refine_max_evals=500)  # heights 1.4-1.6 m
    placement = place_cameras_3d(PERPENDICULAR, 2, WIDE, LENS, search)
    assert all(1.4 <= p.z_m <= 1.6 and -math.pi / 2 <= p.tilt_rad <= 0.0 for p in placement.poses)
    assert placement.objective > 1.0


def test_pose_frame_and_pixels_on_target():
    d0 = _d0(PATH, SQUARE)
    normal = np.array([-math.sin(PATH.phi_rad), math.cos(PATH.phi_rad)])
    x, y = np.array([PATH.x_m, PATH.y_m]) + d0 * normal
    yaw = math.atan2(-normal[1], -normal[0])
    pose = CameraPose2D(x, y, yaw).lifted(z_m=1.0, tilt_rad=0.0, focal_px=SQUARE.fx_px)
    T = pose.T_world_camera()
    assert np.allclose(T[:3, :3].T @ T[:3, :3], np.eye(3)) and np.isclose(np.linalg.det(T[:3, :3]), 1.0)
    assert np.allclose(T[:3, 2], [-normal[0], -normal[1], 0.0]) and np.allclose(T[:3, 1], [0, 0, -1])
    # At d0 a broadside path just fills the image width (the meaning of eq. 2).
    assert pixels_on_target(pose, SQUARE, PATH) == pytest.approx(WIDTH_PX)
    far = CameraPose3D(*(np.array([PATH.x_m, PATH.y_m]) + 2 * d0 * normal), 1.0, yaw, 0.0, SQUARE.fx_px)
    assert pixels_on_target(far, SQUARE, PATH) == pytest.approx(WIDTH_PX / 2)
    zoomed = CameraPose3D(far.x_m, far.y_m, 1.0, yaw, 0.0, 4 * SQUARE.fx_px)
    assert pixels_on_target(zoomed, SQUARE, PATH) == pytest.approx(WIDTH_PX)  # clipped to the image
    away = CameraPose3D(x, y, 1.0, yaw + math.pi, 0.0, SQUARE.fx_px)
    assert pixels_on_target(away, SQUARE, PATH) == 0.0
    above = CameraPose3D(x, y, 1.0, yaw, 0.0, SQUARE.fx_px)
    assert pixels_on_target(above, SQUARE, PATH, height_m=1.0 + 2 * d0) == 0.0  # out of the top of the image


def test_grid_values_are_the_observability_at_the_returned_poses():
    placement = place_cameras_2d(PERPENDICULAR, 3, WIDE, SQUARE, FAST)
    s = paths_array(PERPENDICULAR)
    for i, pose in enumerate(placement.poses):
        g = observability_2d(pose.x_m, pose.y_m, pose.yaw_rad, s, focal_px=SQUARE.fx_px, width_px=WIDTH_PX)
        assert np.allclose(g, placement.observability[i])
        weights = np.prod(1 - placement.observability[:i], axis=0)
        assert float(camera_value(g, weights)) == pytest.approx(placement.values[i])


@pytest.mark.parametrize("make, error, field", [
    (lambda: FeasibleRegion(()), RegionError, "at least one polygon"),
    (lambda: FeasibleRegion((np.array([[0.0, 0.0], [1.0, 1.0]]),)), RegionError, r"polygons_xy_m\[0\]"),
    (lambda: FeasibleRegion((np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]),)), RegionError, "no area"),
    (lambda: FeasibleRegion((np.array([[0.0, 0.0], [1.0, np.nan], [2.0, 0.0]]),)), RegionError, "finite"),
    (lambda: place_cameras_2d([PATH], 1, FeasibleRegion((np.array([[0.0, 0.2], [0.2, 0.0], [0.2, 0.2]]),)), LENS,
                              Search2D(spacing_m=0.5)), RegionError, "spacing_m"),
    (lambda: place_cameras_2d([PATH], 1, FeasibleRegion.box(1.0, -2.0, 3.0, 0.0), LENS, FAST), RegionError,
     "no feasible position observes any path"),
    (lambda: place_cameras_2d([], 1, FeasibleRegion.box(-5, -5, 5, 5), LENS, FAST), PathError, "paths"),
    (lambda: place_cameras_2d([PATH], 0, FeasibleRegion.box(-5, -5, 5, 5), LENS, FAST), PlacementError, "n_cameras"),
    (lambda: PathSegment(float("nan"), 0.0, 0.0, 4.0), PathError, "phi_rad"),
    (lambda: Search2D(spacing_m=float("nan")), PlacementError, "spacing_m"),
    (lambda: Search3D(focal_px=()), PlacementError, "focal_px"),
    (lambda: Search3D(focal_px=(400.0,), delta_rad=-0.1), PlacementError, "delta_rad"),
    (lambda: Search3D(focal_px=(400.0,), form="sideways"), PlacementError, "form"),
])
def test_bad_input_is_refused_naming_the_field(make, error, field):
    with pytest.raises(error, match=field):
        make()

"""Camera robots (paper 002 section 4.3): the marker plane's homography, finding two-coloured markers, driving to a
pose, and one path per line walked."""

from __future__ import annotations

import math

import cv2
import numpy as np

from rigbench.algorithms.homography import apply_homography
from rigbench.algorithms.placement import PathSegment, merge_paths
from rigbench.algorithms.placement.carts import GoToPose, find_carts, identify, lift_homography
from rigbench.algorithms.types import Pose2D

# A camera 8 m up at (0, -10), looking north and 35 deg down; 640 x 480, f = 500 px.
K = np.array([[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]])
_down = math.radians(35.0)
_forward = np.array([0.0, math.cos(_down), -math.sin(_down)])
_right = np.array([1.0, 0.0, 0.0])
R_CAMERA_WORLD = np.vstack([_right, np.cross(_forward, _right), _forward])  # rows: camera x, y, z in the world
CENTRE = np.array([0.0, -10.0, 8.0])


def _project(points_w: np.ndarray) -> np.ndarray:
    p = (points_w - CENTRE) @ R_CAMERA_WORLD.T @ K.T
    return p[:, :2] / p[:, 2:3]


def _ground_homography() -> np.ndarray:
    ground = np.array([[-3.0, -2.0], [3.0, -2.0], [3.0, 4.0], [-3.0, 4.0]])
    image = _project(np.column_stack([ground, np.zeros(4)]))
    return np.linalg.inv(cv2.getPerspectiveTransform(ground.astype(np.float32), image.astype(np.float32)))


def test_the_lifted_homography_maps_pixels_to_points_at_that_height() -> None:
    H_lift = lift_homography(_ground_homography(), K, 0.5)
    points = np.array([[-2.0, 1.0, 0.5], [2.5, 3.0, 0.5], [0.0, -1.0, 0.5]])
    xy, ok = apply_homography(H_lift, _project(points))
    assert ok.all()
    np.testing.assert_allclose(xy, points[:, :2], atol=1e-6)
    # the ground homography puts the same pixels farther from the camera: the parallax the lift removes
    flat, _ = apply_homography(_ground_homography(), _project(points))
    assert (flat[:, 1] > points[:, 1] + 0.05).all()


def _marker_image(poses: list[tuple[float, float, float]]) -> np.ndarray:
    image = np.full((480, 640, 3), 90, np.uint8)
    for x, y, yaw in poses:
        d = np.array([math.cos(yaw), math.sin(yaw)])
        n = np.array([-d[1], d[0]])
        for sign, rgb in ((1, (255, 128, 0)), (-1, (0, 64, 255))):
            c = np.array([x, y]) + sign * 0.09 * d
            quad = np.array([c + a * 0.09 * d + b * 0.14 * n for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
            px = _project(np.column_stack([quad, np.full(4, 0.108)]))
            cv2.fillConvexPoly(image, np.round(px - 0.5).astype(np.int32), rgb)
    return image


def test_markers_give_each_robots_position_and_heading() -> None:
    truth = [(-2.0, 1.0, math.radians(30.0)), (2.0, 3.0, math.radians(-120.0))]
    H_lift = lift_homography(_ground_homography(), K, 0.108)
    found = find_carts(_marker_image(truth), H_lift)
    assert len(found) == 2
    named = identify(found, {"a": Pose2D(-1.8, 1.2, 0.0), "b": Pose2D(2.2, 2.9, 0.0)})
    for name, (x, y, yaw) in zip("ab", truth):
        assert math.dist(named[name].xy_m, (x, y)) < 0.05
        assert abs(math.remainder(named[name].yaw_rad - yaw, 2 * math.pi)) < math.radians(8.0)


def test_no_markers_no_robots() -> None:
    assert find_carts(np.full((480, 640, 3), 90, np.uint8), lift_homography(_ground_homography(), K, 0.1)) == []


def test_the_controller_drives_a_unicycle_to_the_pose() -> None:
    goal = Pose2D(3.0, -2.0, math.radians(100.0))
    driver = GoToPose(goal)
    x, y, yaw, dt = 0.0, 0.0, math.radians(170.0), 0.1
    for _ in range(1000):
        command = driver.step(Pose2D(x, y, yaw))
        yaw += command.omega_rad_s * dt
        x += command.v_m_s * math.cos(yaw) * dt
        y += command.v_m_s * math.sin(yaw) * dt
        if driver.arrived:
            break
    assert driver.arrived
    assert math.dist((x, y), (goal.x_m, goal.y_m)) <= 0.05
    assert abs(math.remainder(yaw - goal.theta_rad, 2 * math.pi)) <= math.radians(2.0)


def test_pacing_legs_become_one_path_and_other_lines_stay_apart() -> None:
    legs = [PathSegment(0.0, -3.0, 0.05, 4.0), PathSegment(math.pi, -3.1, -0.05, 3.8), PathSegment(0.02, -2.9, 0.0, 3.9)]
    across = PathSegment(math.pi / 2, 3.0, 2.7, 4.5)
    parallel = PathSegment(0.0, -3.0, 2.0, 4.0)  # 2 m beside the legs: another line
    merged = merge_paths([*legs, across, parallel])
    assert len(merged) == 3
    one = min(merged, key=lambda p: math.dist((p.x_m, p.y_m), (-3.0, 0.0)))
    assert abs(math.remainder(one.phi_rad, math.pi)) < math.radians(3.0) and 3.8 <= one.length_m <= 4.3


def test_a_track_that_jumps_to_another_person_is_cut_there() -> None:
    from rigbench.algorithms.placement import paths_from_track

    t = np.arange(40) / 10.0
    first = np.column_stack([np.linspace(-6.0, -2.0, 20), np.zeros(20)])  # one person's walk
    second = np.column_stack([np.linspace(4.0, 8.0, 20), np.full(20, 0.2)])  # another's on the same line, 6 m on
    paths = paths_from_track(np.vstack([first, second]), t)
    # one straight run by its ends (13 m); two walks of 4 m by its steps
    assert len(paths) == 2 and all(3.9 < p.length_m < 4.1 for p in paths)


def test_an_arrived_robot_stays_put_under_heading_noise() -> None:
    goal = Pose2D(0.0, 0.0, 0.0)
    driver = GoToPose(goal)
    rng = np.random.default_rng(0)
    assert driver.step(Pose2D(0.0, 0.0, math.radians(1.0))) == driver.step(Pose2D(0.0, 0.0, math.radians(1.0)))
    assert driver.arrived
    for _ in range(200):  # the estimate wanders by 5 deg; the robot is where it should be
        command = driver.step(Pose2D(0.01, -0.01, math.radians(5.0) * rng.standard_normal() / 2))
        assert driver.arrived and command.v_m_s == 0.0 and command.omega_rad_s == 0.0

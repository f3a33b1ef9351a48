"""The image <-> ground homography: recovered from markers of a camera built here, refused when degenerate."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.algorithms.tracking.bench import SyntheticCamera
from rigbench.algorithms.tracking.ground import (GroundCalibrationParams, GroundHomography, HomographyError,
                                                 calibrate_ground_homography, foot_points_px)

CAMERA = SyntheticCamera(720, 480)  # 8 m up, 30 deg down, 60 deg horizontal field of view
MARKERS_GROUND_M = np.array([[-4.0, 10.0], [4.0, 10.0], [5.0, 20.0], [-5.0, 20.0], [0.0, 15.0], [2.0, 12.0]])


def _pixels(xy_ground_m: np.ndarray) -> np.ndarray:
    return CAMERA.project(np.column_stack([xy_ground_m, np.zeros(len(xy_ground_m))]))[0]


def _normalised(H: np.ndarray) -> np.ndarray:
    return H / H[2, 2]


def test_four_markers_give_the_camera_homography() -> None:
    ground = calibrate_ground_homography(_pixels(MARKERS_GROUND_M[:4]), MARKERS_GROUND_M[:4])
    # the projections are exact; cv2.findHomography's solver is accurate to about 1e-6 relative (measured 4e-7),
    # a thousandth of a pixel at 720 x 480
    np.testing.assert_allclose(_normalised(ground.H_image_ground), _normalised(CAMERA.H_image_ground), rtol=1e-6,
                               atol=1e-6)
    probe_m = np.array([[0.3, 11.0], [-2.5, 17.5], [6.0, 25.0]])
    xy, valid = ground.image_to_ground(_pixels(probe_m))
    assert valid.all()
    np.testing.assert_allclose(xy, probe_m, atol=1e-5)  # 1e-6 relative at 25 m
    uv, in_front = ground.ground_to_image(probe_m)
    assert in_front.all()
    np.testing.assert_allclose(uv, _pixels(probe_m), atol=1e-3)
    assert ground.rmse_px == pytest.approx(0.0, abs=1e-3)  # four points fit exactly, up to the solver's 1e-6


def test_ransac_drops_a_misplaced_marker() -> None:
    uv = _pixels(MARKERS_GROUND_M)
    uv[4] += (12.0, -9.0)  # 15 px off: five times the RANSAC threshold
    ground = calibrate_ground_homography(uv, MARKERS_GROUND_M)
    assert ground.inliers.tolist() == [True, True, True, True, False, True]
    xy, _ = ground.image_to_ground(_pixels(MARKERS_GROUND_M[4:5]))
    np.testing.assert_allclose(xy, MARKERS_GROUND_M[4:5], atol=1e-6)


def test_points_above_the_horizon_have_no_ground_point() -> None:
    ground = CAMERA.homography()
    # the horizon is 30 deg above the optical axis: row 240 - f tan(30 deg) = 240 - 360 = -120, above the image;
    # a point 200 rows further up is beyond it
    _, valid = ground.image_to_ground([[360.0, -320.0], [360.0, 400.0]])
    assert valid.tolist() == [False, True]


def test_a_courtyard_camera_is_well_conditioned() -> None:
    # the claim behind max_condition's default: normalised condition numbers of real views stay below ~1e3
    strict = GroundCalibrationParams(max_condition=1e3)
    calibrate_ground_homography(_pixels(MARKERS_GROUND_M), MARKERS_GROUND_M, strict)
    GroundHomography.from_matrix(np.linalg.inv(CAMERA.H_image_ground), width_px=720, height_px=480, params=strict)


def test_foot_point_is_the_bottom_centre() -> None:
    np.testing.assert_array_equal(foot_points_px([[10, 20, 4, 6], [0, 0, 1, 1]]), [[12.0, 26.0], [0.5, 1.0]])


def test_jacobian_matches_finite_differences() -> None:
    ground = CAMERA.homography()
    uv = np.array([[100.0, 300.0], [500.0, 450.0]])
    J = ground.jacobian_ground_image(uv)
    h = 1e-4
    for axis in range(2):
        step = np.zeros(2)
        step[axis] = h
        numeric = (ground.image_to_ground(uv + step)[0] - ground.image_to_ground(uv - step)[0]) / (2 * h)
        np.testing.assert_allclose(J[:, :, axis], numeric, rtol=1e-6)


def test_collinear_ground_markers_are_refused() -> None:
    line_m = np.array([[0.0, 10.0], [1.0, 12.0], [2.0, 14.0], [3.0, 16.0], [4.0, 18.0]])
    with pytest.raises(HomographyError, match="markers_ground_m.*collinear"):
        calibrate_ground_homography(_pixels(line_m), line_m)


def test_three_collinear_of_four_are_refused() -> None:
    xy = np.array([[-4.0, 10.0], [0.0, 10.0], [4.0, 10.0], [0.0, 20.0]])
    with pytest.raises(HomographyError, match="three of the four"):
        calibrate_ground_homography(_pixels(xy), xy)


def test_collinear_image_markers_are_refused() -> None:
    uv = np.array([[100.0, 200.0], [200.0, 250.0], [300.0, 300.0], [400.0, 350.0]])
    with pytest.raises(HomographyError, match="markers_image_px.*collinear"):
        calibrate_ground_homography(uv, MARKERS_GROUND_M[:4])


def test_a_singular_matrix_is_refused() -> None:
    H = np.linalg.inv(CAMERA.H_image_ground)
    H[1] = 2.0 * H[0]  # rank 2: every pixel maps onto the line y = 2 x
    with pytest.raises(HomographyError, match="H_ground_image is singular"):
        GroundHomography.from_matrix(H, width_px=720, height_px=480)


def test_an_ill_conditioned_fit_is_refused() -> None:
    with pytest.raises(HomographyError, match="ill-conditioned"):
        calibrate_ground_homography(_pixels(MARKERS_GROUND_M), MARKERS_GROUND_M,
                                    GroundCalibrationParams(max_condition=1.5))


def test_markers_across_the_horizon_are_refused() -> None:
    xy = np.array([[-4.0, 10.0], [4.0, 10.0], [3.0, -5.0], [-3.0, -6.0]])  # the last two are behind the camera
    with pytest.raises(HomographyError, match="both sides of the horizon"):
        calibrate_ground_homography(_pixels(xy), xy)


@pytest.mark.parametrize(("uv", "xy", "match"), [
    (np.zeros((3, 2)), np.zeros((3, 2)), "at least 4 markers"),
    (np.zeros((4, 2)), np.zeros((5, 2)), "same shape"),
    (np.zeros((4, 3)), np.zeros((4, 2)), r"markers_image_px must be \(N, 2\)"),
    (np.full((4, 2), np.nan), MARKERS_GROUND_M[:4], "markers_image_px must be finite"),
])
def test_bad_marker_arrays_are_refused(uv: np.ndarray, xy: np.ndarray, match: str) -> None:
    with pytest.raises(HomographyError, match=match):
        calibrate_ground_homography(uv, xy)


def test_a_matrix_of_the_wrong_shape_is_refused() -> None:
    with pytest.raises(HomographyError, match=r"H_ground_image must be a finite \(3, 3\)"):
        GroundHomography.from_matrix(np.eye(2), width_px=720, height_px=480)


def test_homography_error_is_a_value_error() -> None:
    assert issubclass(HomographyError, ValueError)

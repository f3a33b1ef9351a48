"""Floor homography calibration (paper 004 III-D) on images drawn analytically: no simulator.

The camera is the Pioneer floor camera's geometry (320 x 240, 80 deg HFOV, lens 0.19 m above the floor and 0.19 m
ahead of the base origin, pitched down 55 deg "near" or 22 deg "far"); its true H_image_floor = K [r1 r2 t] is
built here, and the markers are drawn as the projections of 6 cm squares with cv2.fillPoly on a light-grey floor.
`analytic_homography` and `draw_floor` are shared with test_free_space.py.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from rigbench.algorithms.slam.floor_calibration import (
    FloorHomography,
    MarkerSpec,
    calibrate_floor_homography,
    detect_markers,
)
from rigbench.algorithms.homography import normalised_condition
from rigbench.algorithms.slam.types import SlamInputError
from rigbench.algorithms.types import CameraIntrinsics

WIDTH_PX, HEIGHT_PX, HFOV_DEG = 320, 240, 80.0
LENS_HEIGHT_M, LENS_AHEAD_M = 0.19, 0.19
PITCH_DOWN_DEG = {"near": 55.0, "far": 22.0}
MARKER_HALF_SIZE_M = 0.03
FLOOR_GREY = 190
COLOURS = {"red": (220, 30, 30), "green": (30, 200, 40), "blue": (30, 50, 220), "yellow": (230, 220, 30),
           "magenta": (210, 30, 210), "cyan": (30, 210, 220)}


def intrinsics() -> CameraIntrinsics:
    """The simulator's convention (rigbench/sim/conventions.py): principal point at (W/2, H/2)."""
    f_px = WIDTH_PX / 2 / math.tan(math.radians(HFOV_DEG / 2))
    return CameraIntrinsics(WIDTH_PX, HEIGHT_PX, f_px, f_px, WIDTH_PX / 2, HEIGHT_PX / 2)


def analytic_homography(preset: str) -> np.ndarray:
    """True H_image_floor: base-frame floor (x, y, 1) to pixels, w = depth along the optical axis (> 0 in front)."""
    p = math.radians(PITCH_DOWN_DEG[preset])
    z_cam = np.array([math.cos(p), 0.0, -math.sin(p)])  # optical axis in the base frame
    x_cam = np.array([0.0, -1.0, 0.0])  # image right = base -y
    y_cam = np.cross(z_cam, x_cam)  # image down
    R_camera_base = np.stack([x_cam, y_cam, z_cam])
    lens_base = np.array([LENS_AHEAD_M, 0.0, LENS_HEIGHT_M])
    t_camera_base = -R_camera_base @ lens_base
    return intrinsics().K @ np.column_stack([R_camera_base[:, 0], R_camera_base[:, 1], t_camera_base])


def project(H: np.ndarray, xy: np.ndarray) -> np.ndarray:
    q = np.column_stack([xy, np.ones(len(xy))]) @ H.T
    return q[:, :2] / q[:, 2:]


def grey_floor(seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    noise = rng.normal(0.0, 2.0, (HEIGHT_PX, WIDTH_PX, 1))
    return np.clip(FLOOR_GREY + noise, 0, 255).astype(np.uint8).repeat(3, axis=2)


def draw_floor(image: np.ndarray, H: np.ndarray, polygon_xy_m: np.ndarray, rgb: tuple[int, int, int]) -> None:
    """Fill the projection of a floor polygon; cv2's pixel centres are integers, ours are at +0.5 (hence -0.5)."""
    uv = project(H, polygon_xy_m) - 0.5
    cv2.fillPoly(image, [np.round(uv * 16).astype(np.int32)], rgb, lineType=cv2.LINE_8, shift=4)


def square(x: float, y: float, half: float = MARKER_HALF_SIZE_M) -> np.ndarray:
    return np.array([[x - half, y - half], [x + half, y - half], [x + half, y + half], [x - half, y + half]])


def mat_image(preset: str, markers: dict[str, MarkerSpec], seed: int = 0) -> np.ndarray:
    H = analytic_homography(preset)
    image = grey_floor(seed)
    for spec in markers.values():
        draw_floor(image, H, square(spec.x_base_m, spec.y_base_m), spec.rgb)
    return image


# Marker layouts inside each preset's view (near sees about x 0.2-0.64 m, far from about 0.33 m to the horizon).
LAYOUT = {"near": [(0.30, 0.10), (0.30, -0.10), (0.50, 0.20), (0.50, -0.20), (0.40, 0.0), (0.55, 0.05)],
          "far": [(0.60, 0.25), (0.60, -0.25), (1.20, 0.40), (1.20, -0.40), (0.90, 0.0), (1.40, 0.10)]}


def mat(preset: str, n: int = 4) -> dict[str, MarkerSpec]:
    return {name: MarkerSpec(x, y, rgb) for (name, rgb), (x, y) in zip(list(COLOURS.items())[:n], LAYOUT[preset])}


def test_pose_helper_is_a_camera() -> None:
    # The lens projects to nothing (w = 0 there) and a point straight along the optical axis lands on (cx, cy).
    H = analytic_homography("near")
    p = math.radians(PITCH_DOWN_DEG["near"])
    x_axis = LENS_AHEAD_M + LENS_HEIGHT_M / math.tan(p)
    np.testing.assert_allclose(project(H, np.array([[x_axis, 0.0]]))[0], [WIDTH_PX / 2, HEIGHT_PX / 2], atol=1e-9)


@pytest.mark.parametrize("preset", ["near", "far"])
def test_four_markers_recover_the_homography(preset: str) -> None:
    markers = mat(preset, 4)
    fh = calibrate_floor_homography(mat_image(preset, markers), markers)
    H_true = analytic_homography(preset)
    assert set(fh.markers_used) == set(markers) and fh.markers_missing == ()
    centres = np.array([[m.x_base_m, m.y_base_m] for m in markers.values()])
    uv, in_front = fh.project(centres)
    assert in_front.all()
    # Centroid of a rasterised 6 cm square vs its projected centre: quantisation + projective bias, under 1 px.
    np.testing.assert_allclose(uv, project(H_true, centres), atol=1.0)
    # Other floor points across the view, beyond the mat too: the fitted H extrapolates to within 1.5 px.
    xs = np.linspace(0.25, 0.6, 6) if preset == "near" else np.linspace(0.5, 2.5, 6)
    ys = np.linspace(-0.1, 0.1, 5) if preset == "near" else np.linspace(-0.5, 0.5, 5)
    grid = np.array([[x, y] for x in xs for y in ys])
    uv_grid, _ = fh.project(grid)
    error_px = np.linalg.norm(uv_grid - project(H_true, grid), axis=1)
    assert error_px.max() < 1.5, error_px.max()
    np.testing.assert_allclose(fh.H_floor_image @ fh.H_image_floor, np.eye(3), atol=1e-9)


def test_more_markers_use_ransac_and_reject_a_misplaced_one() -> None:
    markers = mat("near", 6)
    image = mat_image("near", markers)
    # The table says cyan is 5 cm from where it lies: RANSAC must drop it and keep the other five.
    wrong = dict(markers, cyan=MarkerSpec(markers["cyan"].x_base_m + 0.05, markers["cyan"].y_base_m,
                                          markers["cyan"].rgb))
    fh = calibrate_floor_homography(image, wrong)
    assert fh.markers_rejected == ("cyan",)
    assert len(fh.markers_used) == 5
    assert fh.rmse_px < 0.5, fh.rmse_px
    centres = np.array([[m.x_base_m, m.y_base_m] for m in markers.values()])
    np.testing.assert_allclose(fh.project(centres)[0], project(analytic_homography("near"), centres), atol=1.0)


def test_in_front_is_false_behind_the_camera_and_above_the_horizon() -> None:
    markers = mat("far", 4)
    fh = calibrate_floor_homography(mat_image("far", markers), markers)
    # The far camera's principal plane crosses the floor at x = 0.19 - 0.19 tan(22 deg) ~ 0.11 m:
    # points behind that line (x = -0.5 m, or (0, 5) m off to the side) have w < 0.
    _, in_front = fh.project(np.array([[-0.5, 0.0], [2.0, 0.0], [0.0, 5.0]]))
    assert in_front.tolist() == [False, True, False]
    # The horizon of a camera pitched 22 deg down with f = 190.7 px is at v = cy - f tan(22) ~ 43 px: rows above it
    # do not see the floor.
    xy, on_floor = fh.back_project(np.array([[160.0, 10.0], [160.0, 200.0]]))
    assert on_floor.tolist() == [False, True]
    uv_back, _ = fh.project(xy[1:])
    np.testing.assert_allclose(uv_back[0], [160.0, 200.0], atol=1e-9)


@pytest.mark.parametrize("preset", ["near", "far"])
def test_a_real_floor_camera_is_well_conditioned(preset: str) -> None:
    # Backs CalibrationParams.max_condition's comment: a true floor camera is far below the 1e6 refusal.
    H = analytic_homography(preset)
    xy = np.array(LAYOUT[preset][:4])
    assert normalised_condition(H, xy, project(H, xy)) < 1e3


def test_missing_markers_are_named() -> None:
    markers = mat("near", 5)
    drawn = {k: markers[k] for k in ("red", "green", "blue")}
    with pytest.raises(SlamInputError, match=r"floor markers missing for calibration: yellow, magenta"):
        calibrate_floor_homography(mat_image("near", drawn), markers)


def test_four_found_of_five_is_enough_and_reports_the_missing_one() -> None:
    markers = mat("near", 5)
    drawn = {k: v for k, v in markers.items() if k != "magenta"}
    fh = calibrate_floor_homography(mat_image("near", drawn), markers)
    assert fh.markers_missing == ("magenta",)


def test_collinear_markers_are_refused() -> None:
    markers = {name: MarkerSpec(0.25 + 0.1 * i, 0.0, rgb) for i, (name, rgb) in enumerate(list(COLOURS.items())[:4])}
    with pytest.raises(SlamInputError, match="collinear"):
        calibrate_floor_homography(mat_image("near", markers), markers)


def test_three_of_four_collinear_is_refused() -> None:
    names = list(COLOURS)[:4]
    xy = [(0.30, -0.15), (0.40, 0.0), (0.50, 0.15), (0.35, 0.15)]  # the first three on one line
    markers = {n: MarkerSpec(x, y, COLOURS[n]) for n, (x, y) in zip(names, xy)}
    with pytest.raises(SlamInputError, match=r"three of the four floor markers \(red, green, blue\)"):
        calibrate_floor_homography(mat_image("near", markers), markers)


def test_a_marker_seen_twice_is_refused() -> None:
    markers = mat("near", 4)
    image = mat_image("near", markers)
    draw_floor(image, analytic_homography("near"), square(0.30, 0.0), markers["red"].rgb)  # as big as red itself
    with pytest.raises(SlamInputError, match="'red' detected twice"):
        calibrate_floor_homography(image, markers)


def test_two_markers_of_one_colour_on_one_blob_are_refused() -> None:
    markers = mat("near", 4)
    image = mat_image("near", markers)
    orange = MarkerSpec(0.45, 0.0, (225, 45, 25))  # hue within the tolerance of red's, not drawn
    with pytest.raises(SlamInputError, match="matched the same blob"):
        detect_markers(image, dict(markers, orange=orange))


def test_unsaturated_nominal_colour_and_bad_image_are_refused() -> None:
    markers = dict(mat("near", 4), grey=MarkerSpec(0.4, 0.0, (128, 128, 128)))
    with pytest.raises(SlamInputError, match="not a saturated colour"):
        detect_markers(mat_image("near", mat("near", 4)), markers)
    with pytest.raises(SlamInputError, match=r"\(H, W, 3\) uint8"):
        detect_markers(np.zeros((240, 320), np.uint8), mat("near", 4))


def test_detection_survives_shading() -> None:
    # Half the light on the whole mat: RGB halves, hue stays, so the same markers are found at the same places.
    markers = mat("near", 4)
    image = mat_image("near", markers)
    bright = detect_markers(image, markers)
    dim = detect_markers((image * 0.5).astype(np.uint8), markers)
    assert set(bright) == set(dim) == set(markers)
    for name in markers:
        np.testing.assert_allclose(dim[name], bright[name], atol=0.2)


def test_homography_type_checks_shapes() -> None:
    with pytest.raises(SlamInputError, match=r"\(3, 3\)"):
        FloorHomography(np.eye(2), np.eye(3), ("a",), 0.0)
    fh = FloorHomography(np.eye(3), np.eye(3), ("a",), 0.0)
    with pytest.raises(SlamInputError, match=r"\(N, 2\)"):
        fh.project(np.zeros((3, 3)))


def test_projective_bias_correction_matters_on_the_near_camera() -> None:
    # Raw blob centroids of 6 cm squares 0.3 m ahead sit 2-3 px off the projected centres (the near half of each
    # square looks bigger); the correction brings the marker centres back within 0.5 px.
    markers = mat("near", 4)
    image = mat_image("near", markers)
    uncorrected = {k: MarkerSpec(v.x_base_m, v.y_base_m, v.rgb, size_m=0.0) for k, v in markers.items()}
    centres = np.array([[m.x_base_m, m.y_base_m] for m in markers.values()])
    truth = project(analytic_homography("near"), centres)
    error_px = {name: np.linalg.norm(calibrate_floor_homography(image, table).project(centres)[0] - truth, axis=1)
                for name, table in (("corrected", markers), ("raw", uncorrected))}
    assert error_px["corrected"].max() < 0.5, error_px
    assert error_px["raw"].max() > 2.0, error_px

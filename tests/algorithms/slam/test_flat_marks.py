"""Flat marks by planar parallax (algorithms/slam/flat_marks.py) on floor frames synthesised from two poses.

A floor texture in world coordinates (beige with dark flecks) is warped into the near floor camera's image from a
base pose with the analytic H_image_floor of test_floor_calibration.py. A mark painted on the floor appears in both
frames where the floor homography and the odometry say; a patch that does not stay put on the floor between the
frames (as the silhouette of anything standing above it does, by the parallax) does not.
"""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from rigbench.algorithms.slam.flat_marks import FlatMarkParams, FlatMarkTest, camera_on_floor
from rigbench.algorithms.slam.floor_calibration import FloorHomography
from rigbench.algorithms.slam.free_space import FreeSpaceClassifier, FreeSpaceParams
from rigbench.algorithms.slam.types import SlamInputError
from rigbench.algorithms.types import Pose2D
from tests.algorithms.slam.test_floor_calibration import (
    HEIGHT_PX,
    LENS_AHEAD_M,
    LENS_HEIGHT_M,
    WIDTH_PX,
    analytic_homography,
    intrinsics,
)

RES_M = 0.002
X0, Y0, SIZE_M = -1.0, -1.5, 3.0  # the textured floor's extent in the world, metres
FLOOR_RGB, MARK_RGB = (200, 190, 172), (70, 60, 50)


def homography(preset: str = "near") -> FloorHomography:
    H = analytic_homography(preset)
    return FloorHomography(H, np.linalg.inv(H), ("analytic",), 0.0)


def floor_texture(marks: list[tuple[float, float, float, float]]) -> np.ndarray:
    """(rows, cols, 3) float32 world floor: beige, small grey flecks for texture, dark marks (x0, x1, y0, y1)."""
    rng = np.random.default_rng(7)
    n = int(SIZE_M / RES_M)
    texture = np.empty((n, n, 3), np.float32)
    texture[:] = FLOOR_RGB
    for _ in range(3000):
        cx, cy = (int(v) for v in rng.integers(0, n, 2))
        cv2.circle(texture, (cx, cy), 2, (150.0, 145.0, 140.0), -1)
    for x0, x1, y0, y1 in marks:
        c0, c1 = int((x0 - X0) / RES_M), int((x1 - X0) / RES_M)
        r0, r1 = int((y0 - Y0) / RES_M), int((y1 - Y0) / RES_M)
        texture[r0:r1, c0:c1] = MARK_RGB
    return texture


def view(texture: np.ndarray, pose: tuple[float, float, float]) -> np.ndarray:
    """The near camera's RGB frame of the world floor from the base pose (x, y, theta) in the world."""
    x, y, th = pose
    T_world_base = np.array([[np.cos(th), -np.sin(th), x], [np.sin(th), np.cos(th), y], [0.0, 0.0, 1.0]])
    A = np.array([[RES_M, 0.0, X0 + 0.5 * RES_M], [0.0, RES_M, Y0 + 0.5 * RES_M], [0.0, 0.0, 1.0]])
    S = np.array([[1.0, 0.0, -0.5], [0.0, 1.0, -0.5], [0.0, 0.0, 1.0]])
    M = S @ analytic_homography("near") @ np.linalg.inv(T_world_base) @ A
    image = cv2.warpPerspective(texture, M, (WIDTH_PX, HEIGHT_PX), flags=cv2.INTER_LINEAR,
                                borderMode=cv2.BORDER_CONSTANT, borderValue=FLOOR_RGB)
    return np.clip(np.round(image), 0, 255).astype(np.uint8)


def dark(image: np.ndarray) -> np.ndarray:
    return (image.reshape(-1, 3).astype(int).sum(axis=1) < 3 * 110)


MARK = (0.62, 0.68, -0.04, 0.04)  # 6 x 8 cm, 0.4 - 0.5 m ahead of the near camera's lens in both frames below


def _test(baseline_m: float = 0.1) -> FlatMarkTest:
    return FlatMarkTest(homography(), intrinsics(), FlatMarkParams(baseline_m))


@pytest.mark.parametrize("preset", ["near", "far"])
def test_the_camera_height_and_foot_come_from_the_homography(preset: str) -> None:
    foot_xy_m, height_m = camera_on_floor(homography(preset), intrinsics())
    np.testing.assert_allclose(foot_xy_m, [LENS_AHEAD_M, 0.0], atol=1e-9)
    assert height_m == pytest.approx(LENS_HEIGHT_M, abs=1e-9)


def test_a_mark_on_the_floor_is_flat() -> None:
    texture = floor_texture([MARK])
    test = _test()
    first, second = (0.0, 0.0, 0.0), (0.12, 0.0, 0.03)
    image = view(texture, first)
    assert not test.flat_pixels(image, Pose2D(*first), dark(image)).any()  # no reference yet
    image = view(texture, second)
    flat = test.flat_pixels(image, Pose2D(*second), dark(image))
    assert dark(image).sum() > 100
    assert flat[dark(image)].mean() > 0.95


def test_a_patch_that_does_not_stay_put_on_the_floor_is_not_flat() -> None:
    """Between the frames the patch moves 4 cm over the floor, as the top of a box about 5 cm high would appear to
    (baseline 0.12 m, lens 0.19 m high: 0.12 * 0.05 / 0.14)."""
    test = _test()
    first, second = (0.0, 0.0, 0.0), (0.12, 0.0, 0.0)
    test.flat_pixels(view(floor_texture([MARK]), first), Pose2D(*first), np.zeros(WIDTH_PX * HEIGHT_PX, bool))
    x0, x1, y0, y1 = MARK
    image = view(floor_texture([(x0 + 0.04, x1 + 0.04, y0, y1)]), second)
    flat = test.flat_pixels(image, Pose2D(*second), dark(image))
    assert dark(image).sum() > 100
    assert not flat[dark(image)].any()


def test_without_enough_baseline_nothing_is_tested() -> None:
    texture = floor_texture([MARK])
    test = _test(baseline_m=0.1)
    for pose in [(0.0, 0.0, 0.0), (0.04, 0.0, 0.0), (0.08, 0.0, 0.0)]:  # never 0.1 m from an earlier frame
        image = view(texture, pose)
        assert not test.flat_pixels(image, Pose2D(*pose), dark(image)).any()


def test_a_blob_in_the_image_top_row_is_not_tested() -> None:
    """A stripe that runs out of the top of the view may be a leg whose top is out of sight."""
    texture = floor_texture([(0.55, 2.0, -0.03, 0.03)])
    test = _test()
    for pose in [(0.0, 0.0, 0.0), (0.12, 0.0, 0.0)]:
        image = view(texture, pose)
        flat = test.flat_pixels(image, Pose2D(*pose), dark(image))
    assert dark(image).reshape(HEIGHT_PX, WIDTH_PX)[0].any()
    assert not flat.any()


def test_the_classifier_drops_a_flat_marks_evidence() -> None:
    """A 6 x 8 cm mark passes the 4 cm opening, so colour calls it an obstacle; seen again 0.12 m on, it lies flat."""
    texture = floor_texture([MARK])
    plain = FreeSpaceParams.for_preset("near")
    params = replace(plain, flat_mark_baseline_m=0.1)
    classifiers = [FreeSpaceClassifier(homography(), intrinsics(), p) for p in (plain, params)]
    maps = []
    for x_m in (0.0, 0.06, 0.12):
        image = view(texture, (x_m, 0.0, 0.0))
        maps.append([c.classify(image, odom=Pose2D(x_m, 0.0, 0.0), stamp_s=x_m) for c in classifiers])
    geometry = maps[-1][0].geometry
    centres = geometry.cell_centres_m() + [0.12, 0.0]  # world x of the cells in the last frame
    x0, x1, y0, y1 = MARK
    inside = ((centres[..., 0] > x0 + 0.01) & (centres[..., 0] < x1 - 0.01)
              & (centres[..., 1] > y0 + 0.01) & (centres[..., 1] < y1 - 0.01))
    without, with_test = maps[-1]
    assert (without.llr[inside] < 0).mean() > 0.9  # colour alone: an obstacle
    assert (with_test.llr[inside] < 0).mean() < 0.05  # the parallax test: a mark
    with pytest.raises(SlamInputError, match="odometry"):
        classifiers[1].classify(view(texture, (0.0, 0.0, 0.0)))


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(SlamInputError):
        FlatMarkParams(0.0)
    with pytest.raises(SlamInputError):
        FreeSpaceParams(flat_mark_baseline_m=-0.1)

"""The image <-> ground-plane homography of paper 002, section 3.2.1 and eq. 1 (P_W = H P_I).

The paper calibrates each camera with Masoud's method (its [35]) from features on the ground plane; here the
homography is fitted to ground markers whose pixel positions (found by the caller in a frame) and ground
positions (surveyed, metres) are given as correspondences. Pedestrians are assumed to move on that plane, so a
blob's foot point (the bottom centre of its box) maps to the person's position on the ground.

Pixel convention: pixel (u, v) covers [u, u + 1) x [v, v + 1), so the centre of pixel (0, 0) is at (0.5, 0.5)
(the simulator's, rigbench/algorithms/slam/floor_calibration.py uses the same). A box of whole pixels with
top-left pixel (x, y) and size (w, h) covers [x, x + w) x [y, y + h): its foot point is (x + w / 2, y + h).

Decisions:
- The fit is ground -> image (cv2.findHomography from ground metres to pixels) and then inverted, so that the
  RANSAC threshold with more than four markers is in pixels, the unit in which the marker positions are noisy.
  Exactly four markers: the exact fit (method 0), which any four points in general position admit.
- The homography is signed so that the homogeneous scale w is positive for ground points in front of the camera;
  image points with w <= 0 (at or above the horizon) have no ground point and are reported as such.
- Refused (HomographyError, naming the field): fewer than four markers, mismatched or non-finite arrays,
  collinear markers (or, with four, three collinear) on the ground or in the image, markers on both sides of the
  horizon, and a homography whose condition number in Hartley-normalised coordinates exceeds `max_condition`.
  A matrix given directly (`GroundHomography.from_matrix`, e.g. from a calibration file) is checked the same way
  on a grid of its own image points, so a singular matrix (which maps the image onto a line) is refused too.

numpy and cv2 only; nothing here reads ground truth.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.homography import apply_homography, normalised_condition


class HomographyError(ValueError):
    """Calibration data that cannot give a usable image <-> ground homography."""


@dataclass(frozen=True, slots=True)
class GroundCalibrationParams:
    """How the homography is fitted and when it is refused (the paper gives none of these; our choices)."""

    # RANSAC inlier threshold with more than four markers, pixels: several times the error of a marker centre
    # found by a blob centroid (~0.3 px), so one misplaced or misdetected marker cannot bend H.
    ransac_threshold_px: float = 3.0
    # Collinearity: smallest over largest singular value of the centred points (or, with four, a triangle's area
    # over the squared spread). 1e-2 is 1 cm off the line over a 1 m spread: too thin for a stable fit.
    collinear_tolerance: float = 1e-2
    # Condition number of H in Hartley-normalised coordinates. A camera looking down at a courtyard gives a few
    # (1.7 for 8 m up and 30 deg down, the camera of tests/algorithms/tracking/test_ground.py, which checks it is
    # below 1e3); grazing views raise it. 1e6 refuses only numerically singular fits.
    max_condition: float = 1e6
    # Grid points per image side on which `from_matrix` checks a given matrix (5 x 5 spans the image).
    check_grid: int = 5

    def __post_init__(self) -> None:
        if not self.ransac_threshold_px > 0 or not 0 < self.collinear_tolerance < 1 or not self.max_condition > 1:
            raise HomographyError(f"ransac_threshold_px must be > 0, collinear_tolerance in (0, 1) and "
                                  f"max_condition > 1, got {self}")
        if self.check_grid < 3:
            raise HomographyError(f"check_grid must be >= 3 (points per image side), got {self.check_grid}")


@dataclass(frozen=True, slots=True, eq=False)
class GroundHomography:
    """Eq. 1's H for one camera: H_ground_image maps [u, v, 1] (pixels) to the ground plane [x, y, 1] (metres).

    H_ground_image, H_image_ground: (3, 3) float64, inverses of each other, signed so that w > 0 in front of the
    camera. rmse_px: reprojection RMS error over the markers used (0 for a given matrix; for exactly four the
    solver's rounding, ~1e-5 px).
    inliers: (N,) bool, the markers the fit used (all True without RANSAC); (0,) for a matrix given directly.
    """

    H_ground_image: npt.NDArray[np.float64]
    H_image_ground: npt.NDArray[np.float64]
    rmse_px: float
    inliers: npt.NDArray[np.bool_]

    def __post_init__(self) -> None:
        for name in ("H_ground_image", "H_image_ground"):
            H = getattr(self, name)
            if H.shape != (3, 3) or not np.all(np.isfinite(H)):
                raise HomographyError(f"{name} must be a finite (3, 3) matrix, got shape {H.shape}")
            H.setflags(write=False)
        self.inliers.setflags(write=False)

    @classmethod
    def from_matrix(cls, H_ground_image: npt.ArrayLike, *, width_px: int, height_px: int,
                    params: GroundCalibrationParams = GroundCalibrationParams()) -> GroundHomography:
        """A homography given directly (a calibration file), checked on a grid over the lower half of its image.

        The lower half: a camera looking down at the ground sees the ground there (the horizon, if in view, is
        above it), so the grid points have ground points and the checks of `calibrate_ground_homography` apply.
        Raises:
          HomographyError: not a finite (3, 3) matrix, singular (the grid maps onto a line or a point), the grid
            straddles the horizon, or ill-conditioned.
        """
        H = np.asarray(H_ground_image, dtype=np.float64)
        if H.shape != (3, 3) or not np.all(np.isfinite(H)):
            raise HomographyError(f"H_ground_image must be a finite (3, 3) matrix, got shape {H.shape}")
        if width_px < 2 or height_px < 2:
            raise HomographyError(f"width_px and height_px must be >= 2, got {width_px} x {height_px}")
        u = np.linspace(0.0, width_px, params.check_grid)
        v = np.linspace(0.5 * height_px, height_px, params.check_grid)
        uv = np.stack(np.meshgrid(u, v), axis=-1).reshape(-1, 2)
        w = uv @ H[2, :2] + H[2, 2]
        if not (np.all(w > 0) or np.all(w < 0)):
            raise HomographyError("H_ground_image puts the horizon inside the lower half of the image: it is not a "
                                  "homography of a camera looking down at the ground")
        H = H if w[0] > 0 else -H
        xy = (uv @ H[:2, :2].T + H[:2, 2]) / np.abs(w)[:, None]
        reason = _collinear_reason(xy, params.collinear_tolerance, with_triples=False)
        if reason is not None:
            raise HomographyError(f"H_ground_image is singular: it maps the image onto {reason}")
        _check_condition(np.linalg.inv(H), xy, uv, params.max_condition, "H_ground_image")
        return cls(H_ground_image=H, H_image_ground=np.linalg.inv(H), rmse_px=0.0,
                   inliers=np.ones(0, dtype=bool))

    def image_to_ground(self, uv_px: npt.ArrayLike) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
        """Eq. 1: pixels to the ground plane.

        Args:
          uv_px: (N, 2) image points, the module's pixel convention.
        Returns:
          xy_ground_m: (N, 2) float64 ground points, metres; meaningless where not valid.
          valid: (N,) bool, False at or above the horizon (w <= 0).
        """
        return apply_homography(self.H_ground_image, _points(uv_px, "uv_px"))

    def ground_to_image(self, xy_ground_m: npt.ArrayLike) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
        """Ground points (N, 2) metres to pixels (N, 2), and (N,) bool in front of the camera."""
        return apply_homography(self.H_image_ground, _points(xy_ground_m, "xy_ground_m"))

    def jacobian_ground_image(self, uv_px: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """(N, 2, 2) d(xy_ground_m) / d(uv_px) at each image point: metres per pixel, for propagating pixel noise
        to the ground (R_ground = J R_image J^T). Meaningless above the horizon."""
        uv = _points(uv_px, "uv_px")
        H = self.H_ground_image
        xy, _ = apply_homography(H, uv)
        w = uv @ H[2, :2] + H[2, 2]
        # d(a / w) / du = (da/du - (a / w) dw/du) / w for a = h_row . [u, v, 1]
        return (H[None, :2, :2] - xy[:, :, None] * H[None, 2:3, :2]) / w[:, None, None]


def foot_points_px(boxes_xywh_px: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """(N, 2) foot point (bottom centre) of each (N, 4) box [x, y, w, h] in the module's pixel convention: where a
    standing person touches the ground."""
    boxes = np.asarray(boxes_xywh_px, dtype=np.float64).reshape(-1, 4)
    return np.stack([boxes[:, 0] + 0.5 * boxes[:, 2], boxes[:, 1] + boxes[:, 3]], axis=1)


def calibrate_ground_homography(markers_image_px: npt.ArrayLike, markers_ground_m: npt.ArrayLike,
                                params: GroundCalibrationParams = GroundCalibrationParams()) -> GroundHomography:
    """Eq. 1's H from ground markers (paper 002, section 3.2.1).

    Args:
      markers_image_px: (N, 2) the markers' centres in the image, N >= 4, the module's pixel convention.
      markers_ground_m: (N, 2) the same markers on the ground plane, metres.
    Raises:
      HomographyError: fewer than four markers, shapes that differ, non-finite values, collinear markers,
        fewer than four RANSAC inliers, markers on both sides of the horizon, or an ill-conditioned fit.
    """
    uv = _points(markers_image_px, "markers_image_px")
    xy = _points(markers_ground_m, "markers_ground_m")
    if uv.shape != xy.shape:
        raise HomographyError(f"markers_image_px {uv.shape} and markers_ground_m {xy.shape} must have the same "
                              f"shape: one pixel position per ground marker")
    if len(uv) < 4:
        raise HomographyError(f"markers_ground_m: a homography needs at least 4 markers, got {len(uv)}")
    for name, pts in (("markers_ground_m", xy), ("markers_image_px", uv)):
        if not np.all(np.isfinite(pts)):
            raise HomographyError(f"{name} must be finite")
        reason = _collinear_reason(pts, params.collinear_tolerance, with_triples=len(pts) == 4)
        if reason is not None:
            raise HomographyError(f"{name}: {reason}; place the markers on a 2-D pattern")
    if len(uv) == 4:
        H_image_ground, mask = cv2.findHomography(xy, uv, 0)
    else:
        H_image_ground, mask = cv2.findHomography(xy, uv, cv2.RANSAC, params.ransac_threshold_px)
    if H_image_ground is None:
        raise HomographyError("markers_ground_m: cv2.findHomography found no homography through the markers")
    inliers = np.ones(len(uv), dtype=bool) if mask is None else mask.ravel().astype(bool)
    if inliers.sum() < 4:
        raise HomographyError(f"markers_image_px: only {int(inliers.sum())} markers agree on one homography within "
                              f"{params.ransac_threshold_px} px; at least 4 are needed")
    for name, pts in (("markers_ground_m", xy[inliers]), ("markers_image_px", uv[inliers])):
        reason = _collinear_reason(pts, params.collinear_tolerance, with_triples=len(pts) == 4)
        if reason is not None:
            raise HomographyError(f"{name}: the RANSAC inliers are degenerate: {reason}")
    w = xy[inliers] @ H_image_ground[2, :2] + H_image_ground[2, 2]
    if not (np.all(w > 0) or np.all(w < 0)):
        raise HomographyError("markers_ground_m: the markers lie on both sides of the horizon; the marker table "
                              "does not match the image")
    H_image_ground = H_image_ground if w[0] > 0 else -H_image_ground
    _check_condition(H_image_ground, xy[inliers], uv[inliers], params.max_condition, "markers_ground_m")
    projected, _ = apply_homography(H_image_ground, xy[inliers])
    rmse_px = float(np.sqrt(np.mean(np.sum((projected - uv[inliers]) ** 2, axis=1))))
    return GroundHomography(H_ground_image=np.linalg.inv(H_image_ground), H_image_ground=H_image_ground,
                            rmse_px=rmse_px, inliers=inliers)


def _points(a: npt.ArrayLike, name: str) -> npt.NDArray[np.float64]:
    pts = np.asarray(a, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise HomographyError(f"{name} must be (N, 2), got shape {pts.shape}")
    return pts


def _collinear_reason(pts: npt.NDArray[np.float64], tolerance: float, *, with_triples: bool) -> str | None:
    centred = pts - pts.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    if s[0] <= 1e-12 * max(1.0, float(np.abs(pts).max())):
        return "a single point"
    if s[1] / s[0] < tolerance:
        return "a line (the points are collinear)"
    if with_triples:
        spread2 = s[0] ** 2 / len(pts)
        for i, j, k in itertools.combinations(range(len(pts)), 3):
            (ax, ay), (bx, by) = pts[j] - pts[i], pts[k] - pts[i]
            if 0.5 * abs(ax * by - ay * bx) / spread2 < tolerance:
                return f"three of the four points (indices {i}, {j}, {k}) are collinear"
    return None


def _check_condition(H_image_ground: npt.NDArray[np.float64], xy: npt.NDArray[np.float64],
                     uv: npt.NDArray[np.float64], max_condition: float, field: str) -> None:
    # In normalised coordinates the condition number no longer depends on the units (pixels against metres).
    condition = normalised_condition(H_image_ground, xy, uv)
    if not np.isfinite(condition) or condition > max_condition:
        raise HomographyError(f"{field}: the homography is ill-conditioned (normalised condition number "
                              f"{condition:.3g} > max_condition {max_condition:.3g})")

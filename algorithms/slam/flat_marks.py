"""Flat marks by planar parallax (ours, not paper 004's): obstacle blobs that lie in the floor plane are floor marks.

Colour alone cannot tell a dark scuff or a tile's grout from an obstacle's foot (the README's findings: the near
floor camera's false obstacles in slam/floor_angles are scuffs and fleck clusters wider than the 4 cm filter). Where
they lie in depth can: between two frames the floor moves in the image exactly as the floor homography H_f and the
wheel odometry predict, and so does anything painted on it, while a point z above the floor does not. Warping an
earlier frame into the current one through the floor plane (the homography H_ref_cur = H_f T_ref_cur H_f^-1, with
T_ref_cur the odometry between the two poses) leaves a flat mark where it is, and moves a standing obstacle's
silhouette by the parallax: on the floor plane a point z high seen from a camera h high appears baseline * z / (h - z)
away from where the homography puts it. This is the classic ground-plane test of monocular obstacle detection by
inverse perspective mapping; OpenCV does the warp, the rest is written here because no library packages it.

Per frame (`FlatMarkTest.flat_pixels`):
- The reference is the latest earlier frame at least `baseline_m` of odometry away (a short history is kept); with
  none, nothing is tested.
- Residual per pixel: how far the current grey level lies outside the range of the warped reference within one
  pixel (a 3 x 3 min / max), so that a misregistration of up to a pixel (odometry noise, the homography's own error)
  costs nothing; pixels the reference does not see are not counted.
- The obstacle pixels are grouped into blobs (dilated by `dilate_px`, which joins the sparse pixels a near grid
  samples and adds a ring of floor around each blob: the silhouette is where parallax shows, a uniform obstacle's
  inside matches itself after any shift). A blob is flat when the parallax there would show (the median over its
  pixels of the displacement, in the image, of a point `z_test_m` high is at least `min_parallax_px`) and at most
  `inconsistent_fraction` of its counted pixels have a residual over `residual_levels`.
- A blob where parallax would not show (too far, a baseline too short, the robot turning on the spot) stays an
  obstacle: the test only ever removes what it has seen lie flat.

The camera's height and foot point come from H_f and the intrinsics (H_f = K [r1 r2 t] up to scale), so nothing
beyond the free-space classifier's own calibration is needed. numpy and cv2 only; nothing here reads ground truth.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.homography import apply_homography
from rigbench.algorithms.slam.floor_calibration import FloorHomography
from rigbench.algorithms.slam.types import SlamInputError
from rigbench.algorithms.types import CameraIntrinsics, Pose2D


@dataclass(frozen=True, slots=True)
class FlatMarkParams:
    """See the module docstring. Lengths in metres, grey levels 0..255."""

    baseline_m: float  # the least odometry travel between the reference frame and the current one
    z_test_m: float = 0.05  # the height whose parallax must show: a chair's base is 6 cm, a desk leg's foot taller
    min_parallax_px: float = 3.0  # a pixel of tolerance in the residual, and two more of displacement to see
    residual_levels: float = 25.0  # about 10 % of the grey range: far above interpolation error on a sharp floor
    # A flat blob may still have a few inconsistent pixels (a highlight, the warp's error at the view's edge); a
    # standing one's silhouette ring is a tenth of its pixels or more: chosen.
    inconsistent_fraction: float = 0.05
    # Joins the pixels a near grid samples (one in two or three) and adds the ring where the silhouette's parallax
    # shows: chosen.
    dilate_px: int = 3
    max_history: int = 40  # frames kept to find a reference (4 s at the floor camera's 10 Hz in the scenarios)

    def __post_init__(self) -> None:
        if not (self.baseline_m > 0 and self.z_test_m > 0 and self.min_parallax_px >= 0 and self.residual_levels > 0
                and 0 <= self.inconsistent_fraction <= 1 and self.dilate_px >= 1 and self.max_history >= 2):
            raise SlamInputError(f"flat-mark test parameters out of range: {self}")


def camera_on_floor(homography: FloorHomography, intrinsics: CameraIntrinsics) -> tuple[np.ndarray, float]:
    """The camera's foot point (x, y) on the floor in the base frame and its height above the floor, in metres,
    from H_image_floor = K [r1 r2 t] (up to scale and sign)."""
    M = np.linalg.solve(intrinsics.K, np.asarray(homography.H_image_floor, float))
    M = M / np.linalg.norm(M[:, 0])
    r1, r2, t = M[:, 0], M[:, 1], M[:, 2]
    # The scale's sign is unknown; flipping it flips only the centre's z, hence the height's absolute value.
    R = np.column_stack([r1, r2, np.cross(r1, r2)])
    centre = -R.T @ t
    return centre[:2].copy(), float(abs(centre[2]))


class FlatMarkTest:
    """Per floor camera: which obstacle pixels of a frame lie flat on the floor (the module docstring).

    State: the last frames' grey images and odometry poses (`reset` forgets them).
    """

    def __init__(self, homography: FloorHomography, intrinsics: CameraIntrinsics, params: FlatMarkParams) -> None:
        self._params = params
        self._H_image_floor = np.asarray(homography.H_image_floor, float)
        self._H_floor_image = np.asarray(homography.H_floor_image, float)
        self._size = (intrinsics.width_px, intrinsics.height_px)
        self._foot_xy_m, self._height_m = camera_on_floor(homography, intrinsics)
        if not self._height_m > params.z_test_m:
            raise SlamInputError(f"the floor camera stands {self._height_m:.3f} m high, not above the flat-mark "
                                 f"test's height z_test_m = {params.z_test_m}")
        w, h = self._size
        u, v = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
        xy, ahead = homography.back_project(np.stack([u.ravel(), v.ravel()], axis=1))
        self._pixel_floor_m = np.where(ahead[:, None], xy, np.nan)
        self._history: deque[tuple[Pose2D, npt.NDArray[np.float32]]] = deque(maxlen=params.max_history)
        self._kernel = np.ones((2 * params.dilate_px + 1, 2 * params.dilate_px + 1), np.uint8)

    def reset(self) -> None:
        self._history.clear()

    def flat_pixels(self, image: npt.NDArray[np.uint8], pose: Pose2D, obstacle: npt.NDArray[np.bool_]) -> npt.NDArray[np.bool_]:
        """(H * W,) bool: the obstacle pixels (obstacle, (H * W,) bool) that lie in blobs found flat. A blob in the
        image's top row is never flat: its top silhouette, where parallax shows, may be out of sight (a desk leg;
        a vertical edge's parallax runs along the edge itself). Records the frame (RGB image, odometry pose of the
        base) as a later reference."""
        grey = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY).astype(np.float32)
        flat = np.zeros(obstacle.shape, bool)
        ref = self._reference(pose)
        self._history.append((pose, grey))
        if ref is None or not obstacle.any():
            return flat
        ref_pose, ref_grey = ref
        plane = np.ix_([0, 1, 3], [0, 1, 3])  # SE(3) with z = 0 -> the 3 x 3 that acts on floor points (x, y, 1)
        T_ref_cur = np.linalg.solve(ref_pose.as_matrix(), pose.as_matrix())[plane]
        w, h = self._size
        # current pixel -> current floor -> reference floor -> reference pixel; cv2 pixel centres sit at integers
        shift = np.array([[1.0, 0.0, 0.5], [0.0, 1.0, 0.5], [0.0, 0.0, 1.0]])
        H_ref_cur = self._H_image_floor @ T_ref_cur @ self._H_floor_image
        M = np.linalg.inv(shift) @ H_ref_cur @ shift
        warped = cv2.warpPerspective(ref_grey, M, (w, h), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                                     borderMode=cv2.BORDER_CONSTANT, borderValue=-1.0)
        valid = cv2.erode((warped >= 0).astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
        hi = cv2.dilate(warped, np.ones((3, 3), np.uint8))
        lo = cv2.erode(np.where(warped >= 0, warped, 255.0).astype(np.float32), np.ones((3, 3), np.uint8))
        residual = np.maximum(np.maximum(grey - hi, lo - grey), 0.0)
        inconsistent = (residual > self._params.residual_levels) & valid
        blobs = cv2.dilate(obstacle.reshape(h, w).astype(np.uint8), self._kernel)
        n, label = cv2.connectedComponents(blobs, connectivity=8)
        if n <= 1:
            return flat
        label = label.reshape(-1)
        parallax = self._parallax_px(T_ref_cur)
        counted = valid.reshape(-1) & np.isfinite(parallax)
        idx = label[counted]
        n_counted = np.bincount(idx, minlength=n).astype(float)
        n_bad = np.bincount(idx, weights=inconsistent.reshape(-1)[counted], minlength=n)
        # The (lower) median parallax per blob: the counted pixels sorted by blob, then by parallax; each blob's
        # middle one. A blob with no counted pixel is never flat (n_counted > 0 below), whatever it reads here.
        sorted_parallax = parallax[counted][np.lexsort((parallax[counted], idx))]
        starts = np.cumsum(n_counted) - n_counted
        middle = (starts + np.maximum(n_counted - 1, 0) // 2).astype(np.intp)
        median_parallax = sorted_parallax[np.minimum(middle, len(sorted_parallax) - 1)] if len(sorted_parallax) \
            else np.zeros(n)
        is_flat = ((n_counted > 0) & (median_parallax >= self._params.min_parallax_px)
                   & (n_bad <= self._params.inconsistent_fraction * n_counted))
        is_flat[0] = False
        is_flat[label[:w]] = False  # a blob in the image's top row may stand taller than the view
        return obstacle & is_flat[label]

    def _reference(self, pose: Pose2D) -> tuple[Pose2D, npt.NDArray[np.float32]] | None:
        for ref_pose, ref_grey in reversed(self._history):
            if np.hypot(pose.x_m - ref_pose.x_m, pose.y_m - ref_pose.y_m) >= self._params.baseline_m:
                return ref_pose, ref_grey
        return None

    def _parallax_px(self, T_ref_cur: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """(H * W,) the displacement in the reference image between where a point z_test_m high above each pixel's
        floor point appears and where the floor warp puts it (NaN at and above the horizon)."""
        z, h = self._params.z_test_m, self._height_m
        k = h / (h - z)
        c = self._foot_xy_m
        # The point stands at floor point p (current base frame) and appears at c + (p - c) k; solve for p.
        apparent = self._pixel_floor_m
        p = c + (apparent - c) / k
        R, t = T_ref_cur[:2, :2], T_ref_cur[:2, 2]
        p_ref = p @ R.T + t
        seen_ref = c + (p_ref - c) * k  # where the reference camera (foot c in its own frame) sees the point
        warp_ref = apparent @ R.T + t  # where the floor warp puts it: the same floor point, moved
        with np.errstate(invalid="ignore"):  # NaN floor points (at and above the horizon) stay NaN
            uv_a, front_a = apply_homography(self._H_image_floor, seen_ref)
            uv_b, front_b = apply_homography(self._H_image_floor, warp_ref)
        return np.where(front_a & front_b, np.linalg.norm(uv_a - uv_b, axis=1), np.nan)


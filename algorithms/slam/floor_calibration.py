"""The floor homography H_f of paper 004 section III-D, calibrated once from coloured markers on the floor.

The paper calibrates H_f "by matching four artificial landmarks on the floor with the corresponding pixel positions
in the image". Here the landmarks are square markers of distinct saturated colours on a calibration mat whose
positions in the robot base frame the caller knows (`MarkerSpec`). `calibrate_floor_homography` finds each marker
in one RGB frame by colour, takes its blob's centroid, and fits the homography from the base-frame floor plane
(x forward, y left, metres, z = 0) to the image with OpenCV.

Pixel convention: the one of `CameraIntrinsics` as the simulator fills it (rigbench/sim/conventions.py): pixel
(u, v) covers [u, u + 1) x [v, v + 1), so the centre of pixel (0, 0) is at (0.5, 0.5). To sample the image at a
projected point with cv2 (whose pixel centres are at integer positions), subtract 0.5.

Decisions:
- Markers are found by hue in HSV (cv2), with minimum saturation and value, not by RGB distance to the nominal
  colour: shading on a rendered or real floor scales RGB but keeps the hue, and the light-grey floor and its grout
  lines have almost no saturation, so they never pass.
- A marker's position is its blob's pixel centroid, corrected for the projective bias: the centroid of a projected
  square is not the projection of its centre (the near half looks bigger), by 2-3 px for a 6 cm marker 0.3 m ahead
  of the near camera. With the fitted H the bias is predicted (area centroid of the projected square minus the
  projected centre), subtracted from the measurements, and H refitted; two rounds converge to well under 0.1 px.
  To first order the bias depends only on the shape's second moments, which for a square are the same at every
  in-plane rotation, so the mat's squares need not be aligned with the base frame.
- Exactly four markers: the least-squares fit (cv2.findHomography method 0) through all four. More: RANSAC with a
  few pixels' threshold, so one marker hidden by an obstacle of the same hue or badly placed cannot bend H_f; the
  markers RANSAC rejects are reported, not used.
- A fit is refused (SlamInputError) when fewer than four markers are found, a marker matches two blobs of similar
  size, the markers are collinear (or, with four, three of them are), the markers straddle the horizon (the
  homogeneous scale changes sign), or the homography in Hartley-normalised coordinates is ill-conditioned.

numpy and cv2 only; nothing here reads ground truth.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.homography import apply_homography, normalised_condition
from rigbench.algorithms.slam.types import SlamInputError


@dataclass(frozen=True, slots=True)
class MarkerSpec:
    """One calibration marker: its centre on the floor in the robot base frame and its nominal colour (0..255)."""

    x_base_m: float
    y_base_m: float
    rgb: tuple[int, int, int]
    size_m: float = 0.06  # side of the square; only for the centroid's projective-bias correction (0: no correction)


@dataclass(frozen=True, slots=True)
class CalibrationParams:
    """How markers are detected and the homography fitted. Our choices (the paper gives none), justified inline."""

    # cv2 hue runs 0..179 (2 deg a step): 10 steps = 20 deg either side, half the 60 deg between the six primary and
    # secondary colours a mat would use, so neighbouring markers' hues never overlap.
    hue_tolerance: int = 10
    # Saturation and value 0..255. A light-grey floor (and a rendered tile's grout) stays below about 40; a
    # saturated marker under indoor light is above 150. 90 sits between them with margin on both sides.
    min_saturation: int = 90
    # Hue is meaningless in near-black pixels (shadows under the robot): require some brightness.
    min_value: int = 40
    # A 6 cm marker 1 m from a 320 x 240, 80 deg camera is about 11 px across (~120 px^2); fewer than 6 px is noise.
    min_area_px: int = 6
    # The largest marker blob the floor camera can see (6 cm at the near camera's closest floor, 0.22 m ahead of
    # the base) is ~4,900 px, 6.4 % of a QVGA frame; a blob over 10 % is a coloured object, not a marker.
    max_area_fraction: float = 0.10
    # A second blob of the marker's colour at least half the size of the largest: cannot tell which is the marker.
    duplicate_area_ratio: float = 0.5
    # RANSAC inlier threshold with more than four markers: a few pixels, several times the centroid noise (~0.3 px).
    ransac_threshold_px: float = 3.0
    # Collinearity: the smallest over the largest singular value of the centred floor points (or a triangle's
    # area over the squared spread). 1e-2 means 1 cm off the line over a 1 m spread: too thin for a stable fit.
    collinear_tolerance: float = 1e-2
    # Rounds of the projective-bias correction (each a refit); the bias changes by <1 % between rounds.
    bias_rounds: int = 2
    # Condition number of H in Hartley-normalised coordinates. A real floor camera's is below about 1e3 (checked
    # on the near and far presets' geometry in tests/algorithms/slam/test_floor_calibration.py); 1e6 only refuses
    # fits that are numerically singular.
    max_condition: float = 1e6


@dataclass(frozen=True, slots=True, eq=False)
class FloorHomography:
    """H_f: the base-frame floor plane to the floor camera's image.

    H_image_floor: (3, 3) float64, [u, v, 1] ~ H_image_floor @ [x_base_m, y_base_m, 1], signed so that the
    homogeneous scale w is positive for floor points in front of the camera (w is their depth along the optical
    axis, up to a positive factor).
    H_floor_image: (3, 3) float64, its inverse.
    markers_used: names of the markers the fit used; markers_rejected: found but RANSAC outliers; markers_missing:
    not found in the image.
    rmse_px: reprojection RMS error over the markers used (bias-corrected centroids); 0 with exactly four
    markers, which a homography always fits exactly.
    """

    H_image_floor: npt.NDArray[np.float64]
    H_floor_image: npt.NDArray[np.float64]
    markers_used: tuple[str, ...]
    rmse_px: float
    markers_rejected: tuple[str, ...] = ()
    markers_missing: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for name in ("H_image_floor", "H_floor_image"):
            H = getattr(self, name)
            if H.shape != (3, 3) or not np.all(np.isfinite(H)):
                raise SlamInputError(f"{name} must be a finite (3, 3) matrix, got shape {H.shape}")
            H.setflags(write=False)

    def project(self, xy_base_m: npt.ArrayLike) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
        """Floor points to pixels.

        Args:
          xy_base_m: (N, 2) points on the floor in the base frame, metres.
        Returns:
          uv: (N, 2) float64 pixel coordinates (the module's convention); meaningless where not in_front.
          in_front: (N,) bool, False where w <= 0 (behind the camera, or beyond the horizon).
        """
        xy = _points(xy_base_m, "xy_base_m")
        return apply_homography(self.H_image_floor, xy)

    def back_project(self, uv: npt.ArrayLike) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
        """Pixels to floor points: (N, 2) pixel coordinates -> ((N, 2) xy_base_m, (N,) bool below the horizon)."""
        return apply_homography(self.H_floor_image, _points(uv, "uv"))


def _points(a: npt.ArrayLike, name: str) -> npt.NDArray[np.float64]:
    pts = np.asarray(a, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise SlamInputError(f"{name} must be (N, 2), got shape {pts.shape}")
    return pts


def _hsv_of(rgb: tuple[int, int, int]) -> tuple[int, int, int]:
    pixel = np.array([[rgb]], dtype=np.uint8)
    h, s, v = cv2.cvtColor(pixel, cv2.COLOR_RGB2HSV)[0, 0]
    return int(h), int(s), int(v)


def detect_markers(image: npt.NDArray[np.uint8], markers: Mapping[str, MarkerSpec],
                   params: CalibrationParams = CalibrationParams()) -> dict[str, tuple[float, float]]:
    """Find each marker's blob by hue; returns {name: (u, v)} centroids (module pixel convention) of those found.

    Raises:
      SlamInputError: the image is not (H, W, 3) uint8, a marker's nominal colour is not saturated enough to be
        told from the floor, a marker matches two blobs of similar size, or two markers match the same blob.
    """
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise SlamInputError(f"floor calibration needs an (H, W, 3) uint8 RGB image, got {image.shape} {image.dtype}")
    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)
    hue = hsv[..., 0].astype(np.int16)
    bright_and_saturated = (hsv[..., 1] >= params.min_saturation) & (hsv[..., 2] >= params.min_value)
    max_area_px = params.max_area_fraction * image.shape[0] * image.shape[1]
    found: dict[str, tuple[float, float]] = {}
    for name, spec in markers.items():
        h0, s0, v0 = _hsv_of(spec.rgb)
        if s0 < params.min_saturation or v0 < params.min_value:
            raise SlamInputError(f"marker {name!r}: nominal colour {spec.rgb} is not a saturated colour (HSV "
                                 f"saturation {s0}, value {v0}; need >= {params.min_saturation}, {params.min_value})")
        d_hue = np.abs(hue - h0)
        d_hue = np.minimum(d_hue, 180 - d_hue)  # hue is circular: 0 and 179 are neighbours (red)
        mask = ((d_hue <= params.hue_tolerance) & bright_and_saturated).astype(np.uint8)
        n, _, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8)
        areas = stats[1:, cv2.CC_STAT_AREA]
        plausible = np.flatnonzero((areas >= params.min_area_px) & (areas <= max_area_px))
        if plausible.size == 0:
            continue
        order = plausible[np.argsort(-areas[plausible], kind="stable")]
        best = order[0]
        if order.size > 1 and areas[order[1]] >= params.duplicate_area_ratio * areas[best]:
            (u1, v1), (u2, v2) = centroids[1 + order[0]] + 0.5, centroids[1 + order[1]] + 0.5
            raise SlamInputError(f"floor marker {name!r} detected twice: blobs of {areas[order[0]]} and "
                                 f"{areas[order[1]]} px at ({u1:.1f}, {v1:.1f}) and ({u2:.1f}, {v2:.1f}); "
                                 f"remove the other object of colour {spec.rgb} from the view")
        u, v = centroids[1 + best] + 0.5  # cv2 centroids are in pixel-index units (centre of pixel 0 at 0)
        for other, (uo, vo) in found.items():
            if np.hypot(u - uo, v - vo) < 1.0:
                raise SlamInputError(f"floor markers {other!r} and {name!r} matched the same blob at "
                                     f"({u:.1f}, {v:.1f}): give them hues further apart than "
                                     f"{2 * params.hue_tolerance} cv2 hue steps")
        found[name] = (float(u), float(v))
    return found


def _collinear_reason(xy: npt.NDArray[np.float64], names: list[str], tolerance: float) -> str | None:
    centred = xy - xy.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    if s[0] == 0 or s[1] / s[0] < tolerance:
        return f"the floor markers {', '.join(names)} are collinear"
    if len(names) == 4:
        spread2 = s[0] ** 2 / len(names)
        for i, j, k in itertools.combinations(range(4), 3):
            (ax, ay), (bx, by) = xy[j] - xy[i], xy[k] - xy[i]
            area = 0.5 * abs(ax * by - ay * bx)
            if area / spread2 < tolerance:
                return f"three of the four floor markers ({names[i]}, {names[j]}, {names[k]}) are collinear"
    return None


def _centroid_bias_px(H: npt.NDArray[np.float64], centres_xy_m: npt.NDArray[np.float64],
                      sizes_m: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """(N, 2) area centroid of each marker's projected square minus the projection of its centre, in pixels."""
    half = 0.5 * sizes_m[:, None, None]
    corners = centres_xy_m[:, None, :] + half * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64)
    uv, _ = apply_homography(H, corners.reshape(-1, 2))
    uv = uv.reshape(-1, 4, 2)
    x, y = uv[..., 0], uv[..., 1]
    x1, y1 = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    cross = x * y1 - x1 * y
    area = 0.5 * cross.sum(axis=1)
    safe = np.where(np.abs(area) > 1e-12, area, 1.0)
    centroid = np.stack([((x + x1) * cross).sum(axis=1), ((y + y1) * cross).sum(axis=1)], axis=1) / (6 * safe[:, None])
    centre_uv, _ = apply_homography(H, centres_xy_m)
    return np.where(np.abs(area)[:, None] > 1e-12, centroid - centre_uv, 0.0)


def calibrate_floor_homography(image: npt.NDArray[np.uint8], markers: Mapping[str, MarkerSpec],
                               params: CalibrationParams = CalibrationParams()) -> FloorHomography:
    """H_f from one floor-camera frame of the calibration mat (paper 004 III-D).

    Args:
      image: (H, W, 3) uint8 RGB frame of the floor camera, the mat in view.
      markers: name -> MarkerSpec, the mat's markers in the base frame.
    Raises:
      SlamInputError: fewer than four markers found ("floor markers missing for calibration: ..."), a marker
        detected twice, collinear markers, markers straddling the horizon, or an ill-conditioned homography.
    """
    found = detect_markers(image, markers, params)
    missing = tuple(name for name in markers if name not in found)
    if len(found) < 4:
        raise SlamInputError(f"floor markers missing for calibration: {', '.join(missing)} (found "
                             f"{len(found)} of {len(markers)}: {', '.join(found) or 'none'}; at least 4 are needed)")
    names = list(found)
    xy = np.array([[markers[n].x_base_m, markers[n].y_base_m] for n in names], dtype=np.float64)
    uv = np.array([found[n] for n in names], dtype=np.float64)
    reason = _collinear_reason(xy, names, params.collinear_tolerance)
    if reason is not None:
        raise SlamInputError(f"cannot calibrate the floor homography: {reason}; place them on a 2-D pattern")
    if len(names) == 4:
        H, inliers = cv2.findHomography(xy, uv, 0)
    else:
        H, inliers = cv2.findHomography(xy, uv, cv2.RANSAC, params.ransac_threshold_px)
    if H is None:
        raise SlamInputError(f"cv2.findHomography found no homography through the floor markers {', '.join(names)}")
    keep = np.ones(len(names), bool) if inliers is None else inliers.ravel().astype(bool)
    used = [n for n, k in zip(names, keep) if k]
    if len(used) < 4:
        raise SlamInputError(f"only {len(used)} floor markers agree on one homography ({', '.join(used)}); "
                             f"at least 4 are needed")
    reason = _collinear_reason(xy[keep], used, params.collinear_tolerance)
    if reason is not None:
        raise SlamInputError(f"cannot calibrate the floor homography: {reason}")
    w = xy[keep] @ H[2, :2] + H[2, 2]
    if not (np.all(w > 0) or np.all(w < 0)):
        raise SlamInputError("the floor markers lie on both sides of the horizon: the marker table does not match "
                             "the image")
    H = H if w[0] > 0 else -H
    sizes_m = np.array([markers[n].size_m for n in used])
    measured_uv = uv[keep]
    for _ in range(params.bias_rounds if np.any(sizes_m > 0) else 0):
        corrected_uv = measured_uv - _centroid_bias_px(H, xy[keep], sizes_m)
        H, _ = cv2.findHomography(xy[keep], corrected_uv, 0)
        if H is None:
            raise SlamInputError(f"cv2.findHomography failed on the bias-corrected markers {', '.join(used)}")
        H = H if xy[keep][0] @ H[2, :2] + H[2, 2] > 0 else -H
    uv_used = measured_uv - _centroid_bias_px(H, xy[keep], sizes_m)
    condition = normalised_condition(H, xy[keep], uv_used)
    if not np.isfinite(condition) or condition > params.max_condition:
        raise SlamInputError(f"the floor homography is ill-conditioned (normalised condition number "
                             f"{condition:.3g} > {params.max_condition:.3g}): check the marker table")
    projected, _ = apply_homography(H, xy[keep])
    rmse_px = float(np.sqrt(np.mean(np.sum((projected - uv_used) ** 2, axis=1))))
    return FloorHomography(H_image_floor=H, H_floor_image=np.linalg.inv(H), markers_used=tuple(used),
                           rmse_px=rmse_px, markers_rejected=tuple(n for n, k in zip(names, keep) if not k),
                           markers_missing=missing)

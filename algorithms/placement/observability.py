"""Observability of paths from camera poses, paper 002 sections 4.1, 4.2 and 5: G_ij (eq. 3), V_i (eqs. 4-6).

For camera i and path j (s_j = (phi_j, x_j, y_j, l_j), paths.py):

    d0  = l_j f / w                                                    (eq. 2)
    G_ij = 0                                        if d_ij < d0
           (d0 / d_ij)^2 cos theta_ij cos phi_ij cos alpha_ij cos beta_ij   otherwise   (eq. 3)

with d_ij the distance from the camera C to the path's centre P, theta the angle at P between PC and the path's
normal (eq. 7: foreshortening; 0 when the camera sees the path broadside), phi the angle at C between the optical
axis and CP (eq. 8: 0 when the camera looks at the path's centre), and in 3-D beta the elevation of C seen from P
and alpha the angle between the optical axis and CP in the vertical plane (eqs. 9-11). Section 5.3's "spatial"
form replaces the four angles by two angles in space, theta_3D between PC and a path normal raised by delta from
the ground, and phi_3D between the optical axis and CP (eqs. 12-13). The value of a camera is
V_i = sum_j G_ij prod_{k<i} (1 - G_kj) (eq. 5, eq. 4 for the first camera) and the total V = sum_i V_i (eq. 6).

Every function is vectorised: camera parameters are arrays that broadcast together (to shape S), paths are the
rows of an (M, 4) array (`paths.paths_array`), and G has shape S + (M,). Terms that depend only on the position
are computed at the position's shape and broadcast against the orientations afterwards, so a grid of P positions
x Y headings costs P x M distances, not P x Y x M.

Decisions:
- f / w is taken in pixels: the focal length in pixels over the image width in pixels, which is the paper's f
  over the sensor width (both in millimetres) for a pinhole camera.
- |cos theta|: a path is seen as well from either side (the paper's S' = rot_{pi/2}(S) picks one normal, which
  would make the other side's G negative); in the spatial form the raised normal on the camera's side is used.
- cos phi, cos alpha and cos theta_3D, cos phi_3D are clipped at 0: a path behind the camera (or the normal facing
  away) is not observed at all, and a negative factor would make G negative where eq. 5 needs 0 <= G <= 1.
- Tilt is positive upwards, as in eq. 13's image-plane normal (cos t cos yaw, cos t sin yaw, sin t) and in
  PtzCommand: a camera looking down has a negative tilt. Eq. 9 writes cos(beta - gamma_x) with gamma_x downwards;
  with tilt upwards the same angle is cos(beta + tilt).
- In 3-D, P is raised to `path_height_m` (the paper's experiments: Z = 1 m, "approximately half the height of an
  average person"), beta is measured against the horizontal plane through P, and d_ij is the distance in space.
"""

from __future__ import annotations

from enum import StrEnum

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.placement.paths import PlacementError

ArrayLike = npt.ArrayLike


class Form3D(StrEnum):
    """Which 3-D objective of paper 002 section 5."""

    PROJECTION = "projection"  # eq. 3 with theta, phi in the ground plane and alpha, beta in the vertical (eqs. 9-11)
    SPATIAL = "spatial"  # section 5.3: theta_3D, phi_3D in space with the path normal raised by delta (eqs. 12-13)


def minimum_distance_m(length_m: ArrayLike, focal_px: ArrayLike, width_px: ArrayLike) -> npt.NDArray[np.float64]:
    """d0 = l f / w (eq. 2): the distance at which a path of length l just fills the image width."""
    return np.asarray(length_m, dtype=np.float64) * np.asarray(focal_px, dtype=np.float64) / np.asarray(
        width_px, dtype=np.float64)


def _finite(name: str, value: ArrayLike) -> npt.NDArray[np.float64]:
    array = np.asarray(value, dtype=np.float64)
    if not np.isfinite(array).all():
        raise PlacementError(f"{name}: expected finite values, got NaN or inf")
    return array


def _positive(name: str, value: ArrayLike) -> npt.NDArray[np.float64]:
    array = _finite(name, value)
    if not (array > 0).all():
        raise PlacementError(f"{name}: expected positive values, got {array.min()}")
    return array


def checked_paths(paths_s: ArrayLike) -> npt.NDArray[np.float64]:
    """`paths_s` as an (M, 4) float64 array of finite rows (phi_rad, x_m, y_m, length_m > 0), M >= 1."""
    s = np.asarray(paths_s, dtype=np.float64)
    if s.ndim != 2 or s.shape[1] != 4 or s.shape[0] == 0:
        raise PlacementError(f"paths_s: expected an (M, 4) array of s_j = (phi, x, y, l) with M >= 1, got shape "
                             f"{s.shape}")
    if not np.isfinite(s).all():
        raise PlacementError("paths_s: expected finite values, got NaN or inf")
    if not (s[:, 3] > 0).all():
        raise PlacementError(f"paths_s: expected positive lengths l (column 3), got {s[:, 3].min()}")
    return s


def _safe(denominator: np.ndarray) -> np.ndarray:
    # Where a distance is 0 the camera stands on the point: G is 0 there through d < d0 (or cos beta = 0), and the
    # tiny floor only keeps the discarded quotient finite.
    return np.maximum(denominator, 1e-12)


def _scale(d: np.ndarray, d0: np.ndarray) -> np.ndarray:
    """(d0 / d)^2 where d >= d0, else 0: eq. 3's distance term with its cut-off."""
    return np.where(d >= d0, (d0 / _safe(d)) ** 2, 0.0)


def _g2d(x_m, y_m, yaw_rad, s: np.ndarray, focal_over_width) -> np.ndarray:
    """Eq. 3 with theta (eq. 7) and phi (eq. 8), no checks. Camera arrays broadcast; paths on the last axis."""
    phi, px, py, length = s.T
    dx = px - np.asarray(x_m)[..., None]  # CP, camera to path centre
    dy = py - np.asarray(y_m)[..., None]
    d = np.hypot(dx, dy)
    inv_d = 1.0 / _safe(d)
    d0 = length * np.asarray(focal_over_width)[..., None]
    # cos theta: PC against the path's normal (-sin phi, cos phi); the sign of PC drops out with the absolute value.
    position_term = _scale(d, d0) * np.abs(dy * np.cos(phi) - dx * np.sin(phi)) * inv_d
    yaw = np.asarray(yaw_rad)[..., None]
    cos_view = np.maximum(0.0, (dx * inv_d) * np.cos(yaw) + (dy * inv_d) * np.sin(yaw))
    return position_term * cos_view


def _g3d(x_m, y_m, z_m, yaw_rad, tilt_rad, focal_px, s: np.ndarray, *, width_px: float, path_height_m: float,
         delta_rad: float, form: Form3D) -> np.ndarray:
    """Section 5's G_ij, no checks. Camera arrays broadcast; paths on the last axis."""
    phi, px, py, length = s.T
    dx = px - np.asarray(x_m)[..., None]
    dy = py - np.asarray(y_m)[..., None]
    up = np.asarray(z_m)[..., None] - path_height_m  # height of C above the plane of P (C_p C, eq. 11)
    r = np.hypot(dx, dy)  # C_p P
    d = np.sqrt(r * r + up * up)
    inv_d = 1.0 / _safe(d)
    d0 = minimum_distance_m(length, np.asarray(focal_px)[..., None], width_px)
    across = np.abs(dy * np.cos(phi) - dx * np.sin(phi))  # |PC . path normal| in the ground plane
    yaw, tilt = np.asarray(yaw_rad)[..., None], np.asarray(tilt_rad)[..., None]
    if form is Form3D.SPATIAL:
        cos_theta = np.maximum(0.0, (across * np.cos(delta_rad) + up * np.sin(delta_rad)) * inv_d)  # eq. 12
        position_term = _scale(d, d0) * cos_theta
        plan = (dx * np.cos(yaw) + dy * np.sin(yaw)) * inv_d  # horizontal part of CP . n_phi / |CP|
        cos_view = np.maximum(0.0, np.cos(tilt) * plan - np.sin(tilt) * (up * inv_d))  # eq. 13
        return position_term * cos_view
    inv_r = 1.0 / _safe(r)
    cos_beta, sin_beta = r * inv_d, up * inv_d  # eqs. 10-11
    position_term = _scale(d, d0) * across * inv_r * cos_beta  # cos theta (eq. 7) cos beta
    cos_phi = np.maximum(0.0, (dx * np.cos(yaw) + dy * np.sin(yaw)) * inv_r)  # eq. 8
    cos_alpha = np.maximum(0.0, cos_beta * np.cos(tilt) - sin_beta * np.sin(tilt))  # eq. 9, cos(beta + tilt)
    return position_term * cos_phi * cos_alpha


def observability_2d(x_m: ArrayLike, y_m: ArrayLike, yaw_rad: ArrayLike, paths_s: ArrayLike, *, focal_px: float,
                     width_px: float) -> npt.NDArray[np.float64]:
    """G_ij of eq. 3 in the plane (section 4.2: fixed height and tilt, alpha = beta = 0), shape S + (M,).

    `x_m`, `y_m` the camera's ground position and `yaw_rad` its optical axis's heading (counter-clockwise from the
    world x axis) broadcast to S; `paths_s` (M, 4) rows s_j; `focal_px`, `width_px` the lens, d0 = l f / w.
    """
    s = checked_paths(paths_s)
    x, y, yaw = (_finite(n, v) for n, v in (("x_m", x_m), ("y_m", y_m), ("yaw_rad", yaw_rad)))
    ratio = _positive("focal_px", focal_px) / _positive("width_px", width_px)
    return _g2d(x, y, yaw, s, ratio)


def observability_3d(x_m: ArrayLike, y_m: ArrayLike, z_m: ArrayLike, yaw_rad: ArrayLike, tilt_rad: ArrayLike,
                     focal_px: ArrayLike, paths_s: ArrayLike, *, width_px: float, path_height_m: float,
                     delta_rad: float = 0.0, form: Form3D = Form3D.SPATIAL) -> npt.NDArray[np.float64]:
    """G_ij of section 5 with height `z_m`, tilt (positive up) and focal length per camera, shape S + (M,).

    `form` picks eq. 3 with eqs. 9-11 (PROJECTION, `delta_rad` unused) or eqs. 12-13 (SPATIAL, the path normal
    raised by `delta_rad` from the ground: 0 favours side views, pi/2 overhead views).
    """
    s = checked_paths(paths_s)
    cams = [_finite(n, v) for n, v in (("x_m", x_m), ("y_m", y_m), ("z_m", z_m), ("yaw_rad", yaw_rad),
                                       ("tilt_rad", tilt_rad))]
    delta = float(_finite("delta_rad", delta_rad))
    if not 0.0 <= delta <= np.pi / 2:
        raise PlacementError(f"delta_rad: expected an angle in [0, pi/2] above the ground, got {delta}")
    return _g3d(*cams, _positive("focal_px", focal_px), s, width_px=float(_positive("width_px", width_px)),
                path_height_m=float(_finite("path_height_m", path_height_m)), delta_rad=delta, form=Form3D(form))


def coverage_weights(observability_previous: ArrayLike, n_paths: int) -> npt.NDArray[np.float64]:
    """prod_{k<i} (1 - G_kj) of eq. 5, (M,), from the (i-1, M) G of the cameras already placed (ones for none)."""
    g = np.asarray(observability_previous, dtype=np.float64).reshape(-1, n_paths)
    return np.prod(1.0 - g, axis=0)


def camera_value(observability: ArrayLike, weights: ArrayLike) -> npt.NDArray[np.float64]:
    """V_i = sum_j G_ij w_j (eq. 5; eq. 4 with w = 1), over the last axis of G (..., M) against weights (M,)."""
    return np.asarray(observability, dtype=np.float64) @ np.asarray(weights, dtype=np.float64)


def total_objective(observability: ArrayLike) -> float:
    """V = sum_i V_i (eq. 6) of cameras placed in the order of the rows of G (n, M).

    Equal to sum_j (1 - prod_i (1 - G_ij)), so the total does not depend on the order (the values V_i do).
    """
    g = np.atleast_2d(np.asarray(observability, dtype=np.float64))
    before = np.vstack([np.ones((1, g.shape[1])), np.cumprod(1.0 - g, axis=0)[:-1]])
    return float((g * before).sum())

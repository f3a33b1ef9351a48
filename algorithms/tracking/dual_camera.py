"""Paper 002 section 6: a wide fixed camera (#1) steers a pan/tilt/zoom camera (#2) at the most urgent pedestrian.

This module owns the PTZ side of the dual camera: the cross-calibration of the two cameras (section 6.1), the
inverse kinematics of eq. 14-16 (a wide-camera pixel or a ground point to the head's pan and tilt), the zoom from
the blob's size (section 6.3), and `DualCameraController`, which picks the target by Table 1's priority and issues
`PtzCommand`s the way section 6.4's driver received them. numpy and scipy only; it never sees ground truth, only the
tracker's tracks and the calibration.

Frames (T_a_b maps points in frame b into frame a):
- ground: the common world plane of section 6.1 (Fig. 31), x and y on the ground in metres, z up (right-handed).
  `H_ground_image` maps homogeneous wide-camera pixels onto it (eq. 1, P_W = H P_I).
- wide: camera #1's OpenCV frame (x right, y down, z forward); pixel (u, v) covers [u, u + 1) x [v, v + 1), as
  `CameraIntrinsics` is filled (principal point at (W/2, H/2)).
- head: the PTZ head's pivot, where its pan and tilt axes cross; x forward at pan = tilt = 0, y left, z up along
  the pan axis. Pan turns about z, positive left; tilt positive up (robots/ptz_vcc50i.xml, `PtzCommand`).
- ptz: camera #2's OpenCV frame at the current pan and tilt.

Decisions:
- The head is spherical: in robots/ptz_vcc50i.xml the camera sits on the forward line through the tilt axis, and
  the tilt axis crosses the pan axis, so the optical axis always passes through the pivot. Eq. 16's P_C2 = (X, Y, Z)
  in the head frame then gives pan = atan2(Y, X) and tilt = atan2(Z, hypot(X, Y)) in closed form; the camera's
  forward offset from the pivot changes where the image is taken from, not where it points.
- Eq. 15 is P_C2 = T2^-1 Twc1 H_C1 P_C1: T_head_ground = T2^-1 Twc1 is held as one transform. Twc1 (T_wide_ground,
  needed only for the person's height) is recovered from H_C1 and camera #1's intrinsics (H_image_ground is
  proportional to K [r1 r2 t], the plane-induced homography; Zhang's decomposition), so the only extra calibration
  input is the head's pose.
- The aim point is the person's 3-D centroid, not the blob centroid mapped through H_C1 as eq. 15 reads literally:
  H_C1 is exact only on the ground, and a centroid ~0.9 m above it maps to a ground point behind the person (2.5 m
  behind at a 20 deg depression). The track's ground point (the foot point, filtered) is lifted by half the height
  estimated from the blob; Table 3 measures exactly this centring (image centre to the person's centroid).
- The person's height: the ray through the point of the box's top row on the imaged vertical of its foot point
  meets that vertical (camera #1's pose from the homography). A box has no depth, so a person's depth d makes the
  top the far side of the head seen over the near foot: an overestimate of about (camera height - person height)
  d / distance, 9 cm for 0.2 m at 10 m from a 6 m roof, i.e. a slightly wider zoom. The ground width is the
  distance between the box's bottom corners mapped through H_C1: for a fallen person its length across the view.
- Zoom (section 6.3, "computed directly from the size of the foreground object in camera #1's image"; Table 3 was
  taken "zoomed in to capture the full height of the person"): the narrowest hfov at which the person's 3-D box,
  seen from the head at the commanded pan/tilt, spans at most `fill_fraction` of the PTZ image in both height and
  width; clipped to the lens's tele and wide ends.
- Target choice: the track with the highest Table 1 priority (section 3.2.3: the prioritisation decides "which
  activity to focus on in the case of the dual-camera system"). On a tie the current target is kept (hysteresis):
  two walkers would otherwise swap the head back and forth on every frame in which their order flips, and each swap
  costs a slew during which neither is imaged. Between new candidates of equal priority, the one the head reaches
  soonest (then the lowest id) wins, which shortens the hand-over.
- No lead by default: the paper sends the current position (section 6.4: "commands were sent for every frame in
  which the subject had moved") and relies on the driver replacing the running command. `lead_by_slew_time`
  (ours) aims at where the track will be when the head arrives, the slew time found by fixed-point iteration.
- "Moved" is made concrete as a change of the set-point larger than half a PTZ pixel at the current zoom (smaller
  cannot move the image) or a zoom change moving the image edge by half a pixel; a new target always commands.
- Cross-calibration: the head is pointed at (centred on) ground markers of known position and its pan/tilt readings
  are kept; the head's 6-DoF pose is the least-squares fit of the predicted to the read look directions
  (scipy.optimize.least_squares). This is the pan/tilt camera model section 6.1 points to (its reference [18],
  Davis and Chen); section 6.1's homography route needs the PTZ at one fixed pan/tilt, which this generalises.
  A pan zero offset is a yaw of the mount and is absorbed in the pose; the tilt zero is taken as homed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import numpy.typing as npt
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from rigbench.algorithms.types import Activity, CameraIntrinsics, PtzCommand

FloatArray = npt.NDArray[np.float64]


class DualCameraError(ValueError):
    """Bad input to the dual camera: the message names the field and what was expected."""


# -- the head ---------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class PtzHeadLimits:
    """Travel, speed and zoom of the PTZ head. Defaults: Canon VC-C50i, the values of the simulated head, whose limits
    live in sim/ptz.py (PtzLimits) and robots/ptz_vcc50i.xml: pan +-98 deg at 90 deg/s, tilt -30 to +88 deg at
    70 deg/s, HFOV 45 deg (wide) to 1.97 deg (tele)."""

    pan_range_deg: tuple[float, float] = (-98.0, 98.0)
    tilt_range_deg: tuple[float, float] = (-30.0, 88.0)  # positive looks up
    pan_speed_deg_s: float = 90.0
    tilt_speed_deg_s: float = 70.0
    hfov_range_deg: tuple[float, float] = (1.97, 45.0)  # tele, wide

    def __post_init__(self) -> None:
        for name in ("pan_range_deg", "tilt_range_deg", "hfov_range_deg"):
            lo, hi = getattr(self, name)
            if not lo < hi:
                raise DualCameraError(f"PtzHeadLimits.{name}: expected (low, high) with low < high, got {(lo, hi)}")
        if not (0.0 < self.hfov_range_deg[0] and self.hfov_range_deg[1] < 180.0):
            raise DualCameraError(f"PtzHeadLimits.hfov_range_deg: expected within (0, 180), got {self.hfov_range_deg}")
        for name in ("pan_speed_deg_s", "tilt_speed_deg_s"):
            if not getattr(self, name) > 0.0:
                raise DualCameraError(f"PtzHeadLimits.{name}: expected > 0, got {getattr(self, name)}")

    def clip_pan_tilt(self, pan_rad: float, tilt_rad: float) -> tuple[float, float]:
        """Pan and tilt clipped to the travel."""
        pan = min(max(pan_rad, math.radians(self.pan_range_deg[0])), math.radians(self.pan_range_deg[1]))
        tilt = min(max(tilt_rad, math.radians(self.tilt_range_deg[0])), math.radians(self.tilt_range_deg[1]))
        return pan, tilt

    def slew_time_s(self, pan0_rad: float, tilt0_rad: float, pan1_rad: float, tilt1_rad: float) -> float:
        """Time to slew between two set-points at full speed; the axes move together (sim/ptz.py slews each)."""
        return max(abs(pan1_rad - pan0_rad) / math.radians(self.pan_speed_deg_s),
                   abs(tilt1_rad - tilt0_rad) / math.radians(self.tilt_speed_deg_s))


def look_direction_head(pan_rad: float, tilt_rad: float) -> FloatArray:
    """Forward kinematics: the unit optical axis in the head frame, (3,)."""
    ct = math.cos(tilt_rad)
    return np.array([ct * math.cos(pan_rad), ct * math.sin(pan_rad), math.sin(tilt_rad)])


def R_head_ptz(pan_rad: float, tilt_rad: float) -> FloatArray:
    """Rotation of camera #2's OpenCV frame into the head frame at a pan/tilt, (3, 3): columns image-right,
    image-down, optical axis (image up is +z at pan = tilt = 0, robots/ptz_vcc50i.xml)."""
    sp, cp, st, ct = math.sin(pan_rad), math.cos(pan_rad), math.sin(tilt_rad), math.cos(tilt_rad)
    right = [sp, -cp, 0.0]
    down = [st * cp, st * sp, -ct]
    forward = [ct * cp, ct * sp, st]
    return np.array([right, down, forward]).T


def pan_tilt_from_point_head(p_head_m: npt.ArrayLike) -> tuple[float, float]:
    """Inverse kinematics: the (pan_rad, tilt_rad) that centre a point of the head frame (eq. 16's P_C2), unclipped."""
    x, y, z = np.asarray(p_head_m, dtype=float).reshape(3)
    if math.hypot(x, y) == 0.0:
        raise DualCameraError(f"p_head_m: a point on the pan axis {(x, y, z)} has no pan angle")
    return math.atan2(y, x), math.atan2(z, math.hypot(x, y))


# -- calibration -------------------------------------------------------------------------------------------------------
def _check_rigid(name: str, T: npt.ArrayLike) -> FloatArray:
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise DualCameraError(f"{name}: expected a finite (4, 4) rigid transform, got shape {T.shape}")
    R = T[:3, :3]
    # 1e-6: a rotation stored in float32 or printed to 7 digits still passes; a scaled or sheared one does not.
    if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0 or not np.allclose(T[3], [0, 0, 0, 1]):
        raise DualCameraError(f"{name}: expected a rotation with det +1 and last row (0, 0, 0, 1)")
    return T


def _check_homography(H_ground_image: npt.ArrayLike) -> FloatArray:
    H = np.asarray(H_ground_image, dtype=float)
    if H.shape != (3, 3) or not np.all(np.isfinite(H)):
        raise DualCameraError(f"H_ground_image: expected a finite (3, 3) array, got shape {H.shape}")
    s = np.linalg.svd(H, compute_uv=False)
    # A pixel-to-metre homography has singular values spanning ~1e-4 (m/px) to ~1e2; 1e-12 relative is singular.
    if s[-1] <= 1e-12 * s[0]:
        raise DualCameraError(f"H_ground_image: singular (singular values {s}); expected an invertible homography")
    return H


def ground_from_wide_pixels(uv_px: npt.ArrayLike, H_ground_image: npt.ArrayLike) -> FloatArray:
    """Eq. 1 / eq. 14: wide-camera pixels (N, 2) onto the ground plane, (N, 2) metres."""
    uv = np.atleast_2d(np.asarray(uv_px, dtype=float))
    p = np.column_stack([uv, np.ones(len(uv))]) @ np.asarray(H_ground_image, dtype=float).T
    if np.any(np.abs(p[:, 2]) < 1e-12):
        raise DualCameraError(f"uv_px: {uv.tolist()} lies on the wide camera's horizon; no ground point")
    return p[:, :2] / p[:, 2:]


def wide_pose_from_homography(H_ground_image: npt.ArrayLike, intrinsics: CameraIntrinsics) -> FloatArray:
    """Twc1 of eq. 15, T_wide_ground (4, 4), from the image-to-ground homography and camera #1's intrinsics.

    H_image_ground = H_ground_image^-1 is proportional to K [r1 r2 t]; the scale makes r1 and r2 unit (their mean
    norm), its sign puts the camera above the ground (z up), and the rotation is the nearest orthonormal one (SVD).
    """
    H = _check_homography(H_ground_image)
    B = np.linalg.inv(intrinsics.K) @ np.linalg.inv(H)
    scale = 2.0 / (np.linalg.norm(B[:, 0]) + np.linalg.norm(B[:, 1]))
    r1, r2, t = scale * B[:, 0], scale * B[:, 1], scale * B[:, 2]
    if -np.dot(np.cross(r1, r2), t) < 0.0:  # camera centre's height, -r3 . t, must be positive
        r1, r2, t = -r1, -r2, -t
    U, _, Vt = np.linalg.svd(np.column_stack([r1, r2, np.cross(r1, r2)]))
    T = np.eye(4)
    T[:3, :3] = U @ Vt
    T[:3, 3] = t
    return T


@dataclass(frozen=True, slots=True, eq=False)
class DualCameraCalibration:
    """What the controller needs: camera #1's intrinsics and homography, the head's pose, camera #2's image size.

    `T_wide_ground` (Twc1) is derived from the homography; `T_wide_head` is eq. 15's T2.
    """

    wide_intrinsics: CameraIntrinsics
    H_ground_image: FloatArray  # (3, 3): homogeneous wide pixel -> ground (x, y, 1), metres
    T_head_ground: FloatArray  # (4, 4): ground points into the head (pivot) frame = T2^-1 Twc1
    ptz_width_px: int
    ptz_height_px: int
    T_wide_ground: FloatArray = field(init=False)

    def __post_init__(self) -> None:
        H = _check_homography(self.H_ground_image)
        T = _check_rigid("T_head_ground", self.T_head_ground)
        if self.ptz_width_px <= 0 or self.ptz_height_px <= 0:
            raise DualCameraError(f"ptz_width_px, ptz_height_px: expected > 0, got "
                                  f"{(self.ptz_width_px, self.ptz_height_px)}")
        T_wide_ground = wide_pose_from_homography(H, self.wide_intrinsics)
        for name, arr in (("H_ground_image", H), ("T_head_ground", T), ("T_wide_ground", T_wide_ground)):
            arr = arr.copy()
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def T_wide_head(self) -> FloatArray:
        """Eq. 15's T2: head-frame points into camera #1's frame."""
        return self.T_wide_ground @ np.linalg.inv(self.T_head_ground)


def point_head_from_wide_pixel(uv_px: npt.ArrayLike, calibration: DualCameraCalibration, *,
                               height_m: float = 0.0) -> FloatArray:
    """Eq. 14-16: a wide-camera pixel on the ground (a foot point) into the head frame, lifted by `height_m`, (3,)."""
    xy = ground_from_wide_pixels(uv_px, calibration.H_ground_image)[0]
    return (calibration.T_head_ground @ np.array([xy[0], xy[1], height_m, 1.0]))[:3]


def person_height_m(box_xywh_px: npt.ArrayLike, calibration: DualCameraCalibration) -> float:
    """The height of a blob standing on the ground, from its box in camera #1.

    The vertical above the foot point (the box's bottom centre) images as the line through the foot pixel and the
    vertical vanishing point K r3; the person's top is where that line crosses the box's top row (off the image
    centre the vertical is slanted, so the top-centre pixel is not on it). The ray through that pixel lies in one
    plane with the vertical and meets it at the height; the closest approach of the two lines is taken, which is
    that point. Never below 0.
    """
    x, y, w, h = _check_box(box_xywh_px)
    foot_px = np.array([x + w / 2, y + h, 1.0])
    foot_xy = ground_from_wide_pixels(foot_px[:2], calibration.H_ground_image)[0]
    K = calibration.wide_intrinsics.K
    R, t = calibration.T_wide_ground[:3, :3], calibration.T_wide_ground[:3, 3]
    vertical_line = np.cross(foot_px, K @ R[:, 2])  # homogeneous image line; a vanishing point at infinity is fine
    top_px = np.cross(vertical_line, [0.0, 1.0, -y])  # meets the row v = y
    if abs(top_px[2]) < 1e-12 * np.linalg.norm(top_px):
        raise DualCameraError(f"box_xywh_px: the vertical through {(x, y, w, h)}'s foot runs along its top row")
    ray_ground = R.T @ np.linalg.solve(K, top_px / top_px[2])
    ray_ground /= np.linalg.norm(ray_ground)
    # sin of the angle between the ray and the vertical; 1e-6 (0.2 arcsec) only for a camera looking straight down.
    if math.hypot(ray_ground[0], ray_ground[1]) < 1e-6:
        raise DualCameraError(f"box_xywh_px: {(x, y, w, h)} is seen straight down; its height is unobservable")
    A = np.column_stack([ray_ground, [0.0, 0.0, -1.0]])
    (_, height), *_ = np.linalg.lstsq(A, np.array([foot_xy[0], foot_xy[1], 0.0]) + R.T @ t, rcond=None)
    return max(float(height), 0.0)


def zoom_hfov_deg(points_head_m: npt.ArrayLike, pan_rad: float, tilt_rad: float, *, ptz_width_px: int,
                  ptz_height_px: int, fill_fraction: float, limits: PtzHeadLimits) -> float:
    """The hfov (deg) at which points (N, 3) of the head frame span `fill_fraction` of camera #2's image, centred at
    the pan/tilt, in whichever of width and height binds (square pixels); clipped to the lens's tele/wide range."""
    p = np.asarray(points_head_m, dtype=float).reshape(-1, 3) @ R_head_ptz(pan_rad, tilt_rad)  # rows: ptz frame
    if np.any(p[:, 2] <= 0.0):
        raise DualCameraError("points_head_m: every point must lie in front of camera #2 at the given pan/tilt")
    half_x = np.max(np.abs(p[:, 0] / p[:, 2]))
    half_y = np.max(np.abs(p[:, 1] / p[:, 2]))
    # tan(vfov / 2) = tan(hfov / 2) * H / W, so the vertical need in horizontal terms is half_y * W / H.
    tan_half_hfov = max(half_x, half_y * ptz_width_px / ptz_height_px) / fill_fraction
    hfov_deg = math.degrees(2.0 * math.atan(tan_half_hfov))
    return min(max(hfov_deg, limits.hfov_range_deg[0]), limits.hfov_range_deg[1])


def _check_box(box_xywh_px: npt.ArrayLike) -> tuple[float, float, float, float]:
    box = np.asarray(box_xywh_px, dtype=float).reshape(-1)
    if box.shape != (4,) or not np.all(np.isfinite(box)) or box[2] <= 0 or box[3] <= 0:
        raise DualCameraError(f"box_xywh_px: expected finite (x, y, w, h) with w, h > 0, got {box.tolist()}")
    return float(box[0]), float(box[1]), float(box[2]), float(box[3])


# -- cross-calibration ----------------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True, eq=False)
class CrossCalibration:
    """The head's fitted pose and how well the pointing readings agree with it."""

    T_head_ground: FloatArray  # (4, 4)
    rms_error_rad: float  # RMS angle between read and predicted look directions
    max_error_rad: float
    n_markers: int


def side_by_side_prior(T_wide_ground: npt.ArrayLike) -> FloatArray:
    """An initial T_head_ground for a head beside camera #1 (section 6, Fig. 30: "mounted side by side"): the pivot
    at camera #1's centre, level (z up), x along camera #1's optical axis projected on the ground."""
    T_wide_ground = _check_rigid("T_wide_ground", T_wide_ground)
    R, t = T_wide_ground[:3, :3], T_wide_ground[:3, 3]
    forward = R.T @ np.array([0.0, 0.0, 1.0])
    if math.hypot(forward[0], forward[1]) < 1e-6:
        raise DualCameraError("T_wide_ground: camera #1 looks straight down; no forward direction for the prior")
    yaw = math.atan2(forward[1], forward[0])
    T_ground_head = np.eye(4)
    T_ground_head[:3, :3] = Rotation.from_euler("z", yaw).as_matrix()
    T_ground_head[:3, 3] = -R.T @ t
    return np.linalg.inv(T_ground_head)


def cross_calibrate(markers_ground_m: npt.ArrayLike, pan_rad: npt.ArrayLike, tilt_rad: npt.ArrayLike, *,
                    T_head_ground_initial: npt.ArrayLike) -> CrossCalibration:
    """Fit the head's pose from its pan/tilt readings when centred on markers of known ground position.

    Args:
        markers_ground_m: (N, 3) marker centres in the ground frame, metres (z = 0 on the ground), N >= 4.
        pan_rad, tilt_rad: (N,) the head's readings with each marker centred in camera #2's image.
        T_head_ground_initial: (4, 4) starting pose, e.g. `side_by_side_prior`.

    Returns:
        The least-squares pose (scipy.optimize.least_squares over a rotation vector and a translation) minimising the
        chord between each read look direction and the direction to its marker (the angle, for small errors).

    Raises:
        DualCameraError: too few markers, mismatched lengths, or markers on one line (the pose is then not unique).
    """
    markers = np.asarray(markers_ground_m, dtype=float)
    pans, tilts = np.asarray(pan_rad, dtype=float).reshape(-1), np.asarray(tilt_rad, dtype=float).reshape(-1)
    if markers.ndim != 2 or markers.shape[1] != 3 or not np.all(np.isfinite(markers)):
        raise DualCameraError(f"markers_ground_m: expected finite (N, 3), got shape {markers.shape}")
    # Each marker gives two equations for six unknowns; three admit up to four poses (P3P), four make one.
    if len(markers) < 4:
        raise DualCameraError(f"markers_ground_m: expected at least 4 markers, got {len(markers)}")
    if pans.shape != (len(markers),) or tilts.shape != (len(markers),):
        raise DualCameraError(f"pan_rad, tilt_rad: expected ({len(markers)},) each, got {pans.shape}, {tilts.shape}")
    s = np.linalg.svd(markers - markers.mean(axis=0), compute_uv=False)
    # 1e-3: markers within 1 mm per metre of spread of a line constrain no rotation about it.
    if s[1] <= 1e-3 * s[0]:
        raise DualCameraError(f"markers_ground_m: the markers are collinear (spread {s}); place them off one line")
    T0 = _check_rigid("T_head_ground_initial", T_head_ground_initial)
    read = np.column_stack([np.cos(tilts) * np.cos(pans), np.cos(tilts) * np.sin(pans), np.sin(tilts)])

    def residuals(x: FloatArray) -> FloatArray:
        p = markers @ Rotation.from_rotvec(x[:3]).as_matrix().T + x[3:]
        return (p / np.linalg.norm(p, axis=1, keepdims=True) - read).ravel()

    x0 = np.concatenate([Rotation.from_matrix(T0[:3, :3]).as_rotvec(), T0[:3, 3]])
    # Tolerances far below the pointing noise (a VC-C50i reads to ~0.1 deg), so the fit is converged, not stopped.
    fit = least_squares(residuals, x0, xtol=1e-12, ftol=1e-12, gtol=1e-12)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(fit.x[:3]).as_matrix()
    T[:3, 3] = fit.x[3:]
    chord = np.linalg.norm(fit.fun.reshape(-1, 3), axis=1)
    angle = 2.0 * np.arcsin(np.clip(chord / 2.0, 0.0, 1.0))
    return CrossCalibration(T, float(np.sqrt(np.mean(angle ** 2))), float(np.max(angle)), len(markers))


# -- the controller --------------------------------------------------------------------------------------------------
class PtzTarget(Protocol):
    """What the controller reads of a tracker's track (wide camera, ground plane); pipeline.TrackReport has it."""

    @property
    def track_id(self) -> int: ...
    @property
    def xy_ground_m(self) -> npt.ArrayLike: ...  # (2,) filtered foot point on the ground
    @property
    def v_ground_m_s(self) -> npt.ArrayLike: ...  # (2,)
    @property
    def box_xywh_px(self) -> npt.ArrayLike: ...  # (4,) in camera #1's image
    @property
    def activity(self) -> Activity: ...


@dataclass(frozen=True, slots=True)
class HandOver:
    """The controller changed target: for the scorer's hand-over latency. None: no target before / after."""

    stamp_s: float
    from_track_id: int | None
    to_track_id: int | None
    activity: Activity | None  # the new target's activity


@dataclass(frozen=True, slots=True)
class DualCameraParams:
    """How the controller aims and zooms."""

    limits: PtzHeadLimits = PtzHeadLimits()
    # Table 3 was taken "zoomed in to capture the full height of the person"; 0.8 (ours) keeps 10 % of the image
    # above and below, so the centring error of Table 3 (mean 8.77 px, std 5.11 in y) does not cut the head off.
    fill_fraction: float = 0.8
    # Half a PTZ pixel: a smaller change of set-point cannot move the image (see the module's Decisions).
    deadband_px: float = 0.5
    lead_by_slew_time: bool = False  # the paper leads nothing (section 6.4)
    # The head homes to pan = tilt = 0 at power-up (sim/ptz.py PtzController's start); used for the first slew.
    home_pan_rad: float = 0.0
    home_tilt_rad: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 < self.fill_fraction <= 1.0:
            raise DualCameraError(f"DualCameraParams.fill_fraction: expected in (0, 1], got {self.fill_fraction}")
        if not self.deadband_px >= 0.0:
            raise DualCameraError(f"DualCameraParams.deadband_px: expected >= 0, got {self.deadband_px}")


class DualCameraController:
    """Section 6.3-6.4: point camera #2 at the track of highest priority, a command whenever its set-point moved.

    State: the followed track, the last command, the head's believed pan/tilt (the last command approached at the
    head's speed limits since it was sent) and the hand-overs so far. `reset` clears it.
    """

    def __init__(self, calibration: DualCameraCalibration, params: DualCameraParams = DualCameraParams()) -> None:
        self.calibration = calibration
        self.params = params
        self.reset()

    def reset(self) -> None:
        self._target_id: int | None = None
        self._last_command: PtzCommand | None = None
        self._last_stamp_s: float | None = None
        self._believed = (self.params.home_pan_rad, self.params.home_tilt_rad)
        self._handovers: list[HandOver] = []

    @property
    def target_id(self) -> int | None:
        return self._target_id

    @property
    def handovers(self) -> tuple[HandOver, ...]:
        return tuple(self._handovers)

    def step(self, stamp_s: float, targets: Sequence[PtzTarget]) -> PtzCommand | None:
        """One wide-camera frame's tracks in; a new set-point, or None when it did not move (or nothing is tracked)."""
        if self._last_stamp_s is not None and stamp_s < self._last_stamp_s:
            raise DualCameraError(f"stamp_s: {stamp_s} is before the previous step's {self._last_stamp_s}")
        ids = [t.track_id for t in targets]
        if len(set(ids)) != len(ids):
            raise DualCameraError(f"targets: track ids must be unique, got {ids}")
        self._advance_belief(stamp_s)
        self._last_stamp_s = stamp_s
        chosen = self._choose(targets)
        new_id = None if chosen is None else chosen.track_id
        if new_id != self._target_id:
            self._handovers.append(HandOver(stamp_s, self._target_id, new_id, None if chosen is None else
                                            chosen.activity))
            switched, self._target_id = True, new_id
        else:
            switched = False
        if chosen is None:
            return None
        command = self._command_for(chosen)
        if not switched and self._last_command is not None and not self._moved(self._last_command, command):
            return None
        self._last_command = command
        return command

    def _advance_belief(self, stamp_s: float) -> None:
        if self._last_command is None or self._last_stamp_s is None:
            return
        lim, dt = self.params.limits, stamp_s - self._last_stamp_s
        step_pan, step_tilt = math.radians(lim.pan_speed_deg_s) * dt, math.radians(lim.tilt_speed_deg_s) * dt
        pan, tilt = self._believed
        pan += min(max(self._last_command.pan_rad - pan, -step_pan), step_pan)
        tilt += min(max(self._last_command.tilt_rad - tilt, -step_tilt), step_tilt)
        self._believed = (pan, tilt)

    def _choose(self, targets: Sequence[PtzTarget]) -> PtzTarget | None:
        if not targets:
            return None
        top = max(t.activity.priority for t in targets)
        for t in targets:
            if t.track_id == self._target_id and t.activity.priority == top:
                return t  # hysteresis: keep the current target on a tie
        candidates = [t for t in targets if t.activity.priority == top]
        return min(candidates, key=lambda t: (self._slew_time_to(self._aim_head(t, lead_s=0.0)), t.track_id))

    def _slew_time_to(self, aim_head_m: FloatArray) -> float:
        pan, tilt = self.params.limits.clip_pan_tilt(*pan_tilt_from_point_head(aim_head_m))
        return self.params.limits.slew_time_s(*self._believed, pan, tilt)

    def _person_box_ground(self, target: PtzTarget, lead_s: float) -> tuple[FloatArray, FloatArray, float]:
        """Centre xy (led), half the ground width vector, and the height, all from the track and its box."""
        x, y, w, h = _check_box(target.box_xywh_px)
        corners = ground_from_wide_pixels([[x, y + h], [x + w, y + h]], self.calibration.H_ground_image)
        xy = np.asarray(target.xy_ground_m, dtype=float).reshape(2)
        if lead_s:
            xy = xy + lead_s * np.asarray(target.v_ground_m_s, dtype=float).reshape(2)
        return xy, (corners[1] - corners[0]) / 2.0, person_height_m((x, y, w, h), self.calibration)

    def _aim_head(self, target: PtzTarget, lead_s: float) -> FloatArray:
        xy, _, height = self._person_box_ground(target, lead_s)
        return (self.calibration.T_head_ground @ np.array([xy[0], xy[1], height / 2.0, 1.0]))[:3]

    def _command_for(self, target: PtzTarget) -> PtzCommand:
        lead_s = 0.0
        if self.params.lead_by_slew_time:
            # Fixed point t = slew_time(aim(t)): it contracts by about v / (r * omega) per round (a 6 m/s cyclist
            # 10 m away against 90 deg/s: 0.4), so 20 rounds reach 1e-8 of the lead; a target outrunning the head
            # has no fixed point and keeps the last round's lead.
            for _ in range(20):
                lead_next = self._slew_time_to(self._aim_head(target, lead_s))
                converged = abs(lead_next - lead_s) < 1e-6
                lead_s = lead_next
                if converged:
                    break
        xy, half_width, height = self._person_box_ground(target, lead_s)
        T = self.calibration.T_head_ground
        aim = (T @ np.array([xy[0], xy[1], height / 2.0, 1.0]))[:3]
        pan, tilt = self.params.limits.clip_pan_tilt(*pan_tilt_from_point_head(aim))
        corners_ground = np.array([[*(xy + side * half_width), z, 1.0] for side in (-1.0, 1.0) for z in (0.0, height)])
        corners_head = (corners_ground @ T.T)[:, :3]
        hfov = zoom_hfov_deg(corners_head, pan, tilt, ptz_width_px=self.calibration.ptz_width_px,
                             ptz_height_px=self.calibration.ptz_height_px, fill_fraction=self.params.fill_fraction,
                             limits=self.params.limits)
        return PtzCommand(pan_rad=pan, tilt_rad=tilt, hfov_deg=hfov)

    def _moved(self, last: PtzCommand, command: PtzCommand) -> bool:
        """Whether `command` moves the image by more than the deadband against `last` (both carry a zoom)."""
        width = self.calibration.ptz_width_px
        tan_half = math.tan(math.radians(float(last.hfov_deg)) / 2.0)
        # The angle of one pixel at the image centre is atan(2 tan(hfov / 2) / W).
        deadband_rad = self.params.deadband_px * math.atan(2.0 * tan_half / width)
        # A zoom ratio r moves the image edge (W / 2 px from the centre) by (W / 2)|r - 1| px.
        zoom_ratio = math.tan(math.radians(float(command.hfov_deg)) / 2.0) / tan_half
        return (abs(command.pan_rad - last.pan_rad) > deadband_rad or abs(command.tilt_rad - last.tilt_rad) >
                deadband_rad or width / 2.0 * abs(zoom_ratio - 1.0) > self.params.deadband_px)

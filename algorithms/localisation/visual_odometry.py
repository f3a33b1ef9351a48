"""Frame-to-frame visual odometry on one grey camera with depth, as planar motion of the robot base.

The previous frame's corners (cv2.goodFeaturesToTrack) are back-projected with that frame's depth, tracked into the
current grey image with pyramidal Lucas-Kanade (seeded where the wheel prior predicts them, so a turn does not
outrun the search window), and the current camera pose is solved with cv2.solvePnPRansac. The camera motion becomes
base motion through the calibration's T_base_camera and is kept planar (x, y, yaw): the robot drives on a floor.

Why this and not Open3D's RGB-D odometry: measured on the first 95 frames of the front camera of
camera_switch/dynamic_forward (0.3 m/s, 18 Hz: 16.7 mm a frame) at 320 x 240 with noisy Guidance depth, single-threaded
OpenCV on this project's 2-core machine: this pipeline took 4.4 ms a frame (corners 1.6 ms, LK about 2 ms, RANSAC
and refinement under 1 ms) with 0.5 mm RMS translation error and 0.26 mrad yaw error per frame;
`o3d.pipelines.odometry.compute_rgbd_odometry` took 89 ms a frame with the hybrid term (1.6 mm, 0.93 mrad) and 87 ms
with the colour term (0.8 mm, 0.48 mrad). A run has about 300 frames and three localisers: only the OpenCV one fits.
Found there too: the VO under-reads forward motion by about 2.4 % (0.4 mm of 16.7 mm a frame, ideal depth as well as
noisy): a third of the LK tracks, most of them on the floor near the bottom of the image, are 0.1 - 1 px off yet
inside RANSAC's threshold (the same corners moved by the true motion give the motion exactly).

The covariance of an increment is the Gauss-Newton one of the PnP fit: sigma^2 (J^T J)^-1 over the inliers, with
J the reprojection Jacobian (cv2.projectPoints) and sigma^2 the inliers' mean squared reprojection residual (floored
at `min_residual_px`, so a perfect synthetic fit is not taken as exact), carried to (x, y, yaw) of the base by a
numerical Jacobian. More inliers and a smaller residual give a tighter covariance.

numpy and OpenCV only: no simulator, no ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import CameraCalibration, Frame

Mat = npt.NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class VoParams:
    """The visual odometry's and the fusion's settings. Pixel numbers are for the Guidance's 320 x 240."""

    max_corners: int = 150  # goodFeaturesToTrack cap per frame
    corner_quality: float = 0.01
    corner_min_distance_px: float = 7.0
    lk_window_px: int = 15
    lk_levels: int = 3
    min_depth_m: float = 0.3
    max_depth_m: float = 8.0  # the stereo model of sim/depth.py: sigma_z = z^2 sigma_d / (f b), about 0.4 m at 8 m
    ransac_reprojection_px: float = 1.0
    ransac_iterations: int = 100
    ransac_method: int = cv2.SOLVEPNP_SQPNP  # the minimal solver inside RANSAC (the final fit is solvePnPRefineLM)
    min_inliers: int = 20  # fewer inliers than this: the VO failed, the wheels alone move the pose
    min_residual_px: float = 0.3  # floor of the residual sigma in the VO covariance
    # Wheel odometry noise per frame interval: sigma of the increment grows with the distance driven and the angle
    # turned. 1 % opposite scale errors on a 0.36 m track (the PatrolBot's, sim/robot_spec.py) give a heading
    # error of 0.02 / 0.357 = 0.056 rad per metre; 0.02 slip per 50 Hz sample (sim/odometry.py) is far smaller.
    wheel_sigma_m_per_m: float = 0.02  # translation sigma per metre driven (both axes)
    wheel_sigma_rad_per_m: float = 0.06  # heading sigma per metre driven
    wheel_sigma_rad_per_rad: float = 0.02  # heading sigma per radian turned
    wheel_sigma_floor_m: float = 1e-4  # tick quantisation (about 0.06 mm at 10k ticks a turn), a floor for P > 0
    wheel_sigma_floor_rad: float = 1e-4
    # The chi-square gate on the VO-minus-wheel innovation (3 dof): 0.999 keeps a consistent VO 999 times in 1000.
    gate_probability: float = 0.999

    def __post_init__(self) -> None:
        if self.min_inliers < 4:
            raise ValueError(f"min_inliers must be at least 4 (PnP needs 4 points), got {self.min_inliers}")
        if not 0.0 < self.gate_probability < 1.0:
            raise ValueError(f"gate_probability must be in (0, 1), got {self.gate_probability}")
        if not 0.0 < self.min_depth_m < self.max_depth_m:
            raise ValueError("need 0 < min_depth_m < max_depth_m")


@dataclass(frozen=True, slots=True, eq=False)
class VoIncrement:
    """The base's planar motion between two frames of one camera, in the earlier base frame.

    delta: (dx_m, dy_m, dyaw_rad); covariance: (3, 3) in the same units. ok is False when the VO failed (then delta
    and covariance are None and `reason` says why).
    """

    ok: bool
    inliers: int
    tracked: int
    residual_px: float
    delta: Mat | None = None
    covariance: Mat | None = None
    reason: str = ""


def planar(T: Mat) -> Mat:
    """(x, y, yaw) of an SE(3) transform, dropping z, roll and pitch."""
    return np.array([T[0, 3], T[1, 3], math.atan2(T[1, 0], T[0, 0])])


def _se3(rvec: Mat, tvec: Mat) -> Mat:
    T = np.eye(4)
    T[:3, :3] = cv2.Rodrigues(np.asarray(rvec, np.float64).reshape(3))[0]
    T[:3, 3] = np.asarray(tvec, np.float64).reshape(3)
    return T


def se2_matrix(delta: Mat) -> Mat:
    """(4, 4) SE(3) of a planar (x, y, yaw)."""
    c, s = math.cos(delta[2]), math.sin(delta[2])
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[0, 3], T[1, 3] = delta[0], delta[1]
    return T


class FrameToFrameVo:
    """Visual odometry on one camera at a time: `reset(calibration)` chooses the camera; `step(frame, prior)` gives
    the base motion since the previous frame and keeps the frame as the next reference when it has depth."""

    def __init__(self, params: VoParams = VoParams()) -> None:
        self.params = params
        self.calibration: CameraCalibration | None = None
        self._ref_grey: npt.NDArray[np.uint8] | None = None
        self._ref_px: npt.NDArray[np.float32] | None = None  # (N, 2) corners of the reference frame
        self._ref_xyz: npt.NDArray[np.float64] | None = None  # (N, 3) their points in the reference camera, m

    def reset(self, calibration: CameraCalibration) -> None:
        """Use this camera from now on; the next frame only becomes the reference."""
        self.calibration = calibration
        self._T_base_cam = np.asarray(calibration.T_base_camera, np.float64)
        self._T_cam_base = np.linalg.inv(self._T_base_cam)
        self._K = calibration.intrinsics.K
        self._ref_grey = self._ref_px = self._ref_xyz = None

    def step(self, frame: Frame, prior: Mat | None = None) -> VoIncrement:
        """The base motion from the reference frame to `frame` (prior: the expected (dx, dy, dyaw), e.g. the wheels'
        increment, which seeds the tracker). Then `frame` becomes the reference (none without depth)."""
        if self.calibration is None or frame.camera != self.calibration.name:
            raise ValueError(f"frame of camera {frame.camera!r}, but the VO runs on "
                             f"{None if self.calibration is None else self.calibration.name!r}: reset it first")
        grey = frame.image if frame.is_grey else cv2.cvtColor(frame.image, cv2.COLOR_RGB2GRAY)
        try:
            if self._ref_grey is None:
                return VoIncrement(False, 0, 0, math.nan, reason="no reference")
            return self._solve(grey, prior)
        finally:
            self._set_reference(grey, frame.depth_m)

    # -- internals ---------------------------------------------------------------------------------------------------
    def _set_reference(self, grey: npt.NDArray[np.uint8], depth_m: npt.NDArray[np.float32] | None) -> None:
        self._ref_grey = self._ref_px = self._ref_xyz = None
        if depth_m is None:
            return
        p = self.params
        valid = ((depth_m > p.min_depth_m) & (depth_m < p.max_depth_m)).astype(np.uint8)
        corners = cv2.goodFeaturesToTrack(grey, p.max_corners, p.corner_quality, p.corner_min_distance_px,
                                          mask=valid)
        if corners is None or len(corners) < p.min_inliers:
            return
        px = corners.reshape(-1, 2).astype(np.float32)
        u, v = px[:, 0], px[:, 1]
        z = depth_m[np.round(v).astype(int).clip(0, grey.shape[0] - 1), np.round(u).astype(int).clip(0, grey.shape[1] - 1)]
        keep = (z > p.min_depth_m) & (z < p.max_depth_m)
        px, z = px[keep], z[keep].astype(np.float64)
        if len(px) < p.min_inliers:
            return
        K = self._K
        # OpenCV puts pixel centres at integer coordinates, K (sim/conventions.py) at +0.5: shift before K^-1.
        xyz = np.column_stack([(px[:, 0] + 0.5 - K[0, 2]) * z / K[0, 0], (px[:, 1] + 0.5 - K[1, 2]) * z / K[1, 1], z])
        self._ref_grey, self._ref_px, self._ref_xyz = grey, px, xyz

    def _solve(self, grey: npt.NDArray[np.uint8], prior: Mat | None) -> VoIncrement:
        p = self.params
        assert self._ref_px is not None and self._ref_xyz is not None and self._ref_grey is not None
        # The prior as the camera's pose guess: T_cur_ref maps reference-camera points into the current camera.
        T_cur_ref = np.eye(4)
        if prior is not None:
            T_cur_ref = np.linalg.inv(self._T_cam_base @ se2_matrix(prior) @ self._T_base_cam)
        guess, _ = cv2.projectPoints(self._ref_xyz, cv2.Rodrigues(T_cur_ref[:3, :3])[0], T_cur_ref[:3, 3], self._K, None)
        guess = (guess.reshape(-1, 2) - 0.5).astype(np.float32)  # K's pixel centres (+0.5) to OpenCV's
        flags = cv2.OPTFLOW_USE_INITIAL_FLOW if prior is not None else 0
        win = (p.lk_window_px, p.lk_window_px)
        cur, status, _ = cv2.calcOpticalFlowPyrLK(self._ref_grey, grey, self._ref_px, guess.copy(), winSize=win,
                                                   maxLevel=p.lk_levels, flags=flags)
        good = status.reshape(-1).astype(bool)
        tracked = int(good.sum())
        if tracked < p.min_inliers:
            return VoIncrement(False, 0, tracked, math.nan, reason="too few tracks")
        obj, img = self._ref_xyz[good], cur.reshape(-1, 2)[good].astype(np.float64) + 0.5  # to K's pixel centres
        # RANSAC's minimal solver (SQPnP) takes no initial guess: the prior only seeds the tracker.
        ok, rvec, tvec, inl = cv2.solvePnPRansac(obj, img, self._K, None,
                                                 iterationsCount=p.ransac_iterations,
                                                 reprojectionError=p.ransac_reprojection_px, confidence=0.999,
                                                 flags=self.params.ransac_method)
        n_in = 0 if inl is None else len(inl)
        if not ok or n_in < p.min_inliers:
            return VoIncrement(False, n_in, tracked, math.nan, reason="too few inliers")
        idx = inl.reshape(-1)
        # Refine on the inliers alone (RANSAC's final fit can stop early) and take the Jacobian there.
        rvec, tvec = cv2.solvePnPRefineLM(obj[idx], img[idx], self._K, None, rvec, tvec)
        proj, jac = cv2.projectPoints(obj[idx], rvec, tvec, self._K, None)
        res = proj.reshape(-1, 2) - img[idx]
        residual_px = float(np.sqrt(np.mean(np.sum(res**2, axis=1)) / 2.0))  # per image axis
        sigma = max(residual_px, p.min_residual_px)
        J = jac[:, :6]  # d(u, v) / d(rvec, tvec)
        JtJ = J.T @ J
        if np.linalg.cond(JtJ) > 1e12:
            return VoIncrement(False, n_in, tracked, residual_px, reason="degenerate geometry")
        cov6 = sigma**2 * np.linalg.inv(JtJ)
        x6 = np.concatenate([rvec.reshape(3), tvec.reshape(3)])
        delta = self._base_delta(x6)
        # The planar increment's Jacobian in (rvec, tvec), numerically: six cheap evaluations.
        Jp = np.empty((3, 6))
        for k in range(6):
            h = 1e-6
            e = np.zeros(6)
            e[k] = h
            d = self._base_delta(x6 + e) - delta
            d[2] = math.remainder(d[2], math.tau)
            Jp[:, k] = d / h
        cov = Jp @ cov6 @ Jp.T
        return VoIncrement(True, n_in, tracked, residual_px, delta, 0.5 * (cov + cov.T))

    def _base_delta(self, x6: Mat) -> Mat:
        """(x, y, yaw) of the base's motion ref -> cur from PnP's (rvec, tvec) of T_cur_ref."""
        T_ref_cur = np.linalg.inv(_se3(x6[:3], x6[3:]))
        return planar(self._T_base_cam @ T_ref_cur @ self._T_cam_base)

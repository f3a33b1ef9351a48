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

Several VOs fed the same frames (the scorer's localisers on the cameras of several choices, scenarios/families/
camera_selection/localiser_eval.py) can share one `VoWorkShare`: a frame's corners, and an increment between the same
two frames with the same prior, are then computed once and given to each; every VO keeps its own reference.

numpy and OpenCV only: no simulator, no ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Callable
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

    def __post_init__(self) -> None:
        # Read-only: a VoWorkShare hands one increment to several localisers.
        for array in (self.delta, self.covariance):
            if array is not None:
                array.setflags(write=False)


@dataclass(frozen=True, slots=True, eq=False)
class FrameFeatures:
    """One frame as a VO reference: its grey image and, when it has depth and texture enough, its corners
    (px: (N, 2) float32, OpenCV pixel centres) and their points in that camera (xyz: (N, 3), m); else both None."""

    grey: npt.NDArray[np.uint8]
    px: npt.NDArray[np.float32] | None = None
    xyz: Mat | None = None


class VoWorkShare:
    """The per-frame work of several FrameToFrameVo (same VoParams) fed the same frames, done once.

    A frame's features depend only on the frame and its camera's calibration, and an increment only on the
    reference's features, the current frame, the calibration and the prior: VOs sharing this object take each
    other's results where all of those are the same objects (and the prior the same bytes), so each VO gives exactly
    what it gives alone. Only the latest frame of each camera is kept; the entries hold the objects they are keyed
    by, so an identity cannot be reused while its entry lives."""

    def __init__(self, params: VoParams = VoParams()) -> None:
        self.params = params
        self._features: dict[str, tuple[Frame, CameraCalibration, FrameFeatures]] = {}
        # camera -> (current frame, {(id(reference), prior bytes): (reference, calibration, increment)})
        self._increments: dict[str, tuple[Frame, dict[tuple[int, bytes | None],
                                                      tuple[FrameFeatures, CameraCalibration, VoIncrement]]]] = {}

    def features(self, frame: Frame, calibration: CameraCalibration,
                 compute: Callable[[], FrameFeatures]) -> FrameFeatures:
        entry = self._features.get(frame.camera)
        if entry is not None and entry[0] is frame and entry[1] is calibration:
            return entry[2]
        features = compute()
        self._features[frame.camera] = (frame, calibration, features)
        return features

    def increment(self, reference: FrameFeatures, frame: Frame, calibration: CameraCalibration, prior: Mat | None,
                  compute: Callable[[], VoIncrement]) -> VoIncrement:
        entry = self._increments.get(frame.camera)
        if entry is None or entry[0] is not frame:
            entry = (frame, {})
            self._increments[frame.camera] = entry
        key = (id(reference), None if prior is None else np.asarray(prior, np.float64).tobytes())
        hit = entry[1].get(key)
        if hit is not None and hit[0] is reference and hit[1] is calibration:
            return hit[2]
        increment = compute()
        entry[1][key] = (reference, calibration, increment)
        return increment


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
    the base motion since the previous frame and keeps the frame as the next reference when it has depth.
    share: a VoWorkShare with the same params, to reuse the work of other VOs fed the same frames."""

    def __init__(self, params: VoParams = VoParams(), share: VoWorkShare | None = None) -> None:
        if share is not None and share.params != params:
            raise ValueError("a VoWorkShare serves VOs with its own params only")
        self.params = params
        self.calibration: CameraCalibration | None = None
        self._share = share
        self._ref: FrameFeatures | None = None  # the reference frame, with corners

    def reset(self, calibration: CameraCalibration) -> None:
        """Use this camera from now on; the next frame only becomes the reference."""
        self.calibration = calibration
        self._T_base_cam = np.asarray(calibration.T_base_camera, np.float64)
        self._T_cam_base = np.linalg.inv(self._T_base_cam)
        self._K = calibration.intrinsics.K
        self._ref = None

    def step(self, frame: Frame, prior: Mat | None = None) -> VoIncrement:
        """The base motion from the reference frame to `frame` (prior: the expected (dx, dy, dyaw), e.g. the wheels'
        increment, which seeds the tracker). Then `frame` becomes the reference (none without depth)."""
        calibration = self.calibration
        if calibration is None or frame.camera != calibration.name:
            raise ValueError(f"frame of camera {frame.camera!r}, but the VO runs on "
                             f"{None if calibration is None else calibration.name!r}: reset it first")
        share = self._share
        current = (self._features(frame) if share is None
                   else share.features(frame, calibration, lambda: self._features(frame)))
        reference, self._ref = self._ref, (current if current.px is not None else None)
        if reference is None:
            return VoIncrement(False, 0, 0, math.nan, reason="no reference")
        if share is None:
            return self._solve(reference, current.grey, prior)
        return share.increment(reference, frame, calibration, prior,
                               lambda: self._solve(reference, current.grey, prior))

    # -- internals ---------------------------------------------------------------------------------------------------
    def _features(self, frame: Frame) -> FrameFeatures:
        grey = frame.image if frame.is_grey else cv2.cvtColor(frame.image, cv2.COLOR_RGB2GRAY)
        grey.setflags(write=False)  # a VoWorkShare hands it to several VOs (a grey frame's image already is)
        depth_m = frame.depth_m
        if depth_m is None:
            return FrameFeatures(grey)
        p = self.params
        valid = ((depth_m > p.min_depth_m) & (depth_m < p.max_depth_m)).astype(np.uint8)
        corners = cv2.goodFeaturesToTrack(grey, p.max_corners, p.corner_quality, p.corner_min_distance_px,
                                          mask=valid)
        if corners is None or len(corners) < p.min_inliers:
            return FrameFeatures(grey)
        px = corners.reshape(-1, 2).astype(np.float32)
        u, v = px[:, 0], px[:, 1]
        z = depth_m[np.round(v).astype(int).clip(0, grey.shape[0] - 1), np.round(u).astype(int).clip(0, grey.shape[1] - 1)]
        keep = (z > p.min_depth_m) & (z < p.max_depth_m)
        px, z = px[keep], z[keep].astype(np.float64)
        if len(px) < p.min_inliers:
            return FrameFeatures(grey)
        K = self._K
        # OpenCV puts pixel centres at integer coordinates, K (sim/conventions.py) at +0.5: shift before K^-1.
        xyz = np.column_stack([(px[:, 0] + 0.5 - K[0, 2]) * z / K[0, 0], (px[:, 1] + 0.5 - K[1, 2]) * z / K[1, 1], z])
        px.setflags(write=False)
        xyz.setflags(write=False)
        return FrameFeatures(grey, px, xyz)

    def _solve(self, reference: FrameFeatures, grey: npt.NDArray[np.uint8], prior: Mat | None) -> VoIncrement:
        p = self.params
        ref_px, ref_xyz = reference.px, reference.xyz
        assert ref_px is not None and ref_xyz is not None
        # The prior as the camera's pose guess: T_cur_ref maps reference-camera points into the current camera.
        T_cur_ref = np.eye(4)
        if prior is not None:
            T_cur_ref = np.linalg.inv(self._T_cam_base @ se2_matrix(prior) @ self._T_base_cam)
        guess, _ = cv2.projectPoints(ref_xyz, cv2.Rodrigues(T_cur_ref[:3, :3])[0], T_cur_ref[:3, 3], self._K, None)
        guess = (guess.reshape(-1, 2) - 0.5).astype(np.float32)  # K's pixel centres (+0.5) to OpenCV's
        flags = cv2.OPTFLOW_USE_INITIAL_FLOW if prior is not None else 0
        win = (p.lk_window_px, p.lk_window_px)
        cur, status, _ = cv2.calcOpticalFlowPyrLK(reference.grey, grey, ref_px, guess.copy(), winSize=win,
                                                   maxLevel=p.lk_levels, flags=flags)
        good = status.reshape(-1).astype(bool)
        tracked = int(good.sum())
        if tracked < p.min_inliers:
            return VoIncrement(False, 0, tracked, math.nan, reason="too few tracks")
        obj, img = ref_xyz[good], cur.reshape(-1, 2)[good].astype(np.float64) + 0.5  # to K's pixel centres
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

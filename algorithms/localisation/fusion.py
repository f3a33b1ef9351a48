"""Wheel odometry fused with the visual odometry of whichever camera is the main one now.

Between two frames of the camera in use, the wheels' increment (the firmware's odometry poses, at about 50 Hz) is
the prior and the VO's increment (visual_odometry.py, at the camera's rate) the measurement. Both are planar motions
(dx, dy, dyaw) of the base in the earlier frame's base frame, each with a covariance:

- wheels: sigma grows with the distance driven and the angle turned since the last frame
  (VoParams.wheel_sigma_*: per metre and per radian, plus a floor for the tick quantisation); the scale and slip
  errors of sim/odometry.py are of this kind: an error proportional to the motion.
- VO: the PnP fit's Gauss-Newton covariance (residual sigma^2 times (J^T J)^-1 over the inliers).

They are combined by inverse-covariance weighting, P = (P_w^-1 + P_v^-1)^-1 and x = P (P_w^-1 x_w + P_v^-1 x_v),
after a chi-square gate on the innovation x_v - x_w with S = P_w + P_v (3 degrees of freedom): a VO increment
that the wheels rule out (a crowd moving with the robot looks static to the camera) is dropped. When the VO fails
(no reference frame, no depth, too few tracks or inliers) or is gated, the wheel increment alone moves the pose.

The wheels' pose at a frame is carried from the last reading to the frame's stamp (wheel_pose_at): without that the
40 or 60 ms of readings before an 18 Hz frame differ from the VO's 55.6 ms by 5 mm at 0.3 m/s, and on
camera_switch/dynamic_forward the gate dropped 25 % of the back camera's good increments.

A frame of another camera than the last one is a switch: the VO starts again on that camera (the frame becomes its
reference) and the pose carries on; the switch's own interval moves by the wheels alone.

numpy, scipy and OpenCV only: no simulator, no ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.special import gammaincinv

from rigbench.algorithms.localisation.visual_odometry import FrameToFrameVo, Mat, VoParams, VoWorkShare, planar
from rigbench.algorithms.types import CameraCalibration, Frame, OdometryReading, Pose2D


@dataclass(frozen=True, slots=True)
class LocaliserEstimate:
    """The fused pose of the base in the odometry frame after one frame.

    status: "fused" (VO and wheels combined), or why the wheels alone moved the pose: "switched" (the VO started on a
    new camera), "no reference" (the previous frame had no depth or texture), "too few tracks", "too few inliers",
    "degenerate geometry", "gated" (the VO disagreed with the wheels beyond the chi-square gate), "no odometry" (no
    wheel reading yet: the pose did not move). mahalanobis2: the innovation's squared Mahalanobis distance (NaN
    without a VO increment).
    """

    stamp_s: float
    pose: Pose2D
    camera: str
    vo_used: bool
    inliers: int
    status: str
    mahalanobis2: float = math.nan


def _compose(pose: Pose2D, delta: Mat) -> Pose2D:
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    return Pose2D(float(pose.x_m + c * delta[0] - s * delta[1]), float(pose.y_m + s * delta[0] + c * delta[1]),
                  math.remainder(float(pose.theta_rad + delta[2]), math.tau))


def _between(a: Pose2D, b: Pose2D) -> Mat:
    """(dx, dy, dyaw) of b in a's frame."""
    return planar(np.linalg.inv(a.as_matrix()) @ b.as_matrix())


class FusedLocaliser:
    """Wheels + the main camera's VO. `reset(initial_pose)` first; then, in stamp order, `step_odometry` for every
    wheel reading and `step_frame` for every frame of the camera in use (another camera's frame = a switch)."""

    def __init__(self, calibrations: Mapping[str, CameraCalibration], params: VoParams = VoParams(),
                 share: VoWorkShare | None = None) -> None:
        """share: a VoWorkShare for localisers fed the same frames (visual_odometry.py), else None."""
        self.calibrations = dict(calibrations)
        self.params = params
        # The chi-square quantile (3 dof) as scipy.stats.chi2.ppf computes it, 2 P^-1(3/2, p) with P the regularised
        # lower incomplete gamma function, without importing scipy.stats (half a second).
        self._gate_m2 = float(2.0 * gammaincinv(1.5, params.gate_probability))
        self._vo = FrameToFrameVo(params, share)
        self.reset(Pose2D(0.0, 0.0, 0.0))

    def reset(self, initial_pose: Pose2D) -> None:
        """Start at this pose (the odometry frame's origin); no camera is in use until the next frame."""
        self._pose = initial_pose
        self._camera: str | None = None
        self._odom_ref: Pose2D | None = None  # the wheels' pose at the last frame's stamp
        self._odom: list[tuple[float, Pose2D]] = []  # the last two wheel readings: (stamp_s, pose)

    @property
    def camera(self) -> str | None:
        return self._camera

    @property
    def pose(self) -> Pose2D:
        """The best estimate at the last wheel reading: the last fused pose moved by the wheels since that frame."""
        if self._odom_ref is None or not self._odom:
            return self._pose
        return _compose(self._pose, _between(self._odom_ref, self._odom[-1][1]))

    def step_odometry(self, reading: OdometryReading) -> None:
        if self._odom_ref is None:
            self._odom_ref = reading.pose  # the first reading is where the pose was reset: motion counts from here
        self._odom = [*self._odom[-1:], (reading.stamp_s, reading.pose)]

    def wheel_pose_at(self, stamp_s: float) -> Pose2D | None:
        """The wheels' pose at a frame's stamp, carried on from the last reading at the last reading's velocity.

        Readings (50 Hz) and frames (18 Hz) do not share stamps: the readings before a frame span 40 or 60 ms of its
        55.6 ms, 5 mm apart at 0.3 m/s, which the gate would take for a VO error. At most one reading interval is
        extrapolated."""
        if not self._odom:
            return None
        t_last, last = self._odom[-1]
        if len(self._odom) < 2 or stamp_s <= t_last:
            return last
        t_prev, prev = self._odom[0]
        if t_last <= t_prev:
            return last
        frac = min((stamp_s - t_last) / (t_last - t_prev), 1.0)
        return _compose(last, frac * _between(prev, last))

    def switch_camera(self, name: str) -> None:
        """Run the VO on this camera from the next frame on (its first frame becomes the reference)."""
        if name not in self.calibrations:
            raise KeyError(f"no calibration for camera {name!r}; known: {sorted(self.calibrations)}")
        self._camera = name
        self._vo.reset(self.calibrations[name])

    def wheel_covariance(self, increment: Mat) -> Mat:
        """Covariance of a wheel increment (dx, dy, dyaw): sigmas grow with its length and its turn
        (VoParams.wheel_sigma_*), plus floors."""
        p = self.params
        dist_m, turn_rad = math.hypot(increment[0], increment[1]), abs(increment[2])
        s_xy = p.wheel_sigma_m_per_m * dist_m + p.wheel_sigma_floor_m
        s_th = p.wheel_sigma_rad_per_m * dist_m + p.wheel_sigma_rad_per_rad * turn_rad + p.wheel_sigma_floor_rad
        return np.diag([s_xy**2, s_xy**2, s_th**2])

    def step_frame(self, frame: Frame) -> LocaliserEstimate:
        switched = frame.camera != self._camera
        if switched:
            self.switch_camera(frame.camera)
        odom_now = self.wheel_pose_at(frame.stamp_s)
        if odom_now is None:
            self._vo.step(frame)  # keeps the frame as the reference
            return LocaliserEstimate(frame.stamp_s, self._pose, frame.camera, False, 0, "no odometry")
        if self._odom_ref is None:
            self._odom_ref = odom_now
        x_w = _between(self._odom_ref, odom_now)
        P_w = self.wheel_covariance(x_w)
        inc = self._vo.step(frame, prior=x_w)
        delta, used, m2 = x_w, False, math.nan
        status = "switched" if switched else inc.reason
        if inc.ok and inc.delta is not None and inc.covariance is not None:
            innovation = inc.delta - x_w
            innovation[2] = math.remainder(innovation[2], math.tau)
            P_v = inc.covariance
            m2 = float(innovation @ np.linalg.solve(P_w + P_v, innovation))
            if m2 <= self._gate_m2:
                info_w, info_v = np.linalg.inv(P_w), np.linalg.inv(P_v)
                P = np.linalg.inv(info_w + info_v)
                # Weighted in the innovation (x_w + P info_v (x_v - x_w)): the same as P (info_w x_w + info_v x_v),
                # with the yaw difference taken wrapped.
                delta = x_w + P @ info_v @ innovation
                used, status = True, "fused"
            else:
                status = "gated"
        self._pose = _compose(self._pose, delta)
        self._odom_ref = odom_now
        return LocaliserEstimate(frame.stamp_s, self._pose, frame.camera, used, inc.inliers, status, m2)


__all__ = ["FusedLocaliser", "LocaliserEstimate"]

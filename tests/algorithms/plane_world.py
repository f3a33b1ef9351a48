"""A synthetic world for the localiser's tests: each camera faces its own textured plane, rendered exactly by the
plane's homography H = K (R + t n^T / d) K^-1 (for X_k = R X_0 + t and the plane n.X_0 = d), pixel centres at +0.5 as
the simulator's (sim/conventions.py). Shared by tests/algorithms/test_visual_odometry.py and
tests/scenarios/families/camera_selection/test_localiser_eval.py. No simulator."""

from __future__ import annotations

import cv2
import numpy as np

from rigbench.algorithms.types import (CameraCalibration, CameraIntrinsics, EncoderReading, Frame, OdometryReading,
                                       Pose2D)

INTR = CameraIntrinsics(320, 240, 247.0, 247.0, 160.0, 120.0)
# The rig's front and back cameras (sim/rig.py): optical axis along +x and -x of the base, image x to the right.
T_BASE_FRONT = np.array([[0.0, 0.0, 1.0, 0.11], [-1.0, 0.0, 0.0, 0.075], [0.0, -1.0, 0.0, 0.41], [0, 0, 0, 1]])
T_BASE_BACK = np.array([[0.0, 0.0, -1.0, -0.11], [1.0, 0.0, 0.0, -0.075], [0.0, -1.0, 0.0, 0.41], [0, 0, 0, 1]])
CAL = {"front/left": CameraCalibration("front/left", INTR, T_BASE_FRONT, 18.0),
       "back/left": CameraCalibration("back/left", INTR, T_BASE_BACK, 18.0)}
PLANE_DEPTH_M = 2.0
# Tracking is good to about 0.1 px on this texture; at 2 m and f = 247 px that is 0.8 mm sideways, and the fit over
# ~150 corners averages it down: 2 mm and 2 mrad per frame are several sigma of a working VO, far below a failed one
# (a 20 mm step read as no motion, or a wrong sign).
TOL_M, TOL_RAD = 2e-3, 2e-3


def texture(seed: int = 0, size: int = 1200) -> np.ndarray:
    """Blobs of random grey at several scales: corners everywhere, no repetition for LK to confuse."""
    rng = np.random.default_rng(seed)
    img = np.zeros((size, size), np.float32)
    for cell, weight in ((4, 0.5), (12, 1.0), (40, 0.7)):
        small = rng.random((size // cell + 1, size // cell + 1)).astype(np.float32)
        img += weight * cv2.resize(small, (size, size), interpolation=cv2.INTER_NEAREST)[:size, :size]
    img = cv2.GaussianBlur(img, (0, 0), 1.0)
    return cv2.normalize(img, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


class PlaneWorld:
    """Each camera faces its own textured plane, fronto-parallel at PLANE_DEPTH_M to the camera at the start pose.
    `frame(camera, base_pose, ...)` renders what the camera sees with the base at that pose (relative to start)."""

    def __init__(self, cameras=("front/left", "back/left")) -> None:
        self.textures = {c: texture(seed=i) for i, c in enumerate(cameras)}
        # K of the OpenCV pixel index (centres at integers), for warpPerspective: the simulator's K shifted by -0.5
        self.K_index = INTR.K - np.array([[0.0, 0.0, 0.5], [0.0, 0.0, 0.5], [0.0, 0.0, 0.0]])

    def frame(self, camera: str, pose: Pose2D, *, index: int = 0, stamp_s: float = 0.0, depth: bool = True,
              flat: bool = False) -> Frame:
        Tbc = CAL[camera].T_base_camera
        T_cam0_camk = np.linalg.inv(Tbc) @ pose.as_matrix() @ Tbc  # start pose = identity
        T_camk_cam0 = np.linalg.inv(T_cam0_camk)
        R, t = T_camk_cam0[:3, :3], T_camk_cam0[:3, 3]
        n = np.array([0.0, 0.0, 1.0])
        H = self.K_index @ (R + np.outer(t, n) / PLANE_DEPTH_M) @ np.linalg.inv(self.K_index)  # cam0 px -> camk px
        tex = self.textures[camera]
        off = np.array([[1.0, 0, -(tex.shape[1] - INTR.width_px) / 2], [0, 1.0, -(tex.shape[0] - INTR.height_px) / 2],
                        [0, 0, 1.0]])  # texture pixel -> cam0 pixel: the texture's centre is the start view
        img = cv2.warpPerspective(tex, H @ off, (INTR.width_px, INTR.height_px), flags=cv2.INTER_LINEAR)
        if flat:
            img = np.full_like(img, 128)
        depth_m = None
        if depth:
            # The plane n.X0 = d in camk: (R n).Xk = d + (R n).t, with X0 = R^T (Xk - t); z = d_k / (n_k . ray).
            n_k = R @ n
            d_k = PLANE_DEPTH_M + n_k @ t
            u, v = np.meshgrid(np.arange(INTR.width_px), np.arange(INTR.height_px))
            rays = np.stack([(u + 0.5 - INTR.cx_px) / INTR.fx_px, (v + 0.5 - INTR.cy_px) / INTR.fy_px,
                             np.ones_like(u, float)], -1)
            depth_m = (d_k / (rays @ n_k)).astype(np.float32)
        return Frame(index, stamp_s, camera, INTR, img, depth_m)


def odometry(pose: Pose2D, stamp_s: float) -> OdometryReading:
    return OdometryReading(stamp_s, pose, EncoderReading(stamp_s, 0, 0))

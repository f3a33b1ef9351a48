"""Camera and frame conventions: the one place where MuJoCo/OpenGL meets OpenCV.

MuJoCo cameras look down their -z axis with +y up (OpenGL). Algorithms work in the OpenCV camera frame
(x right, y down, z forward). MuJoCo's `fovy` is the vertical field of view in degrees and pixels are square.
Every conversion lives here and is pinned by tests/sim/test_conventions.py.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import CameraIntrinsics

# T_glcam_cvcam: maps points in OpenCV camera coordinates to MuJoCo/OpenGL camera coordinates.
T_GLCAM_CVCAM = np.diag([1.0, -1.0, -1.0, 1.0])
T_GLCAM_CVCAM.setflags(write=False)


def T_world_cvcamera(cam_xpos: npt.ArrayLike, cam_xmat: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """World pose of a MuJoCo camera expressed in the OpenCV camera frame. Returns (4, 4)."""
    T_world_glcam = np.eye(4)
    T_world_glcam[:3, :3] = np.asarray(cam_xmat, dtype=np.float64).reshape(3, 3)
    T_world_glcam[:3, 3] = np.asarray(cam_xpos, dtype=np.float64)
    return T_world_glcam @ T_GLCAM_CVCAM


def fovy_deg_from_focal(f_px: float, height_px: int) -> float:
    """MuJoCo `fovy` (vertical, degrees) for a focal length in pixels."""
    return math.degrees(2.0 * math.atan(0.5 * height_px / f_px))


def focal_from_fovy(fovy_deg: float, height_px: int) -> float:
    return 0.5 * height_px / math.tan(math.radians(fovy_deg) / 2.0)


def vfov_from_hfov_deg(hfov_deg: float, width_px: int, height_px: int) -> float:
    """Vertical field of view for a horizontal one, square pixels."""
    return math.degrees(2.0 * math.atan(math.tan(math.radians(hfov_deg) / 2.0) * height_px / width_px))


def intrinsics_from_fovy(fovy_deg: float, *, width_px: int, height_px: int) -> CameraIntrinsics:
    """OpenCV intrinsics of a MuJoCo camera.

    The principal point is (W/2, H/2) in the convention where pixel (u, v) covers [u, u+1) x [v, v+1),
    so the centre of pixel (0, 0) is at (0.5, 0.5). MuJoCo's projection is symmetric about the image centre.
    """
    f_px = focal_from_fovy(fovy_deg, height_px)
    return CameraIntrinsics(width_px, height_px, f_px, f_px, width_px / 2.0, height_px / 2.0)


def project_point(
    intrinsics: CameraIntrinsics, T_world_camera: npt.NDArray[np.float64], p_world: npt.ArrayLike
) -> tuple[npt.NDArray[np.float64], float]:
    """Pixel coordinates (u, v) of a world point (continuous; pixel centres at +0.5) and its z-depth."""
    T_camera_world = np.linalg.inv(T_world_camera)
    p_c = T_camera_world[:3, :3] @ np.asarray(p_world, dtype=np.float64) + T_camera_world[:3, 3]
    uv = intrinsics.K[:2, :2] @ (p_c[:2] / p_c[2]) + intrinsics.K[:2, 2]
    return uv, float(p_c[2])


def quat_wxyz_to_yaw(quat_wxyz: npt.ArrayLike) -> float:
    """Heading (rotation about world z) of a body whose z axis is vertical."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=np.float64)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def yaw_to_quat_wxyz(yaw_rad: float) -> npt.NDArray[np.float64]:
    return np.array([math.cos(yaw_rad / 2.0), 0.0, 0.0, math.sin(yaw_rad / 2.0)])


def wrap_angle(angle_rad: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi

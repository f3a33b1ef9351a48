"""Camera specifications: intrinsics, rate and mount pose for every camera the simulator renders.

One spec type covers the Guidance grey cameras, the RGB-D sensor, the floor camera, the PTZ camera and fixed
world cameras, so the renderer and the sensor scheduler treat them alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rigbench.algorithms.types import CameraIntrinsics
from rigbench.sim.conventions import intrinsics_from_fovy, vfov_from_hfov_deg

CameraKind = Literal["grey", "rgb"]


@dataclass(frozen=True, slots=True)
class CameraSpec:
    """A camera to add to the world.

    `mount` is a site name of the robot ("rgbd_mount", "floor_cam_mount", ...), "world" for a fixed camera added
    to the scene, or "scene" for a camera the scene file already defines under this name (its pose is the file's).
    The pose is relative to the mount: `pos_m` and the camera's look direction as yaw (about mount z, 0 = mount +x)
    and pitch (positive looks up), with the image's up direction kept vertical (no roll).
    """

    name: str
    width_px: int
    height_px: int
    fovy_deg: float
    rate_hz: float
    kind: CameraKind = "grey"
    depth: bool = False
    mount: str = "world"
    pos_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    yaw_deg: float = 0.0
    pitch_deg: float = 0.0
    # A pan/tilt/zoom head (robots/ptz_vcc50i.xml) carries the camera; pan and tilt are position actuators.
    ptz: bool = False

    @property
    def intrinsics(self) -> CameraIntrinsics:
        return intrinsics_from_fovy(self.fovy_deg, width_px=self.width_px, height_px=self.height_px)

    def xyaxes(self) -> tuple[float, ...]:
        """MJCF `xyaxes` of the camera: image right and image up in the mount frame."""
        return look_xyaxes(self.yaw_deg, self.pitch_deg)


def look_xyaxes(yaw_deg: float, pitch_deg: float) -> tuple[float, ...]:
    """MuJoCo camera axes (x = image right, y = image up; the camera looks down -z) for a look direction."""
    yaw, pitch = math.radians(yaw_deg), math.radians(pitch_deg)
    look = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), math.sin(pitch)])
    if abs(look[2]) > 0.999:  # straight down or up: keep image up along mount +x (forward)
        right = np.array([0.0, -1.0, 0.0]) if look[2] < 0 else np.array([0.0, 1.0, 0.0])
    else:
        right = np.cross(look, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
    up = np.cross(right, look)
    return tuple(float(v) for v in np.concatenate([right, up]).round(12))


def camera_from_hfov(name: str, *, width_px: int, height_px: int, hfov_deg: float, **kwargs) -> CameraSpec:
    return CameraSpec(name, width_px, height_px, vfov_from_hfov_deg(hfov_deg, width_px, height_px), **kwargs)


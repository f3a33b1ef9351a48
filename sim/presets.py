"""Device presets for the cameras a scenario can add by name (datasheet numbers, cited per preset)."""

from __future__ import annotations

from rigbench.sim.cameras import CameraSpec, camera_from_hfov

# Nominal mount height of the floor camera's view geometry is the robot's; the pitch sets the covered floor band.
# Near preset (paper 004): floor 0.2 - 1.1 m ahead; far preset: 0.6 - 4.5 m.
FLOOR_CAMERA_PITCH_DEG = {"near": -55.0, "far": -22.0}


XTION_MODES_PX = ((640, 480), (320, 240))  # the device's depth modes (VGA at 30 fps, QVGA at 30 or 60 fps)


def xtion(name: str = "rgbd", *, rate_hz: float = 30.0, pitch_deg: float = -15.0, yaw_deg: float = 0.0,
          width_px: int = 640, height_px: int = 480) -> CameraSpec:
    """Asus Xtion Pro Live: RGB + depth 640 x 480 or 320 x 240, 58 x 45 deg (so fovy is the datasheet's 45 deg).

    A lower `rate_hz` than the device's 30 fps stands for a node that processes every n-th frame."""
    if (width_px, height_px) not in XTION_MODES_PX:
        raise ValueError(f"the Xtion renders {' or '.join(f'{w} x {h}' for w, h in XTION_MODES_PX)}, "
                         f"not {width_px} x {height_px}")
    return CameraSpec(name, width_px, height_px, 45.0, rate_hz, kind="rgb", depth=True, mount="rgbd_mount",
                      yaw_deg=yaw_deg, pitch_deg=pitch_deg)


def floor_camera(name: str = "floor", *, preset: str = "near", rate_hz: float = 20.0) -> CameraSpec:
    """Colour camera of about 80 deg HFOV looking down at the floor ahead (paper 004)."""
    return camera_from_hfov(name, width_px=320, height_px=240, hfov_deg=80.0, rate_hz=rate_hz, kind="rgb",
                            mount="floor_cam_mount", pitch_deg=FLOOR_CAMERA_PITCH_DEG[preset])


def ptz_vcc50i(name: str = "ptz", *, hfov_deg: float = 45.0, rate_hz: float = 30.0) -> CameraSpec:
    """Canon VC-C50i class PTZ head, wide end of the zoom (45 deg HFOV) by default."""
    return camera_from_hfov(name, width_px=320, height_px=240, hfov_deg=hfov_deg, rate_hz=rate_hz, kind="rgb",
                            mount="ptz_mount", ptz=True)

"""The cross-calibration of the wide camera and the PTZ head (paper 002 section 6.1), done as an installer would.

How: the PTZ head is pointed at each ground marker the wide camera's homography knows, from the side-by-side prior
(section 6: the head beside camera #1, looking its way; algorithms/tracking/dual_camera.py); in its zoomed view the
marker's checker centre is found (algorithms/tracking/markers.py strongest_saddle) and the head is nudged until that
centre sits in the middle of the image; the head's pan and tilt readings at each centred marker then give its pose
(cross_calibrate, least squares). The method sees the PTZ images, the readings and the surveyed marker positions only.
The head is moved by setting its joints in a world of its own (an installer moving the head by hand, no servo lag).
Cached per scene file, camera entries and source.

Decisions:
- The prior is the head mounted like camera #1 (on the same kind of bracket, pitched with it): its pivot at camera
  #1's centre, its forward axis camera #1's optical axis, its up axis camera #1's image up. A level prior
  (dual_camera.side_by_side_prior) would aim a pitched head tens of degrees off.
- Zoom `ZOOM_HFOV_DEG` (12 deg): a 0.6 m marker at 10 - 25 m fills 1.4 - 3.4 deg, a tenth to a quarter of the image,
  and the prior's error (the head 0.4 m beside camera #1: 1 - 2.5 deg at those ranges) keeps the marker in view.
- Centring: up to `MAX_NUDGES` steps of the small-angle correction (pan by the horizontal offset over f / cos tilt,
  tilt by the vertical offset over f) until the centre is within `CENTRED_PX`.
"""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np

from rigbench.algorithms.tracking.dual_camera import (CrossCalibration, cross_calibrate, pan_tilt_from_point_head,
                                                      wide_pose_from_homography)
from rigbench.algorithms.tracking.ground import GroundHomography
from rigbench.algorithms.tracking.markers import strongest_saddle
from rigbench.algorithms.types import CameraIntrinsics
from rigbench.scenarios.cameras import camera_spec
from rigbench.scenarios.families.common.cache import cache_dir, cached_arrays, source_hash
from rigbench.scenarios.spec import CameraEntry

ZOOM_HFOV_DEG = 12.0
MAX_NUDGES = 6
CENTRED_PX = 0.3
SOURCE_MODULES = ("rigbench.sim.render", "rigbench.sim.sensors", "rigbench.algorithms.tracking.markers",
                  "rigbench.scenarios.families.surveillance.ptz_calibration")


class PtzCalibrationError(RuntimeError):
    """Too few markers could be centred to fit the head's pose."""


def _key(scene_sha256: str, wide: CameraEntry, ptz: CameraEntry, H: np.ndarray) -> str:
    text = json.dumps({"scene": scene_sha256, "wide": wide.model_dump(mode="json"), "ptz": ptz.model_dump(mode="json"),
                       "H": np.round(H, 9).tolist(), "source": source_hash(SOURCE_MODULES)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def mounted_like_wide(T_wide_ground: np.ndarray) -> np.ndarray:
    """T_head_ground of a head on camera #1's bracket (see Decisions): x forward = the optical axis, y left = -image
    right, z up = -image down."""
    R_ground_wide = T_wide_ground[:3, :3].T
    T_ground_head = np.eye(4)
    T_ground_head[:3, :3] = np.column_stack([R_ground_wide[:, 2], -R_ground_wide[:, 0], -R_ground_wide[:, 1]])
    T_ground_head[:3, 3] = -R_ground_wide @ T_wide_ground[:3, 3]
    return np.linalg.inv(T_ground_head)


def point_at_markers(scene: str, wide: CameraEntry, ptz: CameraEntry, wide_intrinsics: CameraIntrinsics,
                     ground: GroundHomography, markers_ground_m: np.ndarray) -> dict[str, np.ndarray]:
    """The head's (pan, tilt) readings centred on each marker it could centre, and those markers."""
    import mujoco

    from rigbench.sim.ptz import ptz_set_zoom
    from rigbench.sim.sensors import SensorConfig, SensorSuite
    from rigbench.sim.world import World, WorldConfig

    ptz_cam = camera_spec(ptz)
    world = World.build(WorldConfig(scene=scene, robot=None, rig=None, cameras=(camera_spec(wide), ptz_cam)))
    suite = SensorSuite(world, SensorConfig(), scenario="surveillance/ptz_calibration", seed=0)
    model, data = world.model, world.data
    pan_q = model.joint(f"{ptz.name}/pan").qposadr[0]
    tilt_q = model.joint(f"{ptz.name}/tilt").qposadr[0]
    w, h = ptz_cam.width_px, ptz_cam.height_px
    ptz_set_zoom(model, world.camera_id(ptz.name), ZOOM_HFOV_DEG, w, h)
    f_px = 0.5 * w / math.tan(math.radians(0.5 * ZOOM_HFOV_DEG))
    prior = mounted_like_wide(wide_pose_from_homography(ground.H_ground_image, wide_intrinsics))
    step = [0]

    def view(pan: float, tilt: float) -> np.ndarray:
        data.qpos[pan_q], data.qpos[tilt_q] = pan, tilt
        mujoco.mj_forward(model, data)
        while ptz.name not in suite.due_cameras(step[0]):
            step[0] += 1
        obs, _ = suite.capture(step[0])
        step[0] += 1
        return obs.frames[ptz.name].image

    kept, pans, tilts = [], [], []
    try:
        for i, (x, y) in enumerate(markers_ground_m):
            pan, tilt = pan_tilt_from_point_head((prior @ np.array([x, y, 0.0, 1.0]))[:3])
            for _ in range(MAX_NUDGES):
                found = strongest_saddle(view(pan, tilt), (0.5 * w, 0.5 * h), 0.45 * min(w, h), 4)
                if found is None:
                    break
                du, dv = found[0] - 0.5 * w, found[1] - 0.5 * h
                if math.hypot(du, dv) <= CENTRED_PX:
                    kept.append(i)
                    pans.append(pan)
                    tilts.append(tilt)
                    break
                pan -= math.atan2(du, f_px) / max(math.cos(tilt), 0.2)
                tilt -= math.atan2(dv, f_px)
    finally:
        suite.close()
    return {"kept": np.array(kept, np.int64), "pan_rad": np.array(pans), "tilt_rad": np.array(tilts)}


def cross_calibration(scene: str, scene_sha256: str, wide: CameraEntry, ptz: CameraEntry,
                      wide_intrinsics: CameraIntrinsics, ground: GroundHomography,
                      markers_ground_m: np.ndarray) -> CrossCalibration:
    """The head's pose in the ground frame from the (cached) centred readings."""
    path = cache_dir() / "surveillance" / f"ptz-{_key(scene_sha256, wide, ptz, ground.H_ground_image)}.npz"
    readings = cached_arrays(path, lambda: point_at_markers(scene, wide, ptz, wide_intrinsics, ground, markers_ground_m))
    kept = readings["kept"]
    if len(kept) < 4:
        raise PtzCalibrationError(f"PTZ camera {ptz.name!r}: {len(kept)} of {len(markers_ground_m)} markers could be "
                                  "centred; at least 4 are needed")
    markers = np.column_stack([markers_ground_m[kept], np.zeros(len(kept))])
    prior = mounted_like_wide(wide_pose_from_homography(ground.H_ground_image, wide_intrinsics))
    return cross_calibrate(markers, readings["pan_rad"], readings["tilt_rad"], T_head_ground_initial=prior)

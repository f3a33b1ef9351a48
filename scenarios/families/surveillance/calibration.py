"""Each fixed camera's image-to-ground homography (paper 002 section 3.2.1), from the scene's ground markers.

How: the camera's view of the empty scene (no people) is rendered once with the scenario's own camera. The installer's
estimate of the camera's pose (the mounting's position and angles, off by `INSTALL_SIGMA_*`, seeded) predicts where
each surveyed marker should appear; the method (algorithms/tracking/markers.py) finds each checker's centre near its
prediction in the pixels, and fits the homography (algorithms/tracking/ground.py). The method sees the image, the
markers' surveyed ground positions and the rough prediction only, never the simulator's camera model. Cached per
scene file, camera entry and source like the SLAM floor calibration (scenarios/families/slam/calibration.py).

Decisions:
- Survey: the markers' positions are read from the scene (geoms `<prefix><k>`), as a surveyor's list would give them
  (scenes/README.md lists them).
- The installer's error: 0.2 m in position and 1 deg in each angle (a bracket placed from drawings and a spirit
  level): a few pixels to a dozen at 720 x 480, within the search window of a 0.6 m marker. The prediction only says
  which saddle is which marker; the fit uses the pixels found.
- Markers the camera does not see whole, or that the search refuses, are left out; fewer than four is an error that
  names them.
"""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np

from rigbench.algorithms.tracking.ground import GroundHomography, calibrate_ground_homography
from rigbench.algorithms.tracking.markers import locate_markers
from rigbench.scenarios.cameras import camera_spec
from rigbench.scenarios.families.common.cache import cache_dir, cached_arrays, source_hash
from rigbench.scenarios.spec import CameraEntry

CALIBRATION_SEED = 0
INSTALL_SIGMA_M = 0.2
INSTALL_SIGMA_DEG = 1.0
SOURCE_MODULES = ("rigbench.sim.render", "rigbench.sim.sensors", "rigbench.scenarios.families.surveillance.calibration")


class CalibrationError(RuntimeError):
    """The markers do not give a homography for this camera (too few found)."""


def _key(scene_sha256: str, entry: CameraEntry, prefix: str) -> str:
    text = json.dumps({"scene": scene_sha256, "camera": entry.model_dump(mode="json"), "prefix": prefix,
                       "seed": CALIBRATION_SEED, "sigma": [INSTALL_SIGMA_M, INSTALL_SIGMA_DEG],
                       "source": source_hash(SOURCE_MODULES)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _rotation(rng: np.random.Generator) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_euler("xyz", rng.normal(0.0, math.radians(INSTALL_SIGMA_DEG), 3)).as_matrix()


def render_survey(scene: str, entry: CameraEntry, prefix: str) -> dict[str, np.ndarray]:
    """The camera's view of the empty scene, the markers' surveyed positions and their predicted pixels and sizes."""
    from rigbench.sim.conventions import T_world_cvcamera, intrinsics_from_fovy
    from rigbench.sim.sensors import SensorConfig, SensorSuite
    from rigbench.sim.world import World, WorldConfig

    cam = camera_spec(entry)
    world = World.build(WorldConfig(scene=scene, robot=None, rig=None, cameras=(cam,)))
    suite = SensorSuite(world, SensorConfig(), scenario="surveillance/calibration", seed=CALIBRATION_SEED)
    try:
        step = 0
        while cam.name not in suite.due_cameras(step):
            step += 1
        obs, _ = suite.capture(step)
        image = np.array(obs.frames[cam.name].image)
    finally:
        suite.close()
    model, data = world.model, world.data
    cid = model.camera(world.names.cameras[cam.name]).id
    h, w = image.shape[:2]
    K = intrinsics_from_fovy(float(model.cam_fovy[cid]), width_px=w, height_px=h).K
    T = T_world_cvcamera(data.cam_xpos[cid], data.cam_xmat[cid])
    rng = np.random.default_rng([CALIBRATION_SEED, int(hashlib.sha256(cam.name.encode()).hexdigest()[:8], 16)])
    T_est = T.copy()  # the installer's estimate
    T_est[:3, :3] = T[:3, :3] @ _rotation(rng)
    T_est[:3, 3] = T[:3, 3] + rng.normal(0.0, INSTALL_SIGMA_M, 3)
    names = sorted(model.geom(i).name for i in range(model.ngeom) if model.geom(i).name.startswith(prefix)
                   and model.geom(i).name[len(prefix):].isdigit())
    ground, predicted, half = [], [], []
    T_cam_world = np.linalg.inv(T_est)

    def project(xy: np.ndarray) -> tuple[float, float] | None:
        p = T_cam_world[:3, :3] @ np.array([xy[0], xy[1], 0.0]) + T_cam_world[:3, 3]
        if p[2] <= 0.1:
            return None
        q = K @ p
        return (q[0] / q[2], q[1] / q[2])

    for name in names:
        g = model.geom(name).id
        xy = data.geom_xpos[g][:2].copy()
        half_m = float(model.geom_size[g][0])
        centre = project(xy)
        edges = [project(xy + d) for d in ((half_m, 0), (-half_m, 0), (0, half_m), (0, -half_m))]
        if centre is None or any(e is None for e in edges):
            centre, half_px = (math.nan, math.nan), 0.0
        else:  # the marker's smallest half-extent in the image (the foreshortened one)
            half_px = min(math.hypot(e[0] - centre[0], e[1] - centre[1]) for e in edges)
        ground.append(xy)
        predicted.append(centre)
        half.append(half_px)
    return {"image": image, "names": np.array(names), "ground_m": np.array(ground).reshape(-1, 2),
            "predicted_px": np.array(predicted).reshape(-1, 2), "half_px": np.array(half)}


def ground_homography(scene: str, scene_sha256: str, entry: CameraEntry, prefix: str) -> GroundHomography:
    """The camera's homography, from the cached survey (rendered once)."""
    return ground_calibration(scene, scene_sha256, entry, prefix)[0]


def ground_calibration(scene: str, scene_sha256: str, entry: CameraEntry, prefix: str
                       ) -> tuple[GroundHomography, np.ndarray]:
    """The camera's homography and the surveyed ground positions (K, 2) of the markers it was fitted to."""
    path = cache_dir() / "surveillance" / f"ground-{_key(scene_sha256, entry, prefix)}.npz"
    survey = cached_arrays(path, lambda: render_survey(scene, entry, prefix))
    names = [str(n) for n in survey["names"]]
    fixes = locate_markers(survey["image"], {n: tuple(p) for n, p in zip(names, survey["predicted_px"])},
                           {n: float(h) for n, h in zip(names, survey["half_px"])},
                           ground_m={n: tuple(g) for n, g in zip(names, survey["ground_m"])})
    found = [i for i, f in enumerate(fixes) if f.uv_px is not None]
    if len(found) < 4:
        missing = ", ".join(f"{f.name} ({f.reason})" for f in fixes if f.uv_px is None)
        raise CalibrationError(f"camera {entry.name!r}: {len(found)} ground markers found, at least 4 are needed; "
                               f"not found: {missing or 'none'} (the scene has {len(names)} `{prefix}*` markers)")
    ground = calibrate_ground_homography(np.array([fixes[i].uv_px for i in found]), survey["ground_m"][found])
    return ground, survey["ground_m"][found][ground.inliers]

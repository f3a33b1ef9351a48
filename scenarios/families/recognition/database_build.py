"""The offline stage of paper 003, III-A: every object seen alone from `views` equally spaced bearings at
`distance_m`, with the scenario's own sensor (same camera, mounting and depth noise) and the method's own
segmentation and descriptor; one VFH per view, stored as the object's polar aspect graph.

How: the objects stand on a grid in the empty object room, `ALONE_SPACING_M` apart, so that from 1.5 m in front of
one the others are beyond the Xtion's 3.5 m range (each is seen alone); the robot is put (not driven) at each view's
pose, so that the camera is at the bearing and distance and looks at the object's centre, and one frame is rendered.
The floor is calibrated on the first frame, as a robot would before an experiment. A view whose segmentation finds
no cluster near the object is stored as invalid (never matched), and counted in the database's description.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from rigbench.algorithms.recognition.database import DatabaseKey, ViewDatabase, equally_spaced_bearings
from rigbench.algorithms.recognition.pipeline import segmentation_params
from rigbench.algorithms.recognition.segmentation import Segmenter, calibrate_floor
from rigbench.algorithms.recognition.types import VFH_BINS
from rigbench.algorithms.recognition.vfh import vfh
from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.cameras import camera_spec
from rigbench.scenarios.families.recognition.keys import camera_entry, pipeline_description, sensor_description
from rigbench.scenarios.spec import ScenarioSpec
from rigbench.sim.conventions import yaw_to_quat_wxyz
from rigbench.sim.objects import ObjectPlacement, add_objects
from rigbench.sim.sensors import SensorConfig, SensorSuite
from rigbench.sim.world import SPAWN_CLEARANCE_M, World, WorldConfig, compile_mjcf, compose

ALONE_SPACING_M = 5.0  # fits the room (26 x 22 m) with 1.5 m to spare around the views; neighbours stay out of range
SCENE = "object_room"
DATABASE_SEED = 0  # the database's sensor noise has its own stream, the same for every scenario that shares the key


def _grid(n: int) -> list[tuple[float, float]]:
    cols = min(n, 5)
    rows = math.ceil(n / cols)
    return [((i % cols - (cols - 1) / 2) * ALONE_SPACING_M, ((rows - 1) / 2 - i // cols) * ALONE_SPACING_M)
            for i in range(n)]


def free_joint_adr(world: World) -> int:
    model = world.model
    base = model.body(world.names.base_body).id
    root = model.body_rootid[base]
    for j in range(model.njnt):
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE and model.body_rootid[model.jnt_bodyid[j]] == root:
            return int(model.jnt_qposadr[j])
    raise RuntimeError("the robot has no free joint")


def place_robot(world: World, adr: int, x_m: float, y_m: float, yaw_rad: float) -> None:
    world.data.qpos[adr:adr + 3] = (x_m, y_m, SPAWN_CLEARANCE_M)
    world.data.qpos[adr + 3:adr + 7] = yaw_to_quat_wxyz(yaw_rad)
    world.data.qvel[:] = 0.0
    world.forward()


def view_pose(centre_xy: np.ndarray, bearing_rad: float, distance_m: float,
              T_base_camera: np.ndarray) -> tuple[float, float, float]:
    """The base pose (x, y, yaw) that puts the camera `distance_m` from the object's centre at `bearing_rad`
    (object frame = world frame here: the objects stand unturned), looking horizontally at the centre."""
    cam_xy = centre_xy + distance_m * np.array([math.cos(bearing_rad), math.sin(bearing_rad)])
    look = np.array([math.cos(bearing_rad + math.pi), math.sin(bearing_rad + math.pi)])
    z_axis = T_base_camera[:3, 2]  # the optical axis in the base frame
    cam_yaw_in_base = math.atan2(z_axis[1], z_axis[0])
    base_yaw = math.atan2(look[1], look[0]) - cam_yaw_in_base
    c, s = math.cos(base_yaw), math.sin(base_yaw)
    offset = T_base_camera[:2, 3]
    base_xy = cam_xy - np.array([c * offset[0] - s * offset[1], s * offset[0] + c * offset[1]])
    return float(base_xy[0]), float(base_xy[1]), base_yaw


def build_database(spec: ScenarioSpec, kinds: tuple[str, ...], key: DatabaseKey, path: Path | None,
                   seed: int = DATABASE_SEED) -> ViewDatabase:
    """Render, segment and describe every view of every kind; save to `path` (atomically, unless None) and return
    it. `seed` draws the sensor noise (another seed renders the same views with other noise, for tests)."""
    db_spec = spec.recognition.database
    entry = camera_entry(spec)
    cam = camera_spec(entry)
    centres = _grid(len(kinds))
    placements = [ObjectPlacement(f"db_{i}", kind, x, y, 0.0) for i, (kind, (x, y)) in enumerate(zip(kinds, centres))]
    config = WorldConfig(scene=SCENE, robot=spec.world.robot, spawn=(0.0, 0.0, 0.0), rig=None, cameras=(cam,))
    root, names = compose(config)
    add_objects(placements)(root)
    world = World(compile_mjcf(root), names, config)
    suite = SensorSuite(world, SensorConfig(), scenario="recognition/database", seed=seed)
    bearings = equally_spaced_bearings(db_spec.views)
    histograms = np.zeros((len(kinds), len(bearings), VFH_BINS), np.float32)
    valid = np.zeros((len(kinds), len(bearings)), bool)
    try:
        T_base_camera = suite.calibration()[cam.name].T_base_camera
        adr = free_joint_adr(world)
        params = segmentation_params()
        segmenter = None
        step = 0
        period = max(1, int(round(1.0 / (cam.rate_hz * world.model.opt.timestep))))
        for i, centre in enumerate(centres):
            for j, bearing in enumerate(bearings):
                place_robot(world, adr, *view_pose(np.array(centre), float(bearing), db_spec.distance_m,
                                                    T_base_camera))
                while cam.name not in suite.due_cameras(step):
                    step += 1
                obs, _ = suite.capture(step)
                step += period
                frame = obs.frames[cam.name]
                if segmenter is None:
                    floor = calibrate_floor(frame.depth_m, frame.intrinsics, T_base_camera, params)
                    segmenter = Segmenter(frame.intrinsics, T_base_camera, floor, params)
                clusters = segmenter.segment(frame.depth_m)
                if not clusters:
                    continue
                # The object is the cluster nearest the point the camera looks at, distance_m ahead.
                ahead = T_base_camera[:3, :3] @ np.array([0.0, 0.0, db_spec.distance_m]) + T_base_camera[:3, 3]
                best = min(clusters, key=lambda c: float(np.linalg.norm(c.centroid_base_m[:2] - ahead[:2])))
                if np.linalg.norm(best.centroid_base_m[:2] - ahead[:2]) > 0.75:
                    continue
                histograms[i, j] = vfh(best.points_cam, best.normals_cam)
                valid[i, j] = True
    finally:
        suite.close()
    sensor = sensor_description(spec) | {"camera_entry": entry.model_dump(mode="json")}
    pipeline = pipeline_description(spec) | {"invalid_views": int((~valid).sum())}
    database = ViewDatabase(key, tuple(kinds), bearings, histograms, valid, db_spec.distance_m, sensor, pipeline)
    if path is not None:
        write_bytes(path, database.to_bytes())
    return database

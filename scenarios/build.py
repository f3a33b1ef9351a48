"""From a validated ScenarioSpec to the simulator's typed configuration objects."""

from __future__ import annotations

import numpy as np

from scenarios.spec import CameraEntry, ScenarioSpec
from sim import presets
from sim.cameras import CameraSpec, camera_from_hfov
from sim.odometry import EncoderParams
from sim.render import TiledRenderer, ViewRequest
from sim.rig import RigConfig
from sim.robot_spec import ROBOT_SPECS
from sim.sensors import SensorConfig
from sim.world import World, WorldConfig


def camera_spec(entry: CameraEntry) -> CameraSpec:
    if entry.preset == "xtion":
        return presets.xtion(entry.name)
    if entry.preset == "floor_camera":
        return presets.floor_camera(entry.name, preset=entry.floor_preset)
    if entry.preset == "ptz_vcc50i":
        return presets.ptz_vcc50i(entry.name, hfov_deg=entry.hfov_deg)
    return camera_from_hfov(entry.name, width_px=entry.width_px, height_px=entry.height_px, hfov_deg=entry.hfov_deg,
                            rate_hz=entry.rate_hz, kind=entry.kind, depth=entry.depth, mount=entry.mount,
                            pos_m=entry.pos_m, yaw_deg=entry.yaw_deg, pitch_deg=entry.pitch_deg)


def rig_config(spec: ScenarioSpec) -> RigConfig | None:
    return RigConfig(**spec.rig.model_dump()) if spec.rig is not None else None


def world_config(spec: ScenarioSpec, *, sensor_visuals: bool = True) -> WorldConfig:
    rig = rig_config(spec)
    cameras = tuple(camera_spec(c) for c in spec.cameras)
    requests = []
    if rig is not None:
        requests += [ViewRequest(f"rig/{u}/{s}", rig.width_px, rig.height_px) for u in rig.units
                     for s in ("left", "right") if s == "left" or rig.renders_right(u)]
    requests += [ViewRequest(c.name, c.width_px, c.height_px) for c in cameras]
    size = TiledRenderer.offscreen_size(requests) if requests else (64, 64)
    return WorldConfig(scene=spec.world.scene, robot=spec.world.robot, spawn=spec.world.spawn, rig=rig,
                       cameras=cameras, timestep_s=spec.world.timestep_s, sensor_visuals=sensor_visuals,
                       offscreen_size_px=size)


def sensor_config(spec: ScenarioSpec, *, segmentation: bool = False) -> SensorConfig:
    odo = spec.odometry
    ticks = odo.ticks_per_rev
    if ticks is None and spec.world.robot is not None:
        ticks = ROBOT_SPECS[spec.world.robot].ticks_per_wheel_rev
    encoders = EncoderParams(ticks_per_rev=ticks or 19150, scale_error_left=odo.scale_error_left,
                             scale_error_right=odo.scale_error_right, slip_sigma=odo.slip_sigma)
    s = spec.sensors
    return SensorConfig(encoders=encoders, odometry_rate_hz=odo.rate_hz, laser=s.laser, laser_rate_hz=s.laser_rate_hz,
                        sonar=s.sonar, sonar_rate_hz=s.sonar_rate_hz, grey_noise_sigma=s.grey_noise_sigma,
                        truth_segmentation=s.segmentation or segmentation)


def waypoints_xy(spec: ScenarioSpec, world: World) -> np.ndarray:
    """(N, 2) waypoints: given in the file, or the scene's sites with the given name prefix, in name order."""
    wp = spec.motion.waypoints
    if isinstance(wp, str):
        names = sorted(world.model.site(i).name for i in range(world.model.nsite)
                       if world.model.site(i).name.startswith(wp))
        return np.array([world.data.site(n).xpos[:2] for n in names])
    return np.asarray(wp, dtype=np.float64)

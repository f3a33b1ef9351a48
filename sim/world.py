"""World composition and stepping: scene MJCF + robot MJCF + rig + cameras, composed with dm_control.mjcf and
compiled once. The World owns the model, the data and physics stepping; it renders nothing and scores nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
import numpy.typing as npt
from dm_control import mjcf

from rigbench.algorithms.types import Pose2D
from rigbench.sim.assets import robot_path, scene_path
from rigbench.sim.cameras import CameraSpec
from rigbench.sim.conventions import quat_wxyz_to_yaw
from rigbench.sim.rig import RigConfig, build_rig_mjcf
from rigbench.sim.visual import apply_sensor_visuals, set_offscreen_size

# Wheels rest on the floor with the base origin at ground level; a little clearance avoids an initial penetration impulse.
SPAWN_CLEARANCE_M = 0.002


class WorldBuildError(ValueError):
    """A world that cannot be composed: a missing site, camera or asset."""


@dataclass(frozen=True, slots=True)
class WorldConfig:
    scene: str = "office"
    robot: str | None = "patrolbot"
    # Robot spawn (x_m, y_m, yaw_deg); None takes the scene's "spawn" site.
    spawn: tuple[float, float, float] | None = None
    rig: RigConfig | None = field(default_factory=RigConfig)
    cameras: tuple[CameraSpec, ...] = ()
    timestep_s: float = 0.002
    # Sensor visual settings (no shadows, no MSAA, low tessellation); off only for the naive render benchmark.
    sensor_visuals: bool = True
    # The offscreen buffer; None sizes it for the views the sensor suite renders (sim.sensors.offscreen_size_for).
    offscreen_size_px: tuple[int, int] | None = None
    # Camera carts and tripods (sim/carts.py: MountConfig), added before cameras mount on their sites.
    mounts: tuple = ()


@dataclass(frozen=True, slots=True)
class WorldNames:
    """Compiled-model names of what the world was composed from."""

    robot: str | None  # model prefix, e.g. "patrolbot/"
    base_body: str | None
    left_actuator: str | None
    right_actuator: str | None
    left_joint: str | None
    right_joint: str | None
    cameras: dict[str, str]  # sensor name ("front/left", "rgbd", "cam_1") -> MuJoCo camera name
    sonar_sites: dict[str, str]  # unit name -> site name of its ultrasonic sensor
    ptz: dict[str, tuple[str, str]]  # PTZ sensor name -> (pan actuator, tilt actuator)


def _spawn_pose(scene: mjcf.RootElement, config: WorldConfig) -> tuple[float, float, float]:
    if config.spawn is not None:
        return config.spawn
    site = scene.find("site", "spawn")
    if site is None:
        raise WorldBuildError(f"scene {config.scene!r} has no 'spawn' site; give the spawn pose explicitly")
    pos = site.pos if site.pos is not None else np.zeros(3)
    yaw_deg = float(site.euler[2]) if site.euler is not None else 0.0
    return float(pos[0]), float(pos[1]), yaw_deg


def _attach_camera(root: mjcf.RootElement, robot: mjcf.RootElement | None, spec: CameraSpec,
                   names: dict[str, str], ptz: dict[str, tuple[str, str]]) -> None:
    prefix = f"{robot.model}/" if robot is not None else ""
    if spec.mount == "scene":
        if root.find("camera", spec.name) is None:
            raise WorldBuildError(f"camera {spec.name!r}: mount 'scene' but the scene defines no such camera")
        root.find("camera", spec.name).fovy = spec.fovy_deg
        names[spec.name] = spec.name
        return
    if spec.mount == "world":
        root.worldbody.add("camera", name=spec.name, pos=list(spec.pos_m), xyaxes=list(spec.xyaxes()),
                           fovy=spec.fovy_deg)
        names[spec.name] = spec.name
        return
    # A mount is a site of the robot, or else of the scene (a rooftop bracket, a tripod): the robot's first, so
    # the robots' mount names keep their meaning in every scene.
    site = robot.find("site", spec.mount) if robot is not None else None
    if site is None:
        site = root.find("site", spec.mount)
        if site is None:
            where = f"on robot {robot.model!r} or in the scene" if robot is not None else "in the scene (no robot)"
            raise WorldBuildError(f"camera {spec.name!r}: no site {spec.mount!r} {where}")
        prefix = ""
    if spec.ptz:
        head = mjcf.from_path(str(robot_path("ptz_vcc50i")))
        head.model = spec.name
        head.find("camera", "camera").fovy = spec.fovy_deg
        site.attach(head)
        base = f"{prefix}{spec.name}/"
        names[spec.name] = f"{base}camera"
        ptz[spec.name] = (f"{base}pan", f"{base}tilt")
        return
    holder = mjcf.RootElement(model=spec.name)
    holder.worldbody.add("camera", name="camera", pos=list(spec.pos_m), xyaxes=list(spec.xyaxes()),
                         fovy=spec.fovy_deg)
    site.attach(holder)
    names[spec.name] = f"{prefix}{spec.name}/camera"


def compose(config: WorldConfig) -> tuple[mjcf.RootElement, WorldNames]:
    """The world's MJCF, not yet compiled."""
    root = mjcf.from_path(str(scene_path(config.scene)))
    root.option.timestep = config.timestep_s
    cameras: dict[str, str] = {}
    sonar_sites: dict[str, str] = {}
    ptz: dict[str, tuple[str, str]] = {}
    robot = None
    if config.robot is not None:
        robot = mjcf.from_path(str(robot_path(config.robot)))
        x_m, y_m, yaw_deg = _spawn_pose(root, config)
        frame = root.worldbody.attach(robot)
        frame.pos = [x_m, y_m, SPAWN_CLEARANCE_M]
        frame.euler = [0.0, 0.0, yaw_deg]
        frame.add("freejoint")
        if config.rig is not None:
            mount = robot.find("site", "rig_mount")
            if mount is None:
                raise WorldBuildError(f"robot {config.robot!r} has no 'rig_mount' site")
            mount.attach(build_rig_mjcf(config.rig))
            for unit in config.rig.units:
                for side in ("left", "right"):
                    cameras[f"{unit}/{side}"] = f"{robot.model}/rig/{unit}/{side}"
                sonar_sites[unit] = f"{robot.model}/rig/{unit}/sonar"
    elif config.rig is not None:
        raise WorldBuildError("a rig needs a robot to carry it")
    if config.mounts:
        from rigbench.sim.carts import add_mounts

        add_mounts(root, config.mounts)
    for spec in config.cameras:
        if spec.name in cameras:
            raise WorldBuildError(f"camera name {spec.name!r} is used twice")
        _attach_camera(root, robot, spec, cameras, ptz)
    if config.sensor_visuals:
        apply_sensor_visuals(root)
    size = config.offscreen_size_px
    if size is None:
        from rigbench.sim.sensors import offscreen_size_for  # sensors builds on World: imported here, not above

        size = offscreen_size_for(config.rig, config.cameras)
    set_offscreen_size(root, *size)
    prefix = f"{robot.model}/" if robot is not None else None
    names = WorldNames(
        robot=prefix,
        base_body=f"{prefix}base" if prefix else None,
        left_actuator=f"{prefix}left_wheel" if prefix else None,
        right_actuator=f"{prefix}right_wheel" if prefix else None,
        left_joint=f"{prefix}left_wheel" if prefix else None,
        right_joint=f"{prefix}right_wheel" if prefix else None,
        cameras=cameras, sonar_sites=sonar_sites, ptz=ptz)
    return root, names


def compile_mjcf(root: mjcf.RootElement) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), assets=root.get_assets())


class World:
    """A compiled world: model, data, and stepping. Rendering and scoring live elsewhere."""

    def __init__(self, model: mujoco.MjModel, names: WorldNames, config: WorldConfig) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.names = names
        self.config = config
        self._base_id = model.body(names.base_body).id if names.base_body else -1
        mujoco.mj_forward(model, self.data)

    @classmethod
    def build(cls, config: WorldConfig, *, edit: Sequence[Callable[[mjcf.RootElement], None]] = ()) -> "World":
        """Compose and compile. `edit` callbacks add to the MJCF before compiling (actors, objects)."""
        root, names = compose(config)
        for fn in edit:
            fn(root)
        return cls(compile_mjcf(root), names, config)

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def step(self, n: int = 1) -> None:
        mujoco.mj_step(self.model, self.data, nstep=n)

    def forward(self) -> None:
        mujoco.mj_forward(self.model, self.data)

    def set_wheel_speeds(self, left_rad_s: float, right_rad_s: float) -> None:
        """Velocity targets of the two driven wheels."""
        self.data.actuator(self.names.left_actuator).ctrl[0] = left_rad_s
        self.data.actuator(self.names.right_actuator).ctrl[0] = right_rad_s

    def wheel_angles_rad(self) -> tuple[float, float]:
        """True wheel joint angles: what the encoders count."""
        return (float(self.data.joint(self.names.left_joint).qpos[0]),
                float(self.data.joint(self.names.right_joint).qpos[0]))

    def T_world_base(self) -> npt.NDArray[np.float64]:
        T = np.eye(4)
        T[:3, :3] = self.data.xmat[self._base_id].reshape(3, 3)
        T[:3, 3] = self.data.xpos[self._base_id]
        return T

    def base_pose2d(self) -> Pose2D:
        """True planar pose of the robot base (x, y, heading)."""
        pos = self.data.xpos[self._base_id]
        yaw = quat_wxyz_to_yaw(self.data.xquat[self._base_id])
        return Pose2D(float(pos[0]), float(pos[1]), yaw)

    def camera_id(self, sensor: str) -> int:
        return self.model.camera(self.names.cameras[sensor]).id

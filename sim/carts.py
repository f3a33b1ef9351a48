"""Mobile camera mounts of paper 002's placement experiments: camera carts (section 4.3's eROSI robots) and tripods
(section 5.4, moved by hand).

A cart is a small differential-drive robot carrying a camera on a mast. It is kinematic (a mocap body: MuJoCo
moves nothing, the runner writes its pose): a unicycle whose forward speed and turn rate follow a host's
`WheelCommand` within the cart's speed and acceleration limits, with wheel slip (each control tick's velocities
scaled by seeded noise), so a method that drives blind drifts and one that closes the loop through a camera does
not. Its top carries the paper's two-colour marker, orange at the front and blue at the rear, for an overhead camera
to find its position and heading. Nothing collides with a cart (contype = conaffinity = 0, like people): carts in
the courtyard meet only people, who never push anything.

A tripod is placed by hand: a host's `TripodCommand` puts its head at a pose (x, y, z, heading, tilt) and zooms its
lens, all at once, as a person carrying it would before the next recording. Its camera mounts on the head's site,
so the camera looks along the head's x axis tilted by the head's pitch.

Cameras mount on `<name>_mast` (a cart) or `<name>_head` (a tripod) like on any site (sim/world.py).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np
from dm_control import mjcf

from rigbench.algorithms.types import Pose2D, TripodCommand, WheelCommand
from rigbench.sim.conventions import vfov_from_hfov_deg
from rigbench.sim.drive import slew
from rigbench.sim.people import quat as Q

MountKind = Literal["cart", "tripod"]
PREFIX = "mount."
ORANGE_RGBA = (1.0, 0.5, 0.0, 1.0)
BLUE_RGBA = (0.0, 0.25, 1.0, 1.0)
# The chassis and marker (ours, a small robot of 40 x 30 cm): each colour patch is 18 x 28 cm, about 5 x 3 px
# (foreshortened) from a 640 x 480 camera of 80 deg 15 m away and 6.5 m up, enough for a blob and its centroid.
CHASSIS_HALF_M = (0.20, 0.15, 0.05)
PATCH_HALF_M = (0.09, 0.14, 0.004)
MAST_GAP_M = 0.03


@dataclass(frozen=True, slots=True)
class MountConfig:
    """One camera cart or tripod. Speeds and accelerations apply to carts (a tripod is placed by hand)."""

    name: str
    kind: MountKind
    start_xy_m: tuple[float, float]
    start_yaw_deg: float = 0.0
    # The camera's height above the floor: a cart's mast (1 m, our choice: the paths' height of section 5.4, so the
    # 2-D form's side view is level), or a tripod's head at the start.
    height_m: float = 1.0
    start_tilt_deg: float = 0.0  # tripods only: the head's pitch, positive up
    # A small indoor robot's limits (ours; the paper gives none for the eROSI): 0.3 m/s, 90 deg/s, reached in 0.6 s.
    v_max_m_s: float = 0.3
    omega_max_rad_s: float = math.pi / 2
    accel_m_s2: float = 0.5
    alpha_rad_s2: float = 2.5
    slip_std: float = 0.05  # of the commanded velocities, per control tick (0: a cart that goes where it is told)
    # The tripod's lens: the horizontal fields of view a TripodCommand may zoom between (a 10x zoom of ours).
    hfov_range_deg: tuple[float, float] = (5.0, 60.0)

    def __post_init__(self) -> None:
        if self.kind not in ("cart", "tripod"):
            raise ValueError(f"mount {self.name!r}: kind must be 'cart' or 'tripod', got {self.kind!r}")
        if not 0.1 <= self.height_m <= 5.0:
            raise ValueError(f"mount {self.name!r}: height_m must be in [0.1, 5] m, got {self.height_m}")

    @property
    def body(self) -> str:
        return f"{PREFIX}{self.name}"

    @property
    def site(self) -> str:
        """Where cameras mount."""
        return f"{self.name}_mast" if self.kind == "cart" else f"{self.name}_head"


def _quat(yaw_rad: float, tilt_rad: float = 0.0) -> tuple[float, float, float, float]:
    # Pitch up by tilt: a rotation about the body's y axis by -tilt (x towards +z), after the heading about z.
    return Q.mul(Q.about_z(yaw_rad), Q.about_y(-tilt_rad))


def add_mounts(root: mjcf.RootElement, configs: Sequence[MountConfig]) -> None:
    """Add every cart and tripod to the world's MJCF at its start pose (before cameras attach to their sites)."""
    for c in configs:
        yaw = math.radians(c.start_yaw_deg)
        if c.kind == "cart":
            body = root.worldbody.add("body", name=c.body, mocap="true", pos=[*c.start_xy_m, 0.0],
                                      quat=list(_quat(yaw)))
            look = dict(group=0, contype=0, conaffinity=0)
            hx, hy, hz = CHASSIS_HALF_M
            body.add("geom", name=f"{c.body}.chassis", type="box", size=[hx, hy, hz], pos=[0, 0, hz],
                     rgba=[0.35, 0.35, 0.38, 1.0], **look)
            px, py, pz = PATCH_HALF_M
            for piece, x, rgba in (("front", px, ORANGE_RGBA), ("rear", -px, BLUE_RGBA)):
                body.add("geom", name=f"{c.body}.{piece}", type="box", size=[px, py, pz], pos=[x, 0, 2 * hz + pz],
                         rgba=list(rgba), **look)
            # The mast stops MAST_GAP_M below the lens, so nothing of the cart's own is at the camera's origin (rays
            # from the lens, as the people's visible fractions cast them, would start inside it).
            top = c.height_m - MAST_GAP_M
            body.add("geom", name=f"{c.body}.mast", type="cylinder", size=[0.015, (top - 2 * hz) / 2],
                     pos=[0, 0, (top + 2 * hz) / 2], rgba=[0.2, 0.2, 0.2, 1.0], **look)
            body.add("site", name=c.site, pos=[0, 0, c.height_m])
        else:
            body = root.worldbody.add("body", name=c.body, mocap="true", pos=[*c.start_xy_m, c.height_m],
                                      quat=list(_quat(yaw, math.radians(c.start_tilt_deg))))
            body.add("geom", name=f"{c.body}.head", type="box", size=[0.06, 0.05, 0.05], pos=[-0.06 - MAST_GAP_M, 0, 0],
                     rgba=[0.15, 0.15, 0.15, 1.0], group=0, contype=0, conaffinity=0)
            body.add("site", name=c.site, pos=[0, 0, 0])


class Cart:
    """A cart's unicycle state, stepped at control ticks towards the last WheelCommand (a cart without one stops)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, config: MountConfig,
                 rng: np.random.Generator) -> None:
        self.config = config
        self._data = data
        self._mocap = int(model.body_mocapid[model.body(config.body).id])
        self._rng = rng
        self.x_m, self.y_m = config.start_xy_m
        self.yaw_rad = math.radians(config.start_yaw_deg)
        self.v_m_s = 0.0
        self.omega_rad_s = 0.0
        self._target = WheelCommand(0.0, 0.0)

    def step(self, command: WheelCommand | None, dt_s: float) -> None:
        c = self.config
        if command is not None:
            self._target = command
        v = min(max(self._target.v_m_s, -c.v_max_m_s), c.v_max_m_s)
        w = min(max(self._target.omega_rad_s, -c.omega_max_rad_s), c.omega_max_rad_s)
        self.v_m_s = slew(self.v_m_s, v, c.accel_m_s2 * dt_s)
        self.omega_rad_s = slew(self.omega_rad_s, w, c.alpha_rad_s2 * dt_s)
        slip = 1.0 + c.slip_std * self._rng.standard_normal(2) if c.slip_std > 0 else np.ones(2)
        v_true, w_true = self.v_m_s * slip[0], self.omega_rad_s * slip[1]
        # Midpoint integration of the unicycle over the tick.
        mid = self.yaw_rad + 0.5 * w_true * dt_s
        self.x_m += v_true * math.cos(mid) * dt_s
        self.y_m += v_true * math.sin(mid) * dt_s
        self.yaw_rad = math.remainder(self.yaw_rad + w_true * dt_s, 2 * math.pi)
        self._data.mocap_pos[self._mocap] = (self.x_m, self.y_m, 0.0)
        self._data.mocap_quat[self._mocap] = _quat(self.yaw_rad)

    @property
    def pose(self) -> Pose2D:
        return Pose2D(self.x_m, self.y_m, self.yaw_rad)


class Tripod:
    """A tripod: holds its head where it was last put; a TripodCommand moves it there at once and zooms the lens."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, config: MountConfig,
                 cameras: Mapping[int, tuple[int, int]]) -> None:
        self.config = config
        self._model, self._data = model, data
        self._mocap = int(model.body_mocapid[model.body(config.body).id])
        self._cameras = dict(cameras)  # camera id -> (width, height) of the cameras on this head

    def step(self, command: TripodCommand | None, dt_s: float) -> None:
        if command is None:
            return
        self._data.mocap_pos[self._mocap] = (command.x_m, command.y_m, command.z_m)
        self._data.mocap_quat[self._mocap] = _quat(command.yaw_rad, command.tilt_rad)
        if command.hfov_deg is not None:
            lo, hi = self.config.hfov_range_deg
            hfov = min(max(command.hfov_deg, lo), hi)
            for camera_id, (width, height) in self._cameras.items():
                self._model.cam_fovy[camera_id] = vfov_from_hfov_deg(hfov, width, height)


@dataclass(slots=True)
class Mounts:
    """Every cart and tripod of a world, stepped by the runner at control ticks."""

    carts: dict[str, Cart]
    tripods: dict[str, Tripod]

    def step(self, carts: Mapping[str, WheelCommand], tripods: Mapping[str, TripodCommand], dt_s: float) -> None:
        for name, cart in self.carts.items():
            cart.step(carts.get(name), dt_s)
        for name, tripod in self.tripods.items():
            tripod.step(tripods.get(name), dt_s)
        unknown = (set(carts) - set(self.carts)) | (set(tripods) - set(self.tripods))
        if unknown:
            raise KeyError(f"commands for mounts this world lacks: {sorted(unknown)}")


def build_mounts(model: mujoco.MjModel, data: mujoco.MjData, configs: Sequence[MountConfig],
                 cameras_on: Mapping[str, Mapping[int, tuple[int, int]]],
                 rng_for_mount) -> Mounts:
    """The runtime of every mount. `cameras_on` maps a tripod's name to its cameras (id -> (width, height));
    `rng_for_mount(name)` gives each cart its own seeded slip stream."""
    carts = {c.name: Cart(model, data, c, rng_for_mount(c.name)) for c in configs if c.kind == "cart"}
    tripods = {c.name: Tripod(model, data, c, cameras_on.get(c.name, {})) for c in configs if c.kind == "tripod"}
    return Mounts(carts, tripods)

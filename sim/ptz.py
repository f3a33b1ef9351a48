"""PTZ heads in the world: each head's pan / tilt servos slewed at its speed limits, and its zoom.

The runner steps every head at each control tick: towards a host's `PtzCommand` when there is one, else holding
its last set-point (a head left alone stays where it was pointed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco

from rigbench.algorithms.types import PtzCommand
from rigbench.sim.conventions import vfov_from_hfov_deg
from rigbench.sim.drive import slew
from rigbench.sim.world import World


@dataclass(frozen=True, slots=True)
class PtzLimits:
    """Travel, speed and zoom of a PTZ head. Defaults: Canon VC-C50i (ARIA ArVCC4: pan +-98 deg at up to 90 deg/s,
    tilt -30 to +88 deg at up to 70 deg/s, HFOV 45 deg wide to 1.97 deg tele)."""

    pan_range_deg: tuple[float, float] = (-98.0, 98.0)
    tilt_range_deg: tuple[float, float] = (-30.0, 88.0)  # positive looks up
    pan_speed_deg_s: float = 90.0
    tilt_speed_deg_s: float = 70.0
    hfov_range_deg: tuple[float, float] = (1.97, 45.0)  # tele, wide


VCC50I = PtzLimits()


class PtzController:
    """Pan and tilt set-points for the head's position servos, slewed at the head's speed limits.

    The servos in robots/ptz_vcc50i.xml follow a set-point with about 0.02 s of lag; the speed limit lives here
    rather than in the model, so a scenario changing a limit needs no MJCF edit.
    """

    def __init__(self, limits: PtzLimits = VCC50I, *, pan_rad: float = 0.0, tilt_rad: float = 0.0) -> None:
        self.limits = limits
        self.pan_rad = pan_rad
        self.tilt_rad = tilt_rad

    def step(self, target_pan_rad: float, target_tilt_rad: float, dt_s: float) -> tuple[float, float]:
        """Set-points (pan_rad, tilt_rad) after one control step towards the targets, clipped to the travel."""
        lim = self.limits
        pan = min(max(target_pan_rad, math.radians(lim.pan_range_deg[0])), math.radians(lim.pan_range_deg[1]))
        tilt = min(max(target_tilt_rad, math.radians(lim.tilt_range_deg[0])), math.radians(lim.tilt_range_deg[1]))
        self.pan_rad = slew(self.pan_rad, pan, math.radians(lim.pan_speed_deg_s) * dt_s)
        self.tilt_rad = slew(self.tilt_rad, tilt, math.radians(lim.tilt_speed_deg_s) * dt_s)
        return self.pan_rad, self.tilt_rad


def ptz_set_servos(data: mujoco.MjData, actuators: tuple[str, str], pan_rad: float, tilt_rad: float) -> None:
    """Write pan/tilt set-points to the head's servos; `actuators` as in WorldNames.ptz[sensor]."""
    data.actuator(actuators[0]).ctrl[0] = pan_rad
    data.actuator(actuators[1]).ctrl[0] = tilt_rad


def ptz_set_zoom(model: mujoco.MjModel, camera_id: int, hfov_deg: float, width_px: int, height_px: int, *,
                 limits: PtzLimits = VCC50I) -> float:
    """Zoom: set the camera's vertical fovy for a horizontal field of view, clipped to the lens's range.

    MuJoCo's fovy is vertical; the image aspect ratio converts (square pixels). Takes effect at the next render.
    Returns the fovy written, degrees.
    """
    hfov = min(max(hfov_deg, limits.hfov_range_deg[0]), limits.hfov_range_deg[1])
    fovy_deg = vfov_from_hfov_deg(hfov, width_px, height_px)
    model.cam_fovy[camera_id] = fovy_deg
    return fovy_deg


class PtzHead:
    """One PTZ camera of a world: its controller, servos and zoom."""

    def __init__(self, world: World, sensor: str, *, width_px: int, height_px: int,
                 limits: PtzLimits = VCC50I) -> None:
        self.sensor = sensor
        self._model: mujoco.MjModel = world.model
        self._data: mujoco.MjData = world.data
        self._actuators = world.names.ptz[sensor]
        self._camera_id = world.camera_id(sensor)
        self._size = (width_px, height_px)
        self.controller = PtzController(limits)
        self._target = (0.0, 0.0)

    def step(self, command: PtzCommand | None, dt_s: float) -> None:
        """One control tick: slew towards the command (or hold), write the servo set-points, apply the zoom."""
        if command is not None:
            self._target = (command.pan_rad, command.tilt_rad)
            if command.hfov_deg is not None:
                ptz_set_zoom(self._model, self._camera_id, command.hfov_deg, *self._size,
                             limits=self.controller.limits)
        pan, tilt = self.controller.step(*self._target, dt_s)
        ptz_set_servos(self._data, self._actuators, pan, tilt)


def ptz_heads(world: World, sizes_px: dict[str, tuple[int, int]]) -> dict[str, PtzHead]:
    """A head for every PTZ camera of the world; `sizes_px` gives each camera's image (width, height)."""
    return {name: PtzHead(world, name, width_px=sizes_px[name][0], height_px=sizes_px[name][1])
            for name in world.names.ptz}

"""PTZ heads in the world: each head's pan / tilt servos slewed at its speed limits, and its zoom.

The runner steps every head at each control tick: towards a host's `PtzCommand` when there is one, else holding
its last set-point (a head left alone stays where it was pointed). `PtzController` and the servo and zoom writers
are in sim/drive.py.
"""

from __future__ import annotations

import mujoco

from rigbench.algorithms.types import PtzCommand
from rigbench.sim.drive import VCC50I, PtzController, PtzLimits, ptz_set_servos, ptz_set_zoom
from rigbench.sim.world import World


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

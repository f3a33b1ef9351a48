"""The robot's driver: the scenario's motion script (stand still, hold a velocity, follow waypoints) or, in the
closed loop, the wheel set-points a host commands.

Both go through the robot's drive limits (sim.drive.DriveController). The script is part of the scenario's
definition, not robot software, so it steers from the true pose (sim.drive says why); a host's command comes from
what the method saw.
"""

from __future__ import annotations

import numpy as np

from rigbench.algorithms.types import WheelCommand
from rigbench.scenarios.spec import MotionSpec
from rigbench.sim.drive import DriveController, WaypointFollower
from rigbench.sim.robot_spec import ROBOT_SPECS
from rigbench.sim.world import World


class Motion:
    def __init__(self, spec: MotionSpec, world: World, waypoints_xy: np.ndarray | None) -> None:
        self.spec = spec
        self._follower = None
        self._controller = None
        self._commanded = None
        if world.config.robot is None:
            return
        robot = ROBOT_SPECS[world.config.robot]
        if spec.kind == "waypoints":
            self._follower = WaypointFollower(robot, waypoints_xy, speed_m_s=spec.speed_m_s,
                                              tolerance_m=spec.tolerance_m, loop=spec.loop)
            self._n_waypoints = len(waypoints_xy)
            self._commanded = DriveController(robot)
        else:
            self._controller = DriveController(robot)
            # One controller for the script and a host's commands, so a hand-over keeps the wheels' speed continuous.
            self._commanded = self._controller

    def paused(self, t_s: float) -> bool:
        return any(start <= t_s < start + duration for start, duration in self.spec.pauses)

    def update(self, world: World, dt_s: float, command: WheelCommand | None = None) -> None:
        """One control tick: the host's wheel command when there is one, else the script."""
        if command is not None and self._commanded is not None:
            state = self._commanded.step(command.v_m_s, command.omega_rad_s, dt_s)
        elif self._follower is not None:
            state = self._follower.step(world.base_pose2d(), dt_s)
        elif self._controller is not None:
            # Pauses ramp down and up again through the controller's acceleration limits, as a real stop would.
            moving = self.spec.kind == "velocity" and not self.paused(world.time_s)
            v, omega = (self.spec.v_m_s, self.spec.omega_rad_s) if moving else (0.0, 0.0)
            state = self._controller.step(v, omega, dt_s)
        else:
            return
        world.set_wheel_speeds(state.left_rad_s, state.right_rad_s)

    def metrics(self) -> dict[str, float]:
        if self._follower is None:
            return {}
        f = self._follower
        # A route is completed when every waypoint was reached once (for a loop: back at the first one).
        needed = self._n_waypoints + (1 if self.spec.loop else 0)
        return {"waypoints_reached": float(f.reached), "route_completed": float(f.reached >= needed)}

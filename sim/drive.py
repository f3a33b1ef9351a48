"""Robot motion: a differential-drive controller within the robot's limits and a waypoint follower.

Pure controllers: they turn commands into wheel speeds (rad/s, for World.set_wheel_speeds) and keep no reference
to the world. Robot limits come from sim/robot_spec.py. The PTZ head is in sim/ptz.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import Pose2D
from rigbench.sim.conventions import wrap_angle
from rigbench.sim.robot_spec import RobotSpec


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


def slew(current: float, target: float, max_step: float) -> float:
    """`current` moved towards `target` by at most `max_step` (a rate limit applied per control tick)."""
    return current + _clamp(target - current, max_step)


@dataclass(frozen=True, slots=True)
class DriveState:
    """What the controller commands after one control step: body velocities and the wheel speeds they need."""

    v_m_s: float
    omega_rad_s: float
    left_rad_s: float
    right_rad_s: float


def wheel_speeds(spec: RobotSpec, v_m_s: float, omega_rad_s: float) -> tuple[float, float]:
    """Wheel angular speeds (rad/s, positive forward) for a body velocity: v -/+ omega * track / 2 over the radius."""
    half_track = 0.5 * spec.track_m
    return ((v_m_s - omega_rad_s * half_track) / spec.wheel_radius_m,
            (v_m_s + omega_rad_s * half_track) / spec.wheel_radius_m)


class DriveController:
    """(v, omega) commands clamped to the speed limits and slewed at the acceleration limits per control step.

    This is what the robot's firmware does with a velocity command: it never jumps, so the wheels never slip at
    the accelerations the limits allow.
    """

    def __init__(self, spec: RobotSpec, *, max_speed_m_s: float | None = None,
                 max_yaw_rate_rad_s: float | None = None) -> None:
        self.spec = spec
        # A scenario may ask for less than the practical limit, never for more than ARIA's absolute one.
        speed = spec.max_speed_m_s if max_speed_m_s is None else max_speed_m_s
        yaw_rate = spec.max_yaw_rate_rad_s if max_yaw_rate_rad_s is None else max_yaw_rate_rad_s
        self.max_speed_m_s = min(speed, spec.abs_max_speed_m_s)
        self.max_yaw_rate_rad_s = min(yaw_rate, spec.abs_max_yaw_rate_rad_s)
        self._v = 0.0
        self._omega = 0.0

    @property
    def state(self) -> DriveState:
        left, right = wheel_speeds(self.spec, self._v, self._omega)
        return DriveState(self._v, self._omega, left, right)

    def reset(self, v_m_s: float = 0.0, omega_rad_s: float = 0.0) -> None:
        self._v, self._omega = v_m_s, omega_rad_s

    def step(self, v_m_s: float, omega_rad_s: float, dt_s: float) -> DriveState:
        """One control step of `dt_s` seconds towards the commanded (v, omega)."""
        if dt_s <= 0:
            raise ValueError(f"control step dt_s must be positive, got {dt_s}")
        v_target = _clamp(v_m_s, self.max_speed_m_s)
        omega_target = _clamp(omega_rad_s, self.max_yaw_rate_rad_s)
        self._v = slew(self._v, v_target, self.spec.max_accel_m_s2 * dt_s)
        self._omega = slew(self._omega, omega_target, self.spec.max_yaw_accel_rad_s2 * dt_s)
        # The faster wheel may not exceed the absolute wheel speed: scale both, keeping the path's curvature.
        fastest = abs(self._v) + abs(self._omega) * 0.5 * self.spec.track_m
        if fastest > self.spec.abs_max_speed_m_s:
            scale = self.spec.abs_max_speed_m_s / fastest
            self._v *= scale
            self._omega *= scale
        return self.state


class WaypointFollower:
    """Turn-then-drive follower of a list of (x, y) waypoints, optionally as a closed loop.

    This is the simulator's motion script, not robot software: it steers from the TRUE base pose (World.base_pose2d),
    as a scenario's path is part of its definition. Algorithms never see it. All commands pass through a
    DriveController, so speeds and accelerations stay within the robot's limits.

    Steering: the heading error to the current waypoint sets the yaw rate (proportional, and capped so the turn can
    stop at the yaw acceleration limit). The forward speed falls linearly with the heading error and is zero beyond
    `turn_in_place_rad`, so sharp corners are turned on the spot. Before a waypoint the speed is capped by
    v <= sqrt(v_corner^2 + 2 a d), so the robot brakes in time for the next corner, or to a stop at the last waypoint.
    A waypoint counts as reached within `tolerance_m`.
    """

    def __init__(self, spec: RobotSpec, waypoints_xy: npt.ArrayLike, *, speed_m_s: float = 0.4,
                 tolerance_m: float = 0.15, loop: bool = False, turn_in_place_rad: float = math.radians(45.0),
                 heading_gain_per_s: float = 2.0, brake_margin: float = 0.8) -> None:
        points = np.asarray(waypoints_xy, dtype=np.float64).reshape(-1, 2)
        if len(points) == 0:
            raise ValueError("WaypointFollower needs at least one waypoint")
        if tolerance_m <= 0 or speed_m_s <= 0:
            raise ValueError("tolerance_m and speed_m_s must be positive")
        self.spec = spec
        self.waypoints_xy = points
        self.speed_m_s = min(speed_m_s, spec.max_speed_m_s)
        self.tolerance_m = tolerance_m
        self.loop = loop
        self.turn_in_place_rad = turn_in_place_rad
        self.heading_gain_per_s = heading_gain_per_s
        # Plan braking with a fraction of the acceleration limit, so control-step discretisation never overshoots it.
        self._brake_m_s2 = brake_margin * spec.max_accel_m_s2
        self._yaw_brake_rad_s2 = brake_margin * spec.max_yaw_accel_rad_s2
        self.controller = DriveController(spec, max_speed_m_s=self.speed_m_s)
        self.index = 0
        self.laps = 0
        self.reached = 0  # waypoints reached so far, over all laps
        self.done = False

    def _corner_speed(self) -> float:
        """Speed allowed on arrival at the current waypoint, from the turn the next leg needs."""
        n = len(self.waypoints_xy)
        if self.index + 1 >= n and not self.loop:
            return 0.0
        here = self.waypoints_xy[self.index]
        prev = self.waypoints_xy[self.index - 1] if (self.index > 0 or self.loop) else None
        nxt = self.waypoints_xy[(self.index + 1) % n]
        if prev is None or np.allclose(prev, here) or np.allclose(nxt, here):
            return 0.0
        leg_in, leg_out = here - prev, nxt - here
        turn = abs(wrap_angle(math.atan2(leg_out[1], leg_out[0]) - math.atan2(leg_in[1], leg_in[0])))
        return self.speed_m_s * max(0.0, 1.0 - turn / self.turn_in_place_rad)

    def _advance(self, pose: Pose2D) -> None:
        # Skip every waypoint already within tolerance (several may be, e.g. the start of a loop).
        if self.done:
            return
        for _ in range(len(self.waypoints_xy)):
            target = self.waypoints_xy[self.index]
            if math.hypot(target[0] - pose.x_m, target[1] - pose.y_m) >= self.tolerance_m:
                return
            self.reached += 1
            if self.index + 1 < len(self.waypoints_xy):
                self.index += 1
            elif self.loop:
                self.index = 0
                self.laps += 1
            else:
                self.done = True
                return

    def command(self, pose: Pose2D) -> tuple[float, float]:
        """Desired (v_m_s, omega_rad_s) at this pose, before the acceleration limits; skips reached waypoints."""
        self._advance(pose)
        if self.done:
            return 0.0, 0.0
        target = self.waypoints_xy[self.index]
        dx, dy = target[0] - pose.x_m, target[1] - pose.y_m
        distance = math.hypot(dx, dy)
        heading_error = wrap_angle(math.atan2(dy, dx) - pose.theta_rad)
        omega = _clamp(self.heading_gain_per_s * heading_error,
                       min(self.controller.max_yaw_rate_rad_s,
                           math.sqrt(2.0 * self._yaw_brake_rad_s2 * abs(heading_error))))
        v = self.speed_m_s * max(0.0, 1.0 - abs(heading_error) / self.turn_in_place_rad)
        v_corner = self._corner_speed()
        v = min(v, math.sqrt(v_corner ** 2 + 2.0 * self._brake_m_s2 * distance))
        return v, omega

    def step(self, pose: Pose2D, dt_s: float) -> DriveState:
        """One control step: the wheel speeds to send to World.set_wheel_speeds."""
        v, omega = self.command(pose)
        return self.controller.step(v, omega, dt_s)

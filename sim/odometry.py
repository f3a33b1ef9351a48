"""Wheel encoders and the firmware's dead reckoning.

`WheelEncoders` counts integer ticks from the true wheel joint angles (World.wheel_angles_rad) with seeded errors;
`OdometryIntegrator` integrates those ticks exactly as a differential-drive robot's firmware does, with the
robot's NOMINAL wheel radius and track. The odometry frame starts at the pose the runner gives it (the true spawn
pose), so raw odometry and truth are directly comparable without alignment.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rigbench.algorithms.types import EncoderReading, OdometryReading, Pose2D
from rigbench.sim.conventions import wrap_angle
from rigbench.sim.robot_spec import DEFAULT_TICKS_PER_WHEEL_REV, RobotSpec


@dataclass(frozen=True, slots=True)
class EncoderParams:
    """Encoder resolution and error model.

    scale_error_left/right: per-wheel scale error of the measured rotation (0.01 = the encoder reads 1 % more than
    the wheel turned): tyre wear, pressure, load. slip_sigma: standard deviation of a random slip fraction drawn
    per wheel for every encoder sample, applied to that sample's rotation; its effect therefore depends on the
    sample rate (at 50 Hz and 0.4 m/s, 0.02 gives about 0.2 mm per metre, 1 sigma). Defaults are est.
    """

    ticks_per_rev: int | None = DEFAULT_TICKS_PER_WHEEL_REV  # None: the robot's RobotSpec.ticks_per_wheel_rev
    scale_error_left: float = 0.004  # est.
    scale_error_right: float = -0.003  # est.
    slip_sigma: float = 0.02  # est.
    # No switch for quantisation: EncoderReading holds integer counts, as the firmware reports them.

    def __post_init__(self) -> None:
        if self.ticks_per_rev is not None and self.ticks_per_rev <= 0:
            raise ValueError(f"ticks_per_rev must be positive, got {self.ticks_per_rev}")
        if self.slip_sigma < 0:
            raise ValueError(f"slip_sigma must be >= 0, got {self.slip_sigma}")

    @classmethod
    def noise_off(cls, ticks_per_rev: int | None = DEFAULT_TICKS_PER_WHEEL_REV) -> "EncoderParams":
        """Ideal encoders: only the tick quantisation remains."""
        return cls(ticks_per_rev=ticks_per_rev, scale_error_left=0.0, scale_error_right=0.0, slip_sigma=0.0)


class WheelEncoders:
    """Cumulative tick counters of the two drive wheels, positive forward, starting at zero.

    Each read turns the true rotation since the last read into measured rotation (scale error and slip), adds it to
    a continuous count, and reports the count's floor, as a quadrature counter would.
    """

    def __init__(self, spec: RobotSpec, params: EncoderParams, rng: np.random.Generator, *,
                 initial_angles_rad: tuple[float, float] = (0.0, 0.0)) -> None:
        self.spec = spec
        self.params = params
        self.ticks_per_rev = params.ticks_per_rev or spec.ticks_per_wheel_rev
        self._rng = rng
        self._last_angles = np.array(initial_angles_rad, dtype=np.float64)
        self._counts = np.zeros(2)  # continuous measured counts, ticks
        self._scale = 1.0 + np.array([params.scale_error_left, params.scale_error_right])

    def read(self, stamp_s: float, left_rad: float, right_rad: float) -> EncoderReading:
        """Counts after the wheels reached these true joint angles (World.wheel_angles_rad())."""
        angles = np.array([left_rad, right_rad], dtype=np.float64)
        delta = angles - self._last_angles
        self._last_angles = angles
        factor = self._scale
        if self.params.slip_sigma > 0:
            factor = factor + self.params.slip_sigma * self._rng.standard_normal(2)
        self._counts += delta * factor * (self.ticks_per_rev / (2.0 * math.pi))
        ticks = np.floor(self._counts)
        return EncoderReading(stamp_s, int(ticks[0]), int(ticks[1]))

    @property
    def counts(self) -> tuple[float, float]:
        """Continuous measured counts (before quantisation), ticks."""
        return float(self._counts[0]), float(self._counts[1])


class OdometryIntegrator:
    """Differential-drive dead reckoning from cumulative tick counts, one update per encoder sample.

    Each update moves the pose along the circular arc the two wheel distances define (exact for a constant
    curvature between samples): ds = (dl + dr) / 2, dtheta = (dr - dl) / track.
    """

    def __init__(self, spec: RobotSpec, start: Pose2D = Pose2D(0.0, 0.0, 0.0), *,
                 ticks_per_rev: int | None = None, initial_ticks: tuple[int, int] = (0, 0)) -> None:
        self.spec = spec
        self.metres_per_tick = 2.0 * math.pi * spec.wheel_radius_m / (ticks_per_rev or spec.ticks_per_wheel_rev)
        self._x, self._y, self._theta = start.x_m, start.y_m, start.theta_rad
        self._last_ticks = initial_ticks
        self.last: OdometryReading | None = None

    @property
    def pose(self) -> Pose2D:
        return Pose2D(self._x, self._y, self._theta)

    def update(self, reading: EncoderReading) -> OdometryReading:
        dl = (reading.left_ticks - self._last_ticks[0]) * self.metres_per_tick
        dr = (reading.right_ticks - self._last_ticks[1]) * self.metres_per_tick
        self._last_ticks = (reading.left_ticks, reading.right_ticks)
        ds = 0.5 * (dl + dr)
        dtheta = (dr - dl) / self.spec.track_m
        if abs(dtheta) < 1e-9:
            self._x += ds * math.cos(self._theta)
            self._y += ds * math.sin(self._theta)
        else:
            radius = ds / dtheta
            self._x += radius * (math.sin(self._theta + dtheta) - math.sin(self._theta))
            self._y -= radius * (math.cos(self._theta + dtheta) - math.cos(self._theta))
        self._theta = wrap_angle(self._theta + dtheta)
        self.last = OdometryReading(reading.stamp_s, self.pose, reading)
        return self.last

"""Nominal numbers of the simulated robots, as the robot's own software knows them (ARIA parameter files).

The drive controller, the odometry integrator and the range sensors read these. The MJCF files in robots/ hold the
same geometry for the physics; tests/sim/test_robots.py checks that the two agree. Values marked est. were not
confirmed by a primary source: they are named fields so a user with better data can change them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# (x_m, y_m, heading_deg) of each sonar, in the base frame (origin below the axle midpoint, x forward).
SonarPose = tuple[float, float, float]


def _ring_mm(poses_mm_deg: tuple[tuple[int, int, int], ...]) -> tuple[SonarPose, ...]:
    return tuple((x / 1000.0, y / 1000.0, float(h)) for x, y, h in poses_mm_deg)


@dataclass(frozen=True, slots=True)
class RobotSpec:
    """A differential-drive robot: geometry, limits and on-board sensors, in the base frame."""

    name: str
    wheel_radius_m: float
    track_m: float  # distance between the wheel contact lines
    ticks_per_wheel_rev: int
    max_speed_m_s: float  # practical limit the motion scripts keep to
    max_yaw_rate_rad_s: float
    max_accel_m_s2: float
    max_yaw_accel_rad_s2: float
    body_length_m: float
    body_width_m: float
    body_height_m: float
    body_centre_x_m: float  # body centre relative to the axle (negative: behind it)
    mass_kg: float
    laser_x_m: float
    laser_z_m: float
    laser_upside_down: bool
    sonar_poses: tuple[SonarPose, ...]
    sonar_max_range_m: float = 4.335
    # ARIA's absolute limits (MaxVelocity 2200 mm/s, MaxRVelocity 500 deg/s); no command may exceed them.
    abs_max_speed_m_s: float = 2.2
    abs_max_yaw_rate_rad_s: float = math.radians(500.0)

    def __post_init__(self) -> None:
        if self.wheel_radius_m <= 0 or self.track_m <= 0 or self.ticks_per_wheel_rev <= 0:
            raise ValueError(f"robot {self.name!r}: wheel radius, track and ticks per revolution must be positive")
        if min(self.max_speed_m_s, self.max_yaw_rate_rad_s, self.max_accel_m_s2, self.max_yaw_accel_rad_s2) <= 0:
            raise ValueError(f"robot {self.name!r}: speed and acceleration limits must be positive")

    @property
    def metres_per_tick(self) -> float:
        return 2.0 * math.pi * self.wheel_radius_m / self.ticks_per_wheel_rev


# 500 ticks per motor revolution x gear 38.3:1 (est.), before quadrature.
DEFAULT_TICKS_PER_WHEEL_REV = 19150

PIONEER_3DX = RobotSpec(
    name="pioneer3dx",
    wheel_radius_m=0.0975,  # 195 mm wheels
    track_m=0.33,  # sources give 0.314 - 0.357
    ticks_per_wheel_rev=DEFAULT_TICKS_PER_WHEEL_REV,  # est.
    max_speed_m_s=1.2,  # practical
    max_yaw_rate_rad_s=math.radians(100.0),  # est. (practical; ARIA's absolute is 500 deg/s)
    max_accel_m_s2=0.3,  # est.
    max_yaw_accel_rad_s2=math.radians(100.0),  # est.
    body_length_m=0.485,
    body_width_m=0.381,
    body_height_m=0.217,
    body_centre_x_m=-0.045,
    mass_kg=9.0,
    laser_x_m=0.021,
    laser_z_m=0.29,  # est.
    laser_upside_down=False,
    sonar_poses=_ring_mm((
        (69, 136, 90), (114, 119, 50), (148, 78, 30), (166, 27, 10), (166, -27, -10), (148, -78, -30),
        (114, -119, -50), (69, -136, -90), (-157, -136, -90), (-203, -119, -130), (-237, -78, -150),
        (-255, -27, -170), (-255, 27, 170), (-237, 78, 150), (-203, 119, 130), (-157, 136, 90))),
)

PATROLBOT = RobotSpec(
    name="patrolbot",
    wheel_radius_m=0.0975,  # est.: as the 3-DX
    track_m=0.357,  # est.: 2 / DiffConvFactor (0.0056) of ARIA's patrolbot-sh.p
    ticks_per_wheel_rev=DEFAULT_TICKS_PER_WHEEL_REV,  # est.
    max_speed_m_s=1.2,  # est.: as the 3-DX (ARIA's absolute is 2.2 m/s)
    max_yaw_rate_rad_s=math.radians(100.0),  # est.
    max_accel_m_s2=0.3,  # est.
    max_yaw_accel_rad_s2=math.radians(100.0),  # est.
    body_length_m=0.510,  # ARIA 255 + 255 mm
    body_width_m=0.480,  # sonar ring reaches y = +-229 mm
    body_height_m=0.380,  # est.
    body_centre_x_m=0.0,
    mass_kg=25.0,  # est.
    laser_x_m=0.037,
    laser_z_m=0.22,  # est.
    laser_upside_down=True,
    sonar_poses=_ring_mm((
        (83, 229, 90), (169, 202, 55), (232, 134, 30), (263, 46, 10), (263, -46, -10), (232, -134, -30),
        (169, -202, -55), (83, -229, -90), (-83, -229, -90), (-169, -202, -125), (-232, -134, -150),
        (-263, -46, -170), (-263, 46, 170), (-232, 134, 150), (-169, 202, 125), (-83, 229, 90))),
)

ROBOT_SPECS: dict[str, RobotSpec] = {spec.name: spec for spec in (PIONEER_3DX, PATROLBOT)}

"""The closed-loop drive of a recognition run (`recognition.drive: active | forward`): the mission the experimenter
gives the robot, built from the same seeded plan as the scripted orbits (layout.py), and the robot's orbit driver
(algorithms/recognition/active.py) that drives it.

The mission is in the odometry frame, which starts at the true spawn pose (sim/odometry.py): at the start of a run
its coordinates are the world's, so the plan's object centres and waypoints are handed over as they are. From then
on the driver knows only odometry and what it recognises. Per pass: the object's centre, the circle's radius, the
start bearing, the path budget (the scripted arc's length, so `forward` is the script at the same budget), the ring
the route leaves each cell by (0.48 spacing) and the cell's corners (the lanes between cells). The transit of each
pass is the plan's route from the previous arc's end (after its exit corner) to the pass's ring point.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from rigbench.algorithms.recognition.active import (
    ActiveParams,
    ActivePolicy,
    DriverParams,
    ForwardPolicy,
    Mission,
    OrbitDriver,
    OrbitPass,
)
from rigbench.scenarios.cameras import camera_spec
from rigbench.scenarios.families.recognition.keys import camera_entry
from rigbench.scenarios.families.recognition.layout import OrbitPlan, orbit_plan
from rigbench.scenarios.families.recognition.task import orbit_kinds
from rigbench.sim.robot_spec import ROBOT_SPECS

if TYPE_CHECKING:
    from rigbench.algorithms.recognition.pipeline import RecognitionPipeline
    from rigbench.scenarios.context import RunContext
    from rigbench.scenarios.spec import ScenarioSpec

_SAME_M = 1e-3  # the plan's waypoints are rounded to 0.1 mm: a point within this is the point meant


def mission_from_plan(plan: OrbitPlan, spacing_m: float) -> Mission:
    """The plan's passes and route cut into passes: for pass i the route from after pass i-1's ring exit (its exit
    corner on) to pass i's ring point. The route is [ring in, arc points on the radius..., ring out, exit corner,
    corner walk...] per pass (layout.py); the first ring point is the start pose."""
    route = [np.array(plan.start_pose[:2], np.float64)] + [np.array(w, np.float64) for w in plan.waypoints_xy]
    passes, at, half = [], 0, 0.5 * spacing_m
    for p in plan.passes:
        c = np.array(p.centre_xy, np.float64)
        first_arc = c + p.radius_m * np.array([math.cos(p.start_bearing_rad), math.sin(p.start_bearing_rad)])
        j = next((k for k in range(at + 1, len(route)) if np.linalg.norm(route[k] - first_arc) < _SAME_M), None)
        if j is None:
            raise ValueError(f"pass {p.instance!r}: its arc is not on the plan's route")
        transit, ring = route[at:j], float(np.linalg.norm(route[j - 1] - c))
        k = j
        while k < len(route) and abs(float(np.linalg.norm(route[k] - c)) - p.radius_m) < _SAME_M:
            k += 1  # the arc's points
        if k + 1 >= len(route) or abs(float(np.linalg.norm(route[k] - c)) - ring) > _SAME_M:
            raise ValueError(f"pass {p.instance!r}: the route does not leave its arc by the ring")
        at = k + 1  # the exit corner opens the next pass's transit
        corners = tuple((float(c[0] + sx * half), float(c[1] + sy * half)) for sx, sy in ((1, 1), (-1, 1), (-1, -1),
                                                                                          (1, -1)))
        passes.append(OrbitPass(centre_xy_odom=(float(c[0]), float(c[1])), radius_m=p.radius_m,
                                start_bearing_rad=p.start_bearing_rad, budget_m=p.arc_rad * p.radius_m,
                                ring_radius_m=ring, corners_xy_odom=corners,
                                transit_xy_odom=tuple((float(w[0]), float(w[1])) for w in transit), name=p.instance))
    return Mission(tuple(passes), plan.speed_m_s)


def mission_for(spec: ScenarioSpec, seed: int) -> tuple[Mission, float]:
    """(the mission, the camera's rate in Hz) of a prepared spec (layout `orbits`), from the seed's plan."""
    rate_hz = camera_spec(camera_entry(spec)).rate_hz
    plan = orbit_plan(spec, seed, orbit_kinds(spec), rate_hz)
    return mission_from_plan(plan, spec.recognition.orbit.spacing_m), rate_hz


def orbit_driver(ctx: RunContext, pipeline: RecognitionPipeline) -> OrbitDriver:
    """The run's driver: the mission, the robot's limits, and the direction policy `recognition.drive` names."""
    spec = ctx.spec
    mission, rate_hz = mission_for(spec, ctx.seed)
    robot = ROBOT_SPECS[spec.world.robot]
    params = DriverParams(max_yaw_rate_rad_s=robot.max_yaw_rate_rad_s, max_accel_m_s2=robot.max_accel_m_s2,
                          max_yaw_accel_rad_s2=robot.max_yaw_accel_rad_s2)
    if spec.recognition.drive == "active":
        speed = mission.speed_m_s
        active = ActiveParams(decide_after=spec.recognition.active.decide_after, frame_spacing_m=speed / rate_hz,
                              # braking from the orbit's speed to a stop and accelerating back: v^2 / a in all
                              reversal_cost_m=speed ** 2 / robot.max_accel_m_s2,
                              hmm=pipeline.params.hmm_params())
        policy = ActivePolicy(pipeline.database, active)
    else:
        policy = ForwardPolicy()
    return OrbitDriver(mission, params, policy)

"""The host of paper 004's node: hands it the frames and the wheel odometry as a robot's node receives them, and in
the closed loop (`scorer: nav`) passes the navigator's wheel commands on to the drive.

The node sees the nominal calibration, the floor homographies fitted from the calibration mat's pixels
(calibration.py), its own parameters, and for goal-directed navigation the goals a user would point at in the map:
the map frame is the odometry frame, which starts at the spawn pose the user put the robot at.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from rigbench.algorithms.navigation.node import NavNode, NavNodeParams, NavReport
from rigbench.algorithms.slam.backend import SlamParams
from rigbench.algorithms.slam.free_space import FreeSpaceParams
from rigbench.algorithms.slam.occupancy import OccupancyParams
from rigbench.algorithms.slam.pipeline import NodeOutput, NodeParams, SlamNode
from rigbench.algorithms.types import Commands, Observation
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.slam.calibration import ensure_calibration

EXPLORER_STREAM = 4005  # the explorer's random stream, beside the run's seed


@dataclass(frozen=True, slots=True, eq=False)
class SlamHostOutput:
    """What the host hands the scorer and the recording at a tick: the node's state and, in the closed loop, the
    navigator's step (algorithms/navigation/navigator.py)."""

    node: NodeOutput
    nav: NavReport | None = None


def occupancy_params(ctx: RunContext) -> OccupancyParams:
    slam = ctx.spec.slam
    return OccupancyParams(resolution_m=slam.map_resolution_m, **slam.occupancy)


def node_params(ctx: RunContext) -> NodeParams:
    """The node's parameters: the file's, and the robot's body for the floor model's driven-over training (the body
    a robot's node knows from its own model, as the navigator does)."""
    from rigbench.algorithms.navigation.footprint import Footprint
    from rigbench.sim.robot_spec import ROBOT_SPECS

    slam = ctx.spec.slam
    entries = {c.name: c for c in ctx.spec.cameras}
    robot = ROBOT_SPECS[ctx.spec.world.robot]
    footprint = Footprint.of_body(robot.body_length_m, robot.body_width_m, robot.body_centre_x_m)
    body = (footprint.front_m, footprint.rear_m, footprint.half_width_m)
    floor = tuple((name, replace(FreeSpaceParams.for_preset(entries[name].floor_preset),
                                 **{"driven_body_m": body, **slam.free_space}))
                  for name in slam.floor_cameras)
    return NodeParams(floor=floor, variants=tuple((k, tuple(v)) for k, v in slam.variants.items()),
                      primary=slam.primary, slam=SlamParams(**slam.method),
                      occupancy=occupancy_params(ctx))


def nav_node(ctx: RunContext) -> NavNode:
    """The navigator within the robot's limits (sim/robot_spec.py): DWA, the global planner (unknown floor allowed
    at a cost: the map is built on the way, in both modes), and the goals (the file's points, or exploration)."""
    from rigbench.algorithms.navigation.dwa import DwaParams, DynamicWindow
    from rigbench.algorithms.navigation.explore import Explorer, ExplorerParams
    from rigbench.algorithms.navigation.footprint import Footprint
    from rigbench.algorithms.navigation.navigator import Navigator, NavigatorParams
    from rigbench.algorithms.navigation.planner import GridPlanner
    from rigbench.sim.robot_spec import ROBOT_SPECS

    spec = ctx.spec
    nav = spec.slam.nav
    robot = ROBOT_SPECS[spec.world.robot]
    dwa = DwaParams(max_omega_rad_s=robot.max_yaw_rate_rad_s, max_accel_m_s2=robot.max_accel_m_s2,
                    max_yaw_accel_rad_s2=robot.max_yaw_accel_rad_s2, goal_tolerance_m=nav.goal_tolerance_m,
                    footprint=Footprint.of_body(robot.body_length_m, robot.body_width_m, robot.body_centre_x_m),
                    brake_to_stop=nav.brake == "stop", per_point_margin=nav.per_point_margin)
    explorer_params = ExplorerParams()
    planner_params = explorer_params.planner
    if nav.plan_near_goal:  # a cell planned to instead must lie within the navigator's own tolerance of the goal
        planner_params = replace(planner_params, goal_tolerance_m=nav.goal_tolerance_m - 0.5 * planner_params.cell_m)
    planner = GridPlanner(planner_params)
    if nav.mode == "explore":
        goals = Explorer(explorer_params, np.random.default_rng([ctx.seed, EXPLORER_STREAM]))
    else:
        goals = [tuple(g) for g in nav.goals_xy_m]
    navigator_params = NavigatorParams(goal_time_limit_s=nav.goal_timeout_s, stop_without_goal=nav.stop_without_goal,
                                       dwa_velocity=nav.dwa_velocity, brake_from_command=nav.brake == "commanded")
    navigator = Navigator(navigator_params, planner, DynamicWindow(dwa), goals)
    prior = None
    if nav.prior_map is not None:
        from rigbench.scenarios.families.slam.map_io import load_prior_map

        prior = load_prior_map(spec, spec.name)
    return NavNode(navigator, tuple(spec.slam.floor_cameras),
                   NavNodeParams(control_period_s=dwa.control_period_s,
                                 cover_xy_m=tuple((float(x), float(y)) for x, y in nav.goals_xy_m),
                                 plan_on_shadow=nav.plan_on_shadow),
                   occupancy_params(ctx), prior)


class SlamHost:
    def __init__(self, ctx: RunContext) -> None:
        spec = ctx.spec
        entries = {c.name: c for c in spec.cameras}
        homographies = {name: ensure_calibration(spec.world.robot, entries[name]) for name in spec.slam.floor_cameras}
        self.node = SlamNode(node_params(ctx), ctx.calibration, homographies)
        self.navigator = nav_node(ctx) if spec.slam.nav is not None else None

    def step(self, obs: Observation) -> SlamHostOutput | None:
        out = self.node.step(obs)
        if out is None:
            return None
        nav = self.navigator.observe(out) if self.navigator is not None else None
        return SlamHostOutput(out, nav)

    def commands(self) -> Commands:
        if self.navigator is None:
            return Commands()
        return Commands(wheels=self.navigator.command())

"""The SLAM part of a scenario file: the `slam` section and what it resolves to (paper 004).

Light on purpose (pydantic only): the loader validates with it before anything is built. What the section says:
- `floor_cameras`: the downward floor cameras (`floor_camera` presets) whose frames become free-space maps; the
  first is the primary one (its local maps are aligned at loop closures and feed navigation). Two of them, one
  `near` and one `far`, compare the paper's two downward angles on the same drive (Fig. 5 bottom, Fig. 6).
- `variants`: named sets of loop-closure cameras, each run as its own back end on the same frames (Fig. 5: front
  only, front + back; section III-A: the four-corner rig). An odometry-only back end (no loop closure) always runs
  beside them as the baseline.
- `primary`: the variant whose poses anchor the free-space maps and drive navigation; its metrics carry no suffix.
- `method`, `free_space`, `occupancy`: the methods' parameters (the dataclasses in algorithms/slam/ document each).
- `nav`: the closed loop (scorer `nav`): goal-directed between given points, or autonomous exploration.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from rigbench.scenarios.cameras import camera_spec
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families.base import LoadOptions, Section
from rigbench.scenarios.spec import Coord, Float, Int, ScenarioSpec

VARIANT_NAMES = ("front_back", "front", "corners")



class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class NavSpec(_Strict):
    """The closed loop of paper 004 III-E."""

    mode: Literal["goals", "explore"] = "explore"
    goals_xy_m: tuple[tuple[Coord, Coord], ...] = Field((), max_length=100, description="world x, y of the points "
                                                       "to move between, in order, repeated (mode goals)")
    goal_tolerance_m: Float = Field(0.3, gt=0, le=2.0)
    goal_timeout_s: Float = Field(90.0, gt=0, le=3600)
    prior_map: str | None = Field(None, description="a map to navigate on from the start: a name of scenarios/maps/ "
                                  "or an absolute path to a map .yaml (as a slam run writes: map_<camera>.yaml), "
                                  "built in this scene from this spawn")
    plan_on_shadow: bool = Field(False, description="the planner reads the floor hidden behind obstacles' feet "
                                 "(slam.free_space.shadow_m) as obstacle, as DWA does (NavNodeParams)")
    plan_near_goal: bool = Field(False, description="a goal the map puts in or near an obstacle, or cuts off, is "
                                 "planned to at the nearest reachable cell within goal_tolerance_m less half a "
                                 "planning cell (PlannerParams.goal_tolerance_m; ours)")
    brake: Literal["measured", "stop", "commanded"] = Field(
        "measured", description="DWA's brake: the measured speed less one period's deceleration, a stop that the "
        "drive slews at its acceleration limits (DwaParams.brake_to_stop; ours), or the navigator's last command less "
        "one period's deceleration (NavigatorParams.brake_from_command; ours)")
    stop_without_goal: bool = Field(False, description="with no goal (one given up, the wait before the next, done) "
                                    "command a stop, which the drive slews at its acceleration limits, instead of "
                                    "DWA's brake (NavigatorParams.stop_without_goal; ours)")
    dwa_velocity: Literal["measured", "commanded"] = Field("measured", description="the velocity DWA's window and "
                                                          "brake start from: the odometry's (lagging the wheels) "
                                                          "or the navigator's last command, the drive's set-point "
                                                          "(NavigatorParams.dwa_velocity; ours)")
    per_point_margin: bool = Field(False, description="a body already within DWA's margin of some obstacle points "
                                   "may keep its clearance to those points only, each its own, and keeps the margin "
                                   "to all others (DwaParams.per_point_margin; ours)")


class SlamSpec(_Strict):
    floor_cameras: tuple[str, ...] = Field(("floor",), min_length=1, max_length=2)
    variants: dict[Literal[VARIANT_NAMES], tuple[str, ...]] = Field(  # type: ignore[valid-type]
        default_factory=lambda: {"front_back": ("front", "back")})
    primary: Literal[VARIANT_NAMES] = "front_back"  # type: ignore[valid-type]
    method: dict[str, Any] = Field(default_factory=dict, description="SlamParams fields (algorithms/slam/backend.py)")
    free_space: dict[str, Any] = Field(default_factory=dict,
                                       description="FreeSpaceParams fields (algorithms/slam/free_space.py)")
    occupancy: dict[str, Any] = Field(default_factory=dict,
                                      description="OccupancyParams fields (algorithms/slam/occupancy.py)")
    map_resolution_m: Float = Field(0.02, ge=0.01, le=0.2, description="the global map's cells")
    checkpoints: Int = Field(8, ge=1, le=100, description="Table I: seeded positions compared with the truth")
    nav: NavSpec | None = None


SECTIONS: dict[str, Section] = {"slam": Section(SlamSpec)}


def _check_fields(file: str, field: str, given: dict[str, Any], cls: type, skip: tuple[str, ...] = ()) -> None:
    names = {f.name for f in dataclasses.fields(cls)} - set(skip)
    for key, value in given.items():
        if key not in names:
            raise ScenarioError(file, f"{field}.{key}", f"unknown parameter; expected one of {', '.join(sorted(names))}")
        if not isinstance(value, (int, float, bool, str)):
            raise ScenarioError(file, f"{field}.{key}", f"expected a number, a flag or a name, got {value!r}")


def validate(spec: ScenarioSpec, file: str, options: LoadOptions) -> None:
    slam: SlamSpec = spec.slam
    cameras = {c.name: c for c in spec.cameras}
    if spec.world.robot is None:
        raise ScenarioError(file, "world.robot", "SLAM needs a robot carrying the cameras and wheel odometry")
    for i, name in enumerate(slam.floor_cameras):
        cam = cameras.get(name)
        if cam is None:
            raise ScenarioError(file, f"slam.floor_cameras[{i}]", f"no camera {name!r} among `cameras:` "
                                f"({', '.join(cameras) or 'none'})")
        if cam.preset != "floor_camera":
            raise ScenarioError(file, f"slam.floor_cameras[{i}]", f"camera {name!r} must be a `floor_camera` preset")
    if len(set(slam.floor_cameras)) != len(slam.floor_cameras):
        raise ScenarioError(file, "slam.floor_cameras", "a camera is listed twice")
    if not slam.variants:
        raise ScenarioError(file, "slam.variants", "name at least one set of loop-closure cameras")
    for variant, names in slam.variants.items():
        if not names:
            raise ScenarioError(file, f"slam.variants.{variant}", "expected at least one camera")
        for i, name in enumerate(names):
            cam = cameras.get(name)
            if cam is None:
                raise ScenarioError(file, f"slam.variants.{variant}[{i}]", f"no camera {name!r} among `cameras:`")
            if cam.preset is not None or cam.mount == "world":
                raise ScenarioError(file, f"slam.variants.{variant}[{i}]", f"camera {name!r} must be a camera on "
                                    "the robot given in full (mount, yaw), not a preset or a world camera")
    rates = {name: camera_spec(cameras[name]).rate_hz
             for name in (*slam.floor_cameras, *(n for names in slam.variants.values() for n in names))}
    if len(set(rates.values())) > 1:
        raise ScenarioError(file, "slam", "the floor and loop-closure cameras must share one frame rate (a vertex's "
                            f"local map is taken at the vertex's instant); got {rates}")
    if slam.primary not in slam.variants:
        raise ScenarioError(file, "slam.primary", f"{slam.primary!r} is not among slam.variants "
                            f"({', '.join(slam.variants)})")
    from rigbench.algorithms.slam.backend import SlamParams
    from rigbench.algorithms.slam.free_space import FreeSpaceParams
    from rigbench.algorithms.slam.occupancy import OccupancyParams
    from rigbench.algorithms.slam.types import SlamInputError

    if "driven_body_m" in slam.free_space:
        raise ScenarioError(file, "slam.free_space.driven_body_m", "is the robot's body, which the host takes from "
                            "world.robot; it is not set in a file")
    _check_fields(file, "slam.method", slam.method, SlamParams)
    _check_fields(file, "slam.free_space", slam.free_space, FreeSpaceParams,
                  skip=("x_min_m", "x_max_m", "half_width_m"))
    _check_fields(file, "slam.occupancy", slam.occupancy, OccupancyParams, skip=("resolution_m",))
    # The values as the run will take them, so that one out of range exits 2 here, before any simulation.
    for field, build in (("slam.method", lambda: SlamParams(**slam.method)),
                         ("slam.free_space", lambda: [dataclasses.replace(
                             FreeSpaceParams.for_preset(cameras[n].floor_preset), **slam.free_space)
                             for n in slam.floor_cameras]),
                         ("slam.occupancy", lambda: OccupancyParams(resolution_m=slam.map_resolution_m,
                                                                    **slam.occupancy))):
        try:
            build()
        except (SlamInputError, TypeError, ValueError) as err:
            raise ScenarioError(file, field, str(err)) from err
    nav = slam.nav
    if spec.scorer == "nav" and nav is None:
        raise ScenarioError(file, "slam.nav", "the nav scorer needs a `slam.nav` section (mode: goals or explore)")
    if nav is not None:
        if spec.scorer != "nav":
            raise ScenarioError(file, "slam.nav", "navigation is scored by `scorer: nav`")
        if spec.motion.kind != "stand":
            raise ScenarioError(file, "motion", "navigation drives the robot itself; leave `motion:` out")
        if nav.mode == "goals" and len(nav.goals_xy_m) < 2:
            raise ScenarioError(file, "slam.nav.goals_xy_m", "mode goals needs at least two points to move between")
        if nav.mode == "explore" and nav.goals_xy_m:
            raise ScenarioError(file, "slam.nav.goals_xy_m", "mode explore chooses its own goals; remove the list")
        bounds = scene_floor_bounds(spec.world.scene)
        prior = None
        if nav.prior_map is not None:
            from rigbench.scenarios.families.slam.map_io import load_prior_map

            prior = load_prior_map(spec, file)
        for i, (x, y) in enumerate(nav.goals_xy_m):
            if bounds is not None and not (bounds[0] < x < bounds[2] and bounds[1] < y < bounds[3]):
                raise ScenarioError(file, f"slam.nav.goals_xy_m[{i}]", f"goal ({x:g}, {y:g}) is outside the map of "
                                    f"scene {spec.world.scene!r} (x in [{bounds[0]:g}, {bounds[2]:g}], "
                                    f"y in [{bounds[1]:g}, {bounds[3]:g}])")
            if prior is not None:
                _check_goal_on_map(file, i, x, y, prior)


def _check_goal_on_map(file: str, i: int, x: float, y: float, prior) -> None:
    """A goal the prior map places inside an obstacle cannot be reached: refused before the run."""
    from rigbench.algorithms.slam.types import OBSTACLE

    g = prior.geometry
    r, c = g.cell_of(x, y)
    if 0 <= r < g.shape[0] and 0 <= c < g.shape[1] and prior.labels[r, c] == OBSTACLE:
        raise ScenarioError(file, f"slam.nav.goals_xy_m[{i}]", f"goal ({x:g}, {y:g}) is on an obstacle of the prior "
                            "map; move it onto free floor")


def scene_floor_bounds(scene: str) -> tuple[float, float, float, float] | None:
    """x0, y0, x1, y1 of the scene's floor plane (its half sizes about its centre), or None without one."""
    import xml.etree.ElementTree as ET

    from rigbench.sim.assets import scene_path

    root = ET.parse(scene_path(scene)).getroot()
    for worldbody in root.iter("worldbody"):
        for geom in worldbody.findall("geom"):
            if geom.get("type") == "plane" and geom.get("name") == "floor":
                pos = [float(v) for v in (geom.get("pos") or "0 0 0").split()]
                size = [float(v) for v in (geom.get("size") or "0 0 0").split()]
                return (pos[0] - size[0], pos[1] - size[1], pos[0] + size[0], pos[1] + size[1])
    return None

"""From a validated ScenarioSpec to the simulator: typed configurations, camera naming, and the one world builder
that `rigbench run` and `rigbench snapshot` share (scene, robot, rig, cameras, the scenario's objects and people)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from rigbench.scenarios.families.base import TruthRequest
from rigbench.scenarios.cameras import camera_spec, resolve_camera, rig_config
from rigbench.scenarios.spec import ScenarioSpec
from rigbench.sim.odometry import EncoderParams
from rigbench.sim.robot_spec import ROBOT_SPECS
from rigbench.sim.sensors import SensorConfig
from rigbench.sim.world import World, WorldConfig, compile_mjcf, compose


def world_config(spec: ScenarioSpec, *, sensor_visuals: bool = True) -> WorldConfig:
    """The world of a scenario (the offscreen buffer is sized by sim for the views its sensors render)."""
    return WorldConfig(scene=spec.world.scene, robot=spec.world.robot, spawn=spec.world.spawn, rig=rig_config(spec),
                       cameras=tuple(camera_spec(c) for c in spec.cameras), timestep_s=spec.world.timestep_s,
                       sensor_visuals=sensor_visuals, mounts=mount_configs(spec))


def mount_configs(spec: ScenarioSpec) -> tuple:
    """The scenario's camera carts and tripods (sim/carts.py)."""
    if not spec.world.mounts:
        return ()
    from rigbench.sim.carts import MountConfig

    return tuple(MountConfig(m.name, m.kind, (float(m.start[0]), float(m.start[1])), m.start_yaw_deg,
                             height_m=m.height_m, start_tilt_deg=m.start_tilt_deg, slip_std=m.slip_std)
                 for m in spec.world.mounts)


def sensor_config(spec: ScenarioSpec, truth: TruthRequest = TruthRequest()) -> SensorConfig:
    """The scenario's sensors and noise, rendering the truth that is asked for (and segmentation if the file asks)."""
    odo = spec.odometry
    ticks = odo.ticks_per_rev
    if ticks is None and spec.world.robot is not None:
        ticks = ROBOT_SPECS[spec.world.robot].ticks_per_wheel_rev
    encoder_noise = dict(scale_error_left=odo.scale_error_left, scale_error_right=odo.scale_error_right,
                         slip_sigma=odo.slip_sigma)
    encoders = EncoderParams(ticks_per_rev=ticks, **encoder_noise) if ticks else EncoderParams(**encoder_noise)
    s = spec.sensors
    return SensorConfig(encoders=encoders, odometry_rate_hz=odo.rate_hz, laser=s.laser, laser_rate_hz=s.laser_rate_hz,
                        sonar=s.sonar, sonar_rate_hz=s.sonar_rate_hz, grey_noise_sigma=s.grey_noise_sigma,
                        truth_segmentation=s.segmentation or truth.segmentation or truth.people,
                        truth_depth=truth.true_depth, truth_people=truth.people)


def waypoints_xy(spec: ScenarioSpec, world: World) -> np.ndarray:
    """(N, 2) waypoints: given in the file, or the scene's sites with the given name prefix, in name order."""
    wp = spec.motion.waypoints
    if isinstance(wp, str):
        names = sorted(world.model.site(i).name for i in range(world.model.nsite)
                       if world.model.site(i).name.startswith(wp))
        return np.array([world.data.site(n).xpos[:2] for n in names])
    return np.asarray(wp, dtype=np.float64)


def scene_sites_xy(scene: str) -> dict[str, tuple[float, float]]:
    """Floor position of every site placed directly in the scene's worldbody (where the named markers live)."""
    import xml.etree.ElementTree as ET

    from rigbench.sim.assets import scene_path

    root = ET.parse(scene_path(scene)).getroot()
    out = {}
    for worldbody in root.iter("worldbody"):
        for site in worldbody.findall("site"):
            pos = [float(v) for v in (site.get("pos") or "0 0 0").split()]
            out[site.get("name")] = (pos[0], pos[1])
    return out


def people_configs(spec: ScenarioSpec, seed: int, camera_names: Mapping[str, str]) -> tuple:
    """The scenario's people as sim.people configurations, with this seed's timing and speed jitter applied.

    The jitter has its own random stream (scenario, seed, "people/jitter"), so it never shifts sensor noise."""
    if not spec.people.persons:
        return ()
    from rigbench.sim import people as P
    from rigbench.sim.seeding import rng_for

    sites = scene_sites_xy(spec.world.scene)
    names = camera_names  # sensor name -> compiled MuJoCo camera name (sim.world.WorldNames.cameras)
    rng = rng_for(spec.name, seed, "people/jitter")
    jitter_t, jitter_v = spec.people.timing_jitter_s, spec.people.speed_jitter

    def xy(value):
        return sites[value] if isinstance(value, str) else (float(value[0]), float(value[1]))

    def camera(name):
        return names[resolve_camera(spec, name)]

    out = []
    for person in spec.people.persons:
        dt = float(rng.uniform(-jitter_t, jitter_t)) if jitter_t > 0 else 0.0
        scale = 1.0 + (float(rng.uniform(-jitter_v, jitter_v)) if jitter_v > 0 else 0.0)
        actions = []
        for a in person.actions:
            if a.do == "walk":
                actions.append(P.Walk(to_xy_m=xy(a.to) if a.to is not None else None, speed_m_s=a.speed_m_s * scale,
                                      to_camera=camera(a.to_camera) if a.to_camera else None,
                                      distance_m=a.distance_m))
            elif a.do == "stand":
                actions.append(P.Stand(a.duration_s))
            elif a.do == "turn":
                actions.append(P.Turn(yaw_deg=a.yaw_deg, face_camera=camera(a.face_camera) if a.face_camera else None,
                                      rate_deg_s=a.rate_deg_s))
            elif a.do == "raise_hand":
                actions.append(P.RaiseHand(a.duration_s, side=a.side))
            elif a.do == "cover_lens":
                actions.append(P.CoverLens(camera(a.camera), a.duration_s, distance_m=a.distance_m,
                                           tremble_mm=a.tremble_mm, tremble_hz=a.tremble_hz))
            elif a.do == "wait_until":
                actions.append(P.WaitUntil(max(0.0, a.t_s + dt)))
            elif a.do == "loiter":
                actions.append(P.Loiter(a.duration_s, a.radius_m, speed_m_s=a.speed_m_s * scale))
            elif a.do == "fall":
                actions.append(P.Fall(a.duration_s))
            elif a.do == "lie_down":
                actions.append(P.LieDown(a.bench, a.duration_s, speed_m_s=a.speed_m_s * scale, sit_s=a.sit_s,
                                         lie_s=a.lie_s))
            elif a.do == "get_up":
                actions.append(P.GetUp(a.duration_s))
            elif a.do == "pick":
                actions.append(P.Pick(a.body))
            elif a.do == "place":
                actions.append(P.Place(xy(a.to), a.height_m))
        wear = person.clothing
        out.append(P.PersonConfig(name=person.name, start_xy_m=xy(person.start), start_yaw_deg=person.start_yaw_deg,
                                  height_m=person.height_m, start_s=max(0.0, person.start_s + dt),
                                  actions=tuple(actions), shirt_rgba=(*wear.shirt_rgb, 1.0),
                                  trousers_rgba=(*wear.trousers_rgb, 1.0),
                                  clothing=P.Clothing(wear.pattern, wear.scale_m, (*wear.pattern_rgb, 1.0)),
                                  eye_chart=person.eye_chart))
    return tuple(out)



@dataclass(frozen=True, slots=True, eq=False)
class BuiltWorld:
    """A compiled world with the scenario's people in it, and their configurations (for sim.people.People)."""

    world: World
    persons: tuple


def build_world(spec: ScenarioSpec, seed: int) -> BuiltWorld:
    """The world a scenario runs in, with this seed's people: what `run` and `snapshot` both render."""
    config = world_config(spec)
    root, names = compose(config)
    if spec.objects:
        from rigbench.sim.objects import ObjectPlacement, add_objects

        add_objects([ObjectPlacement(o.name, o.kind, o.xy[0], o.xy[1], o.yaw_deg) for o in spec.objects])(root)
    persons = people_configs(spec, seed, names.cameras)
    if persons:
        from rigbench.sim.people import attach_people

        attach_people(persons)(root)
    return BuiltWorld(World(compile_mjcf(root), names, config), persons)

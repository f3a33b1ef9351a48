"""Where the objects stand and the route that circles them (paper 003, III-B), drawn from the run's seed.

`orbits`: one object of each kind on a grid (`spacing_m` apart, `columns` wide, centred on the room's origin), each
turned by a seeded yaw. Each pass: a seeded start bearing, radius and number of frames (uniform in [min, max]); the
arc's length is what that many frames take at the run's speed and the camera's rate. The camera looks to the
robot's left, so the robot circles counter-clockwise with the object at the circle's centre.

The route between passes never comes near an object: from an arc's end it goes radially out to the cell's inner
ring (`0.48 spacing` from the object), then along the edges of the grid cells (half a spacing from every object) to
the next object's ring, and radially in to its start. Cells are visited in serpentine order, so consecutive cells
share an edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rigbench.scenarios.spec import ObjectEntry, ScenarioSpec
from rigbench.sim.seeding import rng_for

ARC_STEP_RAD = math.radians(10.0)  # waypoints along an arc: the follower steers through 10 deg corners at speed


@dataclass(frozen=True, slots=True)
class Pass:
    """One planned circling of one object."""

    instance: str
    kind: str
    centre_xy: tuple[float, float]
    radius_m: float
    start_bearing_rad: float
    arc_rad: float
    frames: int


@dataclass(frozen=True, slots=True)
class OrbitPlan:
    objects: tuple[ObjectEntry, ...]
    passes: tuple[Pass, ...]
    waypoints_xy: tuple[tuple[float, float], ...]
    speed_m_s: float
    start_pose: tuple[float, float, float]  # x, y, yaw_deg of the robot at the first pass's start, on its tangent


def _grid(n: int, columns: int, spacing: float) -> list[tuple[float, float]]:
    rows = math.ceil(n / columns)
    cols = min(n, columns)
    out = []
    for i in range(n):
        r, c = divmod(i, columns)
        if r % 2 == 1:  # serpentine: consecutive cells are neighbours
            c = cols - 1 - c
        out.append(((c - (cols - 1) / 2) * spacing, ((rows - 1) / 2 - r) * spacing))
    return out


def _corners(centre: tuple[float, float], half: float) -> list[np.ndarray]:
    cx, cy = centre
    return [np.array([cx + sx * half, cy + sy * half]) for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]


def _nearest_corner(centre, half, bearing):
    corners = _corners(centre, half)
    angles = [math.atan2(c[1] - centre[1], c[0] - centre[0]) for c in corners]
    return int(np.argmin([abs(math.remainder(a - bearing, 2 * math.pi)) for a in angles])), corners


def _corner_walk(centre, half, i_from: int, i_to: int) -> list[np.ndarray]:
    """Corners of one cell from index i_from to i_to, the shorter way round (corners are in angular order)."""
    corners = _corners(centre, half)
    forward = (i_to - i_from) % 4
    step = 1 if forward <= 2 else -1
    out, i = [corners[i_from]], i_from
    while i != i_to:
        i = (i + step) % 4
        out.append(corners[i])
    return out


def orbit_plan(spec: ScenarioSpec, seed: int, kinds: tuple[str, ...], camera_rate_hz: float) -> OrbitPlan:
    orbit = spec.recognition.orbit
    rng = rng_for(spec.name, seed, "recognition/layout")
    speed = orbit.speed_m_s + (float(rng.uniform(-orbit.speed_jitter_m_s, orbit.speed_jitter_m_s))
                               if orbit.speed_jitter_m_s > 0 else 0.0)
    spacing, half = orbit.spacing_m, orbit.spacing_m / 2
    ring = 0.48 * spacing
    centres = _grid(len(kinds), orbit.columns, spacing)
    objects, passes = [], []
    for kind, centre in zip(kinds, centres):
        yaw = float(rng.uniform(-180.0, 180.0))
        objects.append(ObjectEntry(name=kind, kind=kind, xy=centre, yaw_deg=round(yaw, 3)))
        radius = orbit.radius_m + (float(rng.uniform(-orbit.radius_jitter_m, orbit.radius_jitter_m))
                                   if orbit.radius_jitter_m > 0 else 0.0)
        frames = int(rng.integers(orbit.min_observations, orbit.max_observations + 1))
        # frames at the camera's rate along the arc: (frames - 1) intervals plus a little so the last one is taken
        arc = min(2 * math.pi, (frames - 0.5) * speed / camera_rate_hz / radius)
        start = float(rng.uniform(-math.pi, math.pi))
        passes.append(Pass(kind, kind, centre, radius, start, arc, frames))
    waypoints: list[np.ndarray] = []
    previous: tuple[Pass, int] | None = None  # the last pass and the corner index it left its cell by
    for p in passes:
        c = np.array(p.centre_xy)
        start_dir = np.array([math.cos(p.start_bearing_rad), math.sin(p.start_bearing_rad)])
        i_in, corners_in = _nearest_corner(p.centre_xy, half, p.start_bearing_rad)
        if previous is not None:
            q, i_out = previous
            shared = [i for i, k in enumerate(_corners(p.centre_xy, half))
                      if any(np.allclose(k, k2) for k2 in _corners(q.centre_xy, half))]
            # the shared corner nearer to where the last cell was left, reached along the last cell's edges
            last_corners = _corners(q.centre_xy, half)
            j = min(shared, key=lambda i: float(np.linalg.norm(_corners(p.centre_xy, half)[i] - last_corners[i_out])))
            shared_xy = _corners(p.centre_xy, half)[j]
            j_last = next(i for i, k in enumerate(last_corners) if np.allclose(k, shared_xy))
            waypoints += _corner_walk(q.centre_xy, half, i_out, j_last)[1:]
            waypoints += _corner_walk(p.centre_xy, half, j, i_in)[1:]
        waypoints.append(c + ring * start_dir)
        n_arc = max(1, math.ceil(p.arc_rad / ARC_STEP_RAD))
        for k in range(n_arc + 1):
            b = p.start_bearing_rad + p.arc_rad * k / n_arc
            waypoints.append(c + p.radius_m * np.array([math.cos(b), math.sin(b)]))
        end = p.start_bearing_rad + p.arc_rad
        waypoints.append(c + ring * np.array([math.cos(end), math.sin(end)]))
        i_out, corners = _nearest_corner(p.centre_xy, half, end)
        waypoints.append(corners[i_out])
        previous = (p, i_out)
    first = passes[0]
    c0 = np.array(first.centre_xy)
    ring_xy = c0 + ring * np.array([math.cos(first.start_bearing_rad), math.sin(first.start_bearing_rad)])
    # Start on the first ring point, facing the object (the follower turns onto the radius first).
    heading = math.degrees(math.atan2(c0[1] - ring_xy[1], c0[0] - ring_xy[0]))
    route = tuple((round(float(x), 4), round(float(y), 4)) for x, y in waypoints[1:])
    start = (round(float(ring_xy[0]), 4), round(float(ring_xy[1]), 4), round(heading, 3))
    return OrbitPlan(tuple(objects), tuple(passes), route, speed, start)


def jittered(spec: ScenarioSpec, seed: int) -> tuple[ObjectEntry, ...]:
    """layout `given`: the file's objects, each moved and turned by the seeded jitter."""
    jitter = spec.recognition.jitter
    if jitter.xy_m == 0 and jitter.yaw_deg == 0:
        return tuple(spec.objects)
    rng = rng_for(spec.name, seed, "recognition/layout")
    out = []
    for obj in spec.objects:
        dx, dy = (rng.uniform(-jitter.xy_m, jitter.xy_m, 2) if jitter.xy_m > 0 else (0.0, 0.0))
        dyaw = float(rng.uniform(-jitter.yaw_deg, jitter.yaw_deg)) if jitter.yaw_deg > 0 else 0.0
        out.append(obj.model_copy(update={"xy": (round(obj.xy[0] + float(dx), 4), round(obj.xy[1] + float(dy), 4)),
                                          "yaw_deg": round(math.remainder(obj.yaw_deg + dyaw, 360.0), 3)}))
    return tuple(out)

"""The seeded orbit layout (scenarios/families/recognition/layout.py): every pass as planned, and a route that never
comes near an object, for any seed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.scenarios.loader import load
from rigbench.scenarios.families.recognition.layout import orbit_plan

KINDS = tuple(f"kind_{i}" for i in range(20))
ROBOT_RADIUS_M = 0.3


def _segment_distance(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(c - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(a + t * ab - c))


@pytest.mark.parametrize("seed", range(6))
def test_the_route_circles_every_object_and_keeps_clear(seed: int) -> None:
    spec = load("recognition/orbits")
    plan = orbit_plan(spec, seed, KINDS, camera_rate_hz=3.0)
    orbit = spec.recognition.orbit
    assert len(plan.objects) == len(plan.passes) == 20
    assert abs(plan.speed_m_s - orbit.speed_m_s) <= orbit.speed_jitter_m_s + 1e-9
    route = np.array([plan.start_pose[:2], *plan.waypoints_xy])
    for p in plan.passes:
        assert orbit.min_observations <= p.frames <= orbit.max_observations
        assert abs(p.radius_m - orbit.radius_m) <= orbit.radius_jitter_m + 1e-9
        # the arc takes the planned frames at the camera's rate
        assert p.arc_rad * p.radius_m / plan.speed_m_s * 3.0 == pytest.approx(p.frames - 0.5, rel=1e-6)
        centre = np.array(p.centre_xy)
        closest = min(_segment_distance(route[i], route[i + 1], centre) for i in range(len(route) - 1))
        # nothing of the route comes closer than the orbit itself (the largest footprint is under 0.6 m)
        assert closest >= p.radius_m - 0.05 - 1e-9, (p.kind, closest)
        assert closest - ROBOT_RADIUS_M > 0.6
    centres = np.array([p.centre_xy for p in plan.passes])
    gaps = np.linalg.norm(centres[:, None] - centres[None], axis=2) + np.eye(20) * 1e9
    assert gaps.min() == pytest.approx(orbit.spacing_m)


def test_the_layout_is_the_seeds() -> None:
    spec = load("recognition/orbits")
    a, b = orbit_plan(spec, 3, KINDS, 3.0), orbit_plan(spec, 3, KINDS, 3.0)
    c = orbit_plan(spec, 4, KINDS, 3.0)
    assert a == b
    assert a.passes != c.passes and [o.yaw_deg for o in a.objects] != [o.yaw_deg for o in c.objects]


def test_start_pose_faces_the_first_object() -> None:
    spec = load("recognition/orbits")
    plan = orbit_plan(spec, 0, KINDS, 3.0)
    x, y, yaw_deg = plan.start_pose
    cx, cy = plan.passes[0].centre_xy
    assert math.degrees(math.atan2(cy - y, cx - x)) == pytest.approx(yaw_deg, abs=1e-2)

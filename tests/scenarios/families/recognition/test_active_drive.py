"""The closed-loop drive of recognition runs (scenarios/families/recognition/mission.py): the mission cut from the
seeded plan, and a short run in the simulator with the robot driving itself."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.scenarios.families.recognition.layout import orbit_plan
from rigbench.scenarios.families.recognition.mission import mission_from_plan
from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run

KINDS = tuple(f"kind_{i}" for i in range(20))


@pytest.mark.parametrize("seed", range(4))
def test_the_mission_is_the_plans_passes_and_lanes(seed: int) -> None:
    spec = load("recognition/orbits")
    plan = orbit_plan(spec, seed, KINDS, camera_rate_hz=3.0)
    mission = mission_from_plan(plan, spec.recognition.orbit.spacing_m)
    assert len(mission.passes) == len(plan.passes) and mission.speed_m_s == plan.speed_m_s
    half = 0.5 * spec.recognition.orbit.spacing_m
    for i, (m, p) in enumerate(zip(mission.passes, plan.passes)):
        c = np.array(p.centre_xy)
        assert m.centre_xy_odom == p.centre_xy and m.radius_m == p.radius_m
        assert m.budget_m == pytest.approx(p.arc_rad * p.radius_m)
        # the transit ends on the ring at the start bearing
        ring = np.array(m.transit_xy_odom[-1]) - c
        assert np.linalg.norm(ring) == pytest.approx(m.ring_radius_m, abs=1e-3)
        assert math.atan2(ring[1], ring[0]) == pytest.approx(p.start_bearing_rad, abs=1e-3)
        assert sorted(np.abs(np.array(m.corners_xy_odom) - c).ravel()) == pytest.approx([half] * 8)
        if i == 0:
            assert m.transit_xy_odom == (plan.start_pose[:2],)
        else:
            # it starts at a corner of the last cell, and nothing of it comes near any object
            assert m.transit_xy_odom[0] in mission.passes[i - 1].corners_xy_odom
            centres = np.array([q.centre_xy for q in plan.passes])
            points = np.array(m.transit_xy_odom)
            assert np.min(np.linalg.norm(points[:, None] - centres[None], axis=2)) >= m.ring_radius_m - 1e-3


SHORT = ["recognition.objects=[trash_can, box_small, penguin]", "recognition.orbit.kinds=[trash_can, penguin]",
         "recognition.orbit.min_observations=8", "recognition.orbit.max_observations=10",
         "recognition.orbit.spacing_m=4.0", "duration_s=50"]


@pytest.mark.slow
def test_a_short_closed_loop_run_completes_its_passes_without_collisions(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("RIGBENCH_CACHE", str(tmp_path / "cache"))
    spec = load("recognition/active", SHORT)
    assert spec.recognition.drive == "active"
    result = run(spec, seed=1)
    assert result.status != "error", result.traceback
    m = result.metrics
    assert m["passes_completed"] == 2 and m["collisions"] == 0 and m["frames_ratio_min"] == 1.0
    assert "route_completed" not in m  # no scripted route: the robot drove itself
    plan_budget = sum(p.budget_m for p in mission_from_plan(
        orbit_plan(spec, 1, ("trash_can", "penguin"), 3.0), 4.0).passes)
    # the true path on the orbits is the budgets (driven on odometry: within its drift and the phase's last step)
    assert m["orbit_path_m"] == pytest.approx(plan_budget, rel=0.05)
    assert m["tracks_scored"] >= 1 and 0.0 <= m["object_accuracy_multi_odom_track"] <= 1.0

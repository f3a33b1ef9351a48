"""The closed loop and the family seam, end to end: a toy family (tests/scenarios/toy_family/family.py, registered
only in a test registry) whose host drives the robot in a circle and points a PTZ camera at a world point, run
through the real loader and runner. No generic module knows the toy family."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families import FAMILIES, FamilyRegistry
from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run
from rigbench.sim.drive import DriveController
from rigbench.sim.robot_spec import ROBOT_SPECS
from tests.scenarios.toy_family.family import FAMILY as TOY

REGISTRY = FamilyRegistry([*FAMILIES, TOY])

V_M_S, OMEGA_RAD_S = 0.3, 0.5  # a circle of radius v / omega = 0.6 m, clear of the lab's furniture
LOOK_AT_M = (0.0, 2.6, 0.72)  # the top of the lab's side table (scenes/lab.xml: side_table_top)


def _scenario(tmp_path: Path, **toy) -> Path:
    doc = {"name": "toy/closed_loop", "duration_s": 6.0, "scorer": "toy_closed_loop",
           "world": {"scene": "lab", "robot": "patrolbot"}, "rig": None,
           "cameras": [{"name": "ptz", "preset": "ptz_vcc50i", "rate_hz": 10}] if "look_at_m" in toy else [],
           "toy": toy}
    path = tmp_path / "toy.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_a_new_family_is_refused_by_the_real_registry_and_accepted_by_its_own(tmp_path: Path) -> None:
    path = _scenario(tmp_path, v_m_s=V_M_S)
    with pytest.raises(ScenarioError) as info:
        load(str(path))
    assert info.value.field == "scorer" and "toy_closed_loop" in info.value.message
    spec = load(str(path), families=REGISTRY)
    assert spec.toy.v_m_s == V_M_S  # the family's section, validated with its model
    with pytest.raises(ScenarioError) as info:
        load(str(path), ["toy.v_mps=1"], families=REGISTRY)
    assert info.value.field == "toy.v_mps"  # the family section is strict too
    with pytest.raises(ScenarioError) as info:
        load(str(path), ["toy.ptz_camera=ptz"], families=REGISTRY)
    assert info.value.field == "toy.look_at_m"  # the family's own validation


@pytest.mark.slow
def test_a_host_drives_the_robot_in_a_circle(tmp_path: Path) -> None:
    spec = load(str(_scenario(tmp_path, v_m_s=V_M_S, omega_rad_s=OMEGA_RAD_S)), families=REGISTRY)
    result = run(spec, seed=0, families=REGISTRY)
    assert result.status == "passed", result.traceback
    assert result.family == "toy"
    m = result.metrics
    # The true trajectory is the commanded circle: radius v / omega. 2 % covers the wheels' contact model on arcs
    # (tests/sim/test_drive.py measures it on straights).
    assert m["circle_radius_m"] == pytest.approx(V_M_S / OMEGA_RAD_S, rel=0.02)
    assert m["circle_residual_max_m"] < 0.01
    # Its centre is where the drive's acceleration limits put it: the robot turns at full rate before it reaches
    # full speed. Integrating the controller's own velocity profile from the spawn (the lab's centre, facing +x)
    # gives the centre the simulated robot must reach.
    cx, cy = _ideal_circle_centre(V_M_S, OMEGA_RAD_S)
    assert m["circle_centre_x_m"] == pytest.approx(cx, abs=0.03)
    assert m["circle_centre_y_m"] == pytest.approx(cy, abs=0.03)


def _ideal_circle_centre(v_m_s: float, omega_rad_s: float, settle_s: float = 2.0) -> tuple[float, float]:
    """Centre of the unicycle path the patrolbot's DriveController commands, once both speeds are reached."""
    robot = ROBOT_SPECS["patrolbot"]
    controller = DriveController(robot)
    dt_s, x, y, theta = 0.02, 0.0, 0.0, 0.0  # the runner's 50 Hz control period
    for _ in range(int(round(settle_s / dt_s))):
        state = controller.step(v_m_s, omega_rad_s, dt_s)
        x += state.v_m_s * math.cos(theta) * dt_s
        y += state.v_m_s * math.sin(theta) * dt_s
        theta += state.omega_rad_s * dt_s
    radius = v_m_s / omega_rad_s
    return x - radius * math.sin(theta), y + radius * math.cos(theta)


@pytest.mark.slow
def test_a_host_points_the_ptz_camera_at_a_target(tmp_path: Path) -> None:
    spec = load(str(_scenario(tmp_path, ptz_camera="ptz", look_at_m=list(LOOK_AT_M))), families=REGISTRY)
    result = run(spec, seed=0, families=REGISTRY)
    assert result.status == "passed", result.traceback
    m = result.metrics
    # The head pans about 65 deg left at 90 deg/s and zooms to 30 deg: after 6 s the target sits at the image centre.
    # Tolerance: the host aims from the lens's rest position while the pan and tilt axes sit a few centimetres
    # behind and below it (robots/ptz_vcc50i.xml): about 3 cm at 2.6 m, 0.7 deg, about 7 px at f = 597 px.
    assert m["target_hfov_deg"] == pytest.approx(30.0, abs=0.01)
    assert math.hypot(m["target_u_px"] - 160.0, m["target_v_px"] - 120.0) < 8.0, m

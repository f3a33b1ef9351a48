"""evo's RPE per metre (the drive family's odom_rpe_* metrics) on synthetic trajectories with a known drift."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.scenarios.families import FAMILIES
from rigbench.scenarios.families.common.trajectory import rpe_per_metre
from rigbench.scenarios.families.drive.metrics import DRIVE_METRICS


def _pose(x: float, y: float, yaw_rad: float) -> np.ndarray:
    T = np.eye(4)
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:2, 3] = [x, y]
    return T


def _straight(length_m: float = 10.0, step_m: float = 0.01):
    xs = np.arange(0.0, length_m + step_m / 2, step_m)
    return list(xs * 0.5), xs  # stamps at 2 m/s... any monotone stamps will do


def test_a_constant_scale_drift_gives_its_per_metre_value() -> None:
    stamps, xs = _straight()
    truth = [_pose(x, 0.0, 0.0) for x in xs]
    odom = [_pose(1.02 * x, 0.0, 0.0) for x in xs]  # the encoders read 2 % long: 0.02 m of error per metre
    assert rpe_per_metre(stamps, truth, odom) == pytest.approx(0.02, rel=1e-6)
    assert rpe_per_metre(stamps, truth, odom, rotation=True) == pytest.approx(0.0, abs=1e-9)


def test_a_constant_heading_drift_gives_its_degrees_per_metre() -> None:
    stamps, xs = _straight()
    truth = [_pose(x, 0.0, 0.0) for x in xs]
    odom = [_pose(x, 0.0, math.radians(1.5) * x) for x in xs]  # 1.5 degrees of heading error gained per metre
    assert rpe_per_metre(stamps, truth, odom, rotation=True) == pytest.approx(1.5, rel=1e-6)


def test_noise_free_odometry_has_no_relative_error() -> None:
    # A curved path (a circle of radius 2 m), odometry exactly the truth.
    t = np.linspace(0.0, 2 * math.pi, 2000)
    truth = [_pose(2 * math.cos(a), 2 * math.sin(a), a + math.pi / 2) for a in t]
    odom = [T.copy() for T in truth]
    assert rpe_per_metre(list(t), truth, odom) == pytest.approx(0.0, abs=1e-9)
    assert rpe_per_metre(list(t), truth, odom, rotation=True) == pytest.approx(0.0, abs=1e-9)


def test_a_path_shorter_than_a_metre_is_one_segment_and_a_standing_robot_has_none() -> None:
    stamps, xs = _straight(length_m=0.5)
    truth = [_pose(x, 0.0, 0.0) for x in xs]
    odom = [_pose(1.04 * x, 0.0, 0.0) for x in xs]
    assert rpe_per_metre(stamps, truth, odom) == pytest.approx(0.04, rel=1e-3)
    still = [_pose(0.0, 0.0, 0.0)] * 5
    assert rpe_per_metre([0, 1, 2, 3, 4], still, still) == 0.0


def test_the_drive_family_declares_rpe_and_no_longer_the_drift_percentage() -> None:
    names = {m.name: m for m in DRIVE_METRICS}
    assert "odom_drift_percent" not in names
    assert names["odom_rpe_trans_m_per_m"].worse == "higher" and names["odom_rpe_trans_m_per_m"].unit == "m"
    assert names["odom_rpe_rot_deg_per_m"].worse == "higher" and names["odom_rpe_rot_deg_per_m"].unit == "deg"
    assert FAMILIES.metric("drive", "odom_rpe_trans_m_per_m") is not None

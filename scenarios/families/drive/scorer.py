"""Scoring of driving scenarios: raw odometry against the true trajectory."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rigbench.algorithms.types import Observation
from rigbench.scenarios.families.common.trajectory import ate_translation_rmse_m, path_length_m, rpe_per_metre
from rigbench.sim.conventions import wrap_angle
from rigbench.scenarios.context import RunContext
from rigbench.sim.ground_truth import Truth

class DriveScorer:
    """Collects the odometry and the true base pose at every odometry sample."""

    def __init__(self, ctx: RunContext | None = None) -> None:
        self.stamps_s: list[float] = []
        self.T_true: list[np.ndarray] = []
        self.T_odom: list[np.ndarray] = []
        self.heading_true: list[float] = []
        self.heading_odom: list[float] = []

    def observe(self, obs: Observation, truth: Truth, output: object = None) -> dict[str, float]:
        """Per-tick series (for the recording): the current odometry error."""
        if obs.odometry is None or truth.T_world_base is None:
            return {}
        self.stamps_s.append(obs.stamp_s)
        self.T_true.append(truth.T_world_base)
        self.T_odom.append(obs.odometry.pose.as_matrix())
        self.heading_true.append(truth.base_pose.theta_rad)
        self.heading_odom.append(obs.odometry.pose.theta_rad)
        err = float(np.linalg.norm(self.T_odom[-1][:2, 3] - self.T_true[-1][:2, 3]))
        return {"odom_error_m": err}

    def finish(self, out_dir: Path | None = None) -> dict[str, float]:
        if len(self.stamps_s) < 2:
            raise RuntimeError("the drive scorer saw fewer than two odometry samples")
        drift = float(np.linalg.norm(self.T_odom[-1][:2, 3] - self.T_true[-1][:2, 3]))
        length = path_length_m(self.T_true)
        return {
            "odom_endpoint_drift_m": drift,
            "odom_ate_m": ate_translation_rmse_m(self.stamps_s, self.T_true, self.T_odom, align=False),
            "odom_ate_aligned_m": ate_translation_rmse_m(self.stamps_s, self.T_true, self.T_odom, align=True),
            "odom_heading_drift_deg": abs(math.degrees(wrap_angle(self.heading_odom[-1] - self.heading_true[-1]))),
            "odom_rpe_trans_m_per_m": rpe_per_metre(self.stamps_s, self.T_true, self.T_odom),
            "odom_rpe_rot_deg_per_m": rpe_per_metre(self.stamps_s, self.T_true, self.T_odom, rotation=True),
            "path_length_m": length,
        }

"""The metrics of driving scenarios: raw wheel odometry against the true trajectory."""

from __future__ import annotations

from rigbench.scenarios.families.base import MetricDef

DRIVE_METRICS: tuple[MetricDef, ...] = (
    MetricDef("odom_endpoint_drift_m", "higher", "m", "odometry position error at the end of the run"),
    MetricDef("odom_ate_m", "higher", "m", "RMS odometry position error over the run (evo APE, no alignment)"),
    MetricDef("odom_ate_aligned_m", "higher", "m", "the same after SE(3) alignment (evo, Umeyama)"),
    MetricDef("odom_heading_drift_deg", "higher", "deg", "odometry heading error at the end of the run"),
    MetricDef("odom_rpe_trans_m_per_m", "higher", "m",
              "odometry translation error per metre travelled (evo RPE, delta 1 m, RMSE over segments)"),
    MetricDef("odom_rpe_rot_deg_per_m", "higher", "deg",
              "odometry rotation error per metre travelled (evo RPE, delta 1 m, RMSE over segments)"),
    # A shorter true path than the route asks for means the robot did not drive it: lower is worse.
    MetricDef("path_length_m", "lower", "m", "distance the robot truly travelled"),
)

"""Trajectory errors with evo (the standard tool), from planar or SE(3) pose lists."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from evo.core import filters, metrics
from evo.core.geometry import GeometryException
from evo.core.trajectory import PoseTrajectory3D


def _trajectory(stamps_s: Sequence[float], T_world_base: Sequence[npt.NDArray[np.float64]]) -> PoseTrajectory3D:
    return PoseTrajectory3D(poses_se3=[np.asarray(T) for T in T_world_base], timestamps=np.asarray(stamps_s, float))


def ate_translation_rmse_m(stamps_s: Sequence[float], T_true: Sequence[np.ndarray], T_est: Sequence[np.ndarray],
                           *, align: bool) -> float:
    """Absolute trajectory error (translation RMSE) of an estimate against truth sampled at the same stamps.

    align=False is evo's default (`evo_ape` without -a): both trajectories are already in the same frame, which holds for
    odometry started at the true spawn pose. align=True first applies the Umeyama SE(3) alignment.
    """
    gt = _trajectory(stamps_s, T_true)
    est = _trajectory(stamps_s, T_est)
    if align:
        try:
            est.align(gt, correct_scale=False)
        except GeometryException:
            # A straight path leaves the rotation about it undetermined: the identity (no alignment) is as good.
            pass
    ape = metrics.APE(metrics.PoseRelation.translation_part)
    ape.process_data((gt, est))
    return float(ape.get_statistic(metrics.StatisticsType.rmse))


RPE_DELTA_M = 1.0  # the segment length of the relative pose error: errors per metre travelled


def rpe_per_metre(stamps_s: Sequence[float], T_true: Sequence[np.ndarray], T_est: Sequence[np.ndarray], *,
                  rotation: bool = False, delta_m: float = RPE_DELTA_M) -> float:
    """Relative pose error per metre travelled: evo's RPE (`evo_rpe --delta 1 --delta_unit m`), RMSE over
    consecutive segments of `delta_m` of the true path, divided by `delta_m`.

    rotation=False: the translation error of each segment's relative pose (m per m); True: its rotation angle
    (deg per m). Drift that grows by a constant amount per metre gives that amount; exact odometry gives 0. A true
    path shorter than `delta_m` is taken as one segment of its own length (the error is still per metre); a robot
    that did not move has no drift per metre: 0.
    """
    gt = _trajectory(stamps_s, T_true)
    est = _trajectory(stamps_s, T_est)
    length = path_length_m(T_true)
    if length <= 0.0:
        return 0.0
    delta = min(delta_m, length)
    relation = metrics.PoseRelation.rotation_angle_deg if rotation else metrics.PoseRelation.translation_part
    rpe = metrics.RPE(relation, delta=delta, delta_unit=metrics.Unit.meters, all_pairs=False,
                      pairs_from_reference=True)
    try:
        rpe.process_data((gt, est))
    except filters.FilterException:
        # Float round-off left the one segment just short of the path: take the whole path as it.
        rpe = metrics.RPE(relation, delta=length * (1 - 1e-9), delta_unit=metrics.Unit.meters,
                          pairs_from_reference=True)
        rpe.process_data((gt, est))
        delta = length
    return float(rpe.get_statistic(metrics.StatisticsType.rmse)) / delta


def path_length_m(T_world_base: Sequence[np.ndarray]) -> float:
    xyz = np.array([T[:3, 3] for T in T_world_base])
    return float(np.sum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))) if len(xyz) > 1 else 0.0

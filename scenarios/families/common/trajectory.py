"""Trajectory errors with evo (the standard tool), from planar or SE(3) pose lists."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from evo.core import metrics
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


def path_length_m(T_world_base: Sequence[np.ndarray]) -> float:
    xyz = np.array([T[:3, 3] for T in T_world_base])
    return float(np.sum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))) if len(xyz) > 1 else 0.0

"""Homography helpers shared by the ground-plane calibrations (algorithms/slam/floor_calibration.py,
algorithms/tracking/ground.py). numpy only."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt


def hartley_normaliser(pts: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Hartley's similarity: centroid to the origin, mean distance sqrt(2)."""
    c = pts.mean(axis=0)
    scale = np.sqrt(2.0) / max(float(np.mean(np.linalg.norm(pts - c, axis=1))), 1e-12)
    return np.array([[scale, 0.0, -scale * c[0]], [0.0, scale, -scale * c[1]], [0.0, 0.0, 1.0]])


def normalised_condition(H_dst_src: npt.NDArray[np.float64], src: npt.NDArray[np.float64],
                         dst: npt.NDArray[np.float64]) -> float:
    """The condition number of H in Hartley-normalised coordinates of its source and destination points, which
    no longer depends on their units (pixels against metres)."""
    return float(np.linalg.cond(hartley_normaliser(dst) @ H_dst_src @ np.linalg.inv(hartley_normaliser(src))))


def apply_homography(H: npt.NDArray[np.float64], pts: npt.NDArray[np.float64]
                     ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
    """(N, 2) points through H, and (N,) whether each is in front (homogeneous scale w > 0; H signed so)."""
    w = pts @ H[2, :2] + H[2, 2]
    valid = w > 0
    out = (pts @ H[:2, :2].T + H[:2, 2]) / np.where(valid, w, 1.0)[:, None]
    return out, valid

"""The data the recognition stages hand each other. numpy only; nothing here carries ground truth."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

VFH_BINS = 308  # PCL's VFHSignature308: 4 x 45 shape bins + 128 viewpoint bins


@dataclass(frozen=True, slots=True, eq=False)
class FloorPlane:
    """The floor in the depth camera's OpenCV frame: n . p + d = 0, n unit, pointing up (towards the camera side)."""

    normal_cam: npt.NDArray[np.float64]  # (3,)
    offset_m: float  # d: the camera's height above the floor is +d (the camera sits on the n side)

    def height_m(self, points_cam: npt.NDArray) -> npt.NDArray[np.float64]:
        """Signed height of each point above the floor, metres."""
        return np.asarray(points_cam, np.float64) @ self.normal_cam + self.offset_m


@dataclass(frozen=True, slots=True, eq=False)
class Cluster:
    """One object candidate of one frame (paper 003, section II-B, steps 1-8).

    points_cam / normals_cam: the object's points and unit normals in the camera's OpenCV frame (normals turned
      towards the camera), after floor and wall removal; what the VFH is computed from.
    centroid_base_m: the centroid in the robot base frame (x forward, y left, z up), metres.
    pixels: flat indices (row * width + col) of the depth pixels the cluster's points came from (for scoring
      against the simulator's segmentation; a real robot's log has the same indices).
    bbox_px: (u_min, v_min, u_max, v_max) of those pixels, inclusive.
    """

    points_cam: npt.NDArray[np.float32]
    normals_cam: npt.NDArray[np.float32]
    centroid_base_m: npt.NDArray[np.float64]
    pixels: npt.NDArray[np.int64]
    bbox_px: tuple[int, int, int, int]

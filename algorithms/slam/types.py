"""Data types of paper 004's lightweight SLAM (algorithms/slam/): grids, local free-space maps, vertices, closures.

numpy only, no ground truth: the contract between the free-space stage, the topological map, the pose graph and
the navigation stage, and what a host hands to a scorer.

Frames: a local map lives in the robot base frame at its keyframe (x forward, y left, metres, on the floor); the
map frame is the odometry frame of the first vertex (where SLAM poses are expressed).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import Pose2D


# The labels of a binarised free-space grid (paper 004 III-E: "boundaries between free-space, obstacles and
# unexplored areas"), as int8.
FREE, OBSTACLE, UNKNOWN = 0, 1, 2


class SlamInputError(ValueError):
    """Input the SLAM stages cannot use (a singular homography, markers missing, a map of the wrong shape)."""


@dataclass(frozen=True, slots=True)
class GridGeometry:
    """A metric grid on the floor, row = y, column = x. Cell (r, c) has its centre at
    (origin_x + (c + 0.5) * resolution, origin_y + (r + 0.5) * resolution) in the grid's frame."""

    resolution_m: float
    origin_xy_m: tuple[float, float]  # lower-left corner of cell (0, 0)
    shape: tuple[int, int]  # (rows, cols)

    def cell_centres_m(self) -> npt.NDArray[np.float64]:
        """(rows, cols, 2) x, y of every cell centre in the grid's frame."""
        rows, cols = self.shape
        xs = self.origin_xy_m[0] + (np.arange(cols) + 0.5) * self.resolution_m
        ys = self.origin_xy_m[1] + (np.arange(rows) + 0.5) * self.resolution_m
        X, Y = np.meshgrid(xs, ys)
        return np.stack([X, Y], axis=-1)

    def cell_of(self, x_m: float, y_m: float) -> tuple[int, int]:
        return (int(np.floor((y_m - self.origin_xy_m[1]) / self.resolution_m)),
                int(np.floor((x_m - self.origin_xy_m[0]) / self.resolution_m)))


@dataclass(frozen=True, slots=True, eq=False)
class LocalMap:
    """Free-space evidence from one floor frame in the base frame at that instant.

    llr: (rows, cols) float32, ln P(C = free | X) / P(C = obstacle | X) per cell (paper 004 eq. 2); NaN where the
    floor camera did not see the cell.
    """

    geometry: GridGeometry
    llr: npt.NDArray[np.float32]
    shadow: npt.NDArray[np.bool_] | None = None

    def __post_init__(self) -> None:
        if self.llr.shape != self.geometry.shape:
            raise SlamInputError(f"local map of shape {self.llr.shape} for a grid of shape {self.geometry.shape}")
        if self.shadow is not None and self.shadow.shape != self.geometry.shape:
            raise SlamInputError(f"shadow of shape {self.shadow.shape} for a grid of shape {self.geometry.shape}")
        self.llr.setflags(write=False)
        if self.shadow is not None:
            self.shadow.setflags(write=False)


@dataclass(frozen=True, slots=True, eq=False)
class Vertex:
    """One keyframe of the topological map (paper 004 III-B): V = (I^N, X, M).

    signature: the place signature (normalised grey histogram of the front/back mosaic).
    images: the grey images of the loop-closure cameras, small (for the mean horizontal flow at a closure).
    """

    index: int
    stamp_s: float
    odom: Pose2D  # the odometry pose at the keyframe
    signature: npt.NDArray[np.float32]
    local_map: LocalMap | None = None
    images: tuple[npt.NDArray[np.uint8], ...] = ()


Heading = Literal[0, 180]


@dataclass(frozen=True, slots=True)
class LoopClosure:
    """An accepted loop closure: vertex `current` revisits vertex `previous`.

    relative: the pose of `current` in the frame of `previous` (what the loop edge of the pose graph says).
    heading_deg: 0 for a pass in the same direction, 180 for the opposite one (which diagonal of the 7 x 7 matrix).
    diagonal_max: the largest appearance distance on the accepted diagonal (the evidence).
    source: how `relative` was measured: "icp" (aligned local maps), "flow" (opposite pass: heading from the mean
    horizontal flow, position from odometry's neighbourhood), or "appearance" (no metric alignment succeeded).
    """

    current: int
    previous: int
    relative: Pose2D
    heading_deg: Heading
    diagonal_max: float
    source: Literal["icp", "flow", "appearance"] = "icp"


@dataclass(frozen=True, slots=True)
class RejectedClosure:
    """A closure the detector accepted and the back end's verification refused (backend.py): never added to the
    graph. reason: why, in words (the metric check that contradicted it, or the gate against the graph)."""

    closure: LoopClosure
    reason: str


@dataclass(frozen=True, slots=True, eq=False)
class SlamOutput:
    """What the SLAM node says at one tick.

    keyframe: the index of the vertex added at this tick, or None.
    poses: (N, 3) x, y, theta of every vertex in the map frame after the latest relaxation (odometry-chained for
    vertices added since).
    closures: loop closures accepted at this tick (added to the graph).
    rejected: closures the detector accepted at this tick and the verification refused.
    relaxed: the pose graph was relaxed at this tick (the global map re-anchored).
    """

    stamp_s: float
    keyframe: int | None
    poses: npt.NDArray[np.float64]
    closures: tuple[LoopClosure, ...] = ()
    relaxed: bool = False
    stamps_s: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    rejected: tuple[RejectedClosure, ...] = ()

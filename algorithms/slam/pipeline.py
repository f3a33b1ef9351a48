"""Paper 004's SLAM node: the free-space stage of every floor camera, one back end per loop-closure camera set, and
the global free-space maps anchored at the primary back end's vertices (a thin pipeline, as in kiss-icp).

Per tick (`step`), from what a robot receives:
- odometry: the latest pose is kept (the firmware's 50 Hz stream);
- a floor frame: classified into a local map at once (paper III-D), so that the floor model's updates do not depend
  on which back ends run beside each other, and navigation always has the freshest map;
- the frames of a camera set: its back end decides on a new vertex (beta / alpha), detects and aligns loop
  closures and relaxes its graph (algorithms/slam/backend.py). The odometry-only baseline is the primary set's back
  end with loop closure off: the same vertices, never corrected (Fig. 5, top left);
- a new vertex of the primary back end: every floor camera's latest local map is fused into its global map at the
  vertex pose; after a relaxation the global maps are re-anchored at the relaxed poses (III-C).

Decisions:
- The floor and loop-closure cameras share one frame rate (checked by the scenario), so that a vertex's local map
  was taken at the vertex's instant.
- The map frame is the odometry frame; the global maps grow as the robot explores (algorithms/slam/occupancy.py).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from rigbench.algorithms.slam.backend import SlamBackend, SlamParams, between, compose_xyt, xyt
from rigbench.algorithms.slam.floor_calibration import FloorHomography
from rigbench.algorithms.slam.free_space import FreeSpaceClassifier, FreeSpaceParams
from rigbench.algorithms.slam.occupancy import GlobalMap, OccupancyParams
from rigbench.algorithms.slam.types import LocalMap, SlamInputError, SlamOutput
from rigbench.algorithms.types import CameraCalibration, Observation, Pose2D

ODOMETRY_BACKEND = "odometry"


@dataclass(frozen=True, slots=True)
class NodeParams:
    """floor: (camera, free-space parameters) per floor camera, the primary first. variants: (name, loop-closure
    cameras) per back end. occupancy: the global maps' fusion and labels (their resolution among them)."""

    floor: tuple[tuple[str, FreeSpaceParams], ...]
    variants: tuple[tuple[str, tuple[str, ...]], ...]
    primary: str
    slam: SlamParams = field(default_factory=SlamParams)
    occupancy: OccupancyParams = field(default_factory=OccupancyParams)

    def __post_init__(self) -> None:
        names = [n for n, _ in self.variants]
        if self.primary not in names:
            raise SlamInputError(f"primary back end {self.primary!r} is not among the variants {names}")
        if ODOMETRY_BACKEND in names:
            raise SlamInputError(f"{ODOMETRY_BACKEND!r} is the odometry-only baseline's name; choose another")
        if not self.floor:
            raise SlamInputError("the SLAM node needs a floor camera")


@dataclass(frozen=True, slots=True, eq=False)
class NodeOutput:
    """The node's state after one tick. `maps` and `local_maps` are live objects (read, never written, by the
    caller); `backends` holds each back end's output at this tick (None: it had no frame)."""

    stamp_s: float
    backends: Mapping[str, SlamOutput | None]
    maps: Mapping[str, GlobalMap]
    local_maps: Mapping[str, LocalMap | None]
    primary: str  # the primary back end's name
    primary_keyframe: int | None
    pose: Pose2D | None  # the primary estimate of the current base pose (last vertex + odometry since)
    odom: Pose2D | None  # the latest wheel odometry


class SlamNode:
    def __init__(self, params: NodeParams, calibration: Mapping[str, CameraCalibration],
                 homographies: Mapping[str, FloorHomography]) -> None:
        self.params = params
        self.floor_cameras = tuple(name for name, _ in params.floor)
        missing = [c for c in self.floor_cameras if c not in homographies]
        if missing:
            raise SlamInputError(f"floor cameras without a calibrated homography: {missing}")
        self.classifiers = {name: FreeSpaceClassifier(homographies[name], calibration[name].intrinsics, fs)
                            for name, fs in params.floor}
        self.variants = dict(params.variants)
        primary_cams = self.variants[params.primary]
        fx = {name: calibration[cams[0]].intrinsics.fx_px for name, cams in params.variants}
        self.backends: dict[str, SlamBackend] = {name: SlamBackend(params.slam, fx[name])
                                                 for name, _ in params.variants}
        self.backends[ODOMETRY_BACKEND] = SlamBackend(replace(params.slam, loop_closure=False), fx[params.primary])
        self.variants[ODOMETRY_BACKEND] = primary_cams
        self.odom: Pose2D | None = None
        self.local_maps: dict[str, LocalMap | None] = dict.fromkeys(self.floor_cameras)
        self.maps = {name: GlobalMap(params=params.occupancy) for name in self.floor_cameras}
        self._primary_poses = np.zeros((0, 3))
        self._primary_odom: list[Pose2D] = []

    @property
    def primary(self) -> SlamBackend:
        return self.backends[self.params.primary]

    def step(self, obs: Observation) -> NodeOutput | None:
        if obs.odometry is not None:
            self.odom = obs.odometry.pose
        if self.odom is None:
            return None
        for name in self.floor_cameras:
            frame = obs.frames.get(name)
            if frame is not None:
                self.local_maps[name] = self.classifiers[name].classify(frame.image, odom=self.odom,
                                                                         stamp_s=frame.stamp_s)
        primary_floor = self.floor_cameras[0]
        outputs: dict[str, SlamOutput | None] = {}
        for name, backend in self.backends.items():
            cams = self.variants[name]
            if not all(c in obs.frames for c in cams):
                outputs[name] = None
                continue
            images = tuple(obs.frames[c].image for c in cams)
            outputs[name] = backend.step(obs.stamp_s, self.odom, images, lambda: self.local_maps[primary_floor])
        out = outputs.get(self.params.primary)
        keyframe = None
        if out is not None:
            keyframe = out.keyframe
            if out.relaxed:
                for m in self.maps.values():
                    m.rebuild(out.poses)
            if keyframe is not None:
                self._primary_odom.append(self.odom)
                pose = out.poses[keyframe]
                for name, m in self.maps.items():
                    local = self.local_maps[name]
                    if local is not None:
                        m.add(keyframe, local, pose)
            self._primary_poses = out.poses
        return NodeOutput(obs.stamp_s, outputs, self.maps, dict(self.local_maps), self.params.primary, keyframe,
                          self.pose(), self.odom)

    def pose(self) -> Pose2D | None:
        """The primary estimate of the base pose now: the last vertex's (relaxed) pose and the odometry since."""
        if self.odom is None:
            return None
        if not self._primary_odom:
            return self.odom
        x, y, t = compose_xyt(self._primary_poses[len(self._primary_odom) - 1],
                              xyt(between(self._primary_odom[-1], self.odom)))
        return Pose2D(float(x), float(y), math.remainder(float(t), math.tau))

"""The host of paper 002's tracker: hands it the first surveillance camera's frames as a video capture would, with
the camera's calibration (the ground homography from the markers, calibration.py) and the operator's settings (the
area of interest, the loitering time, the alert level). The nearest-neighbour baseline runs on the same frames.

With `surveillance.ptz`, the dual camera of section 6: the tracker's tracks steer the PTZ head through the
controller (algorithms/tracking/dual_camera.py), calibrated against the wide camera (ptz_calibration.py); its
set-points go out as host commands, which the head follows at its servo speed limits (sim/ptz.py).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from rigbench.algorithms.tracking.activity import ActivityParams, AreaOfInterest
from rigbench.algorithms.tracking.assign import AssociationParams
from rigbench.algorithms.tracking.background import SegmentationParams
from rigbench.algorithms.tracking.baseline import NearestNeighbourTracker
from rigbench.algorithms.tracking.dual_camera import DualCameraCalibration, DualCameraController, DualCameraParams
from rigbench.algorithms.tracking.ground import GroundHomography
from rigbench.algorithms.tracking.kalman import KalmanParams
from rigbench.algorithms.tracking.pipeline import PedestrianTracker, TrackerOutput, TrackerParams
from rigbench.algorithms.types import Activity, Commands, Observation, PtzCommand
from rigbench.scenarios.context import RunContext

# The `tracker:` overrides a scenario may give, per stage (the dataclasses of algorithms/tracking/ document each).
STAGES: dict[str, type] = {"segmentation": SegmentationParams, "kalman": KalmanParams,
                           "association": AssociationParams, "activity": ActivityParams}


@dataclass(frozen=True, slots=True, eq=False)
class SurveillanceOutput:
    """One frame of the tracked camera: the paper's tracker's result and the baseline's."""

    camera: str
    tracker: TrackerOutput
    baseline: TrackerOutput
    ptz_target: int | None = None  # the track the PTZ camera follows (dual camera), None without one


def tracker_params(spec: Any, rate_hz: float) -> TrackerParams:
    section = spec.surveillance
    overrides: dict[str, dict[str, Any]] = section.tracker
    activity = ActivityParams(loiter_time_s=section.loiter_after_s, loiter_radius_m=section.loiter_radius_m,
                              alert_level=Activity.parse(section.alert_from))
    stages = {"segmentation": SegmentationParams(), "kalman": KalmanParams(), "association": AssociationParams(),
              "activity": activity}
    stages = {k: dataclasses.replace(v, **overrides.get(k, {})) for k, v in stages.items()}
    return TrackerParams(rate_hz=rate_hz, **stages)


def camera_homography(ctx: RunContext, camera: str) -> GroundHomography:
    """The camera's ground homography: the scenario's own, else from the scene's markers (cached)."""
    section = ctx.spec.surveillance
    intr = ctx.calibration[camera].intrinsics
    if section.homography is not None and camera == section.cameras[0]:
        return GroundHomography.from_matrix(np.asarray(section.homography, np.float64), width_px=intr.width_px,
                                            height_px=intr.height_px)
    from rigbench.scenarios.families.common.cache import scene_sha256
    from rigbench.scenarios.families.surveillance.calibration import ground_homography

    entry = next(c for c in ctx.spec.cameras if c.name == camera)
    return ground_homography(ctx.spec.world.scene, scene_sha256(ctx.spec.world.scene), entry, section.markers)


class SurveillanceHost:
    def __init__(self, ctx: RunContext) -> None:
        section = ctx.spec.surveillance
        self.camera = section.cameras[0]
        self.ground = camera_homography(ctx, self.camera)
        area = (AreaOfInterest(np.asarray(section.area_of_interest_xy_m, np.float64))
                if section.area_of_interest_xy_m else None)
        params = tracker_params(ctx.spec, ctx.camera_rates_hz[self.camera])
        self.tracker = PedestrianTracker(params, self.ground, area)
        self.baseline = NearestNeighbourTracker(params, self.ground, area)
        self.ptz = section.ptz.camera if section.ptz is not None else None
        self.controller = dual_camera(ctx, self.ground) if section.ptz is not None else None
        self._pending: PtzCommand | None = None

    def step(self, obs: Observation) -> SurveillanceOutput | None:
        frame = obs.frames.get(self.camera)
        if frame is None:
            return None
        tracked = self.tracker.step(frame.stamp_s, frame.image)
        target = None
        if self.controller is not None:
            command = self.controller.step(frame.stamp_s, tracked.tracks)
            if command is not None:
                self._pending = command
            target = self.controller.target_id
        return SurveillanceOutput(self.camera, tracked, self.baseline.step(frame.stamp_s, frame.image), target)

    def commands(self) -> Commands:
        """A new PTZ set-point once (the head holds it until the next), else nothing."""
        if self._pending is None:
            return Commands()
        command, self._pending = self._pending, None
        return Commands(ptz={self.ptz: command})


def dual_camera(ctx: RunContext, ground: GroundHomography) -> DualCameraController:
    """The controller with the wide camera's homography and the head's cross-calibrated pose."""
    from rigbench.scenarios.families.common.cache import scene_sha256
    from rigbench.scenarios.families.surveillance.calibration import ground_calibration
    from rigbench.scenarios.families.surveillance.ptz_calibration import cross_calibration

    spec, section = ctx.spec, ctx.spec.surveillance
    entries = {c.name: c for c in spec.cameras}
    wide, ptz = entries[section.cameras[0]], entries[section.ptz.camera]
    scene, sha = spec.world.scene, scene_sha256(spec.world.scene)
    _, markers = ground_calibration(scene, sha, wide, section.markers)
    intr = ctx.calibration[wide.name].intrinsics
    head = cross_calibration(scene, sha, wide, ptz, intr, ground, markers)
    ptz_intr = ctx.calibration[ptz.name].intrinsics
    calibration = DualCameraCalibration(intr, ground.H_ground_image, head.T_head_ground, ptz_intr.width_px,
                                        ptz_intr.height_px)
    return DualCameraController(calibration, DualCameraParams(fill_fraction=section.ptz.fill_fraction,
                                                              lead_by_slew_time=section.ptz.lead_by_slew_time))

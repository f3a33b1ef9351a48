"""The host of paper 002's camera placement (sections 4.3 and 5.4): track, fit paths, place, move the cameras.

Each round of `surveillance.placement` runs the paper's loop once ("Track pedestrians across a scene and gather
motion paths. Compute the optimal placement of N cameras. Command the eROSIs to move to these N locations. Repeat"):
- during `observe_s`, the first surveillance camera's tracker (the same MOG2 / Kalman tracker as the `track`
  scorer's) gathers the confirmed tracks' measured ground positions;
- at the window's end the tracks become paths (least-squares lines, the minimum length) and eq. 5 places one
  camera per mount inside the feasible region, in the 2-D form (x, y, yaw: carts) or the 3-D form (+ height,
  tilt: tripods);
- carts are then driven to their poses in a closed loop through the same overhead camera, which finds each cart's
  two-coloured marker (algorithms/placement/carts.py), as the paper's laptop did; tripods are put at their poses
  by hand, at once (a TripodCommand).
The host sees the overhead frames, its calibration (the marker homography) and the mounts' start poses (where the
operator put them) only.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from rigbench.algorithms.placement import (
    CameraPose3D,
    PathParams,
    PathError,
    PathSegment,
    PlacementError,
    merge_paths,
    Search2D,
    Search3D,
    paths_from_tracks,
    place_cameras_2d,
    place_cameras_3d,
)
from rigbench.algorithms.placement.carts import GoToPose, MarkerParams, find_carts, identify, lift_homography
from rigbench.algorithms.homography import apply_homography
from rigbench.algorithms.tracking.ground import foot_points_px
from rigbench.algorithms.tracking.pipeline import PedestrianTracker, TrackerOutput
from rigbench.algorithms.types import CameraIntrinsics, Commands, Observation, Pose2D, TripodCommand, WheelCommand
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.surveillance.host import camera_homography, tracker_params
from rigbench.scenarios.families.surveillance.task import feasible_region


@dataclass(frozen=True, slots=True, eq=False)
class RoundPlan:
    """One round's paths and placement, as the host computed them."""

    round_index: int
    stamp_s: float
    paths: tuple[PathSegment, ...]
    poses: tuple[CameraPose3D, ...]  # one per mount, in `placement.mounts` order
    values: tuple[float, ...]  # eq. 5's V_i
    objective: float  # eq. 6's V on the estimated paths
    elapsed_ms: float  # the placement's computation
    error: str = ""  # why no placement was made (too few paths, an infeasible region); poses empty then


@dataclass(frozen=True, slots=True, eq=False)
class PlacementOutput:
    """One overhead frame: the tracker's result, the round, the newest plan, the mounts' estimated poses."""

    camera: str
    tracker: TrackerOutput
    round_index: int
    plan: RoundPlan | None
    estimates: dict[str, Pose2D] = field(default_factory=dict)
    arrived: dict[str, bool] = field(default_factory=dict)
    view_xy_m: np.ndarray | None = None  # (4, 2) the ground the overhead camera sees, where carts may go


# A cart unseen this long is stopped rather than driven on dead reckoning (ours: 2 s is 0.6 m at full speed, about
# what the slip of sim/carts.py lets dead reckoning drift over a drive of metres).
UNSEEN_STOP_S = 2.0
# The blend's gains (ours): a cart at 0.3 m/s moves 2 cm between 15 Hz frames, so position follows the sightings
# closely; the heading, noisier, is averaged over about 1 / GAIN_YAW frames.
GAIN_XY = 0.5
GAIN_YAW = 0.2
VIEW_MARGIN = 0.05  # of the image's width and height, inside which a marker is whole and found (ours)


def view_footprint(H_plane_image: np.ndarray, intrinsics: CameraIntrinsics) -> np.ndarray:
    """(4, 2) the ground (at the marker's height) that the camera sees, VIEW_MARGIN inside the image's edges;
    an image corner at or above the horizon is moved down the image's side until it meets the ground."""
    w, h = intrinsics.width_px, intrinsics.height_px
    mx, my = VIEW_MARGIN * w, VIEW_MARGIN * h
    corners = []
    for u, v_top, v_bottom in ((mx, my, h - my), (w - mx, my, h - my)):
        for v in (v_bottom, v_top):
            for step in np.linspace(0.0, 1.0, 21):  # walk from the given corner towards the bottom edge
                vv = v + step * (v_bottom - v)
                xy, ok = apply_homography(H_plane_image, np.array([[u, vv]]))
                if ok[0] and float(np.hypot(*xy[0])) < 1e4:
                    corners.append(xy[0])
                    break
            else:
                raise PlacementError("the overhead camera sees no ground: its view holds no place to drive a cart")
    a, b, c, d = corners  # left bottom, left top, right bottom, right top
    return np.array([a, b, d, c])


def placement_search(placement, lens: CameraIntrinsics) -> Search2D | Search3D:
    """The search of the section's form: section 4's grid, or section 5's with the tripods' heights and the lens's
    fixed focal length (5.4: "The focal lengths of the cameras were also used to determine d0")."""
    if placement.form == "2d":
        return Search2D()
    return Search3D(focal_px=(lens.fx_px,), z_m=tuple(placement.heights_m), delta_rad=math.radians(placement.delta_deg),
                    path_height_m=placement.path_height_m)


def _hfov_deg(focal_px: float, width_px: int) -> float:
    return math.degrees(2.0 * math.atan(width_px / (2.0 * focal_px)))


class PlacementHost:
    def __init__(self, ctx: RunContext) -> None:
        section = ctx.spec.surveillance
        self.placement = section.placement
        self.camera = section.cameras[0]
        self.ground = camera_homography(ctx, self.camera)
        self.tracker = PedestrianTracker(tracker_params(ctx.spec, ctx.camera_rates_hz[self.camera]), self.ground, None)
        overhead = ctx.calibration[self.camera].intrinsics
        self.markers = MarkerParams()
        self.H_marker = lift_homography(self.ground.H_ground_image, overhead.K, self.markers.height_m)
        mounts = {m.name: m for m in ctx.spec.world.mounts}
        self.kind = mounts[self.placement.mounts[0]].kind
        self.heights_m = {n: mounts[n].height_m for n in self.placement.mounts}
        # Where the operator put each mount before the run: the controller's first estimate.
        self.estimates = {n: Pose2D(float(mounts[n].start[0]), float(mounts[n].start[1]),
                                    math.radians(mounts[n].start_yaw_deg)) for n in self.placement.mounts}
        self.lens: list[CameraIntrinsics] = [ctx.calibration[c].intrinsics for c in self.placement.cameras]
        self.region = feasible_region(self.placement)
        self.view_xy_m: np.ndarray | None = None
        if self.kind == "cart":
            # A cart is driven by what the overhead camera sees of it: it may only be sent where that camera sees
            # it (the paper's robots were localised by the same camera), a margin inside the image's edges.
            self.view_xy_m = view_footprint(self.H_marker, overhead)
            self.region = self.region.within(self.view_xy_m)
        self.path_params = PathParams(min_length_m=self.placement.min_path_length_m)
        self._tracks: dict[int, list[tuple[float, float, float]]] = {}
        self._round = 0
        self._plan: RoundPlan | None = None
        self._drivers: dict[str, GoToPose] = {}
        self._carts: dict[str, WheelCommand] = {}
        self._tripods: dict[str, TripodCommand] = {}
        self._last_t: float | None = None
        self._seen_s: dict[str, float] = {n: 0.0 for n in self.placement.mounts}  # placed there at the start
        self._seen_once: set[str] = set()

    # -- the loop --------------------------------------------------------------------------------------------------
    def step(self, obs: Observation) -> PlacementOutput | None:
        frame = obs.frames.get(self.camera)
        if frame is None:
            return None
        t = frame.stamp_s
        tracked = self.tracker.step(t, frame.image)
        rounds = self.placement.rounds
        if self._round < len(rounds):
            start, end = rounds[self._round].observe_s
            if start <= t < end:
                # The measured points (the blob's foot through the homography), not the Kalman filter's state: "the
                # points found were then transformed to the world coordinate system and lines fit this data"
                # (section 5.4); the filter's constant velocity overshoots where a person turns back, which leaves
                # a slanted run at each end of a paced line.
                measured = [track for track in tracked.tracks if track.coasting_frames == 0]
                if measured:
                    xy, ok = self.ground.image_to_ground(foot_points_px([track.box_xywh_px for track in measured]))
                    for track, (x, y), valid in zip(measured, xy, ok):
                        if valid:
                            self._tracks.setdefault(track.track_id, []).append((t, float(x), float(y)))
            elif t >= end:
                self._plan = self._place(t)
                self._round += 1
                self._tracks = {}
        if self.kind == "cart":
            self._localise(t, frame.image)
            self._carts = {name: self._drive(t, name, driver) for name, driver in self._drivers.items()}
        return PlacementOutput(self.camera, tracked, self._round, self._plan, dict(self.estimates),
                               {n: d.arrived for n, d in self._drivers.items()}, self.view_xy_m)

    def commands(self) -> Commands:
        tripods, self._tripods = self._tripods, {}
        return Commands(carts=dict(self._carts), tripods=tripods)

    # -- stages ----------------------------------------------------------------------------------------------------
    def _localise(self, t: float, image: np.ndarray) -> None:
        """Each cart's pose: predicted from what it was last commanded (dead reckoning since the previous frame),
        replaced by its marker's sighting when the overhead camera sees it."""
        dt = t - self._last_t if self._last_t is not None else 0.0
        self._last_t = t
        for name, command in self._carts.items():
            p = self.estimates[name]
            mid = p.theta_rad + 0.5 * command.omega_rad_s * dt
            self.estimates[name] = Pose2D(p.x_m + command.v_m_s * math.cos(mid) * dt,
                                          p.y_m + command.v_m_s * math.sin(mid) * dt,
                                          math.remainder(p.theta_rad + command.omega_rad_s * dt, 2 * math.pi))
        seen = identify(find_carts(image, self.H_marker, self.markers), self.estimates)
        for name, sighting in seen.items():
            p = self.estimates[name]
            # A constant-gain blend of the prediction and the sighting: a marker of a few pixels gives the heading
            # to about 10 deg a frame (measured), which the blend averages over about five frames.
            first = name not in self._seen_once
            k_xy, k_yaw = (1.0, 1.0) if first else (GAIN_XY, GAIN_YAW)
            yaw = p.theta_rad + k_yaw * math.remainder(sighting.yaw_rad - p.theta_rad, 2 * math.pi)
            self.estimates[name] = Pose2D(p.x_m + k_xy * (sighting.xy_m[0] - p.x_m),
                                          p.y_m + k_xy * (sighting.xy_m[1] - p.y_m), math.remainder(yaw, 2 * math.pi))
            self._seen_s[name] = t
            self._seen_once.add(name)

    def _drive(self, t: float, name: str, driver: GoToPose) -> WheelCommand:
        if t - self._seen_s[name] > UNSEEN_STOP_S:
            return WheelCommand(0.0, 0.0)
        return driver.step(self.estimates[name])

    def _place(self, t: float) -> RoundPlan:
        tracks = [(np.array([p[1:] for p in pts]), np.array([p[0] for p in pts]))
                  for pts in self._tracks.values() if len(pts) >= self.path_params.min_points]
        began = time.perf_counter()
        try:
            paths = merge_paths(paths_from_tracks(tracks, self.path_params))
            poses, values, objective = self._optimise(paths)
        except PlacementError as e:
            # A round that cannot place keeps the cameras where they are; the scorer records why, naming the field.
            field = "min_path_length_m" if isinstance(e, PathError) else "region_xy_m"
            self._drivers = {}
            return RoundPlan(self._round, t, (), (), (), 0.0, 1e3 * (time.perf_counter() - began),
                             f"surveillance.placement.{field}: {e}")
        elapsed_ms = 1e3 * (time.perf_counter() - began)
        for name, pose, lens in zip(self.placement.mounts, poses, self.lens):
            if self.kind == "cart":
                self._drivers[name] = GoToPose(Pose2D(pose.x_m, pose.y_m, pose.yaw_rad))
            else:
                self._tripods[name] = TripodCommand(pose.x_m, pose.y_m, pose.z_m, pose.yaw_rad, pose.tilt_rad,
                                                    _hfov_deg(pose.focal_px, lens.width_px))
        return RoundPlan(self._round, t, paths, poses, values, objective, elapsed_ms)

    def _optimise(self, paths: tuple[PathSegment, ...]) -> tuple[tuple[CameraPose3D, ...], tuple[float, ...], float]:
        lens = self.lens[0]  # eq. 5 assumes homogeneous cameras (section 5.1): the first mount's lens for all
        n = len(self.placement.mounts)
        search = placement_search(self.placement, lens)
        if isinstance(search, Search2D):
            result = place_cameras_2d(paths, n, self.region, lens, search)
            poses = tuple(p.lifted(z_m=self.heights_m[m], tilt_rad=0.0, focal_px=lens.fx_px)
                          for p, m in zip(result.poses, self.placement.mounts))
        else:
            result = place_cameras_3d(paths, n, self.region, lens, search)
            poses = result.poses
        return poses, result.values, result.objective

"""The camera robots of paper 002 section 4.3: finding them in the overhead camera and driving them to their poses.

Finding (the paper's "eROSI finding algorithm"): each robot carries a two-coloured marker on top, orange at the
front and blue at the rear. The overhead frame is segmented by colour (HSV thresholds, cv2.inRange), each colour's
pixels grouped into blobs (cv2.connectedComponentsWithStats), and an orange blob paired with a blue blob when their
ground distance matches the marker's (the paper's "clustering the colors into groups based on spatial
constraints"). The robot is at the middle of the pair, heading from blue to orange. Blob centres go to the ground
through the camera's homography lifted to the marker's height (`lift_homography`), since the marker is not on the
ground: from 10 m up, a marker 11 cm high would otherwise appear up to 15 cm off towards the image's edge.

Driving: a go-to-pose controller of our own (the paper's robots took "remote motion commands" without saying
which): turn towards the goal, drive to it with the heading error steered out, then turn to the goal's heading.
Speeds are proportional to the remaining error and capped by the robot's limits; each phase hands over at a
tolerance with hysteresis, so a noisy pose estimate does not flip phases back and forth.

numpy and cv2 only; nothing here reads ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum

import cv2
import numpy as np
import numpy.typing as npt
from scipy.optimize import linear_sum_assignment

from rigbench.algorithms.homography import apply_homography
from rigbench.algorithms.types import Pose2D, WheelCommand


def lift_homography(H_ground_image: npt.ArrayLike, K: npt.ArrayLike, height_m: float) -> npt.NDArray[np.float64]:
    """Image -> the plane z = height_m (metres), from the ground plane's image -> ground homography and the camera's
    intrinsics: H_image_ground = s K [r1 r2 t] (Zhang's decomposition); the plane z = h maps by K [r1 r2 t + h r3]."""
    H_ig = np.linalg.inv(np.asarray(H_ground_image, np.float64))
    B = np.linalg.inv(np.asarray(K, np.float64)) @ H_ig
    scale = 2.0 / (np.linalg.norm(B[:, 0]) + np.linalg.norm(B[:, 1]))
    B = B * scale
    # The sign that puts the ground seen at the image centre in front of the camera (positive depth).
    K = np.asarray(K, np.float64)
    centre = np.linalg.inv(H_ig) @ np.array([K[0, 2], K[1, 2], 1.0])
    if (B @ (centre / centre[2]))[2] < 0:
        B = -B
    r1, r2, t = B[:, 0], B[:, 1], B[:, 2]
    r3 = np.cross(r1, r2)  # the world's z (up, for a right-handed x, y on the ground) in the camera frame
    H_plane_image = np.asarray(K, np.float64) @ np.column_stack([r1, r2, t + height_m * r3])
    return np.linalg.inv(H_plane_image)


@dataclass(frozen=True, slots=True)
class MarkerParams:
    """Colour thresholds and the marker's geometry (the scene's; sim/carts.py draws them)."""

    # OpenCV HSV (H in 0..179): the marker's orange (1, 0.5, 0) renders at H 15, S 255 and its blue (0, 0.25, 1) at
    # H 113, S 255. Saturation is what tells them from the courtyard: its brick paving and walls and the benches'
    # wood share the orange's hue at S 120 - 175 (measured in the first courtyard: 42,000 pixels of a 640 x 480 frame
    # pass H 5 - 25 at S >= 120, none but the marker's at S >= 200). A value floor of 60 keeps a marker under a
    # cloud (the sun at 40 % leaves V about 100); saturation does not change with the light's intensity.
    orange_hsv_lo: tuple[int, int, int] = (8, 200, 60)
    orange_hsv_hi: tuple[int, int, int] = (22, 255, 255)
    blue_hsv_lo: tuple[int, int, int] = (100, 200, 60)
    blue_hsv_hi: tuple[int, int, int] = (125, 255, 255)
    min_blob_px: int = 2  # an 18 x 28 cm patch is about 5 x 3 px 15 m from a 640 x 480 camera of 80 deg
    height_m: float = 0.108  # the marker's top above the ground
    # The patches' centres are 0.18 m apart; pairs within 0.05 to 0.45 m (the blob centroid of a 3 px patch moves
    # by a pixel, up to 8 cm on the ground far away, and a patch cut by an edge of shade moves it further).
    pair_min_m: float = 0.05
    pair_max_m: float = 0.45


@dataclass(frozen=True, slots=True)
class CartSighting:
    xy_m: tuple[float, float]
    yaw_rad: float
    pixels: int  # of both blobs: how much the overhead camera saw of the marker


# Pixels of one colour within 2 px of each other are one patch: the cart's own mast, seen from above, crosses its
# marker as a line a pixel or two wide and would otherwise cut a patch in two.
_GROUP_KERNEL = np.ones((5, 5), np.uint8)


def _blobs(mask: np.ndarray, min_px: int) -> list[tuple[np.ndarray, int]]:
    """(centroid, pixels) of each group of the mask's pixels; the centroid is of the pixels themselves."""
    mask = mask > 0
    n, labels = cv2.connectedComponents(cv2.dilate(mask.astype(np.uint8), _GROUP_KERNEL), connectivity=8)
    out = []
    for i in range(1, n):
        ys, xs = np.nonzero((labels == i) & mask)
        if len(xs) >= min_px:
            # +0.5: pixel (u, v) covers [u, u + 1) (the homography's convention, algorithms/tracking/ground.py)
            out.append((np.array([xs.mean(), ys.mean()]) + 0.5, int(len(xs))))
    return out


def find_carts(image_rgb: npt.NDArray[np.uint8], H_marker_image: npt.ArrayLike,
               params: MarkerParams = MarkerParams()) -> list[CartSighting]:
    """Every orange-front, blue-rear marker in the frame: position on the ground and heading. `H_marker_image` maps
    pixels to the marker's plane (lift_homography)."""
    hsv = cv2.cvtColor(np.ascontiguousarray(image_rgb), cv2.COLOR_RGB2HSV)
    front = _blobs(cv2.inRange(hsv, params.orange_hsv_lo, params.orange_hsv_hi), params.min_blob_px)
    rear = _blobs(cv2.inRange(hsv, params.blue_hsv_lo, params.blue_hsv_hi), params.min_blob_px)
    if not front or not rear:
        return []
    H = np.asarray(H_marker_image, np.float64)
    f_xy, f_ok = apply_homography(H, np.array([c for c, _ in front]))
    r_xy, r_ok = apply_homography(H, np.array([c for c, _ in rear]))
    front = [b for b, ok in zip(front, f_ok) if ok]
    rear = [b for b, ok in zip(rear, r_ok) if ok]
    f_xy, r_xy = f_xy[f_ok], r_xy[r_ok]
    if not front or not rear:
        return []
    distance = np.linalg.norm(f_xy[:, None, :] - r_xy[None, :, :], axis=-1)
    mid = 0.5 * (params.pair_min_m + params.pair_max_m)
    cost = np.where((distance >= params.pair_min_m) & (distance <= params.pair_max_m), np.abs(distance - mid), 1e6)
    rows, cols = linear_sum_assignment(cost)
    out = []
    for i, j in zip(rows, cols):
        if cost[i, j] >= 1e6:
            continue
        d = f_xy[i] - r_xy[j]
        centre = 0.5 * (f_xy[i] + r_xy[j])
        out.append(CartSighting((float(centre[0]), float(centre[1])), math.atan2(d[1], d[0]),
                                front[i][1] + rear[j][1]))
    return out


def identify(sightings: Sequence[CartSighting], last: Mapping[str, Pose2D], *,
             gate_m: float = 2.5) -> dict[str, CartSighting]:
    """Which sighting is which robot: the assignment nearest to each robot's last pose, within `gate_m` (ours: a
    robot at 0.3 m/s covers 2 cm between frames, but the first sighting of a robot far from the markers lies as
    far from its start as the homography's error there, measured at up to 1.2 m in the courtyard; 2.5 m still rules
    out a confusion between robots metres apart)."""
    names = list(last)
    if not sightings or not names:
        return {}
    cost = np.array([[math.dist(s.xy_m, (last[n].x_m, last[n].y_m)) for s in sightings] for n in names])
    rows, cols = linear_sum_assignment(cost)
    return {names[i]: sightings[j] for i, j in zip(rows, cols) if cost[i, j] <= gate_m}


class Phase(StrEnum):
    TURN_TO_GOAL = "turn_to_goal"
    DRIVE = "drive"
    TURN_TO_HEADING = "turn_to_heading"
    ARRIVED = "arrived"


@dataclass(frozen=True, slots=True)
class GoToParams:
    """The controller's gains and tolerances (ours). Limits match sim/carts.py's cart: 0.3 m/s and 90 deg/s."""

    v_max_m_s: float = 0.3
    omega_max_rad_s: float = math.pi / 2
    k_v: float = 0.8  # 1/s: full speed beyond 0.375 m from the goal
    k_omega: float = 2.0  # 1/s: full turn rate beyond 45 deg of error
    position_tol_m: float = 0.05  # the camera's place to within 5 cm: G changes by < 2 % (d0 is metres)
    heading_tol_rad: float = math.radians(2.0)  # cos(2 deg) = 0.9994 of eq. 3's cos phi
    # Drive only while the goal is within 30 deg of the heading; beyond 60 deg turn on the spot again.
    drive_cone_rad: float = math.radians(30.0)
    replan_cone_rad: float = math.radians(60.0)
    # Once arrived, turn again only beyond 10 deg: a heading estimated from a marker of a few pixels wanders by about
    # 5 deg (measured, after the host's blend), and a cart that answers every wander never stands still.
    rearm_heading_rad: float = math.radians(10.0)


class GoToPose:
    """Drives one robot to a pose from its estimated poses; `step` returns the next velocity command."""

    def __init__(self, goal: Pose2D, params: GoToParams = GoToParams()) -> None:
        self.goal = goal
        self.params = params
        self.phase = Phase.TURN_TO_GOAL

    def step(self, pose: Pose2D) -> WheelCommand:
        p, g = self.params, self.goal
        dx, dy = g.x_m - pose.x_m, g.y_m - pose.y_m
        distance = math.hypot(dx, dy)
        bearing = math.remainder(math.atan2(dy, dx) - pose.theta_rad, 2 * math.pi)
        heading_error = math.remainder(g.theta_rad - pose.theta_rad, 2 * math.pi)
        if self.phase in (Phase.TURN_TO_GOAL, Phase.DRIVE) and distance <= p.position_tol_m:
            self.phase = Phase.TURN_TO_HEADING
        elif self.phase in (Phase.TURN_TO_HEADING, Phase.ARRIVED) and distance > 3 * p.position_tol_m:
            self.phase = Phase.TURN_TO_GOAL  # pushed or drifted away: go back
        if self.phase == Phase.TURN_TO_GOAL and abs(bearing) <= p.drive_cone_rad:
            self.phase = Phase.DRIVE
        elif self.phase == Phase.DRIVE and abs(bearing) > p.replan_cone_rad:
            self.phase = Phase.TURN_TO_GOAL
        if self.phase == Phase.TURN_TO_HEADING and abs(heading_error) <= p.heading_tol_rad:
            self.phase = Phase.ARRIVED
        elif self.phase == Phase.ARRIVED and abs(heading_error) > p.rearm_heading_rad:
            self.phase = Phase.TURN_TO_HEADING

        def turn(error: float) -> float:
            return float(np.clip(p.k_omega * error, -p.omega_max_rad_s, p.omega_max_rad_s))

        if self.phase == Phase.TURN_TO_GOAL:
            return WheelCommand(0.0, turn(bearing))
        if self.phase == Phase.DRIVE:
            v = min(p.v_max_m_s, p.k_v * distance) * math.cos(bearing)
            return WheelCommand(max(0.0, v), turn(bearing))
        if self.phase == Phase.TURN_TO_HEADING:
            return WheelCommand(0.0, turn(heading_error))
        return WheelCommand(0.0, 0.0)

    @property
    def arrived(self) -> bool:
        return self.phase == Phase.ARRIVED

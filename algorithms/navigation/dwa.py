"""The Dynamic Window Approach (Fox, Burgard and Thrun 1997; paper 004's [7], section III-E): the next wheel command.

Paper 004 feeds DWA "every cell detected as an obstacle boundary" of the binarised local map (fused from recent
keyframes) and lets it "plan the next velocity commands" towards a goal. No maintained Python library implements
DWA (ROS's dwa_local_planner is C++ bound to ROS), so it is written here by hand, vectorised over the candidate
velocities with numpy; obstacle distances come from scipy's cKDTree.

One call (`DynamicWindow.plan`):
1. The dynamic window: the (v, omega) the robot can reach within one control period from its current velocities
   under its acceleration limits, intersected with its speed limits (Fox's V_d and V_s); for the final goal also
   the velocities from which it can still stop at the goal (Fox's admissibility applied to the goal point).
2. A grid of samples of the window; each sample's circular arc (Fox's constant-velocity curvatures), sampled by
   arc length out to the length of the fastest arc over the horizon (`max_v_m_s * horizon_s`).
3. Each candidate's motion over the horizon (a turn in place too) is checked with the robot's body (`Footprint`,
   a rectangle about the axle: its rear corners reach 0.345 m, beyond any disc that fits the 0.88 m passages), and
   rejected when the body comes within `margin_m` of an obstacle point. The horizon is at least the stopping time
   from full speed (checked in DwaParams), so a motion free for the horizon holds the braking distance: the kept
   arcs lie inside Fox's admissible velocities V_a (those that can stop before the nearest obstacle on their arc).
4. The objective on the kept arcs, each term normalised to [0, 1] as Fox et al. do:
   heading = 1 - |theta| / pi with theta the target's bearing from the pose the arc reaches after half the
   distance to the target (at most the horizon; see Decisions); dist = the free arc length before the first
   obstacle on the curvature (Fox's "distance to the closest obstacle on the curvature"; "a large constant" when
   there is none), over the sampled length, for a band as wide as the body; velocity = v / max_v; and, ours, room
   to turn = the nearest obstacle point to the axle over the horizon, up to the circumscribed radius plus the margin.
5. The best kept arc's velocities are the command; with none kept, or at the goal, the command is full braking.

Decisions (where Fox et al. or paper 004 leave it open):
- Fox et al. take the heading at the pose reached after one period plus full braking. With a 50 ms period that
  pose hardly depends on omega (the window's arcs differ there by under 0.01 rad), so dist alone picked the
  curvature and the robot turned away from a doorway it was steering into. Half way to the target along each arc
  the arcs are told apart, an arc aimed at the target scores 1, and the pose never passes the target.
- dist belongs to the curvature, not to the speed: a closest approach over a time horizon instead would make
  any motion towards anything in view score worse than standing still, and the robot would freeze in front of a
  doorway. dist only ranks the admissible arcs, so it keeps the cheap band of the body's width along the
  curvature; the arcs' safety is step 3's.
- A turn in place sweeps the body about the axle. Fox et al.'s disc robot could always turn; this one cannot beside
  a desk leg, so the turn is checked like an arc and earns no dist (see the note in `plan`).
- Room to turn (not in Fox et al.): the rectangle lets the robot skim a wall with its side one margin off (5 cm in
  the first version), where the old disc kept it 12 cm off; skimming the wall into a doorway it then overshot, and
  could turn neither way (the front corner into the wall ahead, the rear one into the wall beside it). Arcs that keep the axle farther from obstacle
  points, up to where a turn in place is free, score higher; like the other terms it only ranks admissible arcs.
- Fox smooths the objective over velocity space; the window here spans two acceleration steps of one 50 ms period
  (0.03 m/s x 10 deg/s), too narrow for smoothing to change the choice, so it is left out.
- Forward motion only (v >= 0): the floor camera looks ahead, so only the space ahead is mapped fresh.
- A robot already inside the margin of an obstacle (map noise, or pressed against one) may take arcs that get no
  closer to it, so it can turn and drive out instead of freezing.
- Samples in time along each motion: the body's farthest point moves at most `path_step_m` between two, so between
  samples the body can come that much nearer an obstacle than both show, which the margin covers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.spatial import cKDTree

from rigbench.algorithms.navigation.footprint import Footprint, contact_gap_m
from rigbench.algorithms.slam.types import SlamInputError
from rigbench.algorithms.types import Pose2D, WheelCommand


@dataclass(frozen=True, slots=True)
class DwaParams:
    """Robot limits (the host fills them from the robot's spec) and the DWA's own settings."""

    max_v_m_s: float = 0.5  # indoor navigation speed among desks (the Pioneer's practical limit is 1.2 m/s)
    max_omega_rad_s: float = math.radians(100.0)  # sim/robot_spec.py's Pioneer 3-DX yaw-rate limit
    max_accel_m_s2: float = 0.3  # sim/robot_spec.py's Pioneer 3-DX
    max_yaw_accel_rad_s2: float = math.radians(100.0)  # sim/robot_spec.py's Pioneer 3-DX
    control_period_s: float = 0.05  # the host's control tick (20 Hz)
    # The body about the wheel axle (the host passes the robot's, sim/robot_spec.py) and the gap it keeps from
    # obstacle points: the boundaries' scatter (a few cm) plus the drift of the pose against the keyframes the
    # medium map was fused from (up to 6 m of travel; the wheels' scale errors turn the heading by about 0.4 deg per
    # metre in the nav scenarios). With 5 cm the body's side grazed a chair base in the smoke nav/goal_pairs (seed 0,
    # the pose 13 cm off the truth by then): chosen, 10 cm (a 0.88 m passage leaves the 0.38 m body 0.25 m a side).
    footprint: Footprint = Footprint()
    margin_m: float = 0.10
    # Arcs are simulated this long: at least the stopping time from full speed (0.5 / 0.3 = 1.7 s), see step 3.
    horizon_s: float = 2.0
    rollout_step_s: float = 0.1  # time step of the returned arcs (for a viewer): 5 cm at full speed: chosen
    # The collision check's step: the body's farthest point moves at most this between two samples; the margin covers
    # what the body can gain on an obstacle between them: chosen.
    path_step_m: float = 0.05
    v_samples: int = 7  # samples of the window's v range (both ends included): chosen
    omega_samples: int = 15  # samples of the window's omega range, an odd count so omega = 0 can be one: chosen
    # Weights of the normalised terms: heading dominates, as in Fox et al.'s objective; dist and speed break ties
    # and keep the robot off walls. Chosen.
    heading_weight: float = 1.0
    dist_weight: float = 0.2
    velocity_weight: float = 0.2
    # The room to turn (step 4): as much as dist, chosen.
    turn_room_weight: float = 0.2
    # The final goal counts as reached within this: above paper 004 Table I's SLAM checkpoint errors (10.77 cm at
    # most), so SLAM noise cannot make the robot hunt for its goal: chosen.
    goal_tolerance_m: float = 0.15
    # How to brake (ours; off by default): False commands the measured speed less one period's deceleration, True a
    # stop, which the base's drive slews at its acceleration limits (sim/drive.py, as the Pioneer's firmware does with
    # its deceleration parameter). The measured speed is the odometry's mean over 0.1 s and lags the wheels, so the
    # first brakes at about half the limit (0.13 m/s^2 of the Pioneer's 0.3, traced in the README's findings) and
    # the robot met desk legs and chair bases still moving; a stop brakes at the limit, and on a map with many false
    # obstacles stops at each of them (measured, in the same findings).
    brake_to_stop: bool = False
    # Which points a body already within the margin may keep its clearance to (ours; off by default): False, every
    # point once the nearest is within the margin (the gap is the nearest point's clearance, see footprint.py's
    # contact_gap_m); True, only the points already within it, each its own clearance (Footprint.within_each). With
    # False one point under the body (map noise: 7 - 16 % of the ticks within 1 m of an obstacle in three of four
    # traced explorations) lets the body close in on every other point down to that point's negative clearance: the
    # robot drove into a desk leg DWA had among its points, 0.16 m "inside" a false one (nav/explore seed 5, traced
    # 2026-12-25 in the README's findings).
    per_point_margin: bool = False

    def __post_init__(self) -> None:
        positive = (self.max_v_m_s, self.max_omega_rad_s, self.max_accel_m_s2, self.max_yaw_accel_rad_s2,
                    self.control_period_s, self.horizon_s, self.rollout_step_s,
                    self.path_step_m, self.goal_tolerance_m)
        if min(positive) <= 0 or self.margin_m < 0 or min(self.heading_weight, self.dist_weight,
                                                          self.velocity_weight, self.turn_room_weight) < 0:
            raise ValueError(f"DWA parameters must be positive (margin and weights may be 0): {self}")
        if self.v_samples < 2 or self.omega_samples < 2:
            raise ValueError(f"the window needs at least 2 samples per axis, got {self.v_samples} x "
                             f"{self.omega_samples}")
        stop_s = max(self.max_v_m_s / self.max_accel_m_s2, self.max_omega_rad_s / self.max_yaw_accel_rad_s2)
        if self.horizon_s < stop_s:
            raise ValueError(f"horizon_s {self.horizon_s} s is shorter than the stopping time from full speed "
                             f"({stop_s:.2f} s): a collision-free arc must cover the braking distance; raise it")


@dataclass(frozen=True, slots=True, eq=False)
class DwaResult:
    """One DWA decision and what it weighed, for a viewer.

    command: the velocities to apply for the next period.
    arcs_xy_m: (K, T, 2) float64 the sampled candidate arcs in the map frame (sample 0 is the robot's position).
    velocities: (K, 2) float64 each candidate's (v m/s, omega rad/s).
    scores: (K,) float64 objective of each candidate, -inf where rejected (touches an obstacle).
    chosen: index of the commanded candidate, or -1 when the command is full braking (none kept, or at the goal).
    """

    command: WheelCommand
    arcs_xy_m: npt.NDArray[np.float64]
    velocities: npt.NDArray[np.float64]
    scores: npt.NDArray[np.float64]
    chosen: int

    def __post_init__(self) -> None:
        for a in (self.arcs_xy_m, self.velocities, self.scores):
            a.setflags(write=False)

    @property
    def admissible(self) -> npt.NDArray[np.bool_]:
        """(K,) candidates that were kept (collision-free over the horizon)."""
        return np.isfinite(self.scores)


class DynamicWindow:
    """DWA for a differential-drive robot. Stateless: the velocities and the local map come with every call."""

    def __init__(self, params: DwaParams = DwaParams()) -> None:
        self.params = params
        self._t_s = np.arange(int(round(params.horizon_s / params.rollout_step_s)) + 1) * params.rollout_step_s
        self._length_m = params.max_v_m_s * params.horizon_s  # the fastest arc's length over the horizon
        self._s_m = np.linspace(0.0, self._length_m, int(np.ceil(self._length_m / params.path_step_m)) + 1)

    def plan(self, pose: Pose2D, velocity: tuple[float, float], target_xy_m: npt.ArrayLike,
             obstacle_xy_m: npt.ArrayLike, *, final: bool,
             brake_velocity: tuple[float, float] | None = None) -> DwaResult:
        """The next wheel command towards a target.

        Args:
          pose: the robot's SLAM pose in the map frame.
          velocity: the robot's current (v m/s, omega rad/s) (what the drive reports).
          target_xy_m: (2,) the goal or the next waypoint, map frame, metres.
          obstacle_xy_m: (M, 2) obstacle-boundary points of the local map, map frame, metres (M may be 0).
          final: the target is the goal itself: the window keeps only speeds that can still stop there, and within
            goal_tolerance_m the command is full braking.
          brake_velocity: the velocity full braking starts from (default: `velocity`), e.g. the last command.
        Raises:
          SlamInputError: obstacle points or the target of the wrong shape, or not finite.
        """
        p = self.params
        target = np.asarray(target_xy_m, np.float64)
        obstacles = np.asarray(obstacle_xy_m, np.float64)
        if target.shape != (2,) or not np.all(np.isfinite(target)):
            raise SlamInputError(f"target_xy_m must be a finite (2,) point, got {target!r}")
        if obstacles.size == 0:
            obstacles = obstacles.reshape(0, 2)
        if obstacles.ndim != 2 or obstacles.shape[1] != 2 or not np.all(np.isfinite(obstacles)):
            raise SlamInputError(f"obstacle_xy_m must be finite (M, 2) map-frame points, got shape {obstacles.shape}")
        v0, w0 = float(velocity[0]), float(velocity[1])
        distance_m = float(np.hypot(*(target - (pose.x_m, pose.y_m))))

        vs, ws = self._window(v0, w0, distance_m if final else None)
        v = np.repeat(vs, len(ws))  # (K,) the grid of samples, v-major
        w = np.tile(ws, len(vs))
        arcs = _arcs(pose, v, w, self._t_s)  # (K, T, 2), for the viewer
        moving = v > 0
        tree = cKDTree(obstacles) if len(obstacles) else None

        # Step 3, the body over the horizon: each arc (a turn in place too) sampled in time so that the body's
        # farthest point moves at most path_step_m between samples; rejected at its first contact.
        fp = p.footprint
        n = np.maximum(1, np.ceil((v + fp.circumscribed_m * np.abs(w)) * p.horizon_s / p.path_step_m)).astype(int)
        arc = np.repeat(np.arange(len(v)), n)  # the arc of each sample
        t = p.horizon_s * (np.arange(len(arc)) - np.repeat(np.cumsum(n) - n, n) + 1) / n[arc]
        xy = _arcs_at(pose, v[arc], w[arc], t)  # (P, 2)
        theta = pose.theta_rad + w[arc] * t
        room_m = fp.circumscribed_m + p.margin_m
        axle_m = tree.query(xy, distance_upper_bound=room_m)[0] if tree is not None else np.full(len(t), np.inf)
        # Contact: the body comes within the margin (or, when it is already within it, gets closer still).
        if p.per_point_margin:
            contact = fp.within_each(xy, theta, obstacles, np.array([pose.x_m, pose.y_m, pose.theta_rad]), p.margin_m,
                                     tree, axle_m)
        else:
            start_m = float(fp.clearance_m(np.array([[pose.x_m, pose.y_m]]), np.array([pose.theta_rad]), tree,
                                           p.margin_m)[0])
            contact = fp.within(xy, theta, tree, contact_gap_m(p.margin_m, start_m), axle_m)
        rejected = np.zeros(len(v), bool)
        rejected[arc[contact]] = True

        # Fox's dist along each curvature (unit speed at omega / v) out to the fastest arc's length: the free length
        # before the axle comes within half the body's width plus the margin of a point (the band the body sweeps
        # moving forward). It only ranks the admissible arcs; their safety is step 3's.
        kappa = np.where(moving, w / np.where(moving, v, 1.0), 0.0)
        curves = _arcs(pose, moving.astype(np.float64), kappa, self._s_m)  # (K, S, 2)
        if tree is not None:
            d_m = tree.query(curves.reshape(-1, 2), distance_upper_bound=room_m)[0].reshape(curves.shape[:2])
        else:
            d_m = np.full(curves.shape[:2], np.inf)
        band = d_m[:, 1:] < min(fp.half_width_m + p.margin_m, float(d_m[0, 0]))
        free_m = np.where(band.any(axis=1), self._s_m[np.argmax(band, axis=1)], np.inf)
        # A turn in place goes nowhere: it earns no free path (else its infinite "free arc" outscores every forward arc
        # that sees an obstacle anywhere ahead, and the robot stands still facing its goal).
        dist = np.where(moving, np.minimum(free_m, self._length_m) / self._length_m, 0.0)
        heading = 1.0 - np.abs(self._bearing_half_way(pose, v, w, target, distance_m)) / np.pi
        # Room to turn: the nearest obstacle point to the axle over the horizon, up to the circumscribed radius plus
        # the margin, where a turn in place is free whatever the heading.
        turn_room = np.ones(len(v))
        np.minimum.at(turn_room, arc, np.minimum(axle_m, room_m) / room_m)
        # Each term is normalised by its largest value over the admissible samples, as DWA implementations do: the
        # window is narrow (one period of acceleration), so on absolute scales the velocity term varies by about a
        # hundredth across it and the robot creeps wherever the heading term has a slight preference.
        ok = ~rejected
        scores = (p.heading_weight * _normalised(heading, ok) + p.dist_weight * _normalised(dist, ok)
                  + p.velocity_weight * _normalised(v, ok) + p.turn_room_weight * _normalised(turn_room, ok))
        scores[rejected] = -np.inf

        velocities = np.column_stack([v, w])
        if (final and distance_m < p.goal_tolerance_m) or np.all(rejected):
            return DwaResult(self.brake(velocity if brake_velocity is None else brake_velocity), arcs, velocities,
                             scores, -1)
        k = int(np.argmax(scores))
        return DwaResult(WheelCommand(float(v[k]), float(w[k])), arcs, velocities, scores, k)

    def brake(self, velocity: tuple[float, float]) -> WheelCommand:
        """Full braking for one period: each velocity towards zero by its acceleration limit (brake_to_stop: a stop,
        which the drive slews at those limits)."""
        p = self.params
        if p.brake_to_stop:
            return WheelCommand(0.0, 0.0)
        dv, dw = p.max_accel_m_s2 * p.control_period_s, p.max_yaw_accel_rad_s2 * p.control_period_s
        v0, w0 = float(velocity[0]), float(velocity[1])
        return WheelCommand(float(np.sign(v0) * max(abs(v0) - dv, 0.0)), float(np.sign(w0) * max(abs(w0) - dw, 0.0)))

    def _window(self, v0: float, w0: float, goal_distance_m: float | None
                ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Samples of the dynamic window's v and omega ranges (Fox's V_d within V_s)."""
        p = self.params
        dv, dw = p.max_accel_m_s2 * p.control_period_s, p.max_yaw_accel_rad_s2 * p.control_period_s
        # Clipping both ends to the limits also handles a robot found outside them (a host that changed them): the
        # window then collapses onto the nearest limit.
        v_lo, v_hi = np.clip([v0 - dv, v0 + dv], 0.0, p.max_v_m_s)
        if goal_distance_m is not None:
            # Speeds from which the robot still stops at the goal (Fox's V_a for the goal point), in discrete time:
            # this period at v, then braking by a * dt per period, covers v dt + (v^2 / 2a - v dt / 2) <= d.
            a, dt = p.max_accel_m_s2, p.control_period_s
            v_stop = a * (math.sqrt((0.5 * dt) ** 2 + 2.0 * goal_distance_m / a) - 0.5 * dt)
            v_hi = max(v_lo, min(v_hi, v_stop))
        w_lo, w_hi = np.clip([w0 - dw, w0 + dw], -p.max_omega_rad_s, p.max_omega_rad_s)
        return np.linspace(v_lo, v_hi, p.v_samples), np.linspace(w_lo, w_hi, p.omega_samples)

    def _bearing_half_way(self, pose: Pose2D, v: npt.NDArray[np.float64], w: npt.NDArray[np.float64],
                          target: npt.NDArray[np.float64], distance_m: float) -> npt.NDArray[np.float64]:
        """(K,) the target's bearing (rad, in [-pi, pi]) from the pose each arc reaches after half the distance to
        the target, or after the horizon if sooner (a pure rotation: after the horizon)."""
        t_s = np.full(len(v), self.params.horizon_s)
        moving = v > 0
        t_s[moving] = np.minimum(t_s[moving], 0.5 * distance_m / v[moving])
        end = _arcs(pose, v, w, t_s[:, None])[:, 0]  # (K, 2)
        to_target = target - end
        bearing = np.arctan2(to_target[:, 1], to_target[:, 0]) - (pose.theta_rad + w * t_s)
        return np.angle(np.exp(1j * bearing))


def _normalised(term: npt.NDArray[np.float64], admissible: npt.NDArray[np.bool_]) -> npt.NDArray[np.float64]:
    """term over its largest value among the admissible samples (unchanged when that is not positive)."""
    top = float(term[admissible].max()) if admissible.any() else 0.0
    return term / top if top > 0 else term


def _arcs_at(pose: Pose2D, v: npt.NDArray[np.float64], w: npt.NDArray[np.float64],
             t_s: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """(P, 2) the position on each of P constant-velocity arcs at its own time (all (P,))."""
    return _arcs(pose, v, w, t_s[:, None])[:, 0]


def _arcs(pose: Pose2D, v: npt.NDArray[np.float64], w: npt.NDArray[np.float64],
          t_s: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """(K, T, 2) positions on the constant-velocity arcs at times t_s ((T,) shared, or (K, T) per arc), closed form
    (the chord of length v t sinc(omega t / 2) at the mean heading; np.sinc is sin(pi x) / (pi x), exact for
    omega = 0 too)."""
    t = np.broadcast_to(t_s, (len(v), np.shape(t_s)[-1]))
    half = 0.5 * w[:, None] * t
    chord = v[:, None] * t * np.sinc(half / np.pi)
    heading = pose.theta_rad + half
    return np.stack([pose.x_m + chord * np.cos(heading), pose.y_m + chord * np.sin(heading)], axis=-1)

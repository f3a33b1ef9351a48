"""The closed-loop orbit driver of the recognition node, and where it circles: paper 003 made active.

Paper 003 circles each object along a scripted arc (III-B) and names active approaches, which "drive the robot
displacement to improve its perception" (its section I), as related work. This module is the robot-side driver that
replaces the script: it drives a mission on odometry alone, and may choose, object by object, which way round to go.

The mission (`Mission`, odometry frame) is what the experimenter hands the robot: per object an `OrbitPass` (the
approximate object centre, the circle's radius, the start bearing, the path budget in metres along the circle, the
safe ring and the corners of the object's cell) and the transit waypoints that lead to it. `OrbitDriver`:
- transit: turn-then-go through the waypoints (as sim/drive.py's follower: the heading error sets the yaw rate, the
  speed falls with it and brakes for corners), then radially in to the circle at the start bearing;
- orbit: the camera looks to the robot's LEFT (mounting yaw +90 deg), so the robot keeps its heading on the circle's
  counter-clockwise tangent, the object on its left, and drives forward (v > 0: counter-clockwise) or backward (v < 0:
  clockwise, reversing). Heading = tangent + direction * atan(k (rho - r)) turns it towards the circle (the radial
  correction), and the yaw rate is the circle's curvature times the speed plus a heading term. Once a track lies
  within `association_radius_m` of the pass's (predicted) centre, the tracker's estimate of the object replaces the
  centre: perception corrects the odometry's drift where it matters, at the object;
- the pass ends when the distance driven on the circle (odometry, whichever way) reaches the budget; the robot then
  leaves radially to the cell's ring, walks the cell's corners to where the next transit joins them, and follows it.

Drift beyond one object (an extension of "perception corrects odometry drift"): the simulated Pioneer's odometry
loses about 0.4 deg of heading per metre driven, so after a hundred metres the mission's later centres, given in the
starting odometry frame, lie metres from where odometry now sees those objects (in recognition/active, seed 0, 30
deg and 5 m by the sixth object: the robot would circle empty floor and drive into the objects). With
`drift_correction` the driver keeps a `DriftModel`, a rigid map mission -> today's odometry frame that turns with
the heading drift as the robot drives and is re-anchored on every object found (its track at the end of its pass),
which also corrects the drift rate and the heading. What remains at the next object is a tenth of a metre or two,
well inside the association radius. Tracks seen before the current pass are never associated: in odometry's drifted
coordinates an object seen long ago may lie where the current one is.

Direction policies (`DirectionPolicy`):
- `ForwardPolicy`: always counter-clockwise: the scripted orbit's behaviour at the same path budget (the baseline).
- `ActivePolicy`: after `decide_after` observations of the pass's track, and again after every new one, it takes the
  track's two leading hypotheses: the objects with the best and second-best Viterbi scores (`hypotheses`: the
  recursion of hmm.decode, keeping every object's best final view, so that its scores are exactly
  HmmResult.object_log_scores). For each direction it predicts the database views each hypothesis would show over
  the remaining budget: the hypothesis's current decoded view, advanced by the bearing the robot would sweep (one
  step per camera frame, `frame_spacing_m / radius` rad; forward increases the bearing around the object), rounded
  to the nearest view. A direction's separation is the sum over those frames of the symmetric chi-squared distance
  (eq. 1, knn.chi2_distances, both ways averaged: neither view is "the observation") between the two hypotheses'
  predicted view histograms. The robot drives the direction with the larger separation; ties keep the current one.
  Turning back costs budget (the distance driven counts whichever way): the way back is scored with the remaining
  budget less `reversal_cost_m` (braking to a stop and coming back to where it was).
  The heuristic is greedy and knows only two hypotheses: it looks for the views where they differ most, not for what
  the track has already seen (a way back past views already observed still counts them), and a view decoded as its
  mirror (VFH cannot tell them apart) predicts the wrong way round. It is a one-step look-ahead, not a plan.

numpy only: no simulator, no scenario, no truth. Poses and points are in the odometry frame (metres, radians).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.recognition import hmm, knn
from rigbench.algorithms.recognition.database import ViewDatabase
from rigbench.algorithms.recognition.tracker import angular_displacements
from rigbench.algorithms.types import Pose2D, WheelCommand

FORWARD = 1  # counter-clockwise around the object, driving forward
BACKWARD = -1  # clockwise, reversing: the object stays on the robot's left
Phase = Literal["route", "orbit", "done"]


def _wrap(angle_rad: float) -> float:
    return math.remainder(angle_rad, 2.0 * math.pi)


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


def _xy(point: Sequence[float] | npt.ArrayLike) -> npt.NDArray[np.float64]:
    return np.asarray(point, np.float64).reshape(2)


# -- the mission --------------------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class OrbitPass:
    """One object to circle, as the experimenter gives it (odometry frame at the start of the run).

    centre_xy_odom: where the object stands (approximately: odometry drifts; the tracker corrects it).
    radius_m: the circle the robot's base drives. start_bearing_rad: where on the circle the pass starts, seen from
      the centre (atan2 of robot - centre). budget_m: the distance the pass may drive along the circle.
    ring_radius_m: the safe ring around the object the robot leaves to (nothing else stands within it).
    corners_xy_odom: the corners of the object's cell: the lanes between cells run along its edges.
    transit_xy_odom: the waypoints from the previous pass's cell to this pass's ring (the last one is on the ring at
      the start bearing); for the first pass, the robot's start.
    """

    centre_xy_odom: tuple[float, float]
    radius_m: float
    start_bearing_rad: float
    budget_m: float
    ring_radius_m: float
    corners_xy_odom: tuple[tuple[float, float], ...]
    transit_xy_odom: tuple[tuple[float, float], ...]
    name: str = ""  # for logs only

    def __post_init__(self) -> None:
        if not self.radius_m > 0 or self.budget_m < 0 or not self.ring_radius_m > self.radius_m:
            raise ValueError(f"pass {self.name!r}: need radius > 0, budget >= 0, ring radius > radius")
        if not self.transit_xy_odom or len(self.corners_xy_odom) < 3:
            raise ValueError(f"pass {self.name!r}: needs transit waypoints and the cell's corners")


@dataclass(frozen=True, slots=True)
class Mission:
    passes: tuple[OrbitPass, ...]
    speed_m_s: float  # on the orbits and in transit

    def __post_init__(self) -> None:
        if not self.passes or not self.speed_m_s > 0:
            raise ValueError("a mission needs at least one pass and a positive speed")


@dataclass(frozen=True, slots=True)
class DriverParams:
    """How the driver steers. The limits are the robot's (its drive clamps and slews the commands anyway); the
    driver only plans its braking and its curvature feed-forward with them."""

    max_yaw_rate_rad_s: float = math.radians(100.0)
    max_accel_m_s2: float = 0.3
    max_yaw_accel_rad_s2: float = math.radians(100.0)
    control_period_s: float = 0.02  # command() is called once per control tick (50 Hz)
    tolerance_m: float = 0.15  # a waypoint is reached this close
    turn_in_place_rad: float = math.radians(45.0)  # no forward speed beyond this heading error
    heading_gain_per_s: float = 2.0
    # Orbit: a radial error of 1 m tilts the heading by atan(1.5) = 56 deg towards the circle (capped below): the
    # radius settles in about 1 / (speed * gain) = 2 s at 0.35 m/s, four times slower than the heading loop.
    radial_gain_per_m: float = 1.5
    max_radial_correction_rad: float = math.radians(45.0)
    brake_margin: float = 0.8  # plan braking with this fraction of the acceleration limits
    association_radius_m: float = 1.0  # a track this close to the pass's centre is the pass's object
    drift_correction: bool = True  # re-anchor the rest of the mission on every object found (module docstring)

    def __post_init__(self) -> None:
        if min(self.max_yaw_rate_rad_s, self.max_accel_m_s2, self.max_yaw_accel_rad_s2, self.control_period_s,
               self.tolerance_m, self.turn_in_place_rad, self.association_radius_m) <= 0:
            raise ValueError(f"driver parameters must be positive: {self}")


@dataclass(frozen=True, slots=True)
class DriverStatus:
    """What the driver reports: for logs, and for the scorer (passes and the true path on the orbits)."""

    phase: Phase
    pass_index: int  # the pass being driven to or circled (== number of passes when done)
    direction: int  # FORWARD or BACKWARD (the orbit's, or the last one's)
    passes_completed: int
    orbit_path_odom_m: float  # distance driven on orbits, all passes, as odometry measured it
    reversals: int  # direction changes on orbits, all passes


# -- what the policies see ---------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True, eq=False)
class TrackHistory:
    """One track's observations as the HMM takes them: K-NN (states, probabilities), the camera's positions and
    the track's current position (odometry frame)."""

    knn: tuple[tuple[npt.NDArray[np.int64], npt.NDArray[np.float64]], ...]
    sensor_xy_odom: npt.NDArray[np.float64]  # (k, 2)
    track_xy_odom: npt.NDArray[np.float64]  # (2,)

    def __len__(self) -> int:
        return len(self.knn)


class DirectionPolicy(Protocol):
    def choose(self, history: TrackHistory, direction: int, remaining_m: float, radius_m: float) -> int:
        """FORWARD or BACKWARD for the rest of the pass, given the pass's track so far."""


class ForwardPolicy:
    """Always counter-clockwise: the scripted orbit, at the same path budget."""

    def choose(self, history: TrackHistory, direction: int, remaining_m: float, radius_m: float) -> int:
        return FORWARD


@dataclass(frozen=True, slots=True)
class ActiveParams:
    decide_after: int = 3  # observations of the pass's track before the first decision
    frame_spacing_m: float = 0.35 / 3.0  # path between two camera frames (speed / rate): the prediction's step
    reversal_cost_m: float = 0.4  # budget lost turning back: braking to a stop (v^2 / 2a) and returning as far
    hmm: hmm.HmmParams = field(default_factory=hmm.HmmParams)

    def __post_init__(self) -> None:
        if self.decide_after < 1 or not self.frame_spacing_m > 0 or self.reversal_cost_m < 0:
            raise ValueError(f"active parameters out of range: {self}")


def hypotheses(history: TrackHistory, n_obj: int, bearings_rad: npt.ArrayLike,
               params: hmm.HmmParams) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    """((n_obj,) each object's best Viterbi log score, (n_obj,) the last view of that object's best path).

    hmm.decode's recursion (eq. 7-9 on the block-diagonal A), keeping every object's best final view rather than
    only the winner's: the scores equal HmmResult.object_log_scores, and the winner's view is decode's last one."""
    bearings = np.asarray(bearings_rad, np.float64).reshape(-1)
    n_view = len(bearings)
    deltas = angular_displacements(history.sensor_xy_odom, history.track_xy_odom)
    log_b = hmm.observation_log(history.knn, n_obj * n_view, params).reshape(-1, n_obj, n_view)
    log_A = hmm.transition_log_blocks(deltas, bearings, params)
    score = np.full((n_obj, n_view), -math.log(n_obj * n_view)) + log_b[0]
    for k in range(1, len(log_b)):
        score = (score[:, :, None] + log_A[k - 1]).max(axis=1) + log_b[k]
    return score.max(axis=1), np.argmax(score, axis=1)  # argmax: ties to the lowest view, as viterbi_block


class ActivePolicy:
    """The direction that best separates the track's two leading hypotheses (module docstring)."""

    def __init__(self, database: ViewDatabase, params: ActiveParams = ActiveParams()) -> None:
        self.database = database
        self.params = params
        self._pair: dict[tuple[int, int], npt.NDArray[np.float64]] = {}
        self.last: dict[str, object] = {}  # the last decision's inputs and scores, for logs and tests

    def _pair_distances(self, a: int, b: int) -> npt.NDArray[np.float64]:
        """(n_view, n_view) symmetric eq. 1 between the views of objects a and b; 0 where a view is invalid (it
        predicts nothing)."""
        if (a, b) not in self._pair:
            db = self.database
            out = np.zeros((db.n_view, db.n_view))
            for i in np.flatnonzero(db.valid[a]):
                fwd = knn.chi2_distances(db.histograms[a, i], db.histograms[b])
                for j in np.flatnonzero(db.valid[b]):
                    back = knn.chi2_distances(db.histograms[b, j], db.histograms[a, i][None])[0]
                    out[i, j] = 0.5 * (fwd[j] + back)
            self._pair[(a, b)] = out
        return self._pair[(a, b)]

    def separation(self, leaders: tuple[tuple[int, int], tuple[int, int]], direction: int,
                   remaining_m: float, radius_m: float) -> float:
        """Sum over the frames left in `remaining_m` of the distance between the two hypotheses' predicted views."""
        (a, view_a), (b, view_b) = leaders
        frames = int(math.floor(max(remaining_m, 0.0) / self.params.frame_spacing_m))
        if frames <= 0:
            return 0.0
        swept = direction * self.params.frame_spacing_m * np.arange(1, frames + 1) / radius_m
        bearings = self.database.bearings_rad
        views_a = [self.database.nearest_view(bearings[view_a] + s) for s in swept]
        views_b = [self.database.nearest_view(bearings[view_b] + s) for s in swept]
        return float(self._pair_distances(a, b)[views_a, views_b].sum())

    def leaders(self, history: TrackHistory) -> tuple[tuple[int, int], tuple[int, int]] | None:
        """((object, view), (object, view)) of the best and second-best hypotheses, or None with one object."""
        db = self.database
        if db.n_obj < 2:
            return None
        scores, views = hypotheses(history, db.n_obj, db.bearings_rad, self.params.hmm)
        order = np.lexsort((np.arange(db.n_obj), -scores))  # best first, ties to the lowest object as decode
        first, second = int(order[0]), int(order[1])
        return (first, int(views[first])), (second, int(views[second]))

    def choose(self, history: TrackHistory, direction: int, remaining_m: float, radius_m: float) -> int:
        if len(history) < self.params.decide_after:
            return direction
        leaders = self.leaders(history)
        if leaders is None:
            return direction
        # Going on costs nothing; turning back loses the braking and the return (reversal_cost_m).
        ahead = self.separation(leaders, direction, remaining_m, radius_m)
        back = self.separation(leaders, -direction, remaining_m - self.params.reversal_cost_m, radius_m)
        self.last = {"leaders": leaders, "ahead": ahead, "back": back, "direction": direction}
        return -direction if back > ahead else direction


# -- the driver ---------------------------------------------------------------------------------------------------
def _rotate(v: npt.NDArray[np.float64], angle_rad: float) -> npt.NDArray[np.float64]:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


class DriftModel:
    """Where the mission's points lie in today's odometry frame: y -> R(phi) (y - m) + o, the identity at the start.

    Odometry's heading error grows with the distance driven (unequal wheel scales: kappa rad per metre; the
    simulated Pioneer's is about -0.4 deg/m, with nothing measurable per radian turned), and a heading error that
    grows while the robot is at x turns the whole world, as odometry sees it, about x. So every odometry step of ds
    metres turns the map by kappa * ds about the robot.

    Each object found (its track at the end of its pass) anchors the map there and corrects it, with a two-state
    Kalman filter on the errors of the map's heading at the last anchor (dphi) and of the rate (dkappa). The residual
    between the track and the map's prediction is, to first order,
        r = dphi * J (o - o_last) + dkappa * g,   g = sum over the steps since the last anchor of ds * J (o - robot)
    (J: a quarter turn; o, o_last: this object's and the last one's tracks). On one straight transit both columns
    point the same way (a heading error and a rate error both shift the next object sideways), so one object cannot
    tell them apart; the filter keeps that in its covariance and the next leg, in another direction, separates them.
    A track is the centroid of the surfaces the camera saw, a tenth of a metre or two off the object's centre: that
    is the measurement noise.
    """

    MAX_RATE_RAD_PER_M = 0.05  # 3 deg per metre: far beyond any odometry; a bad association cannot run away

    def __init__(self, track_sigma_m: float = 0.15, prior_rate_sigma_rad_per_m: float = math.radians(1.0),
                 heading_walk_sigma_rad: float = math.radians(0.5)) -> None:
        self.phi_rad = 0.0
        self.m = np.zeros(2)
        self.o = np.zeros(2)
        self.rate_rad_per_m = 0.0
        # The errors' covariance at the last anchor: the start is exact (odometry starts at the spawn pose).
        self.P = np.diag([1e-12, prior_rate_sigma_rad_per_m ** 2])
        self._R = 2.0 * track_sigma_m ** 2 * np.eye(2)  # this track's and the last anchor's errors
        self._Q = np.diag([heading_walk_sigma_rad ** 2, 0.0])  # per leg: wheel slip's random walk of the heading
        self._last_o: npt.NDArray[np.float64] | None = None
        self._g_m2 = np.zeros(2)
        self._path_m = 0.0

    def __call__(self, mission_xy: npt.ArrayLike) -> npt.NDArray[np.float64]:
        return self.o + _rotate(_xy(mission_xy) - self.m, self.phi_rad)

    def advance(self, robot_xy_odom: npt.NDArray[np.float64], ds_m: float, target_mission_xy: npt.ArrayLike) -> None:
        """One odometry step of ds metres (signed: reversing unwinds the heading error) at the robot's position."""
        if self._last_o is None:
            self._last_o = robot_xy_odom.copy()  # the start: where the map is exact
        angle = self.rate_rad_per_m * ds_m
        self.phi_rad += angle
        self.o = robot_xy_odom + _rotate(self.o - robot_xy_odom, angle)
        d = self(target_mission_xy) - robot_xy_odom
        self._g_m2 += ds_m * np.array([-d[1], d[0]])
        self._path_m += ds_m

    def found(self, mission_xy: npt.ArrayLike, odom_xy: npt.ArrayLike) -> None:
        """An object of the mission is where its track says: correct heading and rate, anchor the map on it."""
        m, o = _xy(mission_xy), _xy(odom_xy)
        residual = o - self(m)
        last = self._last_o if self._last_o is not None else o
        H = np.column_stack([_rotate(o - last, 0.5 * math.pi), self._g_m2])
        S = H @ self.P @ H.T + self._R
        K = self.P @ H.T @ np.linalg.inv(S)
        x = K @ residual  # the errors at the last anchor
        P = (np.eye(2) - K @ H) @ self.P
        F = np.array([[1.0, self._path_m], [0.0, 1.0]])  # the heading error grew by dkappa per metre since
        x = F @ x
        self.P = F @ P @ F.T + self._Q
        self.phi_rad += float(x[0])
        self.rate_rad_per_m = _clamp(self.rate_rad_per_m + float(x[1]), self.MAX_RATE_RAD_PER_M)
        self.m, self.o, self._last_o = m, o, o.copy()
        self._g_m2 = np.zeros(2)
        self._path_m = 0.0


@dataclass(frozen=True, slots=True)
class _Waypoint:
    """A route point: a mission point (mapped to odometry by the drift model when used) or a fixed odometry one."""

    xy: tuple[float, float]
    mission: bool = True


class OrbitDriver:
    """Drives a `Mission` on odometry (module docstring). The host calls `on_odometry` at every odometry sample,
    `on_recognition` after every frame's RecognitionOutput, and `command` at every control tick."""

    def __init__(self, mission: Mission, params: DriverParams = DriverParams(),
                 policy: DirectionPolicy | None = None) -> None:
        self.mission = mission
        self.params = params
        self.policy: DirectionPolicy = policy if policy is not None else ForwardPolicy()
        self.drift = DriftModel()
        self.pose: Pose2D | None = None
        self.phase: Phase = "route"
        self.index = 0
        self.direction = FORWARD
        self.passes_completed = 0
        self.orbit_path_m = 0.0
        self.reversals = 0
        self.found: list[int | None] = []  # per pass finished: its track (None: never associated)
        self._v_m_s = 0.0  # the drive's speed as its slew limit makes it: the curvature feed-forward's speed
        self._history: dict[int, list] = {}  # track id -> [(states, probabilities, camera xy)]
        self._track_xy: dict[int, npt.NDArray[np.float64]] = {}
        self._track: int | None = None
        self._observed_at: dict[int, int] = {}  # track id -> the last frame (a count of on_recognition) it was seen
        self._frame = 0
        self._pass_frame = 0  # the frame count when the current pass began
        self._pass_path_m = 0.0
        self._seen = 0
        self._route: list[_Waypoint] = []
        self._route_index = 0
        self._start_pass([], 0)

    # -- the mission's geometry, in today's odometry frame ------------------------------------------------------------
    @property
    def current(self) -> OrbitPass | None:
        return self.mission.passes[self.index] if self.index < len(self.mission.passes) else None

    def to_odom(self, mission_xy: npt.ArrayLike) -> npt.NDArray[np.float64]:
        return self.drift(mission_xy) if self.params.drift_correction else _xy(mission_xy)

    def predicted_centre(self) -> npt.NDArray[np.float64]:
        """Where the mission says the current pass's object is, in today's odometry frame."""
        return self.to_odom(self.current.centre_xy_odom)

    def centre(self) -> npt.NDArray[np.float64]:
        """The centre of the current pass: its track's estimate once one is associated, else the mission's."""
        if self._track is not None:
            return self._track_xy[self._track]
        return self.predicted_centre()

    def _start_pass(self, exit_route: list[_Waypoint], skip: int) -> None:
        """Head for the current pass: the exit from the last cell, then the pass's transit from `skip` on."""
        p = self.current
        self._track = None
        self._pass_frame = self._frame + 1
        self._pass_path_m = 0.0
        self._seen = 0  # observations of the pass's track already handed to the policy
        self._route = exit_route + ([_Waypoint(w) for w in p.transit_xy_odom[skip:]] if p is not None else [])
        self._route_index = 0
        self.phase = "route" if self._route or p is not None else "done"

    def _exit_route(self, finished: OrbitPass, following: OrbitPass | None) -> tuple[list[_Waypoint], int]:
        """Radially out to the ring at the robot's bearing, then along the cell's corners (the shorter way round) to
        the last of them the next transit passes. Returns the points and how much of the transit they replace.
        After the last pass: out to the ring and the nearest corner, where the robot stops (as the script does:
        beyond the segmentation's range, so the last object is not observed for the rest of the run)."""
        c = self.centre()
        bearing = math.atan2(self.pose.y_m - c[1], self.pose.x_m - c[0])
        ring = c + finished.ring_radius_m * np.array([math.cos(bearing), math.sin(bearing)])

        def angle(corner: tuple[float, float]) -> float:
            k = self.to_odom(corner)
            return math.atan2(k[1] - c[1], k[0] - c[0])

        corners = sorted(finished.corners_xy_odom, key=angle)  # counter-clockwise around the object
        here = int(np.argmin([abs(_wrap(angle(k) - bearing)) for k in corners]))
        join, join_corner = -1, here
        for t, w in enumerate(following.transit_xy_odom if following is not None else ()):
            for i, k in enumerate(corners):
                if math.dist(w, k) < 1e-6:
                    join, join_corner = t, i
        n = len(corners)
        ahead = (join_corner - here) % n
        step = 1 if ahead <= n - ahead else -1
        walk, i = [corners[here]], here
        while i != join_corner:
            i = (i + step) % n
            walk.append(corners[i])
        route = [_Waypoint((float(ring[0]), float(ring[1])), mission=False)] + [_Waypoint(k) for k in walk]
        return route, join + 1

    # -- inputs -------------------------------------------------------------------------------------------------------
    def on_odometry(self, pose: Pose2D) -> None:
        if self.pose is not None:
            dx, dy = pose.x_m - self.pose.x_m, pose.y_m - self.pose.y_m
            if self.current is not None and self.params.drift_correction:
                ds = dx * math.cos(pose.theta_rad) + dy * math.sin(pose.theta_rad)
                self.drift.advance(np.array([pose.x_m, pose.y_m]), ds, self.current.centre_xy_odom)
            if self.phase == "orbit":
                step = math.hypot(dx, dy)
                self._pass_path_m += step
                self.orbit_path_m += step
        self.pose = pose
        if self.phase == "orbit" and self._pass_path_m >= self.current.budget_m:
            self._end_pass()

    def _end_pass(self) -> None:
        finished = self.current
        self.passes_completed += 1
        self.found.append(self._track)
        if self._track is not None and self.params.drift_correction:
            self.drift.found(finished.centre_xy_odom, self._track_xy[self._track])
        following = self.mission.passes[self.index + 1] if self.index + 1 < len(self.mission.passes) else None
        exit_route, skip = self._exit_route(finished, following)
        self.index += 1
        self._start_pass(exit_route, skip)

    def on_recognition(self, output) -> None:
        """One frame's RecognitionOutput: its observations (track id, K-NN, camera position) and track positions."""
        self._frame += 1
        for ob in output.observations:
            self._history.setdefault(int(ob.track_id), []).append(
                (np.asarray(ob.neighbours), np.asarray(ob.probabilities), _xy(ob.sensor_xy_odom)))
            self._observed_at[int(ob.track_id)] = self._frame
        for track, xy in output.track_xy_odom.items():
            self._track_xy[int(track)] = _xy(xy)
        p = self.current
        if p is None:
            return
        self._associate()
        if self.phase == "orbit" and self._track is not None:
            n = len(self._history.get(self._track, ()))
            if n > self._seen:
                self._seen = n
                chosen = self.policy.choose(self.history(self._track), self.direction,
                                            p.budget_m - self._pass_path_m, p.radius_m)
                if chosen != self.direction:
                    self.reversals += 1
                    self.direction = chosen

    def _associate(self) -> None:
        """The pass's track: the nearest to the predicted centre, within the association radius, among the tracks
        observed since the pass began. Old tracks are left out: odometry has drifted since they were seen, and an
        object seen long ago may now lie, in odometry's coordinates, where this one is. Its estimate is the orbit's
        centre from then on."""
        centre = self.predicted_centre()
        best, nearest = None, self.params.association_radius_m
        for track, xy in self._track_xy.items():
            d = float(np.linalg.norm(xy - centre))
            if d <= nearest and self._observed_at.get(track, -1) >= self._pass_frame:
                best, nearest = track, d
        if best is not None:
            self._track = best

    def history(self, track: int) -> TrackHistory:
        rows = self._history[track]
        return TrackHistory(tuple((s, p) for s, p, _ in rows), np.array([x for _, _, x in rows]).reshape(-1, 2),
                            self._track_xy[track])

    # -- output -------------------------------------------------------------------------------------------------------
    def command(self) -> WheelCommand | None:
        """The wheel set-point for the next control tick (None before the first odometry sample)."""
        if self.pose is None:
            return None
        if self.phase == "route":
            v, omega = self._route_command()
        elif self.phase == "orbit":
            v, omega = self._orbit_command()
        else:
            v, omega = 0.0, 0.0
        step = self.params.max_accel_m_s2 * self.params.control_period_s
        self._v_m_s += _clamp(v - self._v_m_s, step)
        return WheelCommand(v, omega)

    def _turn_rate(self, heading_error: float) -> float:
        """Proportional, capped so the turn can stop at the yaw acceleration limit (as sim/drive.py)."""
        brake = self.params.brake_margin * self.params.max_yaw_accel_rad_s2
        return _clamp(self.params.heading_gain_per_s * heading_error,
                      min(self.params.max_yaw_rate_rad_s, math.sqrt(2.0 * brake * abs(heading_error))))

    def route_points(self) -> list[npt.NDArray[np.float64]]:
        """The route to the current pass in today's odometry frame, ending at the circle's start (after the last
        pass: the route out of its cell)."""
        points = [self.to_odom(w.xy) if w.mission else _xy(w.xy) for w in self._route]
        p = self.current
        if p is None:
            return points
        bearing = np.array([math.cos(p.start_bearing_rad), math.sin(p.start_bearing_rad)])
        return points + [self.centre() + p.radius_m * bearing]

    def _route_command(self) -> tuple[float, float]:
        pose, par = self.pose, self.params
        here = np.array([pose.x_m, pose.y_m])
        points = self.route_points()
        while self._route_index < len(points) and np.linalg.norm(points[self._route_index] - here) < par.tolerance_m:
            self._route_index += 1
        if self._route_index >= len(points):
            if self.current is None:
                self.phase = "done"
                return 0.0, 0.0
            self.phase = "orbit"
            self.direction = FORWARD
            return self._orbit_command()
        target = points[self._route_index]
        d = target - here
        distance = float(np.linalg.norm(d))
        error = _wrap(math.atan2(d[1], d[0]) - pose.theta_rad)
        speed = self.mission.speed_m_s
        v = speed * max(0.0, 1.0 - abs(error) / par.turn_in_place_rad)
        # Brake for the next corner: its turn sets the speed allowed there (0 at the circle's start).
        v_corner = 0.0
        if self._route_index + 1 < len(points):
            leg_out = points[self._route_index + 1] - target
            turn = abs(_wrap(math.atan2(leg_out[1], leg_out[0]) - math.atan2(d[1], d[0])))
            v_corner = speed * max(0.0, 1.0 - turn / par.turn_in_place_rad)
        v = min(v, math.sqrt(v_corner ** 2 + 2.0 * par.brake_margin * par.max_accel_m_s2 * distance))
        return v, self._turn_rate(error)

    def _orbit_command(self) -> tuple[float, float]:
        pose, par, p = self.pose, self.params, self.current
        c = self.centre()
        rho = math.hypot(pose.x_m - c[0], pose.y_m - c[1])
        bearing = math.atan2(pose.y_m - c[1], pose.x_m - c[0])
        # The heading stays on the counter-clockwise tangent whichever way the robot goes (the camera looks left),
        # tilted towards the circle: inwards when too far, on the side the motion's direction needs.
        tilt = _clamp(math.atan(par.radial_gain_per_m * (rho - p.radius_m)), par.max_radial_correction_rad)
        error = _wrap(bearing + 0.5 * math.pi + self.direction * tilt - pose.theta_rad)
        v = self.direction * self.mission.speed_m_s * max(0.0, 1.0 - abs(error) / par.turn_in_place_rad)
        # The circle's curvature at the speed the drive really has now (it slews), so a reversal does not over-turn.
        omega = self._v_m_s / p.radius_m + self._turn_rate(error)
        return v, _clamp(omega, par.max_yaw_rate_rad_s)

    def status(self) -> DriverStatus:
        return DriverStatus(self.phase, self.index, self.direction, self.passes_completed, self.orbit_path_m,
                            self.reversals)

    @property
    def done(self) -> bool:
        return self.phase == "done"

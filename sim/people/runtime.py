"""Playing people's scripts on a compiled world: `People.update(t_s)` before each physics step.

Each person advances their own clock from the previous update to `t_s`, action by action (an action that ends
inside a tick hands the rest of the tick to the next one, so motion does not depend on the tick length), then
their part poses are written to `data.mocap_pos/mocap_quat` and any carried body's free joint is set.

Camera poses for Walk(to_camera), Turn(face_camera) and CoverLens are read from `data.cam_xpos/cam_xmat` as the
previous step left them; this module never calls mj_forward. A palm held in front of a moving camera therefore
lags it by one physics step (2 mm at 1 m/s with the 2 ms default step). Benches (LieDown) are static geoms, read
once from the model.

A person is upright, or down: lying on the floor after a Fall, or on a bench after a LieDown, until a GetUp. The
state's `activity` is the truth label of sim/people/activity.py, `action` the finer free-text one.

Decisions:
- Sitting has no knees to bend (the figure's legs are straight): the legs swing forward until the lower foot just
  touches the floor with the pelvis on the seat, the hands come to rest on the thighs; a thigh's far side dips into
  the seat's front edge, unseen inside it.
- Lying down on a bench moves the hip point from the seat's front to the bench's middle while the body tips back,
  turns along the bench and lifts its legs, all on one smoothstep, so the pelvis slides along the seat top.
- The state's velocity is that of the hip point's floor projection over the last update (the runner updates every
  physics step): for a walker the walking velocity, for a faller or someone lying down the body's own motion.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import Activity
from rigbench.sim.conventions import wrap_angle
from rigbench.sim.people import quat as Q
from rigbench.sim.people.activity import Down, LiePhase, true_activity
from rigbench.sim.people.figure import (BODY, HAND, PARTS, REFERENCE_HEIGHT_M, RIGHT_ARM, Figure, body_name,
                                        person_of_body, pose_parts, reach_lean_rad)
from rigbench.sim.people.script import (CoverLens, Fall, GetUp, LieDown, Loiter, PeopleError, PersonConfig, Pick, Place,
                                        RaiseHand, Stand, Turn, WaitUntil, Walk)

RUN_SPEED_M_S = 2.0  # from this speed a Walk is a run: longer steps, larger arm swing
WALK_STEP_M = 0.70  # step length (one foot ahead of the other) at WALK_REF_SPEED_M_S, for a 1.75 m person
WALK_REF_SPEED_M_S = 1.2
RUN_STEP_M = 1.10
WALK_ARM_RATIO, RUN_ARM_RATIO = 0.6, 1.0  # arm swing as a fraction of leg swing
WALK_TURN_RATE_RAD_S = math.radians(360.0)  # how fast a walker turns to face where they are going
GAIT_RAMP_S = 0.3  # legs go from still to full swing (and back) in this time
ARM_RAMP_S = 0.5  # an arm goes up (raise) or forward (carry) in this time
RAISE_ABDUCT_RAD = math.radians(170.0)
CARRY_PITCH_RAD = math.radians(45.0)
COVER_LEAN_RANGE_RAD = (math.radians(-20.0), math.radians(80.0))  # trunk bend to reach a lens: back .. forward
EPS_S = 1e-9
# Benches (LieDown). The hips sit 0.10 m behind the seat's front edge (the pelvis, 0.20 m deep, just on it) and the
# person stands 0.20 m in front of that edge before sitting (the torso, 0.22 m deep, clear of it).
SEAT_HIP_INSET_M = 0.10
SEAT_STAND_OFF_M = 0.20
SIT_ARM_PITCH_RAD = math.radians(35.0)  # seated, the straight arms reach forward so the hands rest on the thighs
BENCH_TURN_RATE_RAD_S = math.radians(90.0)  # turning one's back to the bench: Turn's default rate
# A bench's seat must leave the legs room to reach the floor (legs at most this far forward from vertical) and be
# below the hips of a person standing.
MAX_SIT_LEG_PITCH_RAD = math.radians(85.0)
# Loitering time on a bench (activity.py): paper 002 gives none ("an extended period", section 3.3.1.2 sequence 6;
# its other loiterer, sequence 3 of the first courtyard, stays 22.3 s). Chosen: 10 s, so that a person who stays
# as long as the paper's loiterer is labelled loitering for most of it. Scenarios set their own.
LOITER_S = 10.0

# Palm axes in the camera frame while covering: palm width along image up, its normal along the optical axis,
# its length along image right (the wider image direction). Row-major rotation camera <- palm.
_Q_CAMERA_PALM = Q.from_matrix((0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0))


@dataclass(frozen=True, slots=True)
class PersonState:
    """Ground truth about one person at the last update."""

    name: str
    xy_m: tuple[float, float]  # the person frame's origin: below the hips standing, at the feet once fallen
    yaw_rad: float
    action: str  # walking, running, standing, turning, raising_hand, covering_lens, loitering, falling, fallen,
    #              picking, placing, sitting_down, lying_down, lying, getting_up
    activity: Activity  # the truth label (sim/people/activity.py)
    action_index: int  # -1 before the script starts, len(actions) once it is done
    speed_m_s: float  # the scripted walking speed while walking, else 0
    carrying: str | None  # the free body in the right hand, if any
    hip_xy_m: tuple[float, float]  # the floor point below the hip joints' centre: where the person is, any posture
    velocity_xy_m_s: tuple[float, float]  # of hip_xy_m over the last update


@dataclass(frozen=True, slots=True)
class _BenchRef:
    """A bench's seat as LieDown uses it: a box geom's top face, along its longer horizontal side."""

    name: str
    centre_xy: tuple[float, float]
    axis_xy: tuple[float, float]  # unit vector along the seat's length: its local +x, or +y if that side is longer
    half_length_m: float
    half_depth_m: float
    top_z_m: float


@dataclass(frozen=True, slots=True)
class _BenchPlan:
    """Where one LieDown puts the person, fixed when it starts (the side of the bench nearer to them)."""

    stand_xy: tuple[float, float]  # stands here, back to the bench, before sitting
    yaw_sit_rad: float
    hip_sit_xy: tuple[float, float]
    sit_leg_rad: float  # both legs' forward pitch when seated
    hip_lie_xy: tuple[float, float]
    yaw_lie_rad: float  # lying on the back: the person's +x points at the feet
    top_z_m: float


@dataclass(frozen=True, slots=True)
class _BodyRef:
    name: str
    body_id: int
    qpos_adr: int
    dof_adr: int
    radius_m: float  # how far the body's geometry reaches from its origin


@dataclass(frozen=True, slots=True)
class _Carried:
    body: _BodyRef
    q_yaw_body: Q.Quat  # orientation relative to the person's heading, kept while carried
    picked_at: Q.Vec  # where it lay: Pick moves it from here into the hand over its duration


def _ramp(value: float, target: float, dt_s: float, ramp_s: float) -> float:
    step = dt_s / ramp_s
    return min(target, value + step) if target > value else max(target, value - step)


def _smooth(u: float) -> float:
    """Smoothstep: 0 and 1 with zero slope at both ends, so a posture change starts and ends at rest."""
    u = min(1.0, max(0.0, u))
    return u * u * (3.0 - 2.0 * u)


def _lerp(a: tuple[float, float], b: tuple[float, float], u: float) -> tuple[float, float]:
    return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]))


def _sit_leg_rad(fig: Figure, hip_z_m: float) -> float:
    """The forward pitch of both legs that puts the hip joints `hip_z_m` above the floor with a foot on it
    (bisection: the hips drop monotonically as the straight legs swing forward)."""
    lo, hi = 0.0, MAX_SIT_LEG_PITCH_RAD
    for _ in range(40):  # to 1e-12 rad
        mid = 0.5 * (lo + hi)
        if fig.hip_above_floor_m((mid, mid)) > hip_z_m:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _bench_plan(fig: Figure, bench: _BenchRef, x_m: float, y_m: float) -> _BenchPlan:
    ax, ay = bench.axis_xy
    cx, cy = bench.centre_xy
    nx, ny = -ay, ax  # across the seat
    if (x_m - cx) * nx + (y_m - cy) * ny < 0.0:  # the side the person comes from
        nx, ny = -nx, -ny
    inset = max(0.0, bench.half_depth_m - SEAT_HIP_INSET_M * fig.scale)
    out = bench.half_depth_m + SEAT_STAND_OFF_M * fig.scale
    # Lying on the back the body runs from the soles to the head's top, height_m further: centred on the seat, the
    # hips are (hip height - height / 2) from its middle, towards the head.
    hip_from_mid = fig.hip_above_floor_m((0.0, 0.0)) - 0.5 * fig.scale * REFERENCE_HEIGHT_M
    return _BenchPlan(stand_xy=(cx + out * nx, cy + out * ny), yaw_sit_rad=math.atan2(ny, nx),
                      hip_sit_xy=(cx + inset * nx, cy + inset * ny),
                      sit_leg_rad=_sit_leg_rad(fig, bench.top_z_m + fig.seat_clearance_m(0.0)),
                      hip_lie_xy=(cx - hip_from_mid * ax, cy - hip_from_mid * ay), yaw_lie_rad=math.atan2(ay, ax),
                      top_z_m=bench.top_z_m)


def _gait(speed_m_s: float, fig: Figure) -> tuple[float, float, float]:
    """(step length m, leg swing amplitude rad, arm/leg swing ratio) for a speed. Slow walkers take shorter steps."""
    if speed_m_s >= RUN_SPEED_M_S:
        step, ratio = RUN_STEP_M * fig.scale, RUN_ARM_RATIO
    else:
        step = WALK_STEP_M * fig.scale * min(1.15, max(0.4, math.sqrt(speed_m_s / WALK_REF_SPEED_M_S)))
        ratio = WALK_ARM_RATIO
    # Compass gait: two straight legs at +-A, feet `step` apart, so sin(A) = step / (2 leg length).
    return step, math.asin(min(0.95, step / (2.0 * fig.hip_height_m))), ratio


class _Actor:
    """One person's script player and pose."""

    def __init__(self, config: PersonConfig, rng: np.random.Generator, mocap_ids: Sequence[int],
                 cameras: dict[str, int], bodies: dict[str, _BodyRef], benches: dict[str, _BenchRef],
                 loiter_s: float) -> None:
        self.config = config
        self.fig = Figure.for_height(config.height_m)
        self.rng = rng
        self.mocap_ids = tuple(mocap_ids)
        self.cameras = cameras
        self.bodies = bodies
        self.benches = benches
        self.loiter_s = loiter_s
        self.x, self.y = float(config.start_xy_m[0]), float(config.start_xy_m[1])
        self.yaw = math.radians(config.start_yaw_deg)
        self.phase = 0.0
        self.step_m, self.swing_rad, self.arm_ratio = _gait(WALK_REF_SPEED_M_S, self.fig)
        self.gait = self.raise_l = self.raise_r = self.carry_arm = 0.0
        self.fall = 0.0  # 0 standing .. 1 lying
        self.down: Down | None = None  # lying after a Fall ("fallen") or a LieDown ("bench"), until GetUp ends
        self.plan: _BenchPlan | None = None  # the bench of the current or last LieDown
        self.lie_phase: LiePhase | None = None
        self.sit = self.lie = 0.0  # 0 .. 1 through sitting down and lying down on the bench
        self.bench_since_s = 0.0  # when the person sat down on it
        self.phase_end_s = 0.0  # end of the current timed part of a LieDown or GetUp
        self.hip_xy = (self.x, self.y)
        self.velocity = (0.0, 0.0)
        self.speed = 0.0
        self.index = -1
        self.action_t0 = 0.0
        self.t = 0.0
        self.end_s = 0.0
        self.target: tuple[float, float] = (self.x, self.y)
        self.turn_to = 0.0
        self.anchor = (self.x, self.y)
        self.pause_until: float | None = None
        self.carried: _Carried | None = None
        self.tremble_phase_rad = (0.0, 0.0)  # of the palm's offset along image x and y while covering a lens

    # -- script ---------------------------------------------------------------------------------------------------
    @property
    def action(self):
        return self.config.actions[self.index] if 0 <= self.index < len(self.config.actions) else None

    def advance(self, t0: float, t1: float, data: mujoco.MjData) -> None:
        t = t0
        n = len(self.config.actions)
        while True:
            if self.index < 0:
                if t + EPS_S < self.config.start_s:
                    t_next = min(t1, self.config.start_s)
                    self._idle(t_next - t)
                    t = t_next
                    if t + EPS_S < self.config.start_s:
                        break
                self._begin(0, t, data)
            if self.index >= n:
                self._idle(t1 - t)
                break
            t, done = self._run(t, t1, data)
            if not done:
                break
            self._begin(self.index + 1, t, data)
        self.t = t1

    def _begin(self, index: int, t: float, data: mujoco.MjData) -> None:
        self.index, self.action_t0, self.speed = index, t, 0.0
        a = self.action
        if isinstance(a, Walk):
            if a.to_camera is not None:
                pos, xmat = self._camera(a.to_camera, data)
                fx, fy = -xmat[2], -xmat[5]  # the optical axis is the camera's -z
                n = math.hypot(fx, fy)
                if n < 1e-3:  # looking straight down or up: "in front" is the image's up direction
                    fx, fy = xmat[1], xmat[4]
                    n = math.hypot(fx, fy)
                self.target = (pos[0] + a.distance_m * fx / n, pos[1] + a.distance_m * fy / n)
            else:
                self.target = (float(a.to_xy_m[0]), float(a.to_xy_m[1]))
            self.step_m, self.swing_rad, self.arm_ratio = _gait(a.speed_m_s, self.fig)
        elif isinstance(a, Turn):
            if a.face_camera is not None:
                pos, _ = self._camera(a.face_camera, data)
                self.turn_to = math.atan2(pos[1] - self.y, pos[0] - self.x)
            else:
                self.turn_to = math.radians(a.yaw_deg)
        elif isinstance(a, (Stand, RaiseHand, Fall, Pick, Place)):
            self.end_s = t + a.duration_s
            if isinstance(a, Pick):
                self._take(self.bodies[a.body], data)
        elif isinstance(a, CoverLens):
            self.end_s = t + a.duration_s + 2.0 * a.reach_s
            if a.tremble_mm > 0:  # drawn only for a trembling palm, so a still one leaves the stream as it was
                self.tremble_phase_rad = (float(self.rng.uniform(0.0, 2.0 * math.pi)),
                                          float(self.rng.uniform(0.0, 2.0 * math.pi)))
        elif isinstance(a, WaitUntil):
            self.end_s = max(t, a.t_s)
        elif isinstance(a, Loiter):
            self.end_s = t + a.duration_s
            self.anchor = (self.x, self.y)
            self.pause_until = None
            self.step_m, self.swing_rad, self.arm_ratio = _gait(a.speed_m_s, self.fig)
            self._next_waypoint(a)
        elif isinstance(a, LieDown):
            self.plan = _bench_plan(self.fig, self.benches[a.bench], self.x, self.y)
            self.target = self.plan.stand_xy
            self.lie_phase = "approach"
            self.step_m, self.swing_rad, self.arm_ratio = _gait(a.speed_m_s, self.fig)
        elif isinstance(a, GetUp):
            self.end_s = t + a.duration_s
            self.phase_end_s = t + (0.5 * a.duration_s if self.down == "bench" else a.duration_s)

    def _run(self, t: float, t1: float, data: mujoco.MjData) -> tuple[float, bool]:
        """Plays the current action from t towards t1; returns the time reached and whether the action is over."""
        a = self.action
        if isinstance(a, Walk):
            t_end, arrived = self._walk_towards(self.target, a.speed_m_s, t, t1)
            return t_end, arrived
        if isinstance(a, Turn):
            delta = wrap_angle(self.turn_to - self.yaw)
            rate = math.radians(a.rate_deg_s)
            t_end = min(t1, t + abs(delta) / rate)
            self.yaw = wrap_angle(self.yaw + math.copysign(min(abs(delta), rate * (t_end - t)), delta))
            self._ramps(t_end - t, gait=0.0)
            return t_end, t + abs(delta) / rate <= t1 + EPS_S
        if isinstance(a, Loiter):
            return self._loiter(a, t, t1)
        if isinstance(a, LieDown):
            return self._lie_down(a, t, t1)
        if isinstance(a, GetUp):
            return self._get_up(a, t, t1)
        t_end = min(t1, self.end_s)
        dt = t_end - t
        if isinstance(a, RaiseHand):
            self._ramps(dt, gait=0.0, raise_side=a.side)
        elif isinstance(a, Fall):
            self._ramps(dt, gait=0.0)
            u = 1.0 if a.duration_s <= 0 else min(1.0, (t_end - self.action_t0) / a.duration_s)
            self.fall = u * u  # accelerating, like a toppling body
        elif isinstance(a, Pick):
            self._ramps(dt, gait=0.0, carry=1.0)
        else:
            self._ramps(dt, gait=0.0)
        done = self.end_s <= t1 + EPS_S
        if done:
            if isinstance(a, Place):
                self._put_down(a, data)
            elif isinstance(a, Fall):
                self.fall, self.down = 1.0, "fallen"
        return t_end, done

    def _lie_down(self, a: LieDown, t: float, t1: float) -> tuple[float, bool]:
        """Walk to the bench, turn one's back to it, sit down, lie down, stay: each part hands on what is left of
        the tick to the next."""
        plan, done = self.plan, False
        while t < t1 - EPS_S or self.lie_phase == "turn":
            if self.lie_phase == "approach":
                t, arrived = self._walk_towards(plan.stand_xy, a.speed_m_s, t, t1)
                if not arrived:
                    break
                self.lie_phase = "turn"
            elif self.lie_phase == "turn":
                delta = wrap_angle(plan.yaw_sit_rad - self.yaw)
                t_end = min(t1, t + abs(delta) / BENCH_TURN_RATE_RAD_S)
                self.yaw = wrap_angle(self.yaw + math.copysign(min(abs(delta), BENCH_TURN_RATE_RAD_S * (t_end - t)),
                                                               delta))
                self._ramps(t_end - t, gait=0.0)
                if t + abs(delta) / BENCH_TURN_RATE_RAD_S > t1 + EPS_S:
                    t = t_end
                    break
                t, self.yaw = t_end, plan.yaw_sit_rad
                self.lie_phase, self.bench_since_s, self.phase_end_s = "sit", t, t + a.sit_s
            else:
                t_end = min(t1, self.phase_end_s)
                self._ramps(t_end - t, gait=0.0)
                into = t_end - (self.phase_end_s - {"sit": a.sit_s, "lie": a.lie_s, "hold": a.duration_s}[
                    self.lie_phase])
                if self.lie_phase == "sit":
                    self.sit = into / a.sit_s
                elif self.lie_phase == "lie":
                    self.sit, self.lie = 1.0, into / a.lie_s
                t = t_end
                if t < self.phase_end_s - EPS_S:
                    break
                if self.lie_phase == "sit":
                    self.sit, self.lie_phase, self.phase_end_s = 1.0, "lie", t + a.lie_s
                elif self.lie_phase == "lie":
                    self.lie, self.lie_phase, self.phase_end_s = 1.0, "hold", t + a.duration_s
                    self.down = "bench"
                else:
                    self.lie_phase, done = None, True
                    break
        self._place_on_bench()
        return t, done

    def _get_up(self, a: GetUp, t: float, t1: float) -> tuple[float, bool]:
        """From the floor: the fall backwards. From a bench: lying down, then sitting down, backwards."""
        t_end = min(t1, self.end_s)
        self._ramps(t_end - t, gait=0.0)
        if self.down == "fallen":
            self.fall = 1.0 - _smooth((t_end - self.action_t0) / a.duration_s)
        else:
            half = 0.5 * a.duration_s
            self.lie = 1.0 - min(1.0, (t_end - self.action_t0) / half)
            self.sit = 1.0 - min(1.0, max(0.0, (t_end - self.action_t0 - half) / half))
            self._place_on_bench()
        done = self.end_s <= t1 + EPS_S
        if done:
            self.fall = self.sit = self.lie = 0.0
            if self.down == "bench":
                self.x, self.y = self.plan.stand_xy
                self.yaw = self.plan.yaw_sit_rad
            self.down = None
        return t_end, done

    def _place_on_bench(self) -> None:
        """The person frame's origin and heading follow the posture on the bench (state xy_m and yaw_rad)."""
        if self.plan is not None and (self.sit > 0.0 or self.lie > 0.0):
            x, y, _, yaw, _, _ = self._bench_pose((0.0, 0.0))
            self.x, self.y, self.yaw = x, y, yaw

    def _bench_pose(self, swing_rad: tuple[float, float]) -> tuple[float, float, float | None, float, float, float]:
        """(x, y, origin z or None, yaw, fall angle, legs' extra forward pitch) of the person frame on the bench, for
        the sit and lie blends; `swing_rad` is what is left of the walking swing (the hips rest on the seat whatever
        the legs do).

        Sitting: the origin (below the hips) slides from the standing point to below the seat's hip point while the
        legs swing forward. Lying: the hip point moves along the seat top (at the trunk's clearance) to the bench's
        middle while the body tips back, turns along the bench and the legs come up in line with it; the origin is
        where the hips' offset, so rotated, puts it."""
        plan = self.plan
        s_sit, s_lie = _smooth(self.sit), _smooth(self.lie)
        if s_lie <= 0.0:
            x, y = _lerp(plan.stand_xy, plan.hip_sit_xy, s_sit)
            return x, y, None, plan.yaw_sit_rad, 0.0, plan.sit_leg_rad * s_sit
        tilt = 0.5 * math.pi * s_lie
        legs = plan.sit_leg_rad * (1.0 - s_lie)
        yaw = plan.yaw_sit_rad + s_lie * wrap_angle(plan.yaw_lie_rad - plan.yaw_sit_rad)
        hx, hy = _lerp(plan.hip_sit_xy, plan.hip_lie_xy, s_lie)
        hz = plan.top_z_m + self.fig.seat_clearance_m(tilt)
        h = self.fig.hip_above_floor_m((legs + swing_rad[0], legs + swing_rad[1]))
        # The hips are h above the origin along the person's tipped z axis: R_z(yaw) R_y(-tilt) (0, 0, h).
        return (hx + h * math.sin(tilt) * math.cos(yaw), hy + h * math.sin(tilt) * math.sin(yaw),
                hz - h * math.cos(tilt), yaw, tilt, legs)

    def _walk_towards(self, target: tuple[float, float], speed: float, t: float, t1: float) -> tuple[float, bool]:
        dx, dy = target[0] - self.x, target[1] - self.y
        dist = math.hypot(dx, dy)
        t_arrive = t + dist / speed
        arrived = t_arrive <= t1 + EPS_S
        t_end = min(t1, t_arrive)
        dt = t_end - t
        if dist > 1e-12:
            travel = dist if arrived else speed * dt
            if arrived:
                self.x, self.y = target
            else:
                self.x, self.y = self.x + dx / dist * travel, self.y + dy / dist * travel
            self.phase = (self.phase + math.pi * travel / self.step_m) % (2.0 * math.pi)
            delta = wrap_angle(math.atan2(dy, dx) - self.yaw)
            self.yaw = wrap_angle(self.yaw + math.copysign(min(abs(delta), WALK_TURN_RATE_RAD_S * dt), delta))
        self.speed = 0.0 if arrived else speed
        self._ramps(dt, gait=1.0)
        return t_end, arrived

    def _loiter(self, a: Loiter, t: float, t1: float) -> tuple[float, bool]:
        stop = min(t1, self.end_s)
        while t < stop - EPS_S:
            if self.pause_until is not None:
                t_end = min(stop, self.pause_until)
                self._ramps(t_end - t, gait=0.0)
                self.speed = 0.0
                if t_end >= self.pause_until - EPS_S:
                    self.pause_until = None
                    self._next_waypoint(a)
                t = t_end
            else:
                t, arrived = self._walk_towards(self.target, a.speed_m_s, t, stop)
                if arrived:
                    # A floor on the pause keeps time moving even with radius 0 and no pause.
                    self.pause_until = t + max(0.05, float(self.rng.uniform(*a.pause_s)))
        done = self.end_s <= t1 + EPS_S
        if done:
            self.speed = 0.0
        return max(t, stop), done

    def _next_waypoint(self, a: Loiter) -> None:
        r = a.radius_m * math.sqrt(float(self.rng.uniform()))  # uniform over the disc's area
        phi = float(self.rng.uniform(0.0, 2.0 * math.pi))
        self.target = (self.anchor[0] + r * math.cos(phi), self.anchor[1] + r * math.sin(phi))

    def _idle(self, dt: float) -> None:
        self.speed = 0.0
        if dt > 0:
            self._ramps(dt, gait=0.0)

    def _ramps(self, dt: float, *, gait: float, raise_side: str | None = None, carry: float | None = None) -> None:
        if dt <= 0:
            return
        self.gait = _ramp(self.gait, gait, dt, GAIT_RAMP_S)
        self.raise_l = _ramp(self.raise_l, 1.0 if raise_side == "left" else 0.0, dt, ARM_RAMP_S)
        self.raise_r = _ramp(self.raise_r, 1.0 if raise_side == "right" else 0.0, dt, ARM_RAMP_S)
        if carry is None:
            carry = 1.0 if self.carried is not None else 0.0
        self.carry_arm = _ramp(self.carry_arm, carry, dt, ARM_RAMP_S)

    # -- carried bodies -------------------------------------------------------------------------------------------
    def _take(self, ref: _BodyRef, data: mujoco.MjData) -> None:
        q_world_body = tuple(float(v) for v in data.xquat[ref.body_id])
        picked_at = tuple(float(v) for v in data.xpos[ref.body_id])
        self.carried = _Carried(ref, Q.mul(Q.about_z(-self.yaw), q_world_body), picked_at)  # type: ignore[arg-type]

    def _put_down(self, a: Place, data: mujoco.MjData) -> None:
        ref = self.carried.body
        self._set_free_body(data, ref, (float(a.to_xy_m[0]), float(a.to_xy_m[1]), float(a.height_m)))
        self.carried = None

    def _set_free_body(self, data: mujoco.MjData, ref: _BodyRef, pos: Q.Vec) -> None:
        data.qpos[ref.qpos_adr:ref.qpos_adr + 3] = pos
        data.qpos[ref.qpos_adr + 3:ref.qpos_adr + 7] = Q.mul(Q.about_z(self.yaw), self.carried.q_yaw_body)
        data.qvel[ref.dof_adr:ref.dof_adr + 6] = 0.0

    # -- pose -----------------------------------------------------------------------------------------------------
    def _camera(self, name: str, data: mujoco.MjData) -> tuple[tuple[float, ...], tuple[float, ...]]:
        cid = self.cameras[name]
        return tuple(data.cam_xpos[cid].tolist()), tuple(data.cam_xmat[cid].tolist())

    def write(self, data: mujoco.MjData) -> None:
        leg = self.gait * self.swing_rad * math.sin(self.phase)
        arm_l, arm_r = -self.arm_ratio * leg, self.arm_ratio * leg  # each arm swings with the opposite leg
        arm_l *= 1.0 - self.raise_l
        arm_r = (arm_r * (1.0 - self.raise_r)) * (1.0 - self.carry_arm) + CARRY_PITCH_RAD * self.carry_arm
        a = self.action
        cover = self._cover_target(a, data, leg) if isinstance(a, CoverLens) else None
        x, y, yaw, origin_z = self.x, self.y, self.yaw, None
        fall_rad, legs = 0.5 * math.pi * self.fall, (leg, -leg)
        if self.plan is not None and (self.sit > 0.0 or self.lie > 0.0):
            x, y, origin_z, yaw, fall_rad, sit_leg = self._bench_pose(legs)
            legs = (leg + sit_leg, -leg + sit_leg)
            # The hands come forward onto the thighs as the person sits, and back along the body as they lie.
            hands = SIT_ARM_PITCH_RAD * _smooth(self.sit) * (1.0 - _smooth(self.lie))
            arm_l, arm_r = arm_l + hands, arm_r + hands
        poses = pose_parts(self.fig, x, y, yaw, leg_pitch_rad=legs, arm_pitch_rad=(arm_l, arm_r),
                           arm_abduct_rad=(RAISE_ABDUCT_RAD * self.raise_l, RAISE_ABDUCT_RAD * self.raise_r),
                           fall_rad=fall_rad, lean_rad=cover[3] if cover else 0.0, origin_z_m=origin_z)
        if cover is not None:
            self._cover(cover, poses)
        self.hip_xy = (poses[BODY][0][0], poses[BODY][0][1])
        for mid, (pos, quat) in zip(self.mocap_ids, poses):
            data.mocap_pos[mid] = pos
            data.mocap_quat[mid] = quat
        if self.carried is not None:
            self._write_carried(a, poses[HAND], data)

    def _write_carried(self, a, palm: tuple[Q.Vec, Q.Quat], data: mujoco.MjData) -> None:
        """The carried body against the palm (on its normal's side, towards the midline when the arm hangs); Pick
        moves it there from where it lay and Place from there to where it goes, each over its duration."""
        (px, py, pz), palm_q = palm
        ref = self.carried.body
        off = Q.rotate(palm_q, (0.0, self.fig.palm_half_m[1] + ref.radius_m, 0.0))
        held = (px + off[0], py + off[1], pz + off[2])
        if isinstance(a, (Pick, Place)):
            u = 1.0 if a.duration_s <= 0 else min(1.0, max(0.0, (self.t - self.action_t0) / a.duration_s))
            if isinstance(a, Pick):
                start, goal = self.carried.picked_at, held
            else:
                start, goal = held, (float(a.to_xy_m[0]), float(a.to_xy_m[1]), float(a.height_m))
            held = tuple(p + u * (g - p) for p, g in zip(start, goal))  # type: ignore[assignment]
        self._set_free_body(data, ref, held)

    def _cover_target(self, a: CoverLens, data: mujoco.MjData, leg_rad: float):
        """(blend, palm position, palm quat, trunk lean) while covering a lens, or None when the palm is at rest.

        The palm moves in over reach_s, stays, and moves back; the trunk bends forward (or back a little) so that
        the straight arm reaches the palm where it can: a lens at knee height needs a deep bow.
        """
        into = self.t - self.action_t0
        if a.reach_s > 0:
            blend = min(1.0, into / a.reach_s, (self.end_s - self.t) / a.reach_s)
        else:
            blend = 1.0 if self.t < self.end_s - EPS_S else 0.0
        if blend <= 0.0:
            return None
        pos, xmat = self._camera(a.camera, data)
        d = a.distance_m + self.fig.palm_half_m[1]  # palm centre: its near face is distance_m from the lens
        target = (pos[0] - xmat[2] * d, pos[1] - xmat[5] * d, pos[2] - xmat[8] * d)
        if a.tremble_mm > 0:
            # Tremble: an offset in the lens plane (camera x = image right, camera y = image up), a deterministic
            # function of the time into the action; the blend below brings it in and out with the palm.
            w = 2.0 * math.pi * a.tremble_hz * (self.t - self.action_t0)
            ex = 1e-3 * a.tremble_mm * math.sin(w + self.tremble_phase_rad[0])
            ey = 1e-3 * a.tremble_mm * math.sin(w + self.tremble_phase_rad[1])
            target = tuple(target[i] + xmat[3 * i] * ex + xmat[3 * i + 1] * ey for i in range(3))
        q_target = Q.mul(Q.from_matrix(xmat), _Q_CAMERA_PALM)
        rel = Q.rotate(Q.about_z(-self.yaw), (target[0] - self.x, target[1] - self.y, target[2]))
        hip_z = self.fig.hip_above_floor_m((leg_rad, -leg_rad))
        lean = reach_lean_rad(self.fig, hip_z, rel, lean_range_rad=COVER_LEAN_RANGE_RAD)
        return blend, target, q_target, blend * lean

    @staticmethod
    def _cover(cover, poses: list) -> None:
        """Puts the palm between its rest pose and the lens; the right arm points at it."""
        blend, target, q_target, _ = cover
        (rest, q_rest), shoulder = poses[HAND], poses[RIGHT_ARM][0]
        palm = tuple(r + blend * (g - r) for r, g in zip(rest, target))
        poses[HAND] = (palm, Q.slerp(q_rest, q_target, blend))
        v = (palm[0] - shoulder[0], palm[1] - shoulder[1], palm[2] - shoulder[2])
        n = math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
        if n > 1e-6:
            poses[RIGHT_ARM] = (shoulder, Q.between((0.0, 0.0, -1.0), (v[0] / n, v[1] / n, v[2] / n)))

    def state(self) -> PersonState:
        a = self.action
        n = len(self.config.actions)
        lying = {"fallen": "fallen", "bench": "lying", None: "standing"}[self.down]
        if self.index < 0 or self.index >= n or isinstance(a, (Stand, WaitUntil)):
            action = lying
        elif isinstance(a, Walk) or (isinstance(a, LieDown) and self.lie_phase == "approach"):
            action = "running" if a.speed_m_s >= RUN_SPEED_M_S else "walking"
        elif isinstance(a, LieDown):
            action = {"turn": "turning", "sit": "sitting_down", "lie": "lying_down", "hold": "lying"}[self.lie_phase]
        else:
            action = {Turn: "turning", RaiseHand: "raising_hand", CoverLens: "covering_lens", Loiter: "loitering",
                      Fall: "falling", GetUp: "getting_up", Pick: "picking", Place: "placing"}[type(a)]
        activity = true_activity(a, down=self.down, lie_phase=self.lie_phase if isinstance(a, LieDown) else None,
                                 fall_fraction=self.fall, bench_s=self.t - self.bench_since_s, loiter_s=self.loiter_s,
                                 action_s=self.t - self.action_t0)
        return PersonState(self.config.name, (self.x, self.y), self.yaw, action, activity, self.index, self.speed,
                           self.carried.body.name if self.carried is not None else None, self.hip_xy, self.velocity)


def _bench(model: mujoco.MjModel, name: str, fig: Figure, where: str) -> _BenchRef:
    gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
    if gid < 0:
        seats = sorted(model.geom(g).name for g in range(model.ngeom)
                       if model.geom(g).name.startswith("bench") and "_leg" not in model.geom(g).name)
        raise PeopleError(f"{where}: no geom {name!r} in the model; benches (their seat geoms): {seats}")
    if model.geom_type[gid] != mujoco.mjtGeom.mjGEOM_BOX or model.body_weldid[model.geom_bodyid[gid]] != 0:
        raise PeopleError(f"{where}: geom {name!r} is not a static box, so it is not a bench seat")
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    R = data.geom_xmat[gid].reshape(3, 3)
    if abs(R[2, 2]) < 0.99:
        tilt_deg = float(np.degrees(np.arccos(abs(R[2, 2]))))
        raise PeopleError(f"{where}: the seat {name!r} is tilted (its z axis is {tilt_deg:.0f} deg from vertical); a "
                          "bench seat must be level")
    hx, hy, hz = (float(v) for v in model.geom_size[gid])
    along, half_length, half_depth = (R[:2, 0], hx, hy) if hx >= hy else (R[:2, 1], hy, hx)
    along = along / np.linalg.norm(along)
    top = float(data.geom_xpos[gid, 2]) + hz
    if top + fig.seat_clearance_m(0.0) >= fig.hip_above_floor_m((0.0, 0.0)) - 1e-3:
        raise PeopleError(f"{where}: the seat {name!r} is {top:.2f} m high, too high to sit on for a person "
                          f"{fig.scale * REFERENCE_HEIGHT_M:.2f} m tall")
    if fig.hip_above_floor_m((MAX_SIT_LEG_PITCH_RAD,) * 2) > top + fig.seat_clearance_m(0.0):
        raise PeopleError(f"{where}: the seat {name!r} is {top:.2f} m high, too low to sit on with straight legs")
    return _BenchRef(name, (float(data.geom_xpos[gid, 0]), float(data.geom_xpos[gid, 1])),
                     (float(along[0]), float(along[1])), half_length, half_depth, top)


def _free_body(model: mujoco.MjModel, name: str, where: str) -> _BodyRef:
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if bid < 0:
        free = [model.body(b).name for b in range(model.nbody) if model.body_jntnum[b] > 0
                and model.jnt_type[model.body_jntadr[b]] == mujoco.mjtJoint.mjJNT_FREE]
        raise PeopleError(f"{where}: no body {name!r} in the model; free bodies: {free}")
    jnt = model.body_jntadr[bid]
    if model.body_jntnum[bid] != 1 or model.jnt_type[jnt] != mujoco.mjtJoint.mjJNT_FREE:
        raise PeopleError(f"{where}: body {name!r} is not a free body (one free joint), so it cannot be carried")
    geoms = tuple(range(model.body_geomadr[bid], model.body_geomadr[bid] + model.body_geomnum[bid]))
    radius = max((float(np.linalg.norm(model.geom_pos[g])) + float(model.geom_rbound[g]) for g in geoms), default=0.05)
    return _BodyRef(name, bid, int(model.jnt_qposadr[jnt]), int(model.jnt_dofadr[jnt]), radius)


class People:
    """Every person of a world, in config order (their id in `person_ids` and `names`)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, configs: Sequence[PersonConfig],
                 rng: np.random.Generator, *, loiter_s: float = LOITER_S) -> None:
        """`loiter_s`: how long on a bench before a person counts as loitering (sim/people/activity.py)."""
        if not math.isfinite(loiter_s) or loiter_s < 0:
            raise PeopleError(f"loiter_s must be a finite number >= 0 seconds, got {loiter_s!r}")
        configs = tuple(configs)
        self.names = tuple(c.name for c in configs)
        if len(set(self.names)) != len(self.names):
            raise PeopleError(f"person names must be unique, got {list(self.names)}")
        self._data = data
        near_m = float(model.vis.map.znear * model.stat.extent)
        # One child stream per person: adding a person never changes another person's random choices.
        streams = rng.spawn(len(configs)) if configs else []
        self._actors: list[_Actor] = []
        for config, stream in zip(configs, streams):
            mocap_ids = []
            for part in PARTS:
                bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body_name(config.name, part))
                if bid < 0 or model.body_mocapid[bid] < 0:
                    raise PeopleError(f"person {config.name!r}: the model has no mocap body "
                                      f"{body_name(config.name, part)!r}; build the world with "
                                      "edit=[attach_people(configs)]")
                mocap_ids.append(int(model.body_mocapid[bid]))
            cameras: dict[str, int] = {}
            bodies: dict[str, _BodyRef] = {}
            benches: dict[str, _BenchRef] = {}
            for i, a in enumerate(config.actions):
                where = f"person {config.name!r}, action {i} ({type(a).__name__})"
                camera = getattr(a, "to_camera", None) or getattr(a, "face_camera", None) or getattr(a, "camera", None)
                if camera is not None:
                    cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
                    if cid < 0:
                        known = [model.camera(c).name for c in range(model.ncam)]
                        raise PeopleError(f"{where}: no camera {camera!r} in the model; cameras: {known}")
                    cameras[camera] = cid
                if isinstance(a, CoverLens) and a.distance_m <= near_m:
                    raise PeopleError(f"{where}: the near clip plane is {near_m:.3f} m from the lens (znear "
                                      f"{model.vis.map.znear:g} x extent {model.stat.extent:.2f}), so a palm at "
                                      f"{a.distance_m} m would not be drawn; build the world with "
                                      "attach_people(configs)")
                if isinstance(a, Pick):
                    bodies[a.body] = _free_body(model, a.body, where)
                if isinstance(a, LieDown):
                    benches[a.bench] = _bench(model, a.bench, Figure.for_height(config.height_m), where)
            self._actors.append(_Actor(config, stream, mocap_ids, cameras, bodies, benches, float(loiter_s)))
        self._by_name = {a.config.name: a for a in self._actors}
        self._t = float(data.time)
        for actor in self._actors:
            actor.t = self._t
            actor.write(data)

    def update(self, t_s: float) -> None:
        """Advances every script to simulation time `t_s` and writes the poses. Call before each physics step."""
        t_s = float(t_s)
        if t_s < self._t - EPS_S:
            raise PeopleError(f"time went backwards: update({t_s}) after update({self._t})")
        t_s = max(t_s, self._t)
        dt = t_s - self._t
        for actor in self._actors:
            before = actor.hip_xy
            actor.advance(self._t, t_s, self._data)
            actor.write(self._data)
            if dt > EPS_S:
                actor.velocity = ((actor.hip_xy[0] - before[0]) / dt, (actor.hip_xy[1] - before[1]) / dt)
        self._t = t_s

    def _actor(self, name: str) -> _Actor:
        try:
            return self._by_name[name]
        except KeyError:
            raise PeopleError(f"no person {name!r}; people: {list(self.names)}") from None

    def state(self, name: str) -> PersonState:
        return self._actor(name).state()

    def states(self) -> tuple[PersonState, ...]:
        """Every person's state, in id order."""
        return tuple(a.state() for a in self._actors)

    def done(self, name: str) -> bool:
        """Whether the person's script has finished (they stand, or lie, still from now on)."""
        actor = self._actor(name)
        return actor.index >= len(actor.config.actions)

    def person_ids(self, model: mujoco.MjModel) -> npt.NDArray[np.int32]:
        """(ngeom,) int32: for each geom, the id (index in `names`) of the person it belongs to, or -1."""
        index = {name: i for i, name in enumerate(self.names)}
        of_body = np.full(model.nbody, -1, np.int32)
        for b in range(model.nbody):
            person = person_of_body(model.body(b).name)
            if person is not None and person in index:
                of_body[b] = index[person]
        return of_body[model.geom_bodyid]

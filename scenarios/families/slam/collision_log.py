"""The collision log of a SLAM or navigation run: each contact episode between the robot and the scene, what it
touched, and whether the navigator's obstacle map held the obstacle where it touched.

A collision is a contact episode between a robot geom and a static geom other than the floor: contact that resumes
within `COLLISION_GAP_S` of the last is the same episode (a robot pushing against a desk leg bounces in and out of
contact from one physics step to the next, and counting each touch made one push hundreds of collisions).
`contact_s` adds up the time in contact, so a long push still shows.

What a reader needs to tell a perception miss from a control miss, at the episode's first contact:
- the contact point in the robot's true base frame, and the obstacle points DWA kept its arcs from
  (NavReport.obstacles_xy_m) in the base frame of the navigator's own pose estimate: `dwa_nearest_m` is the
  distance between the contact point and the nearest of them. Within `SEEN_TOL_M` the obstacle was in DWA's map
  where it touched (a control miss: braking too late, or arcs too close); beyond it, or with no points at all, it
  was not (a perception miss, or a pose error as large). Both frames are the robot's, so the SLAM pose's drift in
  the map frame does not count against the map.
- how long before the first contact the contact point had been among DWA's points without a break
  (`dwa_known_s`, over the last `HISTORY_S` at most), and the robot's true speed at the contact (`true_speed_m_s`,
  over the last `SPEED_WINDOW_S`) and when the point came into DWA's points (`speed_when_known_m_s`): an obstacle
  known for longer than the robot needed to stop from that speed (over its deceleration limit) was braked for too
  late; one that came into the points just before was seen too late.
- the navigator's state and command then, and whether DWA was braking (no arc kept).

`collisions.csv` holds one row per episode (`CollisionLog.write_csv`).
"""

from __future__ import annotations

import csv
import io
import math
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.navigation.node import NavReport
from rigbench.algorithms.types import Pose2D
from rigbench.scenarios.atomic import write_bytes
from rigbench.sim.ground_truth import Truth

COLLISION_GAP_S = 1.0
# The map metrics' obstacle tolerance (map_metrics.TOL_M): a DWA point this close to the contact point stood for the
# obstacle that was touched.
SEEN_TOL_M = 0.05
HISTORY_S = 10.0  # how far back dwa_known_s looks: several times the 1.7 s a Pioneer needs to stop from 0.5 m/s
SPEED_WINDOW_S = 0.2  # the true speed at a contact: the mean over the ticks before it

COLUMNS = ("episode", "start_s", "end_s", "contact_s", "obstacle", "robot_geom", "true_x_m", "true_y_m",
           "true_theta_deg", "contact_x_m", "contact_y_m", "nav_state", "command_v_m_s", "command_omega_rad_s",
           "dwa_braking", "dwa_points", "dwa_nearest_m", "dwa_known_s", "true_speed_m_s", "speed_when_known_m_s")


@dataclass(frozen=True, slots=True)
class CollisionEpisode:
    """One contact episode; the fields after `contact_s` are as at its first contact (NaN / "" where unknown: no
    true pose, a stream cache without contact positions, an open-loop run without a navigator)."""

    start_s: float
    end_s: float
    contact_s: float
    obstacles: tuple[str, ...]  # every static geom touched during the episode, "geom (body)", first one first
    robot_geom: str
    true_pose: Pose2D | None
    contact_xy_m: tuple[float, float]  # world frame
    nav_state: str
    command: tuple[float, float]  # (v m/s, omega rad/s) the navigator last issued
    dwa_braking: bool | None  # no arc kept (DwaResult.chosen == -1); None without a DWA decision
    dwa_points: int  # how many obstacle points DWA had (-1 without a navigator)
    dwa_nearest_m: float
    dwa_known_s: float  # how long the contact point had been among DWA's points (0 if not at contact)
    true_speed_m_s: float  # the base's true speed over the plane just before the contact
    speed_when_known_m_s: float  # the same when the contact point came into DWA's points (NaN if it never did)

    @property
    def seen(self) -> bool | None:
        """Whether DWA's obstacle points held the obstacle where it touched (None when that cannot be told)."""
        if self.dwa_points < 0 or math.isnan(self.dwa_nearest_m):  # inf: DWA had no points at all
            return None
        return self.dwa_nearest_m <= SEEN_TOL_M


def _geom_name(model: mujoco.MjModel, geom: int) -> str:
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, geom) or f"#{geom}"
    body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.geom_bodyid[geom])) or "world"
    return f"{name} ({body})"


def _to_base(pose: Pose2D, xy: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    d = np.asarray(xy, np.float64).reshape(-1, 2) - (pose.x_m, pose.y_m)
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)


class CollisionLog:
    """Follows the truth's contacts tick by tick (`observe`); `episodes` once the run is over.

    robot_geom / obstacle_geom: (ngeom,) bool, which geoms are the robot's and which are static scene other than the
    floor (scorer.py's GeomClasses)."""

    def __init__(self, model: mujoco.MjModel, robot_geom: npt.NDArray[np.bool_],
                 obstacle_geom: npt.NDArray[np.bool_]) -> None:
        self._model = model
        self._robot_geom = robot_geom
        self._obstacle_geom = obstacle_geom
        self._episodes: list[CollisionEpisode] = []
        self._open: dict | None = None  # the episode being followed: its first-contact fields, its running totals
        self._last_contact_s = -math.inf
        self._last_stamp_s: float | None = None
        # (stamp, true pose, the navigator's estimate, DWA's points) of the last HISTORY_S: dwa_known_s, the speed
        self._history: deque[tuple[float, Pose2D | None, Pose2D | None, npt.NDArray[np.float64] | None]] = deque()

    @property
    def episodes(self) -> list[CollisionEpisode]:
        done = list(self._episodes)
        if self._open is not None:
            done.append(self._episode(self._open))
        return done

    @property
    def contact_time_s(self) -> float:
        return sum(e.contact_s for e in self.episodes)

    def unseen(self) -> int | None:
        """How many episodes touched an obstacle DWA's points did not hold there (None without a navigator)."""
        seen = [e.seen for e in self.episodes]
        if any(s is None for s in seen):
            return None
        return sum(1 for s in seen if not s)

    def observe(self, stamp_s: float, truth: Truth, nav: NavReport | None, estimate: Pose2D | None) -> None:
        """One tick: truth's contacts; the navigator's report and the pose estimate its DWA used (None without)."""
        pairs = truth.contacts
        robot_a, robot_b = self._robot_geom[pairs[:, 0]], self._robot_geom[pairs[:, 1]]
        hit_b = robot_a & self._obstacle_geom[pairs[:, 1]]
        hit_a = robot_b & self._obstacle_geom[pairs[:, 0]]
        touching = np.flatnonzero(hit_a | hit_b)
        dt = 0.0 if self._last_stamp_s is None else stamp_s - self._last_stamp_s
        self._last_stamp_s = stamp_s
        self._history.append((stamp_s, truth.base_pose, estimate, None if nav is None else nav.obstacles_xy_m))
        while stamp_s - self._history[0][0] > HISTORY_S:
            self._history.popleft()
        if not len(touching):
            return
        obstacles = [int(pairs[i, 1] if hit_b[i] else pairs[i, 0]) for i in touching]
        if stamp_s - self._last_contact_s > COLLISION_GAP_S:
            if self._open is not None:
                self._episodes.append(self._episode(self._open))
            self._open = self._first_contact(stamp_s, truth, nav, estimate, touching[0], hit_b[touching[0]])
        self._open["end_s"] = stamp_s
        self._open["contact_s"] += dt
        for geom in obstacles:
            name = _geom_name(self._model, geom)
            if name not in self._open["obstacles"]:
                self._open["obstacles"].append(name)
        self._last_contact_s = stamp_s

    def _first_contact(self, stamp_s: float, truth: Truth, nav: NavReport | None, estimate: Pose2D | None,
                       index: int, robot_first: bool) -> dict:
        pair = truth.contacts[index]
        robot = int(pair[0] if robot_first else pair[1])
        if len(truth.contact_pos_m) == len(truth.contacts):
            contact_xy = truth.contact_pos_m[index, :2].astype(np.float64)
        else:  # a stream cache recorded before the contacts' positions were
            contact_xy = np.array([math.nan, math.nan])
        step = None if nav is None else nav.step
        nearest, points = math.nan, -1
        if nav is not None:
            points = len(nav.obstacles_xy_m)
            if points and estimate is not None and truth.base_pose is not None and np.all(np.isfinite(contact_xy)):
                contact_base = _to_base(truth.base_pose, contact_xy)
                dwa_base = _to_base(estimate, nav.obstacles_xy_m)
                nearest = float(np.min(np.linalg.norm(dwa_base - contact_base, axis=1)))
            elif not points:
                nearest = math.inf
        known = (math.nan if math.isnan(nearest) else self._known_s(stamp_s, contact_xy) if nearest <= SEEN_TOL_M
                 else 0.0)
        speed_known = self._speed_m_s(stamp_s - known) if nearest <= SEEN_TOL_M else math.nan
        return {"start_s": stamp_s, "end_s": stamp_s, "contact_s": 0.0, "obstacles": [],
                "robot_geom": _geom_name(self._model, robot), "true_pose": truth.base_pose,
                "contact_xy_m": (float(contact_xy[0]), float(contact_xy[1])),
                "nav_state": "" if step is None else step.state,
                "command": (math.nan, math.nan) if step is None else (step.command.v_m_s, step.command.omega_rad_s),
                "dwa_braking": None if step is None or step.dwa is None else step.dwa.chosen < 0,
                "dwa_points": points, "dwa_nearest_m": nearest, "dwa_known_s": known,
                "true_speed_m_s": self._speed_m_s(stamp_s), "speed_when_known_m_s": speed_known}

    def _known_s(self, stamp_s: float, contact_xy: npt.NDArray[np.float64]) -> float:
        """How long before stamp_s the world point contact_xy had been among DWA's points, without a break, each tick
        compared in its own base frames (truth's for the point, the estimate's for DWA's points)."""
        earliest = stamp_s
        for t, true_pose, estimate, points in reversed(self._history):
            if true_pose is None or estimate is None or points is None or not len(points):
                break
            gap = np.min(np.linalg.norm(_to_base(estimate, points) - _to_base(true_pose, contact_xy), axis=1))
            if gap > SEEN_TOL_M:
                break
            earliest = t
        return stamp_s - earliest

    def _speed_m_s(self, at_s: float) -> float:
        """The true speed over the plane over the SPEED_WINDOW_S of history before at_s (NaN without enough)."""
        now = None
        for t, pose, _, _ in reversed(self._history):
            if now is None:
                if t <= at_s + 1e-9:
                    now = (t, pose)
                continue
            if now[0] - t >= SPEED_WINDOW_S:
                if pose is None or now[1] is None:
                    return math.nan
                return math.hypot(now[1].x_m - pose.x_m, now[1].y_m - pose.y_m) / (now[0] - t)
        return math.nan

    @staticmethod
    def _episode(fields: dict) -> CollisionEpisode:
        return CollisionEpisode(**{**fields, "obstacles": tuple(fields["obstacles"])})

    def write_csv(self, path: Path) -> None:
        """One row per episode (COLUMNS), written atomically."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(COLUMNS)
        for k, e in enumerate(self.episodes, start=1):
            pose = e.true_pose
            writer.writerow([
                k, f"{e.start_s:.3f}", f"{e.end_s:.3f}", f"{e.contact_s:.3f}", "; ".join(e.obstacles), e.robot_geom,
                "" if pose is None else f"{pose.x_m:.3f}", "" if pose is None else f"{pose.y_m:.3f}",
                "" if pose is None else f"{math.degrees(pose.theta_rad):.1f}",
                f"{e.contact_xy_m[0]:.3f}", f"{e.contact_xy_m[1]:.3f}", e.nav_state,
                f"{e.command[0]:.3f}", f"{e.command[1]:.3f}", "" if e.dwa_braking is None else int(e.dwa_braking),
                e.dwa_points if e.dwa_points >= 0 else "", f"{e.dwa_nearest_m:.3f}", f"{e.dwa_known_s:.2f}",
                f"{e.true_speed_m_s:.3f}", f"{e.speed_when_known_m_s:.3f}"])
        write_bytes(path, buffer.getvalue().encode())

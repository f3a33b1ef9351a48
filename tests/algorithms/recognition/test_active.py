"""The orbit driver and its direction policies (algorithms/recognition/active.py) on a kinematic robot: v and omega
integrated from the driver's commands through the drive's speed and acceleration limits, odometry exact unless a
test adds drift, and the tracker replaced by the object's position as odometry would see it. No simulator."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rigbench.algorithms.recognition import hmm
from rigbench.algorithms.recognition.active import (
    BACKWARD,
    FORWARD,
    ActiveParams,
    ActivePolicy,
    DriftModel,
    DriverParams,
    Mission,
    OrbitDriver,
    OrbitPass,
    TrackHistory,
    hypotheses,
)
from rigbench.algorithms.recognition.database import DatabaseKey, ViewDatabase, equally_spaced_bearings
from rigbench.algorithms.recognition.types import VFH_BINS
from rigbench.algorithms.types import Pose2D

DT_S = 0.02  # the control and odometry period
RING_M = 2.4
HALF_CELL_M = 2.5
PIONEER_CAMERA_FORWARD_M = 0.17  # robots/pioneer3dx.xml, rgbd_mount


class KinematicRobot:
    """A differential drive that follows (v, omega) set-points within the Pioneer's limits, as sim/drive.py's
    DriveController does, and integrates its pose exactly."""

    def __init__(self, x: float, y: float, theta: float) -> None:
        self.x, self.y, self.theta = x, y, theta
        self.v = self.omega = 0.0

    def step(self, command) -> None:
        v, omega = (0.0, 0.0) if command is None else (command.v_m_s, command.omega_rad_s)
        v = max(-1.2, min(1.2, v))
        omega = max(-math.radians(100), min(math.radians(100), omega))
        self.v += max(-0.3 * DT_S, min(0.3 * DT_S, v - self.v))
        self.omega += max(-math.radians(100) * DT_S, min(math.radians(100) * DT_S, omega - self.omega))
        self.theta += self.omega * DT_S
        self.x += self.v * math.cos(self.theta) * DT_S
        self.y += self.v * math.sin(self.theta) * DT_S

    @property
    def pose(self) -> Pose2D:
        return Pose2D(self.x, self.y, self.theta)

    def camera_xy(self, forward_m: float) -> np.ndarray:
        return np.array([self.x + forward_m * math.cos(self.theta), self.y + forward_m * math.sin(self.theta)])


def cell(centre, start_bearing: float, budget_m: float, transit=None, radius_m: float = 1.5) -> OrbitPass:
    cx, cy = centre
    corners = tuple((cx + sx * HALF_CELL_M, cy + sy * HALF_CELL_M) for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)))
    ring = (cx + RING_M * math.cos(start_bearing), cy + RING_M * math.sin(start_bearing))
    return OrbitPass((cx, cy), radius_m, start_bearing, budget_m, RING_M, corners,
                     tuple(transit or ()) + (ring,))


def facing(p: OrbitPass) -> KinematicRobot:
    """On the pass's ring point, facing the object (as the scenario spawns the robot)."""
    x, y = p.transit_xy_odom[-1]
    return KinematicRobot(x, y, math.atan2(p.centre_xy_odom[1] - y, p.centre_xy_odom[0] - x))


def frame(robot: KinematicRobot, objects: dict[int, np.ndarray], knn=None) -> SimpleNamespace:
    """A RecognitionOutput as the driver reads it: every object within 3 m of the camera in view, as its track."""
    camera = robot.camera_xy(PIONEER_CAMERA_FORWARD_M)
    seen = []
    for track, xy in objects.items():
        d = xy - camera
        if np.hypot(*d) < 3.0 and abs(math.remainder(math.atan2(d[1], d[0]) - robot.theta - math.pi / 2,
                                                      2 * math.pi)) < math.radians(29):
            states, probs = knn if knn is not None else (np.array([0]), np.array([1.0]))
            seen.append(SimpleNamespace(track_id=track, neighbours=states, probabilities=probs, sensor_xy_odom=camera))
    return SimpleNamespace(observations=tuple(seen), track_xy_odom=dict(objects))


def drive(driver: OrbitDriver, robot: KinematicRobot, seconds: float, objects=None, frame_every: int = 17,
          until_done: bool = True):
    """Run the loop; returns per tick (time, x, y, theta, phase, pass index)."""
    log = []
    for k in range(int(seconds / DT_S)):
        driver.on_odometry(robot.pose)
        robot.step(driver.command())
        if objects is not None and k % frame_every == 0:
            driver.on_recognition(frame(robot, objects))
        log.append((k * DT_S, robot.x, robot.y, robot.theta, driver.phase, driver.index))
        if until_done and driver.done:
            break
    return log


def orbit_rows(log, index: int = 0, settle_s: float = 4.0):
    rows = [r for r in log if r[4] == "orbit" and r[5] == index]
    return [r for r in rows if r[0] >= rows[0][0] + settle_s]


def camera_bearing_error_rad(row, centre, forward_m: float) -> float:
    """The angle between the camera's optical axis (the robot's left) and the line from the camera to the centre."""
    _, x, y, theta, *_ = row
    cam = np.array([x + forward_m * math.cos(theta), y + forward_m * math.sin(theta)])
    d = np.asarray(centre) - cam
    return math.remainder(math.atan2(d[1], d[0]) - (theta + math.pi / 2), 2 * math.pi)


# -- the orbit ------------------------------------------------------------------------------------------------------
def test_it_circles_the_centre_at_the_radius_with_the_camera_on_it() -> None:
    p = cell((1.0, -2.0), start_bearing=0.7, budget_m=2 * math.pi * 1.5)
    robot = facing(p)
    driver = OrbitDriver(Mission((p,), 0.35))
    log = drive(driver, robot, 60.0)
    rows = orbit_rows(log)
    assert driver.done and driver.passes_completed == 1 and len(rows) > 500
    radii = [math.hypot(r[1] - 1.0, r[2] + 2.0) for r in rows]
    assert max(abs(r - 1.5) for r in radii) < 0.03
    # a camera on the base looks straight at the centre; the Pioneer's, 0.17 m ahead of it, by atan(0.17 / 1.5)
    # off (the base turns about the centre, the camera's line of sight is parallel to the radius): geometry only
    assert max(abs(camera_bearing_error_rad(r, p.centre_xy_odom, 0.0)) for r in rows) < math.radians(2.0)
    offset = math.atan2(PIONEER_CAMERA_FORWARD_M, 1.5)
    assert max(abs(abs(camera_bearing_error_rad(r, p.centre_xy_odom, PIONEER_CAMERA_FORWARD_M)) - offset)
               for r in rows) < math.radians(2.0)
    # counter-clockwise: the bearing around the centre increases
    bearings = np.unwrap([math.atan2(r[2] + 2.0, r[1] - 1.0) for r in rows])
    assert np.all(np.diff(bearings) > -1e-9) and bearings[-1] - bearings[0] > math.radians(250)


class _ReverseAfter:
    """A policy that turns back once the track has `n` observations."""

    def __init__(self, n: int) -> None:
        self.n = n

    def choose(self, history, direction, remaining_m, radius_m):
        return BACKWARD if len(history) >= self.n else direction


def test_it_reverses_when_told_keeping_the_object_on_its_left_and_stops_at_the_budget() -> None:
    centre = np.array([0.0, 0.0])
    p = cell(tuple(centre), start_bearing=0.0, budget_m=4.0)
    robot = facing(p)
    driver = OrbitDriver(Mission((p,), 0.35), policy=_ReverseAfter(8))
    log = drive(driver, robot, 60.0, objects={5: centre})
    assert driver.done and driver.reversals == 1 and driver.direction == BACKWARD
    rows = orbit_rows(log, settle_s=0.0)
    bearings = np.unwrap([math.atan2(r[2], r[1]) for r in rows])
    turn = int(np.argmax(bearings))
    assert 0 < turn < len(rows) - 50  # it went counter-clockwise, then clockwise
    back = rows[turn + 100:]  # once it is reversing at speed
    assert np.all(np.diff([math.atan2(r[2], r[1]) for r in back]) < 0)
    assert max(abs(math.hypot(r[1], r[2]) - 1.5) for r in back) < 0.03
    assert max(abs(camera_bearing_error_rad(r, centre, 0.0)) for r in back) < math.radians(3.0)
    # the budget counts the distance driven whichever way; the pass ends on it (within one odometry step)
    assert driver.orbit_path_m == pytest.approx(4.0, abs=0.01)
    path = sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(rows, rows[1:]))
    assert path == pytest.approx(4.0, abs=0.02)


def test_a_pass_ends_at_its_budget() -> None:
    p = cell((0.0, 0.0), start_bearing=-2.0, budget_m=1.2)
    robot = facing(p)
    driver = OrbitDriver(Mission((p,), 0.3))
    log = drive(driver, robot, 40.0)
    rows = orbit_rows(log, settle_s=0.0)
    assert driver.passes_completed == 1 and driver.done
    assert driver.orbit_path_m == pytest.approx(1.2, abs=0.01)
    # then out of the cell to its nearest corner, and stop there: out of the segmentation's 3 m range
    drive(driver, robot, 3.0, until_done=False)
    assert min(math.dist((robot.x, robot.y), k) for k in p.corners_xy_odom) < 0.3 and robot.v == 0.0
    swept = math.remainder(math.atan2(rows[-1][2], rows[-1][1]) - math.atan2(rows[0][2], rows[0][1]), 2 * math.pi)
    assert swept == pytest.approx(1.2 / 1.5, abs=math.radians(8))  # the arc, less the turn onto the circle


def test_the_tracker_replaces_the_mission_centre_within_the_association_radius() -> None:
    mission_centre, true_centre, far = np.array([0.0, 0.0]), np.array([0.3, 0.4]), np.array([1.6, -0.3])
    p = cell(tuple(mission_centre), start_bearing=math.pi / 2, budget_m=6.0)
    robot = facing(p)
    # the object 0.5 m from where the mission says (tracked) and a second track 1.6 m away (never the pass's)
    driver = OrbitDriver(Mission((p,), 0.35))
    log = drive(driver, robot, 60.0, objects={0: true_centre, 1: far})
    rows = orbit_rows(log, settle_s=10.0)
    assert driver.found == [0]
    assert max(abs(math.hypot(r[1] - true_centre[0], r[2] - true_centre[1]) - 1.5) for r in rows) < 0.03


def test_it_follows_the_transit_to_the_next_pass_and_keeps_clear_of_the_objects() -> None:
    a = cell((0.0, 0.0), start_bearing=-2.5, budget_m=2.0)
    # the plan's lanes: from a's cell corner (2.5, 2.5) along the shared edge to b's corner (2.5, -2.5)... as
    # layout.py walks them; here b is east of a
    transit = ((2.5, -2.5), (5.0, -2.5))
    b = cell((5.0, 0.0), start_bearing=-1.2, budget_m=2.0, transit=transit)
    robot = facing(a)
    objects = {0: np.array(a.centre_xy_odom), 1: np.array(b.centre_xy_odom)}
    driver = OrbitDriver(Mission((a, b), 0.35))
    log = drive(driver, robot, 120.0, objects=objects)
    assert driver.done and driver.passes_completed == 2 and driver.found == [0, 1]
    xy = np.array([(r[1], r[2]) for r in log])
    for w in transit:
        assert np.min(np.linalg.norm(xy - w, axis=1)) < 0.2  # every lane corner was driven through
    for centre in objects.values():
        assert np.min(np.linalg.norm(xy - centre, axis=1)) > 1.4  # nothing closer than the orbit
    assert orbit_rows(log, index=1, settle_s=0.0), "the second pass was driven"


# -- drift ----------------------------------------------------------------------------------------------------------
def test_the_drift_model_learns_the_heading_drift_from_the_objects_it_finds() -> None:
    """Odometry's map of the world turns about the robot by kappa per metre. A heading error and a rate error look
    alike on one straight leg; over legs in other directions the model learns both and predicts the next object."""
    kappa = math.radians(0.45)  # a Pioneer with 0.25 % wheel scale difference
    truth, model = DriftModel(), DriftModel()
    truth.rate_rad_per_m = kappa
    objects = [np.array(p) for p in ((0.0, 0.0), (5.0, 0.0), (5.0, 5.0), (0.0, 5.0), (0.0, 10.0), (5.0, 10.0))]
    errors = []
    for start, end in zip(objects, objects[1:]):
        steps = int(np.linalg.norm(end - start) / 0.01)
        for i in range(steps):
            robot = truth(start + (end - start) * (i + 1) / steps)  # where odometry puts the robot
            truth.advance(robot, 0.01, end)
            model.advance(robot, 0.01, end)
        errors.append(float(np.linalg.norm(model(end) - truth(end))))
        model.found(end, truth(end))  # the tracker sees the object where odometry puts it
    raw = np.linalg.norm(truth(objects[-1]) - objects[-1])
    assert raw > 1.0  # the mission's point, taken as it is, is far off
    assert model.rate_rad_per_m == pytest.approx(kappa, rel=0.1)
    assert errors[-1] < 0.05 and errors[-1] < 0.2 * errors[0], errors


def test_with_drifting_odometry_it_still_finds_every_object() -> None:
    """Three objects on a line with the odometry's heading drifting 0.45 deg per metre: without the drift model the
    third lies about 1 m from its mission point; with it, the robot finds and circles each."""
    passes = [cell((0.0, 0.0), -2.0, 1.5),
              cell((5.0, 0.0), -2.0, 1.5, transit=((2.5, -2.5), (5.0, -2.5))),
              cell((10.0, 0.0), -2.0, 1.5, transit=((7.5, -2.5), (10.0, -2.5)))]
    kappa = math.radians(0.45)

    def run(correct: bool) -> tuple[OrbitDriver, float]:
        robot = facing(passes[0])
        odom = [robot.x, robot.y, robot.theta]
        driver = OrbitDriver(Mission(tuple(passes), 0.35), DriverParams(drift_correction=correct))
        closest = 1e9
        for k in range(int(200 / DT_S)):
            driver.on_odometry(Pose2D(*odom))
            before = (robot.x, robot.y, robot.theta)
            robot.step(driver.command())
            ds = (robot.x - before[0]) * math.cos(robot.theta) + (robot.y - before[1]) * math.sin(robot.theta)
            odom[2] += robot.theta - before[2] + kappa * ds
            odom[0] += ds * math.cos(odom[2])
            odom[1] += ds * math.sin(odom[2])
            if k % 17 == 0:
                # the objects where odometry sees them: the true pose turned and shifted into odometry's frame
                turn = odom[2] - robot.theta
                seen = {}
                for i, q in enumerate(passes):
                    d = np.array(q.centre_xy_odom) - (robot.x, robot.y)
                    seen[i] = np.array(odom[:2]) + [d[0] * math.cos(turn) - d[1] * math.sin(turn),
                                                    d[0] * math.sin(turn) + d[1] * math.cos(turn)]
                view = frame(robot, {i: np.array(q.centre_xy_odom) for i, q in enumerate(passes)})
                view.track_xy_odom = seen
                driver.on_recognition(view)
            closest = min(closest, min(math.hypot(robot.x - q.centre_xy_odom[0], robot.y - q.centre_xy_odom[1])
                                       for q in passes))
            if driver.done:
                break
        return driver, closest

    driver, closest = run(correct=True)
    assert driver.done and driver.found == [0, 1, 2] and closest > 1.35
    assert driver.drift.rate_rad_per_m == pytest.approx(kappa, rel=0.2)


# -- the active policy ----------------------------------------------------------------------------------------------
def _database(histograms: np.ndarray) -> ViewDatabase:
    n_obj, n_view, _ = histograms.shape
    return ViewDatabase(DatabaseKey("s", "o", "p"), tuple(f"object_{i}" for i in range(n_obj)),
                        equally_spaced_bearings(n_view), histograms.astype(np.float32),
                        np.ones((n_obj, n_view), bool))


def _histograms(rng: np.random.Generator, n: int) -> np.ndarray:
    h = rng.uniform(0.1, 1.0, (n, VFH_BINS))
    return h / h.sum(axis=1, keepdims=True) * 100.0


def _planted(same_views: tuple[int, ...]) -> ViewDatabase:
    """Three objects of eight views; objects 0 and 1 show identical histograms at `same_views`, different ones
    elsewhere; object 2 differs from both everywhere."""
    rng = np.random.default_rng(7)
    h = np.stack([_histograms(rng, 8) for _ in range(3)])
    h[1, list(same_views)] = h[0, list(same_views)]
    return _database(h)


def _track_at_view(view: int, n: int, objects=(0, 1), n_view: int = 8) -> TrackHistory:
    """n observations a few degrees apart around view `view` (bearing 45 deg * view), each as likely to be view
    `view` of either object."""
    centre = np.array([2.0, -1.0])
    bearings = math.radians(45.0 * view) + math.radians(2.0) * np.arange(n)
    sensor = centre + 1.5 * np.c_[np.cos(bearings), np.sin(bearings)]
    states = np.array([o * n_view + view for o in objects])
    knn = tuple((states, np.full(len(states), 1.0 / len(states))) for _ in range(n))
    return TrackHistory(knn, sensor, centre)


def test_hypotheses_scores_are_the_decoders() -> None:
    rng = np.random.default_rng(3)
    n_obj, n_view = 4, 8
    bearings = equally_spaced_bearings(n_view)
    for _ in range(5):
        n = int(rng.integers(2, 12))
        knn = tuple((rng.choice(n_obj * n_view, 6, replace=False), rng.dirichlet(np.ones(6))) for _ in range(n))
        angles = np.cumsum(rng.uniform(-0.3, 0.3, n))
        sensor = 1.5 * np.c_[np.cos(angles), np.sin(angles)]
        history = TrackHistory(knn, sensor, np.zeros(2))
        params = hmm.HmmParams(k_neighbours=6)
        scores, views = hypotheses(history, n_obj, bearings, params)
        from rigbench.algorithms.recognition.tracker import angular_displacements

        result = hmm.decode(knn, angular_displacements(sensor, np.zeros(2)), n_obj, bearings, params)
        np.testing.assert_allclose(scores, result.object_log_scores)
        assert views[result.object] == result.views[-1]


def test_the_active_policy_turns_back_where_the_hypotheses_differ() -> None:
    # At view 1, going forward (views 2, 3, 4) both objects look alike; going back (views 0, 7, 6) they differ.
    policy = ActivePolicy(_planted(same_views=(1, 2, 3, 4, 5)), ActiveParams(decide_after=3, frame_spacing_m=0.1,
                                                                             reversal_cost_m=0.3))
    history = _track_at_view(1, 4)
    remaining = 1.5 * math.radians(135)  # three views' worth
    assert policy.leaders(history) == ((0, 1), (1, 1))
    assert policy.choose(history, FORWARD, remaining, 1.5) == BACKWARD
    assert policy.last["back"] > 0 and policy.last["ahead"] == 0.0
    # reversing already, it keeps going back
    assert policy.choose(history, BACKWARD, remaining, 1.5) == BACKWARD


def test_the_active_policy_goes_on_where_the_way_ahead_separates() -> None:
    policy = ActivePolicy(_planted(same_views=(0, 1, 7, 6, 5)), ActiveParams(decide_after=3, frame_spacing_m=0.1))
    history = _track_at_view(1, 4)
    assert policy.choose(history, FORWARD, 1.5 * math.radians(135), 1.5) == FORWARD
    assert policy.last["ahead"] > 0 and policy.last["back"] == 0.0


def test_the_active_policy_waits_and_keeps_its_direction_on_a_tie() -> None:
    same = _planted(same_views=tuple(range(8)))  # objects 0 and 1 alike from everywhere: nothing to gain
    policy = ActivePolicy(same, ActiveParams(decide_after=3, frame_spacing_m=0.1, reversal_cost_m=0.0))
    assert policy.choose(_track_at_view(1, 4), FORWARD, 2.0, 1.5) == FORWARD
    assert policy.choose(_track_at_view(1, 4), BACKWARD, 2.0, 1.5) == BACKWARD
    differ = ActivePolicy(_planted(same_views=(1, 2, 3, 4, 5)), ActiveParams(decide_after=3, frame_spacing_m=0.1))
    assert differ.choose(_track_at_view(1, 2), FORWARD, 3.0, 1.5) == FORWARD  # two observations: too early
    assert differ.choose(_track_at_view(1, 3), FORWARD, 3.0, 1.5) == BACKWARD
    assert differ.choose(_track_at_view(1, 3), FORWARD, 0.05, 1.5) == FORWARD  # no frame left to gain


def test_the_driver_reverses_for_the_active_policy_on_a_planted_pair() -> None:
    database = _planted(same_views=(1, 2, 3, 4, 5))
    centre = np.array([0.0, 0.0])
    p = cell(tuple(centre), start_bearing=math.radians(40), budget_m=1.5 * math.radians(150))
    robot = facing(p)
    policy = ActivePolicy(database, ActiveParams(decide_after=3, frame_spacing_m=0.35 / 3))
    driver = OrbitDriver(Mission((p,), 0.35), policy=policy)
    knn = (np.array([1, 9]), np.array([0.5, 0.5]))  # view 1 of objects 0 and 1, as likely
    for k in range(int(60 / DT_S)):
        driver.on_odometry(robot.pose)
        robot.step(driver.command())
        if k % 17 == 0:
            driver.on_recognition(frame(robot, {3: centre}, knn=knn))
        if driver.done:
            break
    assert driver.done and driver.reversals == 1 and driver.direction == BACKWARD

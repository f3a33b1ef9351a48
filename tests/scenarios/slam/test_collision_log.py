"""The collision log (scenarios/families/slam/collision_log.py) on hand-made contacts in a two-geom scene: episodes,
what they touched, and whether DWA's obstacle points held the obstacle where it touched."""

from __future__ import annotations

import csv
import math

import mujoco
import numpy as np

from rigbench.algorithms.navigation.dwa import DwaResult
from rigbench.algorithms.navigation.navigator import NavStep
from rigbench.algorithms.navigation.node import NavReport
from rigbench.algorithms.types import Pose2D, WheelCommand
from rigbench.scenarios.families.slam.collision_log import SEEN_TOL_M, CollisionLog
from rigbench.sim.ground_truth import Truth

XML = """<mujoco><worldbody>
  <geom name="floor" type="plane" size="5 5 0.1"/>
  <body name="desk_c00"><geom name="leg_1" type="box" size="0.02 0.02 0.35" pos="1 0 0.35"/></body>
  <body name="robot/base" pos="0.7 0 0.1"><freejoint/><geom name="robot/bumper" type="box" size="0.2 0.2 0.1"/></body>
</worldbody></mujoco>"""
FLOOR, LEG, BUMPER = 0, 1, 2
ROBOT_GEOM = np.array([False, False, True])
OBSTACLE_GEOM = np.array([False, True, False])
CONTACT_XY = (0.98, 0.0)  # where the bumper meets the leg
TRUE_POSE = Pose2D(0.7, 0.0, 0.0)


def truth(stamp_s: float, touching: bool, positions: bool = True, pose: Pose2D | None = TRUE_POSE) -> Truth:
    pairs = [(FLOOR, BUMPER)] + ([(BUMPER, LEG)] if touching else [])
    pos = [(0.7, 0.0, 0.0)] + ([(*CONTACT_XY, 0.1)] if touching else [])
    return Truth(stamp_s=stamp_s, tick=int(round(stamp_s * 100)), T_world_base=None, base_pose=pose,
                 T_world_camera={}, segmentation={}, visibility={}, T_world_object={},
                 contacts=np.array(pairs, np.int32), contact_pos_m=np.array(pos) if positions else np.zeros((0, 3)))


def report(points_xy_m: list[tuple[float, float]], braking: bool = False) -> NavReport:
    dwa = DwaResult(WheelCommand(0.0, 0.0) if braking else WheelCommand(0.3, 0.1), np.zeros((1, 2, 2)),
                    np.zeros((1, 2)), np.zeros(1), -1 if braking else 0)
    step = NavStep(dwa.command, None, None, "driving", dwa)
    return NavReport((), step, 0, np.array(points_xy_m, np.float64).reshape(-1, 2))


def log() -> CollisionLog:
    return CollisionLog(mujoco.MjModel.from_xml_string(XML), ROBOT_GEOM, OBSTACLE_GEOM)


def test_touches_within_the_gap_are_one_episode_and_a_later_touch_another() -> None:
    collisions = log()
    for stamp_s, touching in [(0.0, False), (0.1, True), (0.2, True), (0.3, False), (0.9, True), (1.0, False),
                              (2.5, True), (2.6, True)]:
        collisions.observe(stamp_s, truth(stamp_s, touching), None, None)
    episodes = collisions.episodes
    assert [(e.start_s, e.end_s) for e in episodes] == [(0.1, 0.9), (2.5, 2.6)]
    # time in contact: each touching tick counts the time since the tick before it
    assert math.isclose(episodes[0].contact_s, 0.1 + 0.1 + 0.6) and math.isclose(episodes[1].contact_s, 1.5 + 0.1)
    assert episodes[0].obstacles == ("leg_1 (desk_c00)",) and episodes[0].robot_geom == "robot/bumper (robot/base)"
    assert episodes[0].contact_xy_m == CONTACT_XY
    assert collisions.unseen() is None  # no navigator: nothing to compare with


def test_an_obstacle_in_dwas_points_where_it_touched_was_seen_even_with_a_drifted_pose() -> None:
    """DWA's points are placed with the navigator's estimate, the contact with the truth: compared in the base frame
    of each, a pose estimate 0.4 m and 30 deg off does not make a mapped obstacle unseen."""
    estimate = Pose2D(1.1, -0.3, math.radians(30.0))
    ahead = (CONTACT_XY[0] - TRUE_POSE.x_m, CONTACT_XY[1] - TRUE_POSE.y_m)  # the contact in the true base frame
    c, s = math.cos(estimate.theta_rad), math.sin(estimate.theta_rad)
    mapped = (estimate.x_m + c * ahead[0] - s * ahead[1], estimate.y_m + s * ahead[0] + c * ahead[1])
    for points, seen in [([mapped, (5.0, 5.0)], True), ([CONTACT_XY], False), ([], False)]:
        collisions = log()
        collisions.observe(0.0, truth(0.0, True), report(points, braking=True), estimate)
        (episode,) = collisions.episodes
        assert episode.seen is seen and collisions.unseen() == (0 if seen else 1)
        assert episode.dwa_braking is True and episode.command == (0.0, 0.0) and episode.nav_state == "driving"
        if seen:
            assert episode.dwa_nearest_m < 1e-9
        else:
            assert episode.dwa_nearest_m > SEEN_TOL_M


def test_without_the_contacts_positions_seen_cannot_be_told() -> None:
    collisions = log()
    collisions.observe(0.0, truth(0.0, True, positions=False), report([CONTACT_XY]), TRUE_POSE)
    (episode,) = collisions.episodes
    assert math.isnan(episode.contact_xy_m[0]) and episode.seen is None and collisions.unseen() is None


def test_the_csv_has_a_row_per_episode(tmp_path) -> None:
    collisions = log()
    collisions.observe(0.0, truth(0.0, True), report([CONTACT_XY]), TRUE_POSE)
    collisions.observe(3.0, truth(3.0, True), report([]), TRUE_POSE)
    path = tmp_path / "collisions.csv"
    collisions.write_csv(path)
    rows = list(csv.DictReader(path.open()))
    assert [r["episode"] for r in rows] == ["1", "2"]
    assert rows[0]["obstacle"] == "leg_1 (desk_c00)" and float(rows[0]["dwa_nearest_m"]) == 0.0
    assert rows[1]["dwa_points"] == "0" and rows[1]["dwa_nearest_m"] == "inf" and rows[1]["dwa_known_s"] == "0.00"
    assert [p.name for p in tmp_path.iterdir()] == ["collisions.csv"]  # no temporary file left behind


def test_how_long_dwa_knew_the_obstacle_and_how_fast_the_robot_came() -> None:
    """The robot drives at 0.4 m/s towards the leg and slows to 0.1 m/s at 1.5 s; DWA's points hold the leg from 1.0 s
    on (placed where it is, with a perfect estimate), and the contact comes at 2.5 s: known for 1.5 s, at 0.4 m/s."""
    collisions = log()
    for k in range(26):
        stamp_s = 0.1 * k
        x_m = 0.7 - 0.1 * (2.5 - stamp_s) if stamp_s >= 1.5 else 0.6 - 0.4 * (1.5 - stamp_s)
        pose = Pose2D(x_m, 0.0, 0.0)
        points = [CONTACT_XY] if stamp_s >= 1.0 - 1e-9 else [(5.0, 5.0)]
        collisions.observe(stamp_s, truth(stamp_s, k == 25, pose=pose), report(points), pose)
    (episode,) = collisions.episodes
    assert math.isclose(episode.dwa_known_s, 1.5, abs_tol=1e-9)
    assert math.isclose(episode.true_speed_m_s, 0.1, rel_tol=1e-9)
    assert math.isclose(episode.speed_when_known_m_s, 0.4, rel_tol=1e-9)
    collisions = log()
    collisions.observe(0.0, truth(0.0, True), report([(5.0, 5.0)]), TRUE_POSE)
    assert collisions.episodes[0].dwa_known_s == 0.0  # not among the points at contact
    collisions = log()
    collisions.observe(0.0, truth(0.0, True), None, None)
    assert math.isnan(collisions.episodes[0].dwa_known_s)  # no navigator

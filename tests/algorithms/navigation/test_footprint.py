"""The robot's rectangle: its geometry from the robot's spec, and its clearance against brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from rigbench.algorithms.navigation.footprint import Footprint
from rigbench.sim.robot_spec import ROBOT_SPECS


def brute_clearance_m(fp: Footprint, x: float, y: float, theta: float, points: np.ndarray) -> float:
    """Signed distance by brute force: outside, the distance to the rectangle filled with 2 mm samples; inside, minus
    the distance to the nearest edge."""
    c, s = math.cos(theta), math.sin(theta)
    body = (points - (x, y)) @ np.array([[c, -s], [s, c]])  # into the body frame
    inside = (body[:, 0] > -fp.rear_m) & (body[:, 0] < fp.front_m) & (np.abs(body[:, 1]) < fp.half_width_m)
    xs = np.linspace(-fp.rear_m, fp.front_m, int((fp.front_m + fp.rear_m) / 0.002) + 1)
    ys = np.linspace(-fp.half_width_m, fp.half_width_m, int(2 * fp.half_width_m / 0.002) + 1)
    filled = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    out = cKDTree(filled).query(body)[0]
    depth = np.minimum.reduce([body[:, 0] + fp.rear_m, fp.front_m - body[:, 0], fp.half_width_m - np.abs(body[:, 1])])
    return float(np.min(np.where(inside, -depth, out)))


def test_the_pioneer_body_from_its_spec() -> None:
    spec = ROBOT_SPECS["pioneer3dx"]
    fp = Footprint.of_body(spec.body_length_m, spec.body_width_m, spec.body_centre_x_m)
    assert fp == Footprint()  # the default is the Pioneer 3-DX
    assert fp.front_m + fp.rear_m == pytest.approx(spec.body_length_m)
    assert fp.rear_m - fp.front_m == pytest.approx(-2 * spec.body_centre_x_m)
    assert fp.circumscribed_m == pytest.approx(math.hypot(0.2875, 0.1905))  # the rear corners: 0.345 m
    assert fp.inscribed_m == pytest.approx(0.1905)
    with pytest.raises(ValueError, match="positive"):
        Footprint(0.2, 0.2, 0.0)


def test_clearance_matches_brute_force_outside_and_inside() -> None:
    rng = np.random.default_rng(3)
    fp = Footprint()
    points = rng.uniform(-1.0, 1.0, size=(8, 2))
    tree = cKDTree(points)
    cap_m = 0.3
    poses = rng.uniform([-0.3, -0.3, -np.pi], [0.3, 0.3, np.pi], size=(40, 3))
    got = fp.clearance_m(poses[:, :2], poses[:, 2], tree, cap_m)
    for (x, y, th), g in zip(poses, got):
        want = min(brute_clearance_m(fp, x, y, th, points), cap_m)
        assert g == pytest.approx(want, abs=0.0015)  # the brute force's 2 mm samples
    assert np.any(got < 0) and np.any((got > 0) & (got < cap_m))  # both sides were exercised
    assert np.all(fp.clearance_m(poses[:, :2], poses[:, 2], None, cap_m) == cap_m)  # no points: all free


def test_within_agrees_with_the_exact_clearance() -> None:
    rng = np.random.default_rng(4)
    fp = Footprint()
    points = rng.uniform(-1.0, 1.0, size=(80, 2))
    tree = cKDTree(points)
    poses = rng.uniform([-0.5, -0.5, -np.pi], [0.5, 0.5, np.pi], size=(400, 3))
    for gap_m in (0.1, 0.0, -0.02):
        exact = fp.clearance_m(poses[:, :2], poses[:, 2], tree, 1.0) < gap_m
        np.testing.assert_array_equal(fp.within(poses[:, :2], poses[:, 2], tree, gap_m), exact)
    assert not fp.within(poses[:, :2], poses[:, 2], None, 0.1).any()


def test_the_rear_corner_reaches_what_a_disc_about_the_axle_misses() -> None:
    # A leg 0.33 m from the axle on the rear left corner's diagonal: under the body, yet outside the disc about the
    # axle that DWA used before (0.26 m plus its 0.05 m margin).
    fp = Footprint()
    corner = np.array([-fp.rear_m, fp.half_width_m])
    leg = 0.33 * corner / np.linalg.norm(corner)  # on the corner's diagonal, inside the body
    tree = cKDTree(leg[None])
    assert np.linalg.norm(leg) > 0.26 + 0.05
    assert fp.clearance_m(np.zeros((1, 2)), np.zeros(1), tree, 0.1)[0] < 0  # the body covers it


def test_within_each_keeps_the_margin_to_every_point_but_those_already_within_it() -> None:
    """A point under the body at the start (map noise) and a leg 5 cm ahead of the front: `within` with the nearest
    point's clearance as the gap (contact_gap_m) lets the body drive into the leg; within_each stops it at the margin
    for the leg, while letting the body keep its clearance to the point under it (a slide, not a closing in). It
    agrees with the exact clearance, point by point, on random poses."""
    fp = Footprint()
    start = np.array([0.0, 0.0, 0.0])
    under, leg = np.array([0.0, 0.1]), np.array([fp.front_m + 0.15, 0.0])
    points = np.array([under, leg])
    ahead = np.array([[0.02, 0.0], [0.06, 0.0], [0.12, 0.0]])  # the axle 2, 6 and 12 cm on
    theta = np.zeros(3)
    start_m = float(fp.clearance_m(start[None, :2], start[2:], cKDTree(points), 0.1)[0])
    assert start_m < 0
    old = fp.within(ahead, theta, cKDTree(points), min(0.1, start_m - 1e-3))
    assert not old.any()  # the leg 3 cm from the front is no contact for the old rule
    np.testing.assert_array_equal(fp.within_each(ahead, theta, points, start, 0.1), [False, True, True])
    # sliding along: the point under the body keeps its clearance; moving so that it goes deeper is contact
    assert not fp.within_each(np.array([[0.05, 0.0]]), np.zeros(1), points[:1], start, 0.1).any()
    assert fp.within_each(np.array([[0.0, 0.05]]), np.zeros(1), points[:1], start, 0.1).all()
    # against the exact clearance point by point
    rng = np.random.default_rng(5)
    pts = rng.uniform(-0.6, 0.6, size=(30, 2))
    poses = rng.uniform([-0.2, -0.2, -np.pi], [0.2, 0.2, np.pi], size=(120, 3))
    start_each = np.array([fp.clearance_m(start[None, :2], start[2:], cKDTree(p[None]), 1.0)[0] for p in pts])
    allowed = np.where(start_each < 0.1, start_each - 1e-3, 0.1)
    exact = np.array([[fp.clearance_m(q[None, :2], q[2:], cKDTree(p[None]), 1.0)[0] for p in pts] for q in poses])
    np.testing.assert_array_equal(fp.within_each(poses[:, :2], poses[:, 2], pts, start, 0.1),
                                  (exact < allowed[None]).any(axis=1))

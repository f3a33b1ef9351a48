"""The SLAM back end (rigbench.algorithms.slam.backend) on a synthetic run: a rounded-rectangle loop driven twice
one way and once the other, drifting wheel odometry, planted signatures that repeat where the robot revisits, and
local maps of a planted room (walls and pillars) seen from the true poses. The back end sees only odometry, images
and local maps; the test scores it against the planted truth."""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
import pytest

from rigbench.algorithms.slam.backend import SlamBackend, SlamParams
from rigbench.algorithms.slam.signature import emd_gl
from rigbench.algorithms.slam.types import GridGeometry, LocalMap, SlamInputError
from rigbench.algorithms.types import Pose2D

TICK_S = 0.1
SPEED_M_S = 0.3
STRAIGHTS_M = (3.0, 2.0, 3.0, 2.0)
RADIUS_M = 0.5
LAP_M = sum(STRAIGHTS_M) + 2 * math.pi * RADIUS_M  # 13.14 m
FX_PX = 190.7  # the 320 px wide test images at 80 deg HFOV: 160 / tan(40 deg)
GRID = GridGeometry(resolution_m=0.01, origin_xy_m=(0.1, -0.8), shape=(160, 150))  # 1.5 m ahead, 1.6 m wide


def loop_pose(s_m: float) -> np.ndarray:
    """x, y, heading of the loop's tangent at arc length s (counter-clockwise from (0, 0) heading +x)."""
    s = s_m % LAP_M
    corners = [(0.0, 0.0, 0.0), (3.5, 0.5, math.pi / 2), (3.0, 3.0, math.pi), (-0.5, 2.5, 1.5 * math.pi)]
    for (x0, y0, th), straight in zip(corners, STRAIGHTS_M):
        c, d = math.cos(th), math.sin(th)
        if s <= straight:
            return np.array([x0 + c * s, y0 + d * s, th])
        s -= straight
        arc = math.pi / 2 * RADIUS_M
        if s <= arc:
            phi = s / RADIUS_M
            cx, cy = x0 + c * straight - d * RADIUS_M, y0 + d * straight + c * RADIUS_M  # centre on the left
            return np.array([cx + RADIUS_M * math.sin(th + phi), cy - RADIUS_M * math.cos(th + phi), th + phi])
        s -= arc
    return np.array([0.0, 0.0, 2 * math.pi])


def room_boxes() -> list[tuple[float, float, float, float]]:
    """Walls 0.8 m outside the loop's bounding box and 0.2 m pillars beside the straights, alternately 0.5 m left
    and right of the path: every forward view sees corners."""
    boxes = [(-1.4, -1.3, -1.0, 4.0), (4.3, 4.4, -1.0, 4.0), (-1.4, 4.4, -1.0, -0.9), (-1.4, 4.4, 3.9, 4.0)]
    rng = np.random.default_rng(7)
    for s in np.arange(0.3, LAP_M, 0.55):
        x, y, th = loop_pose(s)
        side = 0.5 if int(s / 0.55) % 2 else -0.5
        px, py = x - side * math.sin(th), y + side * math.cos(th)
        half = 0.1 + 0.03 * rng.random()
        boxes.append((px - half, px + half, py - half, py + half))
    return boxes


BOXES = room_boxes()


def planted_map(T_world_base: np.ndarray) -> LocalMap:
    centres = GRID.cell_centres_m()
    c, s = math.cos(T_world_base[2]), math.sin(T_world_base[2])
    x = T_world_base[0] + c * centres[..., 0] - s * centres[..., 1]
    y = T_world_base[1] + s * centres[..., 0] + c * centres[..., 1]
    inside = np.zeros(GRID.shape, dtype=bool)
    for x0, x1, y0, y1 in BOXES:
        inside |= (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
    return LocalMap(GRID, np.where(inside, -3.0, 3.0).astype(np.float32))




def panorama() -> np.ndarray:
    """A cylindrical panorama of noise with structure at every scale (blurred at 2, 6 and 18 px, as a natural
    image's spectrum falls), spanning about +-20 grey levels, one pixel per 1 / FX_PX rad of bearing: a camera of
    world yaw psi sees columns u - FX_PX * psi, so turning left (psi up) moves the scene right."""
    rng = np.random.default_rng(3)
    shape = (240, round(2 * math.pi * FX_PX))
    layers = [cv2.GaussianBlur(rng.standard_normal(shape).astype(np.float32), (0, 0), sigma) * sigma
              for sigma in (2.0, 6.0, 18.0)]
    total = sum(layers)
    return 20.0 * total / np.abs(total).max()


PANORAMA = panorama()


def images_at(s_m: float, yaw_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """The front and back images of a robot at arc length s heading yaw_rad: brightness 30 + 180 s / lap (a
    place's look, the same for both cameras and both directions) on the panorama seen at each camera's bearing."""
    g = 30.0 + 180.0 * ((s_m % LAP_M) / LAP_M)
    columns = np.arange(320)
    out = []
    for camera_yaw in (yaw_rad, yaw_rad + math.pi):
        crop = np.take(PANORAMA, columns - round(FX_PX * camera_yaw), axis=1, mode="wrap")
        out.append(np.clip(np.rint(g + crop), 0, 255).astype(np.uint8))
    return out[0], out[1]


@dataclass
class Tick:
    stamp_s: float
    truth: np.ndarray  # x, y, theta (world = odometry frame at the start)
    odom: Pose2D
    images: tuple[np.ndarray, np.ndarray] | None


HEADING_DRIFT_RAD_PER_M = math.radians(0.6)
TURN_SCALE = 1.01


def drive() -> list[Tick]:
    """The run: two laps counter-clockwise, a turn in place, a lap clockwise. Odometry over-reads turns by 1 % and
    drifts 0.6 deg per metre; it starts at the truth (the map frame is the odometry frame)."""
    step = SPEED_M_S * TICK_S
    truths, s_of = [], []
    for s in np.arange(0.0, 2 * LAP_M, step):
        truths.append(loop_pose(s) + [0.0, 0.0, 2 * math.pi * (s // LAP_M)])
        s_of.append(s)
    last = truths[-1].copy()
    for k in range(1, 21):  # turn round in place: 180 deg in 2 s
        truths.append(last + [0.0, 0.0, math.pi * k / 20])
        s_of.append(s_of[-1])
    base = truths[-1][2] - (loop_pose(s_of[-1])[2] + math.pi)
    for s in np.arange(s_of[-1], s_of[-1] - LAP_M, -step):
        p = loop_pose(s)
        truths.append(np.array([p[0], p[1], p[2] + math.pi + base]))
        s_of.append(s)
    ticks, odom = [], np.zeros(3)
    for k, truth in enumerate(truths):
        if k:
            prev = truths[k - 1]
            c, s = math.cos(prev[2]), math.sin(prev[2])
            dx, dy = truth[0] - prev[0], truth[1] - prev[1]
            fwd, lat = c * dx + s * dy, -s * dx + c * dy
            dth = (truth[2] - prev[2]) * TURN_SCALE + HEADING_DRIFT_RAD_PER_M * math.hypot(dx, dy)
            co, so = math.cos(odom[2]), math.sin(odom[2])
            odom = odom + [co * fwd - so * lat, so * fwd + co * lat, dth]
        # a frame every other tick (5 Hz), as a camera slower than the odometry
        images = images_at(s_of[k], truth[2]) if k % 2 == 0 else None
        ticks.append(Tick(k * TICK_S, truth, Pose2D(*odom), images))
    return ticks


def run(ticks: list[Tick], params: SlamParams = SlamParams()):
    backend = SlamBackend(params, FX_PX)
    truth_of_vertex, outputs, calls = [], [], []

    for tick in ticks:
        def local_map(t=tick):
            calls.append(t.stamp_s)
            return planted_map(t.truth)

        out = backend.step(tick.stamp_s, tick.odom, tick.images, local_map)
        if out.keyframe is not None:
            truth_of_vertex.append(tick.truth)
        outputs.append(out)
    return backend, np.array(truth_of_vertex), outputs, calls


@pytest.fixture(scope="module")
def ticks():
    return drive()


@pytest.fixture(scope="module")
def slam(ticks):
    return run(ticks)


@pytest.fixture(scope="module")
def odometry_only(ticks):
    return run(ticks, SlamParams(loop_closure=False))


def position_errors_m(poses: np.ndarray, truth: np.ndarray) -> np.ndarray:
    return np.linalg.norm(poses[:, :2] - truth[:, :2], axis=1)


def test_odometry_only_poses_are_the_keyframes_odometry_exactly(odometry_only):
    backend, truth, outputs, _ = odometry_only
    odom = np.array([[v.odom.x_m, v.odom.y_m, v.odom.theta_rad] for v in backend.vertices])
    np.testing.assert_array_equal(outputs[-1].poses, odom)
    assert backend.closures == () and not any(o.relaxed for o in outputs)
    assert [e.kind for e in backend.edges] == ["odometry"] * (len(backend.vertices) - 1)
    assert all(v.images == () for v in backend.vertices)  # no flow to measure: no images kept


def test_vertices_every_beta_of_path_and_local_maps_only_at_vertices(slam, ticks):
    backend, _, outputs, calls = slam
    vertices = backend.vertices
    assert len(calls) == len(vertices)  # local_map() once per vertex, never otherwise
    assert calls == [v.stamp_s for v in vertices]
    assert all(o.keyframe is None for o, t in zip(outputs, ticks) if t.images is None)
    assert all([im.shape for im in v.images] == [(120, 160)] * 2 for v in vertices)  # kept at half size
    path = np.cumsum([0.0] + [math.hypot(b.odom.x_m - a.odom.x_m, b.odom.y_m - a.odom.y_m)
                              for a, b in zip(ticks, ticks[1:])])
    at = {t.stamp_s: p for t, p in zip(ticks, path)}
    gaps = np.diff([at[v.stamp_s] for v in vertices])
    looks = np.array([emd_gl(a.signature, b.signature) for a, b in zip(vertices, vertices[1:])])
    params, frame_step = SlamParams(), 2 * SPEED_M_S * TICK_S
    assert ((gaps > params.beta_m) | (looks > params.alpha_gl)).all()  # each vertex had a reason
    assert gaps.max() <= params.beta_m + frame_step + 1e-9  # and came at the first frame past beta
    assert (looks > params.alpha_gl).sum() >= 1  # the appearance rule fired where the planted look wraps round
    np.testing.assert_array_equal(outputs[-1].stamps_s, [v.stamp_s for v in vertices])


def test_loop_closes_at_true_revisits_in_both_directions(slam):
    backend, truth, _, _ = slam
    closures = backend.closures
    assert len(closures) >= 10
    for c in closures:
        assert np.linalg.norm(truth[c.current, :2] - truth[c.previous, :2]) < 0.25  # a true revisit
    assert {c.heading_deg for c in closures} == {0, 180}
    assert {c.source for c in closures if c.heading_deg == 180} == {"flow"}
    for c in closures:
        true_dtheta = math.remainder(truth[c.current, 2] - truth[c.previous, 2], math.tau)
        if c.heading_deg == 180:
            # The flow's yaw against the truth: the panorama's shifts are whole pixels (0.75 deg at FX_PX), and the
            # stored images are half size.
            assert abs(math.remainder(c.relative.theta_rad - true_dtheta, math.tau)) < math.radians(1.5)
    icp = [c for c in closures if c.source == "icp"]
    assert len(icp) >= 5
    for c in icp:  # ICP's relative pose against the planted truth
        cp, sp = math.cos(truth[c.previous, 2]), math.sin(truth[c.previous, 2])
        d = truth[c.current, :2] - truth[c.previous, :2]
        true_rel = np.array([cp * d[0] + sp * d[1], -sp * d[0] + cp * d[1]])
        assert np.linalg.norm([c.relative.x_m, c.relative.y_m] - true_rel) < 0.02
        assert abs(math.remainder(c.relative.theta_rad - (truth[c.current, 2] - truth[c.previous, 2]),
                                  math.tau)) < math.radians(1.0)
    loop_edges = [e for e in backend.edges if e.kind == "loop"]
    assert [(e.i, e.j) for e in loop_edges] == [(c.previous, c.current) for c in closures]


def test_relaxation_reduces_the_error_against_the_truth(slam, odometry_only):
    backend, truth, outputs, _ = slam
    _, truth_odom, outputs_odom, _ = odometry_only
    np.testing.assert_array_equal(truth, truth_odom)  # the same vertices: closures do not change the keyframing
    slam_error = position_errors_m(outputs[-1].poses, truth)
    odom_error = position_errors_m(outputs_odom[-1].poses, truth)
    assert odom_error.max() > 0.5  # the drift is real
    assert slam_error.mean() < 0.4 * odom_error.mean()
    assert slam_error.max() < 0.5 * odom_error.max()
    assert any(o.relaxed for o in outputs) and all(bool(o.closures) == o.relaxed for o in outputs)


def test_vertices_after_the_last_relaxation_are_chained_by_odometry(slam):
    backend, _, outputs, _ = slam
    last_relaxed = max(k for k, o in enumerate(outputs) if o.relaxed)
    anchor = len(outputs[last_relaxed].poses) - 1
    final = outputs[-1].poses
    np.testing.assert_array_equal(final[:anchor + 1], outputs[last_relaxed].poses)  # untouched since
    v = backend.vertices
    for k in range(anchor + 1, len(final)):
        a, b = v[anchor].odom, v[k].odom
        c, s = math.cos(a.theta_rad), math.sin(a.theta_rad)
        rel = (c * (b.x_m - a.x_m) + s * (b.y_m - a.y_m), -s * (b.x_m - a.x_m) + c * (b.y_m - a.y_m))
        ca, sa = math.cos(final[anchor, 2]), math.sin(final[anchor, 2])
        expected = final[anchor, :2] + [ca * rel[0] - sa * rel[1], sa * rel[0] + ca * rel[1]]
        np.testing.assert_allclose(final[k, :2], expected, atol=1e-9)


def test_outputs_already_handed_out_never_change(slam):
    _, _, outputs, _ = slam
    first_relaxed = next(k for k, o in enumerate(outputs) if o.relaxed)
    before, after = outputs[first_relaxed - 1].poses, outputs[first_relaxed].poses
    assert not before.flags.writeable and not after.flags.writeable
    moved = np.abs(after[:len(before)] - before).max()
    assert moved > 0.05  # the relaxation moved the old vertices, in a new array: the one handed out before is intact
    np.testing.assert_array_equal(before[:len(outputs[0].poses)], outputs[0].poses)


def test_a_change_of_view_makes_a_vertex_without_travelling():
    backend = SlamBackend(SlamParams(), FX_PX)
    still = Pose2D(1.0, 2.0, 0.3)
    dark, bright = images_at(0.0, 0.3), images_at(0.5 * LAP_M, 0.3)  # 90 grey levels apart > alpha
    assert backend.step(0.0, still, dark, lambda: None).keyframe == 0
    assert backend.step(0.2, still, dark, lambda: None).keyframe is None
    assert backend.step(0.4, still, bright, lambda: None).keyframe == 1
    assert backend.step(0.6, still, None, lambda: None).keyframe is None
    np.testing.assert_array_equal(backend.step(0.8, still, None, lambda: None).poses, [[1.0, 2.0, 0.3]] * 2)


def test_a_front_only_rig_never_accepts_an_opposite_pass(ticks):
    front_only = [Tick(t.stamp_s, t.truth, t.odom, None if t.images is None else t.images[:1]) for t in ticks]
    backend, _, _, _ = run(front_only)
    assert backend.closures and {c.heading_deg for c in backend.closures} == {0}


def test_bad_input_is_refused_with_what_was_expected():
    with pytest.raises(SlamInputError, match="fx_px"):
        SlamBackend(SlamParams(), 0.0)
    with pytest.raises(SlamInputError, match="beta_m"):
        SlamParams(beta_m=0.0)
    with pytest.raises(SlamInputError, match="min_gap"):
        SlamParams(min_gap=3)
    backend = SlamBackend(SlamParams(), FX_PX)
    backend.step(1.0, Pose2D(0.0, 0.0, 0.0), images_at(0.0, 0.0), lambda: None)
    with pytest.raises(SlamInputError, match="non-decreasing"):
        backend.step(0.5, Pose2D(0.0, 0.0, 0.0), None, lambda: None)
    with pytest.raises(SlamInputError, match="2 loop-closure cameras"):
        backend.step(2.0, Pose2D(1.0, 0.0, 0.0), images_at(0.0, 0.0)[:1], lambda: None)
    with pytest.raises(SlamInputError, match="LocalMap"):
        backend.step(3.0, Pose2D(2.0, 0.0, 0.0), images_at(0.0, 0.0), lambda: np.zeros((3, 3)))
    with pytest.raises(SlamInputError, match="uint8"):
        backend.step(4.0, Pose2D(3.0, 0.0, 0.0), (np.zeros((4, 4)), np.zeros((4, 4))), lambda: None)
    with pytest.raises(SlamInputError, match="finite"):
        backend.step(5.0, Pose2D(math.nan, 0.0, 0.0), None, lambda: None)


def test_a_closure_whose_local_maps_do_not_align_is_refused(ticks):
    # From the second lap on, the local maps are those of a place 1 m to the side of the truth: the same-direction
    # revisits still look alike, but ICP finds the two contours disagree, which contradicts the place match.
    second_lap_s = LAP_M / SPEED_M_S

    def shifted(tick: Tick) -> LocalMap:
        if tick.stamp_s < second_lap_s:
            return planted_map(tick.truth)
        x, y, th = tick.truth
        return planted_map(np.array([x - math.sin(th), y + math.cos(th), th]))

    def run_with(params: SlamParams) -> tuple[SlamBackend, list]:
        backend = SlamBackend(params, FX_PX)
        outputs = [backend.step(t.stamp_s, t.odom, t.images, lambda t=t: shifted(t)) for t in ticks]
        return backend, outputs

    backend, outputs = run_with(SlamParams(verify_closures=True))
    refused = {(r.closure.current, r.closure.previous) for o in outputs for r in o.rejected
               if r.closure.heading_deg == 0 and "do not align" in r.reason}
    assert len(refused) >= 3
    loop_edges = [(e.i, e.j) for e in backend.edges if e.kind == "loop"]
    assert loop_edges == [(c.previous, c.current) for c in backend.closures]  # what ICP refused never reached it
    assert {c.heading_deg for c in backend.closures} == {0, 180}  # the first lap's and the flow's still close
    unverified, _ = run_with(SlamParams())  # the default: no verification
    kept = {(c.current, c.previous) for c in unverified.closures if c.source == "appearance"}
    assert refused <= kept  # the same candidates, kept unmeasured when not verified


def test_a_closure_the_graph_cannot_explain_is_refused_by_the_gate(ticks):
    # Halfway through the run the odometry jumps 1.5 m sideways (a planted kidnap its sigmas know nothing of): a
    # revisit across the jump claims a relative pose some 1.5 m from the graph's estimate, dozens of sigmas away,
    # while closures on one side of it agree with the graph.
    jump_at = len(ticks) // 2
    jump_s = ticks[jump_at].stamp_s
    jumped = [t if k < jump_at else Tick(t.stamp_s, t.truth, Pose2D(t.odom.x_m, t.odom.y_m + 1.5, t.odom.theta_rad),
                                         t.images) for k, t in enumerate(ticks)]
    backend, _, outputs, _ = run(jumped, SlamParams(verify_closures=True, loop_gate_chi2=16.27))  # chi2(3), 0.999
    stamp = [v.stamp_s for v in backend.vertices]
    gated = [r.closure for o in outputs for r in o.rejected if "chi2" in r.reason]
    assert len(gated) >= 5
    assert all(stamp[c.previous] < jump_s <= stamp[c.current] for c in gated)  # only those across the jump
    assert not any(stamp[c.previous] < jump_s <= stamp[c.current] for c in backend.closures)
    ungated, _, _, _ = run(jumped, SlamParams(verify_closures=True))  # verified, no gate
    assert any(stamp[c.previous] < jump_s <= stamp[c.current] for c in ungated.closures)

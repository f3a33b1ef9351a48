"""The localiser the camera switch serves (algorithms/localisation): VO on synthetic frames of a textured plane.

A plane at known depth seen by a camera with the Guidance's intrinsics (320 x 240, f = 247 px) is rendered exactly by
the plane's homography, H = K (R + t n^T / d) K^-1 (for X_k = R X_0 + t and the plane n.X_0 = d), so the true motion
of every frame is known. Pixel centres at +0.5, as the simulator's (sim/conventions.py). No simulator.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.localisation import FrameToFrameVo, FusedLocaliser, VoParams, VoWorkShare
from rigbench.algorithms.localisation.visual_odometry import planar, se2_matrix
from rigbench.algorithms.types import Pose2D
from tests.algorithms.plane_world import CAL, PLANE_DEPTH_M, TOL_M, TOL_RAD, PlaneWorld, odometry


def pose_close(a: Pose2D, b: Pose2D, tol_m: float, tol_rad: float) -> bool:
    return (math.hypot(a.x_m - b.x_m, a.y_m - b.y_m) <= tol_m
            and abs(math.remainder(a.theta_rad - b.theta_rad, math.tau)) <= tol_rad)


@pytest.fixture(scope="module")
def world() -> PlaneWorld:
    return PlaneWorld()


def test_the_synthetic_plane_is_consistent(world):
    # The renderer itself against its own geometry: a corner's depth and the true motion predict where LK finds it.
    f0 = world.frame("front/left", Pose2D(0, 0, 0))
    f1 = world.frame("front/left", Pose2D(0.02, 0.0, 0.0))
    assert np.allclose(f0.depth_m, PLANE_DEPTH_M)  # fronto-parallel at the start
    # Driving 20 mm forward towards a plane 2 m ahead shrinks its depth by 20 mm.
    assert np.allclose(f1.depth_m, PLANE_DEPTH_M - 0.02, atol=1e-5)


@pytest.mark.parametrize("camera", ["front/left", "back/left"])
@pytest.mark.parametrize("delta", [(0.02, 0.0, 0.0), (0.015, 0.004, 0.01), (0.0, 0.0, -0.03), (-0.01, -0.005, 0.0)])
def test_vo_recovers_a_known_motion_of_a_textured_plane(world, camera, delta):
    vo = FrameToFrameVo(VoParams())
    vo.reset(CAL[camera])
    assert not vo.step(world.frame(camera, Pose2D(0, 0, 0))).ok  # the first frame is only the reference
    inc = vo.step(world.frame(camera, Pose2D(*delta)), prior=np.zeros(3))
    assert inc.ok, inc.reason
    assert np.hypot(*(inc.delta[:2] - delta[:2])) < TOL_M
    assert abs(inc.delta[2] - delta[2]) < TOL_RAD
    assert inc.inliers >= VoParams().min_inliers
    # The covariance is a covariance: symmetric, positive definite, and the error is within a few sigma of it.
    assert np.allclose(inc.covariance, inc.covariance.T)
    assert np.all(np.linalg.eigvalsh(inc.covariance) > 0)
    error = inc.delta - np.asarray(delta)
    assert error @ np.linalg.solve(inc.covariance, error) < 16.0  # Mahalanobis distance under 4 sigma


def _drive(world: PlaneWorld, poses: list[Pose2D], cameras: list[str], *, odom_poses: list[Pose2D] | None = None,
           depth=None, flat=None, params: VoParams = VoParams()):
    """Run a FusedLocaliser: at step k, the wheel reading (odom_poses[k], default the truth), then camera k's frame."""
    odom_poses = odom_poses or poses
    loc = FusedLocaliser(CAL, params)
    loc.reset(poses[0])
    out = []
    for k, (pose, cam) in enumerate(zip(poses, cameras)):
        stamp = k / 18.0
        loc.step_odometry(odometry(odom_poses[k], stamp))
        frame = world.frame(cam, pose, index=k, stamp_s=stamp, depth=True if depth is None else depth[k],
                            flat=False if flat is None else flat[k])
        out.append(loc.step_frame(frame))
    return loc, out


def _path(n: int, step_m: float = 0.017, turn_rad: float = 0.004) -> list[Pose2D]:
    poses, T = [], np.eye(4)
    for _ in range(n):
        poses.append(Pose2D(*planar(T)))
        T = T @ se2_matrix(np.array([step_m, 0.0, turn_rad]))
    return poses


def test_noise_free_wheels_and_vo_give_the_true_pose(world):
    poses = _path(8)
    loc, out = _drive(world, poses, ["front/left"] * 8)
    assert [e.status for e in out[1:]] == ["fused"] * 7
    assert all(e.vo_used for e in out[1:])
    # Both sources are right, so their weighted mean is too (to the VO's per-frame error, over 7 frames).
    assert pose_close(out[-1].pose, poses[-1], TOL_M, TOL_RAD)


def test_vo_corrects_wheels_that_drift(world):
    """Wheels whose heading runs off by 0.05 rad a metre (a 1 % differential scale error on a 0.36 m track gives
    about that): the fused pose follows the camera, the wheels alone do not."""
    poses = _path(12, turn_rad=0.0)
    odom, T = [], np.eye(4)
    for _ in poses:
        odom.append(Pose2D(*planar(T)))
        T = T @ se2_matrix(np.array([0.017, 0.0, 0.05 * 0.017]))
    # The wheel sigma per metre must admit such a drift, or the gate (rightly) drops the VO.
    loc, out = _drive(world, poses, ["front/left"] * 12, odom_poses=odom)
    assert all(e.status == "fused" for e in out[1:])
    fused_err = abs(out[-1].pose.theta_rad - poses[-1].theta_rad)
    wheel_err = abs(odom[-1].theta_rad - poses[-1].theta_rad)
    assert wheel_err > 5e-3  # 0.05 rad/m over 0.19 m: 9.4 mrad
    assert fused_err < wheel_err / 3


def test_a_frame_without_depth_or_texture_falls_back_to_the_wheels(world):
    poses = _path(6)
    odom = [Pose2D(p.x_m + 0.001 * k, p.y_m, p.theta_rad) for k, p in enumerate(poses)]  # wheels 1 mm/frame off
    loc, out = _drive(world, poses, ["front/left"] * 6, odom_poses=odom, depth=[True, True, False, True, True, True],
                      flat=[False, False, False, False, True, False])
    # Frame 2 has no depth: its own step still uses frame 1 as reference; frame 3 has no reference to match.
    assert out[2].vo_used and out[2].status == "fused"
    assert not out[3].vo_used and out[3].status == "no reference"
    # Frame 4 is blank: no tracks from frame 3's corners. Frame 5's reference (frame 4) has no corners.
    assert not out[4].vo_used and out[4].status in ("too few tracks", "too few inliers", "gated")
    assert not out[5].vo_used and out[5].status == "no reference"
    # Without the VO the pose moved exactly by the wheels' increment.
    for k in (3, 4, 5):
        inc_wheels = planar(np.linalg.inv(odom[k - 1].as_matrix()) @ odom[k].as_matrix())
        expected = planar(out[k - 1].pose.as_matrix() @ se2_matrix(inc_wheels))
        got = np.array([out[k].pose.x_m, out[k].pose.y_m, out[k].pose.theta_rad])
        assert np.allclose(got, expected, atol=1e-12)


def test_a_switch_keeps_the_pose_and_restarts_the_vo_on_the_new_camera(world):
    poses = _path(8)
    cams = ["front/left"] * 4 + ["back/left"] * 4
    odom = [Pose2D(p.x_m + 0.001 * k, p.y_m, p.theta_rad) for k, p in enumerate(poses)]  # wheels 1 mm/frame off
    loc, out = _drive(world, poses, cams, odom_poses=odom)
    assert out[4].status == "switched" and not out[4].vo_used and out[4].camera == "back/left"
    assert loc.camera == "back/left"
    # The switch's own interval moves by the wheels from the pose before it: the pose is not reset.
    inc_wheels = planar(np.linalg.inv(odom[3].as_matrix()) @ odom[4].as_matrix())
    expected = planar(out[3].pose.as_matrix() @ se2_matrix(inc_wheels))
    assert np.allclose([out[4].pose.x_m, out[4].pose.y_m, out[4].pose.theta_rad], expected, atol=1e-12)
    assert all(e.vo_used for e in out[5:])  # the back camera's VO runs from its first frame on
    assert pose_close(out[-1].pose, poses[-1], 0.001 + 2 * TOL_M, 2 * TOL_RAD)  # one wheel-only step: 1 mm


def test_a_gross_vo_outlier_is_gated(world):
    """The wheels say 17 mm forward, the camera sees the same view again (a crowd walking with the robot looks
    like that): the innovation is far outside the gate and the wheels alone move the pose."""
    loc = FusedLocaliser(CAL)
    loc.reset(Pose2D(0, 0, 0))
    loc.step_odometry(odometry(Pose2D(0, 0, 0), 0.0))
    loc.step_frame(world.frame("front/left", Pose2D(0, 0, 0), stamp_s=0.0))
    loc.step_odometry(odometry(Pose2D(0.017, 0, 0), 1 / 18))
    est = loc.step_frame(world.frame("front/left", Pose2D(0, 0, 0), index=1, stamp_s=1 / 18))
    assert est.status == "gated" and not est.vo_used
    assert est.mahalanobis2 > 100
    assert (est.pose.x_m, est.pose.y_m, est.pose.theta_rad) == pytest.approx((0.017, 0.0, 0.0), abs=1e-12)


def test_the_wheel_pose_is_carried_to_the_frame_stamp():
    """Readings at 50 Hz, a frame at 1/18 s between two of them: at constant velocity and turn rate, the pose
    carried on from the last reading is the true pose at the frame's stamp (to the arc's second order)."""
    v, w = 0.3, 0.2
    loc = FusedLocaliser(CAL)
    loc.reset(Pose2D(0, 0, 0))
    true = lambda t: Pose2D(*planar(se2_matrix(np.array([v * t, 0.0, w * t]))))  # noqa: E731 - a chord, exact enough
    for t in (0.0, 0.02, 0.04):
        loc.step_odometry(odometry(true(t), t))
    got = loc.wheel_pose_at(1 / 18)
    want = true(1 / 18)
    assert pose_close(got, want, 1e-4, 1e-9)
    # The last reading alone would be 4.7 mm short: the gate would see that as a VO error at every frame.
    assert not pose_close(true(0.04), want, 4e-3, 1.0)


def test_a_frame_of_an_uncalibrated_camera_is_refused(world):
    loc = FusedLocaliser({"front/left": CAL["front/left"]})
    loc.reset(Pose2D(0, 0, 0))
    with pytest.raises(KeyError):
        loc.step_frame(world.frame("back/left", Pose2D(0, 0, 0)))


def test_vos_sharing_their_work_give_what_each_gives_alone(world):
    """Two VOs on one VoWorkShare, fed the same frames: one computation per frame pair and prior, handed to both,
    equal to a lone VO's; another prior is computed anew."""
    share = VoWorkShare(VoParams())
    a, b, alone = FrameToFrameVo(VoParams(), share), FrameToFrameVo(VoParams(), share), FrameToFrameVo(VoParams())
    for vo in (a, b, alone):
        vo.reset(CAL["front/left"])
    f0 = world.frame("front/left", Pose2D(0, 0, 0))
    f1 = world.frame("front/left", Pose2D(0.017, 0.0, 0.004), index=1)
    for vo in (a, b, alone):
        vo.step(f0)
    prior = np.array([0.017, 0.0, 0.004])
    inc_a, inc_b, inc_alone = a.step(f1, prior=prior), b.step(f1, prior=prior.copy()), alone.step(f1, prior=prior)
    assert inc_b is inc_a and inc_a.ok
    assert np.array_equal(inc_a.delta, inc_alone.delta) and np.array_equal(inc_a.covariance, inc_alone.covariance)
    assert (inc_a.inliers, inc_a.tracked, inc_a.residual_px) == (inc_alone.inliers, inc_alone.tracked,
                                                                 inc_alone.residual_px)
    assert not inc_a.delta.flags.writeable  # one increment serves several localisers: none may change it
    # A VO whose reference is another frame, or whose prior differs, gets its own computation.
    c = FrameToFrameVo(VoParams(), share)
    c.reset(CAL["front/left"])
    c.step(f0)
    assert c.step(f1, prior=np.zeros(3)) is not inc_a
    with pytest.raises(ValueError):
        FrameToFrameVo(VoParams(min_inliers=30), share)


def test_the_gate_is_the_chi_square_quantile():
    from scipy.stats import chi2

    for p in (0.95, 0.99, 0.999):
        assert FusedLocaliser(CAL, VoParams(gate_probability=p))._gate_m2 == float(chi2.ppf(p, df=3))

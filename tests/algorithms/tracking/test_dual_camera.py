"""The dual camera (paper 002 section 6) against a rig built here: a wide pinhole camera 6 m up, pitched down 25 deg,
a PTZ head beside it at a planted pose, people as 3-D boxes projected through the test's own pinhole model."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from rigbench.algorithms.tracking.dual_camera import (
    DualCameraCalibration, DualCameraController, DualCameraError, DualCameraParams, HandOver, PtzHeadLimits,
    R_head_ptz, cross_calibrate, look_direction_head, pan_tilt_from_point_head, person_height_m,
    point_head_from_wide_pixel, side_by_side_prior, wide_pose_from_homography, zoom_hfov_deg)
from rigbench.algorithms.types import Activity, CameraIntrinsics

WIDE = CameraIntrinsics(720, 480, 600.0, 600.0, 360.0, 240.0)
PTZ_W, PTZ_H = 320, 240  # sim/presets.py ptz_vcc50i


def _T(R: np.ndarray, t) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def _wide_pose(pitch_down_deg: float = 25.0, height_m: float = 6.0) -> np.ndarray:
    """T_wide_ground of a camera at (0, 0, height) looking along +x, pitched down."""
    s, c = math.sin(math.radians(pitch_down_deg)), math.cos(math.radians(pitch_down_deg))
    R_ground_wide = np.column_stack([[0.0, -1.0, 0.0], [-s, 0.0, -c], [c, 0.0, -s]])  # right, down, forward
    return np.linalg.inv(_T(R_ground_wide, [0.0, 0.0, height_m]))


T_WIDE_GROUND = _wide_pose()
H_GROUND_IMAGE = np.linalg.inv(WIDE.K @ T_WIDE_GROUND[:3][:, [0, 1, 3]])  # the plane-induced homography, inverted
# The head beside the wide camera: 0.3 m to its right, 5 cm up, yawed, pitched and rolled by a few degrees.
T_GROUND_HEAD = _T(Rotation.from_euler("ZYX", [0.07, 0.15, -0.02]).as_matrix(), [0.05, -0.3, 6.05])
T_HEAD_GROUND = np.linalg.inv(T_GROUND_HEAD)
CALIBRATION = DualCameraCalibration(WIDE, H_GROUND_IMAGE, T_HEAD_GROUND, PTZ_W, PTZ_H)


def _project_wide(p_ground: np.ndarray) -> np.ndarray:
    p = (T_WIDE_GROUND @ np.column_stack([p_ground, np.ones(len(p_ground))]).T)[:3]
    uv = WIDE.K @ p
    return (uv[:2] / uv[2]).T


def _person_corners(xy, height_m: float = 1.8, width_m: float = 0.5, depth_m: float = 0.0) -> np.ndarray:
    """The 8 corners of an upright person's box standing at xy: width across the wide camera's view (ground y),
    depth along it (ground x); depth 0 is a cut-out facing the camera."""
    x, y = xy
    return np.array([[x + dx, y + dy, z] for dx in (-depth_m / 2, depth_m / 2) for dy in (-width_m / 2, width_m / 2)
                     for z in (0.0, height_m)])


def _box(corners_ground: np.ndarray) -> np.ndarray:
    uv = _project_wide(corners_ground)
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    return np.array([lo[0], lo[1], hi[0] - lo[0], hi[1] - lo[1]])


@dataclass(frozen=True)
class Track:
    track_id: int
    xy_ground_m: np.ndarray
    v_ground_m_s: np.ndarray
    box_xywh_px: np.ndarray
    activity: Activity


def _track(track_id: int, xy, activity: Activity = Activity.WALKING, velocity=(0.0, 0.0), height_m: float = 1.8,
           width_m: float = 0.5) -> Track:
    return Track(track_id, np.array(xy, float), np.array(velocity, float),
                 _box(_person_corners(xy, height_m, width_m)), activity)


def _ground_hit(pan: float, tilt: float) -> np.ndarray:
    """Forward kinematics to the ground: where the head's optical axis meets z = 0."""
    d = T_GROUND_HEAD[:3, :3] @ look_direction_head(pan, tilt)
    c = T_GROUND_HEAD[:3, 3]
    return c - c[2] / d[2] * d


def _head(p_ground) -> np.ndarray:
    return (T_HEAD_GROUND @ np.append(p_ground, 1.0))[:3]


# -- kinematics ----------------------------------------------------------------------------------------------------
def test_ptz_frame_convention_at_home() -> None:
    # robots/ptz_vcc50i.xml: at pan = tilt = 0 the camera looks along +x with image up along +z.
    np.testing.assert_allclose(R_head_ptz(0.0, 0.0), [[0, 0, 1], [-1, 0, 0], [0, -1, 0]], atol=1e-15)
    np.testing.assert_allclose(look_direction_head(math.pi / 2, 0.0), [0, 1, 0], atol=1e-15)  # pan positive left
    np.testing.assert_allclose(look_direction_head(0.0, 0.3)[2], math.sin(0.3), atol=1e-15)  # tilt positive up


@pytest.mark.parametrize("pan_deg", [-40.0, -5.0, 0.0, 12.0, 35.0])
@pytest.mark.parametrize("tilt_deg", [-25.0, -8.0, 3.0])
def test_inverse_kinematics_round_trip(pan_deg: float, tilt_deg: float) -> None:
    pan, tilt = math.radians(pan_deg), math.radians(tilt_deg)
    g = _ground_hit(pan, tilt)
    np.testing.assert_allclose(pan_tilt_from_point_head(_head(g)), (pan, tilt), atol=1e-9)
    # Eq. 14-16 through camera #1: the ground point seen in the wide image, mapped back by H and the calibration.
    uv = _project_wide(g[None])[0]
    np.testing.assert_allclose(pan_tilt_from_point_head(point_head_from_wide_pixel(uv, CALIBRATION)), (pan, tilt),
                               atol=1e-6)
    # The PTZ pinhole at that pan/tilt images the point at its principal point.
    p_ptz = R_head_ptz(pan, tilt).T @ _head(g)
    np.testing.assert_allclose(p_ptz[:2] / p_ptz[2], (0.0, 0.0), atol=1e-12)


def test_wide_pose_recovered_from_the_homography() -> None:
    np.testing.assert_allclose(wide_pose_from_homography(H_GROUND_IMAGE * -3.7, WIDE), T_WIDE_GROUND, atol=1e-9)
    np.testing.assert_allclose(CALIBRATION.T_wide_head, T_WIDE_GROUND @ T_GROUND_HEAD, atol=1e-9)  # eq. 15's T2


def test_singular_homography_is_refused() -> None:
    with pytest.raises(DualCameraError, match="H_ground_image: singular"):
        DualCameraCalibration(WIDE, np.ones((3, 3)), T_HEAD_GROUND, PTZ_W, PTZ_H)


def test_person_height_from_the_box() -> None:
    # A cut-out standing anywhere: exact, also off the central column, where the imaged vertical is slanted and the
    # top-centre pixel of the box would read 1.756 m at (15, 8).
    for xy in ((10.0, 0.0), (30.0, 0.0), (15.0, 8.0), (10.0, -6.0), (25.0, 10.0)):
        assert person_height_m(_box(_person_corners(xy)), CALIBRATION) == pytest.approx(1.8, abs=1e-9)
    # A person with depth d: the box's bottom is the near foot (x - d/2) and its top the far side of the head
    # (x + d/2, 1.8), whose ray from the camera (height 6 m) passes the near foot's vertical at
    # 6 - 4.2 (x - d/2) / (x + d/2): 1.883 m for d = 0.2 m at 10 m, the documented overestimate.
    for x in (10.0, 20.0):
        box = _box(_person_corners((x, 0.0), depth_m=0.2))
        assert person_height_m(box, CALIBRATION) == pytest.approx(6 - 4.2 * (x - 0.1) / (x + 0.1), abs=1e-9)


def test_zoom_for_a_person_of_known_height() -> None:
    limits = PtzHeadLimits()
    # Head pivot at the person's mid-height, person 20 m ahead: the top and feet are 0.9 / 20 off the axis, and the
    # height binds (4:3 image): tan(hfov / 2) = 0.045 * 4 / 3 / fill.
    person = [[20.0, 0.0, -0.9], [20.0, 0.0, 0.9]]
    hfov = zoom_hfov_deg(person, 0.0, 0.0, ptz_width_px=PTZ_W, ptz_height_px=PTZ_H, fill_fraction=0.8, limits=limits)
    assert hfov == pytest.approx(math.degrees(2 * math.atan(0.045 * 4 / 3 / 0.8)), abs=1e-9)
    far = [[200.0, 0.0, -0.9], [200.0, 0.0, 0.9]]  # needs 0.86 deg: the tele end, 1.97 deg
    near = [[2.0, 0.0, -0.9], [2.0, 0.0, 0.9]]  # needs 74 deg: the wide end, 45 deg
    assert zoom_hfov_deg(far, 0.0, 0.0, ptz_width_px=PTZ_W, ptz_height_px=PTZ_H, fill_fraction=0.8,
                         limits=limits) == limits.hfov_range_deg[0]
    assert zoom_hfov_deg(near, 0.0, 0.0, ptz_width_px=PTZ_W, ptz_height_px=PTZ_H, fill_fraction=0.8,
                         limits=limits) == limits.hfov_range_deg[1]
    # A person lying across the view (2 m wide, 0.4 m high, 15 m ahead): the width binds.
    lying = [[15.0, -1.0, -0.2], [15.0, 1.0, 0.2]]
    assert zoom_hfov_deg(lying, 0.0, 0.0, ptz_width_px=PTZ_W, ptz_height_px=PTZ_H, fill_fraction=0.8,
                         limits=limits) == pytest.approx(math.degrees(2 * math.atan(1 / 15 / 0.8)), abs=1e-9)


# -- cross-calibration ---------------------------------------------------------------------------------------------
def _markers(rng: np.random.Generator, n: int) -> np.ndarray:
    return np.column_stack([rng.uniform(6, 30, n), rng.uniform(-12, 12, n), np.zeros(n)])


def _readings(markers: np.ndarray, T_head_ground: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pt = np.array([pan_tilt_from_point_head((T_head_ground @ np.append(m, 1.0))[:3]) for m in markers])
    return pt[:, 0], pt[:, 1]


def _pose_errors(T: np.ndarray, T_true: np.ndarray) -> tuple[float, float]:
    """Position error of the pivot (m) and rotation error (rad)."""
    position = np.linalg.norm(np.linalg.inv(T)[:3, 3] - np.linalg.inv(T_true)[:3, 3])
    rotation = Rotation.from_matrix(T[:3, :3] @ T_true[:3, :3].T).magnitude()
    return float(position), float(rotation)


def test_cross_calibration_recovers_the_head_pose() -> None:
    rng = np.random.default_rng(0)
    markers = _markers(rng, 10)
    pan, tilt = _readings(markers, T_HEAD_GROUND)
    prior = side_by_side_prior(T_WIDE_GROUND)  # level, at the wide camera: 0.3 m and 9 deg from the truth
    exact = cross_calibrate(markers, pan, tilt, T_head_ground_initial=prior)
    np.testing.assert_allclose(exact.T_head_ground, T_HEAD_GROUND, atol=1e-8)
    # Readings with 0.5 mrad (0.03 deg) noise: at 6-30 m that is 3-15 mm across the line of sight per marker, so
    # over 10 markers the pivot lands within a few mm to a cm; 3 cm and 2 mrad are ~5 sigma.
    sigma = 5e-4
    noisy = cross_calibrate(markers, pan + rng.normal(0, sigma, 10), tilt + rng.normal(0, sigma, 10),
                            T_head_ground_initial=prior)
    position_m, rotation_rad = _pose_errors(noisy.T_head_ground, T_HEAD_GROUND)
    assert position_m < 0.03 and rotation_rad < 2e-3, (position_m, rotation_rad)
    # The residual estimates the noise: 2-D noise of sigma per axis, less the 6 fitted of 20 degrees of freedom.
    assert 0.5 * sigma < noisy.rms_error_rad < 1.5 * sigma * math.sqrt(2)
    # A wrong pose explains the readings worse: the fit is not passing whatever it is given.
    off = cross_calibrate(markers, pan + 0.01, tilt, T_head_ground_initial=prior)
    assert _pose_errors(off.T_head_ground, T_HEAD_GROUND)[1] > 5e-3


def test_cross_calibration_refuses_degenerate_markers() -> None:
    line = np.column_stack([np.linspace(5, 25, 6), np.zeros(6), np.zeros(6)])
    pan, tilt = _readings(line, T_HEAD_GROUND)
    with pytest.raises(DualCameraError, match="collinear"):
        cross_calibrate(line, pan, tilt, T_head_ground_initial=T_HEAD_GROUND)
    three = _markers(np.random.default_rng(1), 3)
    with pytest.raises(DualCameraError, match="at least 4"):
        cross_calibrate(three, *_readings(three, T_HEAD_GROUND), T_head_ground_initial=T_HEAD_GROUND)


# -- the controller ------------------------------------------------------------------------------------------------
def _ptz_pixels(p_ground: np.ndarray, pan: float, tilt: float, hfov_deg: float) -> np.ndarray:
    """The test's PTZ pinhole: ground points (N, 3) to pixels, principal point at the image centre."""
    f = PTZ_W / 2 / math.tan(math.radians(hfov_deg) / 2)
    p = (np.column_stack([p_ground, np.ones(len(p_ground))]) @ T_HEAD_GROUND.T)[:, :3] @ R_head_ptz(pan, tilt)
    return np.column_stack([f * p[:, 0] / p[:, 2] + PTZ_W / 2, f * p[:, 1] / p[:, 2] + PTZ_H / 2])


def test_command_centres_and_frames_the_person() -> None:
    controller = DualCameraController(CALIBRATION)
    command = controller.step(0.0, [_track(1, (18.0, 0.0))])
    assert command is not None and command.hfov_deg is not None
    corners = _person_corners((18.0, 0.0))
    centroid = _ptz_pixels(np.array([[18.0, 0.0, 0.9]]), command.pan_rad, command.tilt_rad, command.hfov_deg)[0]
    np.testing.assert_allclose(centroid, (PTZ_W / 2, PTZ_H / 2), atol=1e-6)  # Table 3's centring error: 0 here
    rows = _ptz_pixels(corners, command.pan_rad, command.tilt_rad, command.hfov_deg)[:, 1]
    # The zoom keeps the person inside the central fill_fraction of the image, centred on its centroid: the farthest
    # corner is 0.8 * 240 / 2 = 96 px from the centre row (the head's roll makes the two halves differ by a few px;
    # the box's ground width, 0.52 m for the 0.5 m person, moves a top corner by a fraction of a pixel).
    assert np.max(np.abs(rows - PTZ_H / 2)) == pytest.approx(0.8 * PTZ_H / 2, abs=0.5)


def test_switches_to_a_fallen_person_over_a_walker() -> None:
    controller = DualCameraController(CALIBRATION)
    walker = _track(1, (15.0, 3.0))
    assert controller.step(0.0, [walker]) is not None and controller.target_id == 1
    fallen = _track(2, (20.0, -4.0), Activity.FALLEN, height_m=0.4, width_m=1.7)
    command = controller.step(1 / 30, [walker, fallen])
    assert controller.target_id == 2 and command is not None
    np.testing.assert_allclose((command.pan_rad, command.tilt_rad),
                               pan_tilt_from_point_head(_head([20.0, -4.0, 0.2])), atol=2e-3)
    assert controller.handovers == (HandOver(0.0, None, 1, Activity.WALKING),
                                    HandOver(1 / 30, 1, 2, Activity.FALLEN))


def test_keeps_its_target_on_ties() -> None:
    near_a, far_b = _track(5, (12.0, 1.0)), _track(3, (20.0, 0.0))
    # Given both at once, the controller takes the one it reaches first (id 3, 20 m ahead, is nearer the direction
    # of the head's home, pitched down 8.6 deg): the tie-break the hysteresis must override.
    fresh = DualCameraController(CALIBRATION)
    fresh.step(0.0, [near_a, far_b])
    assert fresh.target_id == 3
    controller = DualCameraController(CALIBRATION)
    controller.step(0.0, [near_a])
    controller.step(0.1, [near_a, far_b])
    assert controller.target_id == 5  # equal priority: kept
    stopped_a = _track(5, (12.0, 1.0), Activity.STOPPED)
    controller.step(0.2, [stopped_a, far_b])
    assert controller.target_id == 5
    controller.step(0.3, [stopped_a, _track(3, (20.0, 0.0), Activity.RUNNING)])
    assert controller.target_id == 3  # higher priority wins at once
    controller.step(0.4, [stopped_a])  # the runner is lost: back to the stopped person
    assert [(h.from_track_id, h.to_track_id) for h in controller.handovers] == [(None, 5), (5, 3), (3, 5)]
    controller.step(0.5, [])
    assert controller.target_id is None and controller.handovers[-1] == HandOver(0.5, 5, None, None)


def test_commands_only_when_the_set_point_moved() -> None:
    controller = DualCameraController(CALIBRATION)
    assert controller.step(0.0, [_track(1, (20.0, 0.0))]) is not None
    assert controller.step(1 / 30, [_track(1, (20.0, 0.0))]) is None
    # 1 mm at ~20 m is 0.05 mrad, a tenth of a PTZ pixel at this zoom (0.47 mrad): not a move.
    assert controller.step(2 / 30, [_track(1, (20.0, 0.001))]) is None
    # 2 cm is 1 mrad, two pixels: a move.
    assert controller.step(3 / 30, [_track(1, (20.0, 0.02))]) is not None
    controller.reset()
    assert controller.step(0.0, [_track(1, (20.0, 0.02))]) is not None and controller.handovers[0].stamp_s == 0.0


def test_respects_the_head_limits() -> None:
    controller = DualCameraController(CALIBRATION)
    limits = PtzHeadLimits()
    far = controller.step(0.0, [_track(1, (150.0, 0.0))])
    assert far is not None and far.hfov_deg == limits.hfov_range_deg[0]  # would need < 1.97 deg: the tele end
    near = controller.step(1.0, [_track(1, (3.0, 0.0))])
    assert near is not None and near.hfov_deg == limits.hfov_range_deg[1]  # would need > 45 deg: the wide end
    behind = controller.step(2.0, [_track(1, (-10.0, 9.0))])  # ~140 deg to the left: beyond the 98 deg travel
    assert behind is not None and behind.pan_rad == pytest.approx(math.radians(98.0), abs=1e-12)
    with pytest.raises(DualCameraError, match="stamp_s"):
        controller.step(1.5, [])


def test_lead_by_slew_time() -> None:
    velocity = np.array([0.0, 3.0])
    target = _track(1, (15.0, 0.0), Activity.RUNNING, velocity=velocity)
    plain = DualCameraController(CALIBRATION).step(0.0, [target])
    assert plain is not None  # the paper's way: aim at the current position
    np.testing.assert_allclose((plain.pan_rad, plain.tilt_rad), pan_tilt_from_point_head(_head([15.0, 0.0, 0.9])),
                               atol=1e-9)
    led = DualCameraController(CALIBRATION, DualCameraParams(lead_by_slew_time=True)).step(0.0, [target])
    assert led is not None
    # Self-consistent: the command aims where the target will be when the head, slewing from home, gets there.
    t_s = PtzHeadLimits().slew_time_s(0.0, 0.0, led.pan_rad, led.tilt_rad)
    assert t_s > 0.05
    aim = np.append(np.array([15.0, 0.0]) + velocity * t_s, 0.9)
    np.testing.assert_allclose((led.pan_rad, led.tilt_rad), pan_tilt_from_point_head(_head(aim)), atol=1e-6)


def test_reads_the_trackers_reports() -> None:
    from rigbench.algorithms.tracking.pipeline import TrackReport  # the tracker's output type meets PtzTarget

    ours = _track(4, (16.0, 2.0), Activity.LOITERING)
    report = TrackReport(4, tuple(ours.box_xywh_px), ours.xy_ground_m, ours.v_ground_m_s, ours.activity, 0)
    assert DualCameraController(CALIBRATION).step(0.0, [report]) == DualCameraController(CALIBRATION).step(0.0, [ours])

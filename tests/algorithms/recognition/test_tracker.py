"""Paper 003's multi-object tracker and eq. 3 on synthetic odometry, where every expected value is known exactly."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.algorithms.recognition.tracker import (
    MultiObjectTracker,
    TrackerParams,
    angular_displacements,
    base_to_odom,
    bearings_rad,
    wrap_rad,
)
from rigbench.algorithms.types import Pose2D

DEG = np.pi / 180


def seen_from(pose: Pose2D, objects_odom_m: np.ndarray, height_m: float = 0.4) -> np.ndarray:
    """(K, 3) base-frame centroids of odometry-frame points: the inverse of the tracker's conversion."""
    c, s = np.cos(pose.theta_rad), np.sin(pose.theta_rad)
    d = np.atleast_2d(objects_odom_m) - [pose.x_m, pose.y_m]
    xy_base = d @ np.array([[c, -s], [s, c]])  # R^T d, row-wise
    return np.column_stack([xy_base, np.full(len(xy_base), height_m)])


def circle_poses(centre_xy, radius_m: float, bearings: np.ndarray) -> list[Pose2D]:
    """The robot on a circle about `centre_xy`, facing the centre."""
    return [Pose2D(centre_xy[0] + radius_m * np.cos(b), centre_xy[1] + radius_m * np.sin(b), b + np.pi)
            for b in bearings]


def test_base_to_odom_rotates_then_translates() -> None:
    pose = Pose2D(1.0, 2.0, np.pi / 2)  # facing +y of the odometry frame
    out = base_to_odom(pose, [[1.0, 0.0, 0.3], [0.0, 1.0, 0.3]])  # 1 m ahead, 1 m to the left
    np.testing.assert_allclose(out, [[1.0, 3.0], [0.0, 2.0]], atol=1e-12)


def test_two_static_objects_seen_by_a_moving_robot_give_two_tracks_at_their_positions() -> None:
    objects = np.array([[3.0, 1.0], [2.5, -1.5]])
    tracker = MultiObjectTracker()
    for k in range(20):  # drives forward while turning right, so both the position and heading change
        pose = Pose2D(0.1 * k, 0.02 * k, -0.03 * k)
        ids = tracker.update(0.1 * k, pose, seen_from(pose, objects), keys=[(k, 0), (k, 1)])
        assert ids == [0, 1]
    tracks = tracker.tracks
    assert [t.id for t in tracks] == [0, 1]
    for t, truth in zip(tracks, objects):
        np.testing.assert_allclose(t.position_odom_m, truth, atol=1e-9)
        assert len(t.observations) == 20
        np.testing.assert_allclose([o.centroid_odom_m for o in t.observations], np.tile(truth, (20, 1)), atol=1e-9)
    assert tracks[1].keys == tuple((k, 1) for k in range(20))
    assert tracks[0].observations[7].robot_pose == Pose2D(0.1 * 7, 0.02 * 7, -0.03 * 7)
    assert tracks[0].observations[7].stamp_s == pytest.approx(0.7)


@pytest.mark.parametrize("step_deg", [5.0, -5.0])
def test_circling_an_object_in_5_degree_steps_gives_5_degree_displacements(step_deg: float) -> None:
    centre = np.array([1.0, 2.0])
    bearings = (170.0 + step_deg * np.arange(19)) * DEG  # crosses +-180 deg, where a naive difference jumps
    poses = circle_poses(centre, 1.5, bearings)
    robot_xy = np.array([(p.x_m, p.y_m) for p in poses])
    np.testing.assert_allclose(bearings_rad(robot_xy, centre), wrap_rad(bearings), atol=1e-12)
    # eq. 3: delta = bearing(k-1) - bearing(k): counter-clockwise (increasing bearing) is negative
    np.testing.assert_allclose(angular_displacements(robot_xy, centre), np.full(18, -step_deg * DEG), atol=1e-12)

    tracker = MultiObjectTracker()
    for k, pose in enumerate(poses):
        assert tracker.update(float(k), pose, seen_from(pose, centre)) == [0]
    (track,) = tracker.tracks
    np.testing.assert_allclose(track.angular_displacements_rad(), np.full(18, -step_deg * DEG), atol=1e-9)


def test_wrap_is_half_open_at_minus_pi() -> None:
    np.testing.assert_allclose(wrap_rad([np.pi, -np.pi, 3 * np.pi, 0.0, -0.5, 2 * np.pi + 0.5]),
                               [np.pi, np.pi, np.pi, 0.0, -0.5, 0.5], atol=1e-12)


@pytest.mark.parametrize(("separation_m", "n_tracks"), [(0.3, 1), (1.0, 2)])
def test_objects_closer_than_the_gate_share_a_track(separation_m: float, n_tracks: int) -> None:
    """The paper's person next to the fan: seen one at a time (segmentation finds one or the other), two objects
    within the gate (0.5 m) feed one track; farther apart they get one each."""
    objects = np.array([[2.0, 0.0], [2.0, separation_m]])
    tracker = MultiObjectTracker()
    for k in range(10):
        pose = Pose2D(0.05 * k, 0.0, 0.0)
        tracker.update(0.1 * k, pose, seen_from(pose, objects[k % 2]), keys=[k])
    tracks = tracker.tracks
    assert len(tracks) == n_tracks
    if n_tracks == 1:
        assert tracks[0].keys == tuple(range(10))  # a track mixing both objects' observations
    else:
        assert [t.keys for t in tracks] == [(0, 2, 4, 6, 8), (1, 3, 5, 7, 9)]


def test_one_to_one_assignment_keeps_two_objects_within_the_gate_apart_when_seen_together() -> None:
    objects = np.array([[2.0, 0.0], [2.0, 0.3]])
    tracker = MultiObjectTracker()
    for k in range(5):
        pose = Pose2D(0.05 * k, 0.0, 0.0)
        assert tracker.update(0.1 * k, pose, seen_from(pose, objects)) == [0, 1]
    np.testing.assert_allclose([t.position_odom_m for t in tracker.tracks], objects, atol=1e-9)


def test_assignment_maximises_matches_rather_than_taking_the_nearest_track() -> None:
    """Tracks at x = 0 and 0.6 m; centroids at 0.35 and 0.95 m. Greedy nearest would give 0.35 to the track at
    0.6 and leave 0.95 outside every gate (a new track); the optimal assignment matches both."""
    pose = Pose2D(0.0, 0.0, 0.0)
    tracker = MultiObjectTracker(TrackerParams(gate_m=0.5))
    assert tracker.update(0.0, pose, [[0.0, 0.0], [0.6, 0.0]]) == [0, 1]
    assert tracker.update(0.1, pose, [[0.35, 0.0], [0.95, 0.0]]) == [0, 1]
    assert len(tracker.tracks) == 2


def test_assignment_prefers_more_matches_to_a_smaller_total_distance() -> None:
    """Tracks at (0, 0) and (0, 0.55); centroids at (0, 0.1) and (0.45, 0). The least total distance pairs
    (0, 0.1) with track 0 (0.1 m) and leaves (0.45, 0) 0.71 m from track 1, outside the gate; matching both within
    the gate (0.45 m each) is the answer, so that no track loses its object to a cheaper pairing."""
    pose = Pose2D(0.0, 0.0, 0.0)
    tracker = MultiObjectTracker(TrackerParams(gate_m=0.5))
    assert tracker.update(0.0, pose, [[0.0, 0.0], [0.0, 0.55]]) == [0, 1]
    assert tracker.update(0.1, pose, [[0.0, 0.1], [0.45, 0.0]]) == [1, 0]


def test_a_long_unseen_object_reappearing_beyond_the_gate_opens_a_second_track() -> None:
    params = TrackerParams(gate_m=0.5, measurement_sigma_m=0.05, process_sigma_m_per_sqrt_s=0.002)
    truth = np.array([2.0, 1.0])
    tracker = MultiObjectTracker(params)
    for k in range(10):
        pose = Pose2D(0.1 * k, 0.0, 0.0)
        tracker.update(float(k), pose, seen_from(pose, truth))
    P_seen = tracker.track(0).covariance_m2.copy()
    tracker.update(1000.0, Pose2D(0.0, 0.0, 0.0), np.zeros((0, 3)))  # a frame with no cluster: time passes
    # static model: the covariance widens by q * dt per axis and nothing else
    np.testing.assert_allclose(tracker.track(0).covariance_m2, P_seen + 0.002**2 * 991.0 * np.eye(2), rtol=1e-12)

    drifted = truth + [0.0, 0.7]  # odometry drift moved the object by more than the gate
    pose = Pose2D(0.0, 0.0, 0.0)
    assert tracker.update(1001.0, pose, seen_from(pose, drifted)) == [1]
    nearer = truth + [0.0, 0.3]  # within the gate of track 0 (and nearer it than track 1): joins it
    assert tracker.update(1002.0, pose, seen_from(pose, nearer)) == [0]
    assert [len(t.observations) for t in tracker.tracks] == [11, 1]


def test_without_process_noise_the_estimate_is_the_mean_of_the_centroids() -> None:
    """Constant position, identity measurement, one R for all: the Kalman estimate after n updates is the sample
    mean and the covariance R / n."""
    rng = np.random.default_rng(3)
    z = np.array([1.0, -2.0]) + rng.normal(0.0, 0.05, (12, 2))
    tracker = MultiObjectTracker(TrackerParams(measurement_sigma_m=0.05, process_sigma_m_per_sqrt_s=0.0))
    for k, zk in enumerate(z):
        tracker.update(float(k), Pose2D(0.0, 0.0, 0.0), zk[None])
    (track,) = tracker.tracks
    np.testing.assert_allclose(track.position_odom_m, z.mean(axis=0), atol=1e-12)
    np.testing.assert_allclose(track.covariance_m2, 0.05**2 / 12 * np.eye(2), rtol=1e-9)


def test_2cm_centroid_noise_leaves_the_estimate_within_1cm_after_30_observations() -> None:
    """The mean of 30 samples of 2 cm noise per axis has a radial error of Rayleigh scale 3.65 mm: beyond 1 cm
    with probability exp(-(10 / 3.65)**2 / 2) = 2.3 %. The filter (process noise small) must do about as well; a
    filter that forgets (process noise 2 cm/sqrt(s)) keeps only 77 of 100 within 1 cm, at 7.7 mm RMS."""
    rng = np.random.default_rng(0)
    truth = np.array([3.0, -1.0])
    errors_m = []
    for _ in range(100):
        tracker = MultiObjectTracker()
        for k in range(30):
            pose = Pose2D(0.05 * k, 0.01 * k, 0.02 * k)
            centroid_base = seen_from(pose, truth) + [*rng.normal(0.0, 0.02, 2), 0.0]
            assert tracker.update(0.1 * k, pose, centroid_base) == [0]
        errors_m.append(np.linalg.norm(tracker.track(0).position_odom_m - truth))
    errors_m = np.array(errors_m)
    assert errors_m[0] < 0.01
    assert np.count_nonzero(errors_m < 0.01) >= 90, np.sort(errors_m)[-8:]
    # RMS radial error of a 30-sample mean: 0.02 * sqrt(2 / 30) = 5.2 mm
    assert np.sqrt(np.mean(errors_m**2)) == pytest.approx(0.02 * np.sqrt(2 / 30), rel=0.2)


def test_keys_default_to_the_index_and_stamps_must_not_decrease() -> None:
    tracker = MultiObjectTracker()
    tracker.update(1.0, Pose2D(0.0, 0.0, 0.0), [[1.0, 0.0], [3.0, 0.0]])
    assert [t.keys for t in tracker.tracks] == [(0,), (1,)]
    with pytest.raises(ValueError, match="decrease"):
        tracker.update(0.5, Pose2D(0.0, 0.0, 0.0), [[1.0, 0.0]])
    with pytest.raises(ValueError, match="keys"):
        tracker.update(2.0, Pose2D(0.0, 0.0, 0.0), [[1.0, 0.0]], keys=["a", "b"])
    assert tracker.update(2.0, Pose2D(0.0, 0.0, 0.0), []) == []

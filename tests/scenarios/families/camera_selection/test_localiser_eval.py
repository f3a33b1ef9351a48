"""The scoring side of the localiser (localiser_eval.py): tracks on synthetic frames, evo ATE, TUM files."""

from __future__ import annotations

import numpy as np
import pytest
from evo.core import metrics as evo_metrics
from evo.core import sync
from evo.tools import file_interface

from rigbench.algorithms.localisation import FusedLocaliser
from rigbench.algorithms.localisation.visual_odometry import planar, se2_matrix
from rigbench.algorithms.types import Observation, Pose2D
from rigbench.scenarios.families.camera_selection.localiser_eval import LocaliserTracks
from rigbench.scenarios.families.camera_selection.localiser_metrics import localiser_metric_defs
from tests.algorithms.plane_world import CAL, PlaneWorld, odometry

N = 14


def _run(odom_heading_error_rad_per_m: float = 0.0, switch_at: int = 7) -> LocaliserTracks:
    """Drive 17 mm a frame; the wheels' heading drifts by the given rate; "method" switches front -> back."""
    world = PlaneWorld()
    tracks = LocaliserTracks(CAL, ("method", "keep_main"))
    T_true, T_odom = np.eye(4), np.eye(4)
    T_true[:2, 3] = T_odom[:2, 3] = (1.0, 0.5)  # a start away from the origin: the estimate must start there too
    step = 0.017
    for k in range(N):
        stamp = k / 18.0
        pose_rel = Pose2D(*planar(np.linalg.inv(_start()) @ T_true))  # the world renders relative to the start
        frames = {c: world.frame(c, pose_rel, index=k, stamp_s=stamp) for c in CAL}
        obs = Observation(stamp, k, frames, odometry(Pose2D(*planar(T_odom)), stamp))
        choices = {"method": "front/left" if k < switch_at else "back/left", "keep_main": "front/left"}
        tracks.observe(obs, choices, T_true)
        T_true = T_true @ se2_matrix(np.array([step, 0.0, 0.003]))
        T_odom = T_odom @ se2_matrix(np.array([step, 0.0, 0.003 + odom_heading_error_rad_per_m * step]))
    return tracks


def _start() -> np.ndarray:
    T = np.eye(4)
    T[:2, 3] = (1.0, 0.5)
    return T


def test_exact_wheels_and_vo_give_zero_ate_on_every_track():
    m = _run()
    out = m.metrics()
    assert set(out) == {d.name for d in localiser_metric_defs(("method", "keep_main"))}
    assert out["odom_ate_m"] == pytest.approx(0.0, abs=1e-9)  # the wheels are the truth here
    # The per-frame VO error (about 0.5 mm, test_visual_odometry.py) accumulates over 13 frames: a few mm at most.
    assert out["vo_ate_m"] < 3e-3 and out["vo_ate_keep_main_m"] < 3e-3
    # The method track switched once: that frame moved by the wheels alone; every other one fused the VO.
    statuses = [e.status for e in m.estimates["method"]]
    assert statuses.count("switched") == 2  # its first frame (the VO starts) and the switch
    assert out["vo_used_fraction"] == pytest.approx((N - 2) / N)
    assert out["vo_gated_fraction"] == 0.0


def test_the_fused_tracks_beat_drifting_wheels():
    out = _run(odom_heading_error_rad_per_m=0.05).metrics()
    # 0.05 rad/m over 0.22 m: the wheels' lateral error grows to about 1.2 mm (RMS about 0.5 mm); the cameras see it.
    assert out["odom_ate_m"] > 4e-4
    assert out["vo_ate_keep_main_m"] < out["odom_ate_m"]


def test_the_tum_files_give_the_same_ate_through_evos_reader(tmp_path):
    tracks = _run(odom_heading_error_rad_per_m=0.05)
    out = tracks.metrics()
    paths = tracks.write_tum(tmp_path)
    assert {p.name for p in paths} == {"localiser_method.tum", "localiser_keep_main.tum", "localiser_odom.tum",
                                       "localiser_truth.tum"}
    truth = file_interface.read_tum_trajectory_file(str(tmp_path / "localiser_truth.tum"))
    for name, key in (("method", "vo_ate_m"), ("keep_main", "vo_ate_keep_main_m"), ("odom", "odom_ate_m")):
        est = file_interface.read_tum_trajectory_file(str(tmp_path / f"localiser_{name}.tum"))
        ref, est = sync.associate_trajectories(truth, est)  # what evo_ape does before it compares
        ape = evo_metrics.APE(evo_metrics.PoseRelation.translation_part)
        ape.process_data((ref, est))
        assert ape.get_statistic(evo_metrics.StatisticsType.rmse) == pytest.approx(out[key], rel=1e-9, abs=1e-12)
    assert not list(tmp_path.glob(".*"))  # no staging file left behind


def test_ticks_before_the_first_odometry_reading_are_not_scored():
    world = PlaneWorld()
    tracks = LocaliserTracks(CAL, ("method",))
    frames = {"front/left": world.frame("front/left", Pose2D(0, 0, 0))}
    tracks.observe(Observation(0.0, 0, frames, None), {"method": "front/left"}, np.eye(4))
    assert tracks.estimates["method"] == []
    assert np.isnan(tracks.metrics()["vo_ate_m"])


def test_tracks_sharing_the_vo_work_give_what_separate_localisers_give():
    """Three tracks on one VoWorkShare (localiser_eval.py): the same camera on some ticks, different cameras on others,
    one track skipping ticks (its reference and prior differ then). Every estimate equals that of a localiser of its
    own fed the same frames."""
    world = PlaneWorld()
    names = ("method", "keep_main", "oracle")
    tracks = LocaliserTracks(CAL, names)
    alone = {t: FusedLocaliser(CAL) for t in names}
    T_true = np.eye(4)
    for k in range(10):
        stamp = k / 18.0
        pose = Pose2D(*planar(T_true))
        frames = {c: world.frame(c, pose, index=k, stamp_s=stamp) for c in CAL}
        reading = odometry(pose, stamp)
        choices = {"method": "front/left" if k < 4 else "back/left", "keep_main": "front/left"}
        if k not in (3, 6):
            choices["oracle"] = "back/left" if 2 <= k < 5 else "front/left"
        tracks.observe(Observation(stamp, k, frames, reading), choices, T_true)
        expected = {}
        for t, loc in alone.items():
            if k == 0:
                loc.reset(reading.pose)
            loc.step_odometry(reading)
            if t in choices:
                expected[t] = loc.step_frame(frames[choices[t]])
        for t, est in expected.items():
            got = tracks.estimates[t][-1]
            assert (got.pose, got.camera, got.vo_used, got.inliers, got.status) == (
                est.pose, est.camera, est.vo_used, est.inliers, est.status)
            assert got.mahalanobis2 == est.mahalanobis2 or (np.isnan(got.mahalanobis2) and np.isnan(est.mahalanobis2))
        T_true = T_true @ se2_matrix(np.array([0.017, 0.0, 0.003]))
    assert {len(v) for v in tracks.estimates.values()} == {10, 8}

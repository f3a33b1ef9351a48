"""Stay localised: the fused localiser (algorithms/localisation) run on several camera-choice sequences of one run,
scored against truth with evo.

Paper 000 switches cameras so that the robot stays localised. `LocaliserTracks` runs one FusedLocaliser per named
track ("method": the method's main camera; "keep_main": never switching; "oracle": the cameras of the oracle
follower, metrics.oracle_follow, which leaves a deficient view at the first deficient frame), all on
the same frames and wheel readings, plus the wheels alone, and reports the absolute trajectory error of each.

Conventions (the drive family's, scenarios/families/drive/scorer.py, and sim/odometry.py): the odometry frame starts
at the true spawn pose, so every localiser starts at the first odometry reading's pose and the ATE is taken without
alignment (evo's APE, translation RMSE, `evo_ape` without -a). Estimates and truth are sampled at every tick where
the track's camera delivered a frame; the wheels alone at the ticks of the "method" track (else the first track),
with the latest odometry pose then. Truth is taken planar (x, y, yaw of T_world_base): the localisers estimate a
planar pose, and the base's height and tilt over the floor (about 2 mm of suspension here) are not their error.
The TUM files written hold that same planar truth, so `evo_ape tum truth.tum <track>.tum` gives the metrics.
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from evo.core.trajectory import PoseTrajectory3D
from evo.tools import file_interface

from rigbench.algorithms.localisation import FusedLocaliser, LocaliserEstimate, VoParams, VoWorkShare
from rigbench.algorithms.types import CameraCalibration, Observation, Pose2D
from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.families.camera_selection.localiser_metrics import (
    DEFAULT_TRACKS,
    METHOD_TRACK,
    ate_metric_name,
)
from rigbench.scenarios.families.common.trajectory import ate_translation_rmse_m

def planar_truth(T_world_base: np.ndarray) -> np.ndarray:
    """The (4, 4) of the base's planar pose (x, y, yaw): what a planar localiser can be held to."""
    T = np.asarray(T_world_base, np.float64)
    return Pose2D(float(T[0, 3]), float(T[1, 3]), math.atan2(T[1, 0], T[0, 0])).as_matrix()


class LocaliserTracks:
    """One FusedLocaliser per track, fed the same observations; each track says which camera it uses at each tick."""

    def __init__(self, calibrations: Mapping[str, CameraCalibration], track_names: Sequence[str] = DEFAULT_TRACKS,
                 params: VoParams = VoParams()) -> None:
        if not track_names or len(set(track_names)) != len(track_names):
            raise ValueError(f"track names must be distinct and at least one, got {list(track_names)}")
        self.track_names = tuple(track_names)
        self._reference_track = METHOD_TRACK if METHOD_TRACK in self.track_names else self.track_names[0]
        # Tracks on the same camera with the same reference frame measure the same VO increment: one share does it
        # once per tick (exactly what each would compute alone); each track keeps its own fusion state.
        share = VoWorkShare(params)
        self.localisers = {t: FusedLocaliser(calibrations, params, share) for t in self.track_names}
        self.estimates: dict[str, list[LocaliserEstimate]] = {t: [] for t in self.track_names}
        self._truth: dict[str, list[np.ndarray]] = {t: [] for t in self.track_names}
        self._odom_last: Pose2D | None = None
        self.odom_stamps_s: list[float] = []
        self.odom_poses: list[Pose2D] = []
        self.odom_truth: list[np.ndarray] = []
        self._started = False

    def observe(self, obs: Observation, choices: Mapping[str, str], T_world_base_true: np.ndarray | None,
                stamp_s: float | None = None) -> None:
        """One tick: the wheel reading first (if any), then each track's frame (if its camera was captured).

        choices: track name -> the camera (sensor name) that track uses at this tick; a track not named, or whose
        camera has no frame now, skips the tick. T_world_base_true: the true base pose at this tick."""
        stamp = obs.stamp_s if stamp_s is None else stamp_s
        if obs.odometry is not None:
            if not self._started:
                # The odometry frame starts at the true spawn pose (sim/odometry.py): so does every localiser.
                for loc in self.localisers.values():
                    loc.reset(obs.odometry.pose)
                self._started = True
            for loc in self.localisers.values():
                loc.step_odometry(obs.odometry)
            self._odom_last = obs.odometry.pose
        if not self._started or T_world_base_true is None:
            return
        truth = planar_truth(T_world_base_true)
        for track in self.track_names:
            camera = choices.get(track)
            frame = obs.frames.get(camera) if camera is not None else None
            if frame is None:
                continue
            est = self.localisers[track].step_frame(frame)
            self.estimates[track].append(est)
            self._truth[track].append(truth)
            if track == self._reference_track and self._odom_last is not None:
                self.odom_stamps_s.append(stamp)
                self.odom_poses.append(self._odom_last)
                self.odom_truth.append(truth)

    # -- results -----------------------------------------------------------------------------------------------------
    def _trajectory(self, track: str) -> tuple[list[float], list[np.ndarray], list[np.ndarray]]:
        ests = self.estimates[track]
        return [e.stamp_s for e in ests], self._truth[track], [e.pose.as_matrix() for e in ests]

    def metrics(self) -> dict[str, float]:
        """vo_ate_m (the method track), vo_ate_<track>_m for the others, odom_ate_m (wheels alone),
        vo_used_fraction and vo_gated_fraction (the method track, else the first). An ATE is NaN for a track
        with under two samples and a fraction for one with none: the gate never passes a NaN (it reports it), and
        every camera-switch scenario delivers the initial main camera and the wheels at every tick."""
        out: dict[str, float] = {}
        for track in self.track_names:
            stamps, T_true, T_est = self._trajectory(track)
            out[ate_metric_name(track)] = (ate_translation_rmse_m(stamps, T_true, T_est, align=False)
                                           if len(stamps) >= 2 else math.nan)
        out["odom_ate_m"] = (ate_translation_rmse_m(self.odom_stamps_s, self.odom_truth,
                                                    [p.as_matrix() for p in self.odom_poses], align=False)
                             if len(self.odom_stamps_s) >= 2 else math.nan)
        ests = self.estimates[self._reference_track]
        n = len(ests)
        out["vo_used_fraction"] = sum(e.vo_used for e in ests) / n if n else math.nan
        out["vo_gated_fraction"] = sum(e.status == "gated" for e in ests) / n if n else math.nan
        return out

    def write_tum(self, out_dir: Path | str) -> list[Path]:
        """localiser_<track>.tum per track, localiser_odom.tum (wheels alone) and localiser_truth.tum (the planar
        truth at every stamp any of them has), each written atomically. Returns the paths."""
        out_dir = Path(out_dir)
        truth_by_stamp: dict[float, np.ndarray] = {}
        written = []
        series = {t: self._trajectory(t) for t in self.track_names}
        series["odom"] = (self.odom_stamps_s, self.odom_truth, [p.as_matrix() for p in self.odom_poses])
        for name, (stamps, T_true, T_est) in series.items():
            for s, T in zip(stamps, T_true):
                truth_by_stamp.setdefault(s, T)
            written.append(_write_tum(out_dir / f"localiser_{name}.tum", stamps, T_est))
        stamps = sorted(truth_by_stamp)
        written.append(_write_tum(out_dir / "localiser_truth.tum", stamps, [truth_by_stamp[s] for s in stamps]))
        return written


def _write_tum(path: Path, stamps_s: Sequence[float], T: Sequence[np.ndarray]) -> Path:
    buf = io.BytesIO()
    if len(stamps_s):
        traj = PoseTrajectory3D(poses_se3=[np.asarray(x) for x in T], timestamps=np.asarray(stamps_s, float))
        file_interface.write_tum_trajectory_file(buf, traj)
    write_bytes(path, buf.getvalue())
    return path

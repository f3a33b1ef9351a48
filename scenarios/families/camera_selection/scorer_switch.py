"""Scoring of camera switching under occlusion (paper 000): the method's main camera against the oracle's.

At every tick where the selection cameras were captured, the scorer records what the method decided and what ground
truth says: each camera's localisation score (oracle_localisation.py: visible, textured, static world whose true image
motion stays below V_min) and each camera's visibility. `finish` turns the series into the metrics of metrics.py
(deficient views, hand-overs, regret, over the scenario's oracle window) and writes the timeline (CSV) and the
paper's plots next to metrics.json.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from rigbench.algorithms.camera_selection import GUIDANCE, Selection
from rigbench.algorithms.types import Observation
from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.camera_selection.localiser_eval import LocaliserTracks
from rigbench.scenarios.families.camera_selection.metrics import SwitchTimeline, oracle_follow, switch_metrics
from rigbench.scenarios.families.camera_selection.oracle_localisation import (
    LocalisationParams,
    WindowedOracle,
    localisation_score,
)
from rigbench.scenarios.families.camera_selection.task import (
    selection_cameras,
    selection_rate_hz,
    switch_params,
    window_s,
)
from rigbench.sim.ground_truth import Truth


class CameraSwitchScorer:
    def __init__(self, ctx: RunContext) -> None:
        spec = ctx.spec
        self.spec = spec
        self.cameras = selection_cameras(spec)
        self.initial_main = ctx.resolve_camera(spec.selection.main_camera)
        self.window_frames = ctx.frames_per_window(selection_rate_hz(spec), window_s(spec))
        # The live "oracle best" series of the recording and the CSV; the metrics take the same trailing window
        # (the last window_frames frames) from the scores.
        self.oracle = WindowedOracle(self.cameras, self.window_frames)
        self.params = switch_params(spec)
        # The localiser the switch serves (paper 000's purpose: stay localised), on three camera sequences of the
        # same run: the method's main camera, the initial main kept, and the oracle follower's (metrics.oracle_follow,
        # advanced online here from the per-frame scores). Only with a robot: the localiser fuses its wheels.
        self.localiser = LocaliserTracks(ctx.calibration) if spec.world.robot is not None else None
        self._oracle_main = self.initial_main
        self.K = {c: ctx.calibration[c].intrinsics.K for c in self.cameras}
        self._params = LocalisationParams(stride_px=spec.oracle.stride_px,
                                          discount_rotation=spec.oracle.discount_rotation)
        # oracle.v_min_px is at paper 000's sensor, as the method's V_min: the same apparent angular rate in each
        # camera's own pixels and frames (GUIDANCE.scale_image_speed), so oracle and method share one "static".
        self._v_min_px = {c: GUIDANCE.scale_image_speed(spec.oracle.v_min_px, ctx.calibration[c].intrinsics,
                                                        ctx.calibration[c].rate_hz) for c in self.cameras}
        self._T_prev: dict[str, np.ndarray] = {}
        self.stamps_s: list[float] = []
        self.main_after: list[str] = []
        self.blocked: list[bool] = []
        self.ranking: list[tuple[str, ...]] = []
        self.static_fraction: dict[str, list[float]] = {c: [] for c in self.cameras}
        self.dynamic_fraction: dict[str, list[float]] = {c: [] for c in self.cameras}
        self.oracle_score: dict[str, list[float]] = {c: [] for c in self.cameras}
        self.histograms: dict[str, list[np.ndarray]] = {c: [] for c in self.cameras}
        self.hist_stamps_s: list[float] = []

    def observe(self, obs: Observation, truth: Truth, selection: Selection | None = None) -> dict[str, float]:
        if selection is None:
            if self.localiser is not None:  # wheel readings between frames
                self.localiser.observe(obs, {}, truth.T_world_base)
            return {}
        scores = {}
        for c in self.cameras:
            T_now = truth.T_world_camera[c]
            # The true motion between the previous frame and this one (none at the first frame).
            T_prev = self._T_prev.get(c, T_now)
            scores[c] = localisation_score(truth.depth_m[c], truth.static_mask[c], truth.image_clean[c], self.K[c],
                                           T_now, T_prev, self._v_min_px[c], self._params).fraction
            self._T_prev[c] = T_now
        self.oracle.push(selection.stamp_s, scores)
        self._oracle_main = oracle_follow({c: (v,) for c, v in scores.items()}, self.cameras, self._oracle_main,
                                          self.params)[0]
        if self.localiser is not None:
            self.localiser.observe(obs, {"method": selection.main_camera, "keep_main": self.initial_main,
                                         "oracle": self._oracle_main}, truth.T_world_base)
        self.stamps_s.append(selection.stamp_s)
        self.ranking.append(self.oracle.ranking())
        self.main_after.append(selection.main_camera)
        self.blocked.append(bool(selection.blocked))
        for c in self.cameras:
            vis = truth.visibility[c]
            self.static_fraction[c].append(vis.static_fraction)
            self.dynamic_fraction[c].append(vis.dynamic_fraction)
            self.oracle_score[c].append(scores[c])
        hists = selection.debug.get("histograms") if selection.debug else None
        if hists and all(c in hists for c in self.cameras):
            self.hist_stamps_s.append(selection.stamp_s)
            for c in self.cameras:
                self.histograms[c].append(np.asarray(hists[c], dtype=np.float64))
        series = {"selection/main_index": float(self.cameras.index(selection.main_camera)),
                  "selection/oracle_best_index": float(self.cameras.index(self.ranking[-1][0])),
                  "selection/blocked": float(selection.blocked)}
        series.update({f"oracle/score/{c}": scores[c] for c in self.cameras})
        series.update({f"selection/score/{c}": float(v) for c, v in selection.scores.items()})
        return series

    def timeline(self) -> SwitchTimeline:
        return SwitchTimeline(
            stamps_s=np.asarray(self.stamps_s), main_camera=tuple(self.main_after), blocked=np.asarray(self.blocked),
            oracle_score={c: np.asarray(v) for c, v in self.oracle_score.items()},
            initial_main=self.initial_main, cameras=self.cameras)

    def finish(self, out_dir: Path | None = None) -> dict[str, float]:
        if len(self.stamps_s) < 2:
            raise RuntimeError("the camera-switch scorer saw fewer than two selection ticks")
        timeline = self.timeline()
        metrics = switch_metrics(timeline, self.params)
        if self.localiser is not None:
            metrics.update(self.localiser.metrics())
        if out_dir is not None:
            self._write_outputs(Path(out_dir), timeline)
            if self.localiser is not None:
                self.localiser.write_tum(Path(out_dir))
        return metrics

    def _write_outputs(self, out_dir: Path, timeline: SwitchTimeline) -> None:
        from rigbench.scenarios.families.camera_selection import plots

        buf = io.StringIO()
        writer = csv.writer(buf)
        oracle_follows = oracle_follow(self.oracle_score, self.cameras, self.initial_main, self.params)
        writer.writerow(["stamp_s", "main_camera", "oracle_best", "oracle_follow", "blocked"]
                        + [f"static_fraction/{c}" for c in self.cameras]
                        + [f"dynamic_fraction/{c}" for c in self.cameras]
                        + [f"oracle_score/{c}" for c in self.cameras])
        for i, t in enumerate(self.stamps_s):
            writer.writerow([f"{t:.4f}", self.main_after[i], self.ranking[i][0], oracle_follows[i],
                             int(self.blocked[i])]
                            + [f"{self.static_fraction[c][i]:.4f}" for c in self.cameras]
                            + [f"{self.dynamic_fraction[c][i]:.4f}" for c in self.cameras]
                            + [f"{self.oracle_score[c][i]:.5f}" for c in self.cameras])
        write_bytes(out_dir / "timeline.csv", buf.getvalue().encode())
        plots.plot_selection_timeline(timeline, out_dir / "selection_timeline.png", self.params)
        if self.hist_stamps_s:
            switch_stamps = [t for t, a, b in zip(self.stamps_s[1:], self.main_after[:-1], self.main_after[1:])
                             if a != b]
            plots.plot_histograms_over_time(np.asarray(self.hist_stamps_s),
                                            {c: np.stack(v) for c, v in self.histograms.items()},
                                            switch_stamps, out_dir / "histograms.png")

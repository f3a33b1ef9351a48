"""Scoring of camera selection in a manufacturing cell (paper 001): per 2 s segment, the method's ranking of the
fixed cameras against the oracle's, for tracking and for identification.

Tracking oracle: the camera that sees most of the objects of interest (spec.oracle.objects: free bodies such as the
ball and the green box, or a person such as person.operator) while they move faster than min_speed_px in its image.
Identification oracle: the camera that sees most of the template object (spec.oracle.template_object). Both are
averaged per segment by a SegmentOracle over segments of task.segment_s(spec) (oracle_segments.py).
Besides the agreement of the rankings, identification is scored by the paper's own claim for it ("the video does
not fail to display the green box"): whether the method's first camera shows the template object at all
(identification_shows_target, metrics_select.shows_target), beside a random pick's expectation.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from rigbench.algorithms.camera_selection import SegmentSelection, Selection
from rigbench.algorithms.types import Observation
from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.camera_selection.metrics_select import (
    SHOWS_TARGET_MIN_FRACTION,
    segment_agreement,
    shows_target,
)
from rigbench.scenarios.families.camera_selection.oracle_segments import (
    SegmentOracle,
    identification_score,
    object_image_speed_px,
    tracking_score,
)
from rigbench.scenarios.families.camera_selection.task import segment_s, selection_cameras, selection_rate_hz
from rigbench.sim.ground_truth import Truth
from rigbench.sim.world import World


def _geoms_of(world: World, name: str) -> np.ndarray:
    """Geom ids of a body (and everything welded below it) or of a person (`person.<name>`: its mocap parts)."""
    model = world.model
    ids = []
    for g in range(model.ngeom):
        root = model.body(int(model.body_rootid[model.geom_bodyid[g]])).name
        if root == name or root.startswith(f"{name}."):
            ids.append(g)
    if not ids:
        raise ValueError(f"the world has no body or actor {name!r} for the oracle")
    return np.asarray(ids)


class CameraSelectScorer:
    def __init__(self, ctx: RunContext) -> None:
        spec, world = ctx.spec, ctx.world
        self.spec = spec
        self.cameras = selection_cameras(spec)
        self.frames_per_segment = ctx.frames_per_window(selection_rate_hz(spec), segment_s(spec))
        self.tracking = SegmentOracle(self.cameras, self.frames_per_segment)
        self.identification = SegmentOracle(self.cameras, self.frames_per_segment)
        self.intrinsics = {c: ctx.calibration[c].intrinsics for c in self.cameras}
        self.objects = {name: _geoms_of(world, name) for name in spec.oracle.objects}
        self.template_geoms = (_geoms_of(world, spec.oracle.template_object)
                               if spec.oracle.template_object else np.zeros(0, int))
        self._prev: dict[str, tuple[np.ndarray, dict[str, np.ndarray]]] = {}
        self.method_segments: list[SegmentSelection] = []
        # For a policy that reports no SegmentSelection (any SelectionPolicy): its main camera at each segment's
        # end ranks first, the others follow by their mean score over the segment.
        self.fallback_segments: list[SegmentSelection] = []
        self._sums = {c: 0.0 for c in self.cameras}
        self._ticks = 0
        self._start_s: float | None = None

    def _object_poses(self, truth: Truth) -> dict[str, np.ndarray]:
        """Pose of each object of interest: a free body's own, a person's trunk."""
        out = {}
        for name in self.objects:
            if name in truth.T_world_object:
                out[name] = truth.T_world_object[name]
            else:  # a person: the trunk's motion stands for the whole figure
                out[name] = truth.T_world_object[f"{name}.body"]
        return out

    def observe(self, obs: Observation, truth: Truth, selection: Selection | None = None) -> dict[str, float]:
        if selection is None:
            return {}
        poses = self._object_poses(truth)
        tracking, identification = {}, {}
        for c in self.cameras:
            T_cam = truth.T_world_camera[c]
            T_cam_prev, poses_prev = self._prev.get(c, (T_cam, poses))
            speeds = {}
            for name, geoms in self.objects.items():
                speed = object_image_speed_px(poses[name], poses_prev[name], np.zeros(3), T_cam, T_cam_prev,
                                              self.intrinsics[c])
                speeds.update({int(g): speed for g in geoms})
            seg = truth.segmentation[c]
            tracking[c] = tracking_score(seg, set(speeds), speeds, self.spec.oracle.min_speed_px)
            identification[c] = identification_score(seg, set(int(g) for g in self.template_geoms))
            self._prev[c] = (T_cam, poses)
        self.tracking.push(selection.stamp_s, tracking)
        self.identification.push(selection.stamp_s, identification)
        segment = selection.segment
        if isinstance(segment, SegmentSelection):
            self.method_segments.append(segment)
        self._fallback_segment(selection)
        series = {f"oracle/tracking/{c}": v for c, v in tracking.items()}
        series.update({f"oracle/identification/{c}": v for c, v in identification.items()})
        return series

    def _fallback_segment(self, selection: Selection) -> None:
        if self._start_s is None:
            self._start_s = selection.stamp_s
        for c in self.cameras:
            self._sums[c] += float(selection.scores.get(c, 0.0))
        self._ticks += 1
        if self._ticks < self.frames_per_segment:
            return
        means = {c: v / self._ticks for c, v in self._sums.items()}
        others = sorted((c for c in self.cameras if c != selection.main_camera), key=lambda c: -means[c])
        ranking = (selection.main_camera, *others)
        self.fallback_segments.append(SegmentSelection(len(self.fallback_segments), self._start_s, selection.stamp_s,
                                                       ranking, (), means, {}))
        self._sums = {c: 0.0 for c in self.cameras}
        self._ticks, self._start_s = 0, None

    def finish(self, out_dir: Path | None = None) -> dict[str, float]:
        tracking, ident = self.tracking.segments, self.identification.segments
        method_segments = self.method_segments or self.fallback_segments
        n = min(len(method_segments), len(tracking))
        if n == 0:
            raise RuntimeError("no complete segment: the run is shorter than one segment")
        method = method_segments[:n]
        # A segment where no camera sees anything the oracle looks for (nothing of interest moving, or the template
        # object hidden everywhere) has no best view: it is left out of the agreement rather than ranked by ties.
        scored = [i for i in range(n) if max(tracking[i].scores.values()) > 0]
        metrics = {"segments": float(n), "segments_scored": float(len(scored))}
        if scored:
            metrics.update({k: v for k, v in segment_agreement(
                [method[i].tracking_ranking for i in scored], [tracking[i].ranking for i in scored]).items()
                if k != "segments"})
        if all(s.identification_ranking for s in method) and self.template_geoms.size:
            seen = [i for i in range(n) if max(ident[i].scores.values()) > SHOWS_TARGET_MIN_FRACTION]
            metrics["identification_segments_scored"] = float(len(seen))
            if seen:
                agreement = segment_agreement([method[i].identification_ranking for i in seen],
                                              [ident[i].ranking for i in seen])
                metrics.update({f"identification_{k}": v for k, v in agreement.items() if k != "segments"})
            # Paper 001's claim for identification: the selected view shows the target (metrics_select.shows_target)
            metrics.update(shows_target([method[i].identification_ranking[0] for i in range(n)],
                                        [ident[i].scores for i in range(n)]))
        if out_dir is not None:
            self._write_outputs(Path(out_dir), method, [t.ranking for t in tracking[:n]],
                                [t.ranking for t in ident[:n]], [t.scores for t in ident[:n]])
        return {k: float(v) for k, v in metrics.items()}

    def _write_outputs(self, out_dir: Path, method: list[SegmentSelection], oracle_tracking, oracle_ident,
                       oracle_ident_scores) -> None:
        from rigbench.scenarios.families.camera_selection import plots

        buf = io.StringIO()
        writer = csv.writer(buf)
        writer.writerow(["segment", "start_s", "end_s", "method_tracking", "oracle_tracking", "method_identification",
                         "oracle_identification"] + [f"tracking_score/{c}" for c in self.cameras]
                        + [f"identification_score/{c}" for c in self.cameras]
                        + [f"oracle_identification_score/{c}" for c in self.cameras])
        for s, ot, oi, ois in zip(method, oracle_tracking, oracle_ident, oracle_ident_scores):
            writer.writerow([s.index, f"{s.start_stamp_s:.3f}", f"{s.end_stamp_s:.3f}", " ".join(s.tracking_ranking),
                             " ".join(ot), " ".join(s.identification_ranking), " ".join(oi)]
                            + [f"{s.tracking_scores.get(c, 0.0):.3f}" for c in self.cameras]
                            + [f"{s.identification_scores.get(c, 0.0):.3f}" for c in self.cameras]
                            + [f"{ois.get(c, 0.0):.5f}" for c in self.cameras])
        write_bytes(out_dir / "segments.csv", buf.getvalue().encode())
        index = np.array([s.index for s in method])
        plots.plot_segment_scores(index, {c: np.array([s.tracking_scores.get(c, 0.0) for s in method])
                                          for c in self.cameras},
                                  [s.tracking_ranking[0] for s in method], [r[0] for r in oracle_tracking],
                                  out_dir / "tracking_scores.png", "tracking score per segment (paper 001 Fig. 4)")
        if method and method[0].identification_ranking:
            plots.plot_segment_scores(index, {c: np.array([s.identification_scores.get(c, 0.0) for s in method])
                                              for c in self.cameras},
                                      [s.identification_ranking[0] for s in method], [r[0] for r in oracle_ident],
                                      out_dir / "identification_scores.png", "identification score per segment")

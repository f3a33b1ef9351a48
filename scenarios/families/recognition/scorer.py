"""Scoring of recognition runs: what the node said per observation and per track, against what only the simulator
knows (which object each cluster's pixels belong to, and where the camera truly was around it).

Truth per observation: the object instance holding the majority (at least half) of the cluster's pixels in the
rendered segmentation (none: a background cluster), and the true view (metrics.py). A track's object is the instance
most of its observations belong to. Tracking failures follow the paper's three (III-C): objects never tracked, an
object split into several tracks, two objects merged into one track.
"""

from __future__ import annotations

import csv
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rigbench.algorithms.recognition.active import DriverStatus
from rigbench.algorithms.recognition.pipeline import Decision, RecognitionOutput, ViewObservation, decide
from rigbench.algorithms.types import Observation
from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.recognition.host import load_database, recognition_params
from rigbench.scenarios.families.recognition.metrics import GAIN_AT, METHODS
from rigbench.sim.ground_truth import Truth
from rigbench.sim.objects import object_of_body

MAJORITY = 0.5
MERGE_FRACTION = 0.2
SEEN_FRACTION = 0.004  # of the image: an object this visible, within range, should be tracked
SEEN_RANGE_M = 3.0  # the segmentation's cut-off (paper 003, II-B step 2)


@dataclass(frozen=True, slots=True)
class TrueObservation:
    observation: ViewObservation
    instance: str | None
    view: int | None
    offset_rad: float | None = None  # from the true bearing to the nearest database view's, absolute


class RecognitionScorer:
    def __init__(self, ctx: RunContext) -> None:
        spec = ctx.spec
        self.ctx = ctx
        self.rec = spec.recognition
        self.camera = self.rec.camera
        self.database = load_database(ctx)
        self.params = recognition_params(ctx)
        model = ctx.world.model
        self.instances = [o.name for o in spec.objects]
        index = {name: i for i, name in enumerate(self.instances)}
        body_object = np.array([index.get(object_of_body(model.body(b).name) or "", -1) for b in range(model.nbody)])
        self.geom_object = np.append(body_object[model.geom_bodyid], -1)  # index -1 (background) maps to -1
        self.kind = {o.name: o.kind for o in spec.objects}
        self.pose = {o.name: (np.array(o.xy, np.float64), math.radians(o.yaw_deg)) for o in spec.objects}
        robot = ctx.world.names.robot
        self._robot_geoms = np.array([model.body(model.geom_bodyid[g]).name.startswith(robot or "\0")
                                      for g in range(model.ngeom)])
        self.records: list[TrueObservation] = []
        self.track_xy: dict[int, np.ndarray] = {}
        self.seen: set[str] = set()
        self.timing: dict[str, list[float]] = {"segmentation": [], "descriptor_knn": []}
        self.collisions = 0
        # the closed loop (drive: active | forward): the driver's last status and the true path on its orbits
        self._drive: DriverStatus | None = None
        self._orbit_true_m = 0.0
        self._last_base_xy: np.ndarray | None = None
        self._db_index = {kind: i for i, kind in enumerate(self.database.objects)}

    # -- per tick ----------------------------------------------------------------------------------------------------
    def _true_view(self, instance: str, T_world_camera: np.ndarray) -> tuple[int, float]:
        """The database view nearest to the camera's true bearing around the object, and how far off it is."""
        centre, yaw = self.pose[instance]
        d = T_world_camera[:2, 3] - centre
        bearing = math.atan2(d[1], d[0]) - yaw
        view = self.database.nearest_view(bearing)
        return view, abs(math.remainder(bearing - float(self.database.bearings_rad[view]), 2 * math.pi))

    def _touching(self, truth: Truth) -> bool:
        for g1, g2 in truth.contacts.tolist():
            if (self._robot_geoms[g1] and self.geom_object[g2] >= 0) or (self._robot_geoms[g2]
                                                                          and self.geom_object[g1] >= 0):
                return True
        return False

    def _drive_path(self, truth: Truth, output: object) -> None:
        """The true distance the base moves while the driver says it is on an orbit (its status comes with the
        ticks without a frame: the phase of the last one holds at a frame's tick)."""
        if isinstance(output, DriverStatus):
            self._drive = output
        if truth.base_pose is None:
            return
        xy = np.array([truth.base_pose.x_m, truth.base_pose.y_m])
        if self._last_base_xy is not None and self._drive is not None and self._drive.phase == "orbit":
            self._orbit_true_m += float(np.linalg.norm(xy - self._last_base_xy))
        self._last_base_xy = xy

    def observe(self, obs: Observation, truth: Truth, output: RecognitionOutput | None) -> dict[str, float]:
        if self.rec.drive != "script":
            self._drive_path(truth, output)
        if obs.odometry is not None and self._touching(truth):
            self.collisions += 1
        seg = truth.segmentation.get(self.camera)
        if seg is None:
            return {}
        labels = self.geom_object[seg.reshape(-1)]
        T_world_camera = truth.T_world_camera[self.camera]
        counts = np.bincount(labels[labels >= 0], minlength=len(self.instances))
        for i in np.flatnonzero(counts >= SEEN_FRACTION * labels.size):
            name = self.instances[i]
            if np.linalg.norm(self.pose[name][0] - T_world_camera[:2, 3]) <= SEEN_RANGE_M:
                self.seen.add(name)
        if not isinstance(output, RecognitionOutput):
            return {}
        for key in self.timing:
            if key in output.timing_ms:
                self.timing[key].append(output.timing_ms[key])
        self.track_xy.update(output.track_xy_odom)
        series: dict[str, float] = {}
        for ob in output.observations:
            own = labels[ob.cluster.pixels]
            votes = np.bincount(own[own >= 0], minlength=len(self.instances))
            best = int(np.argmax(votes)) if votes.size else -1
            instance = self.instances[best] if best >= 0 and votes[best] >= MAJORITY * own.size else None
            view, offset = self._true_view(instance, T_world_camera) if instance is not None else (None, None)
            self.records.append(TrueObservation(ob, instance, view, offset))
            if instance is not None and self.kind[instance] in self._db_index:
                series[f"recognition/true_state/track_{ob.track_id}"] = float(
                    self._db_index[self.kind[instance]] * self.database.n_view + view)
        return series

    # -- at the end --------------------------------------------------------------------------------------------------
    def _kind_right(self, db_object: int, instance: str | None) -> bool:
        return instance is not None and self.database.objects[db_object] == self.kind[instance]

    def _view_right(self, db_object: int, view: int, record: TrueObservation) -> bool:
        return self._kind_right(db_object, record.instance) and view == record.view

    def _at(self, d: Decision, recs: list[TrueObservation], k: int, dominant: str) -> tuple[float, float]:
        """Fig. 5 at k observations: (object, view) rate of a decision on the first k. mono: the fractions of the k
        single views right; the fused methods: their one object against the track's, and the fraction of views."""
        views = float(np.mean([self._view_right(d.objects[i], d.views[i], recs[i]) for i in range(k)]))
        if d.method == "mono":
            return float(np.mean([self._kind_right(d.objects[i], recs[i].instance) for i in range(k)])), views
        return float(self._kind_right(d.object, dominant)), views

    def finish(self, out_dir: Path | None) -> dict[str, float]:
        by_track: dict[int, list[TrueObservation]] = {}
        for r in self.records:
            by_track.setdefault(r.observation.track_id, []).append(r)
        scored, background, merged = {}, 0, 0
        for track, recs in by_track.items():
            if len(recs) < self.rec.min_track_observations:
                continue
            votes = Counter(r.instance for r in recs)
            dominant = votes.most_common(1)[0][0]
            if dominant is None:
                background += 1
                continue
            if any(name not in (None, dominant) and n >= MERGE_FRACTION * len(recs) for name, n in votes.items()):
                merged += 1
            scored[track] = (dominant, recs)
        tracked = Counter(d for d, _ in scored.values())
        metrics: dict[str, float] = {
            "tracks_scored": float(len(scored)),
            "observations_scored": float(sum(len(r) for _, r in scored.values())),
            "objects_never_tracked": float(len(self.seen - set(tracked))),
            "split_tracks": float(sum(n - 1 for n in tracked.values())),
            "merged_tracks": float(merged),
            "background_tracks": float(background),
            "invalid_database_views": float((~self.database.valid).sum()),
            "collisions": float(self.collisions),
        }
        if self.rec.drive != "script":
            metrics["passes_completed"] = float(self._drive.passes_completed if self._drive is not None else 0)
            metrics["orbit_path_m"] = self._orbit_true_m
            metrics["orbit_reversals"] = float(self._drive.reversals if self._drive is not None else 0)
        for key, values in (("segmentation_ms", self.timing["segmentation"]),
                            ("descriptor_ms", self.timing["descriptor_knn"])):
            if values:
                metrics[key] = float(np.mean(values))
        if not scored:
            return metrics
        online: dict[str, tuple[list[float], list[float]]] = {m: ([], []) for m in METHODS}
        per_track: dict[str, tuple[list[float], list[float]]] = {m: ([], []) for m in METHODS}
        curve: dict[int, dict[str, list[float]]] = {}
        mono_rows: list[tuple[bool, float]] = []  # (single view right, offset from the nearest database bearing)
        rows = []
        for track, (dominant, recs) in sorted(scored.items()):
            obs = [r.observation for r in recs]
            xy = self.track_xy.get(track, obs[-1].centroid_xy_odom)
            mono = decide(obs, xy, self.database, self.params, "mono")
            mono_rows += [(self._kind_right(o, r.instance), r.offset_rad) for r, o in zip(recs, mono.objects)
                          if r.offset_rad is not None]
            row: dict = {"track": track, "object": self.kind[dominant], "observations": len(recs)}
            for k in range(1, len(recs) + 1):
                here = recs[k - 1]
                for m in METHODS:
                    d = mono if m == "mono" else decide(obs[:k], xy, self.database, self.params, m)
                    # online: the answer at the k-th observation, for the object it shows
                    now = d.objects[k - 1] if m == "mono" else d.object
                    online[m][0].append(float(self._kind_right(now, here.instance)))
                    online[m][1].append(float(self._view_right(d.objects[k - 1], d.views[k - 1], here)))
                    o_k, v_k = self._at(d, recs, k, dominant)
                    cell = curve.setdefault(k, {})
                    cell.setdefault(f"{m}_object", []).append(o_k)
                    cell.setdefault(f"{m}_view", []).append(v_k)
                    if k == len(recs):
                        per_track[m][0].append(o_k)
                        per_track[m][1].append(v_k)
                        row[f"{m}_object"] = self.database.objects[d.object]
                        row[f"{m}_object_rate"] = round(o_k, 4)
                        row[f"{m}_view_rate"] = round(v_k, 4)
            rows.append(row)
        for m in METHODS:
            metrics[f"object_accuracy_{m}"] = float(np.mean(online[m][0]))
            metrics[f"view_accuracy_{m}"] = float(np.mean(online[m][1]))
            metrics[f"object_accuracy_{m}_track"] = float(np.mean(per_track[m][0]))
            metrics[f"view_accuracy_{m}_track"] = float(np.mean(per_track[m][1]))
        # Single views by how far the camera was from a database bearing: the sparse database's share of the errors.
        spacing = 2 * math.pi / self.database.n_view
        near = [ok for ok, off in mono_rows if off <= spacing / 6]
        between = [ok for ok, off in mono_rows if off >= spacing / 3]
        if near:
            metrics["object_accuracy_mono_near_view"] = float(np.mean(near))
        if between:
            metrics["object_accuracy_mono_between_views"] = float(np.mean(between))
        far = [cell for k, cell in curve.items() if k >= GAIN_AT]
        if far:
            def pooled(key: str) -> float:
                return float(np.mean([v for cell in far for v in cell[key]]))

            metrics["gain_object_at_25"] = pooled("multi_odom_object") - pooled("mono_object")
            metrics["gain_view_at_25"] = pooled("multi_odom_view") - pooled("mono_view")
            metrics["gain_odom_at_25"] = pooled("multi_odom_object") - pooled("multi_object")
        if out_dir is not None:
            self._write(out_dir, curve, rows)
        return metrics

    def _write(self, out_dir: Path, curve: dict[int, dict[str, list[float]]], rows: list[dict]) -> None:
        out_dir.mkdir(parents=True, exist_ok=True)
        keys = [f"{m}_{w}" for m in METHODS for w in ("object", "view")]
        table = [{"observations": k, "tracks": len(cell["mono_object"]),
                  **{key: round(float(np.mean(cell[key])), 4) for key in keys}}
                 for k, cell in sorted(curve.items()) if k <= self.rec.curve_max_observations]
        write_bytes(out_dir / "recognition_curve.csv", _csv(table).encode())
        if self.rec.write_tracks and rows:
            write_bytes(out_dir / "tracks.csv", _csv(rows).encode())
        from rigbench.scenarios.families.recognition.plots import plot_curve

        plot_curve(table, out_dir / "recognition_curve.png")


def _csv(rows: list[dict]) -> str:
    import io

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]) if rows else ["observations"], lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()

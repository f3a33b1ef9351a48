"""Scoring of surveillance runs (paper 002) against what only the simulator knows: the people's boxes, positions and
scripted activities.

Per frame of the tracked camera: the truth persons in view (their visible box, ground point and activity label) and
each tracker's tracks. At the end: CLEAR-MOT, identity and HOTA scores in the image and on the ground
(track_metrics.py), the ground error, per-class activity scores, and the alerts against the scripted episodes;
for the paper's tracker and the nearest-neighbour baseline alike. Writes the tracks and the truth as MOT Challenge
files (`gt.txt`, `tracks.txt`, `tracks_baseline.txt`).

Decisions:
- A person is in the truth of a frame when at least `MIN_VISIBLE` of them shows (the visible fraction of
  sim/ground_truth.py, the image border counting as an occluder): a quarter of a person is what a blob tracker can
  be asked to find. Hypotheses on a person less visible than that are neither hits nor false positives: they are
  dropped before scoring when their box overlaps such a person's full box by IoU 0.5 (TrackEval's preprocessing of
  MOT17's distractors does the same).
- The truth label is the most urgent (Table 1) of the script's label and `in_area_of_interest` when the person's
  ground point is inside the scenario's polygon (the operator's area, the same one the tracker is given).
- The dual camera (scorer `dual_camera`, Table 3): the followed person is the truth person the controller's target
  track matches in the wide camera's image at that frame. The centring error is their visible box's centre from
  the PTZ image's centre, on the frames where at least half of them shows (Table 3's frames were zoomed to the
  whole person); "in view" is at least `MIN_VISIBLE`; a hand-over's latency runs from the change of person to the
  first frame with them within a tenth of the image of its centre (the first acquisition counts).
- Episodes for the alerts: the runs of frames over which a person's truth label is one activity of at least the
  alert level; an alert counts for the first episode of its class and person it falls in (or after the start of,
  until the next), else it is a false alert.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.path import Path as Polygon

from rigbench.algorithms.types import Activity, Observation, most_urgent
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.surveillance.host import SurveillanceOutput, camera_homography
from rigbench.scenarios.families.surveillance.metrics import BASELINE
from rigbench.scenarios.families.surveillance.track_metrics import (BoxFrame, Episode, PointFrame, activity_scores,
                                                                    alert_latencies_s, attribute_alerts, box_iou,
                                                                    clear_mot_ground, clear_mot_image, hota_ground,
                                                                    hota_image, image_matches, mot_rows, write_mot)
from rigbench.sim.ground_truth import Truth

MIN_VISIBLE = 0.25


class _Hypotheses:
    """One tracker's frames as the metrics read them, and its alerts."""

    def __init__(self) -> None:
        self.boxes: list[BoxFrame] = []
        self.points: list[PointFrame] = []
        self.alerts: list = []


class SurveillanceScorer:
    def __init__(self, ctx: RunContext) -> None:
        self.ctx = ctx
        section = ctx.spec.surveillance
        self.camera = section.cameras[0]
        self.alert_level = Activity.parse(section.alert_from)
        self.area = Polygon(np.asarray(section.area_of_interest_xy_m)) if section.area_of_interest_xy_m else None
        self.names: list[str] = [p.name for p in ctx.spec.people.persons]
        self.stamps_s: list[float] = []
        self.truth_boxes: list[BoxFrame] = []
        self.truth_points: list[PointFrame] = []
        self.hyp = {"": _Hypotheses(), BASELINE: _Hypotheses()}
        self.rmse_px = camera_homography(ctx, self.camera).rmse_px  # the host's calibration (cached)
        self.ptz = section.ptz.camera if section.ptz is not None else None
        if self.ptz is not None:
            intr = ctx.calibration[self.ptz].intrinsics
            self.ptz_size = (intr.width_px, intr.height_px)
        # per frame: the followed track, and each person's box and visible fraction in the PTZ image
        self.ptz_frames: list[tuple[int | None, dict[int, tuple[tuple[int, int, int, int] | None, float]]]] = []

    def _label(self, person) -> Activity:
        labels = [person.activity]
        if self.area is not None and self.area.contains_point(person.xy_m):
            labels.append(Activity.IN_AREA_OF_INTEREST)
        return most_urgent(labels)

    def observe(self, obs: Observation, truth: Truth, output: object) -> dict[str, float]:
        if not isinstance(output, SurveillanceOutput):
            return {}
        ids, boxes, labels, xy, hidden = [], [], [], [], []
        for name, person in truth.people.items():
            view = person.views.get(self.camera)
            if view is None or view.bbox_xywh_px is None:
                continue
            if view.visible_fraction >= MIN_VISIBLE:
                ids.append(self.names.index(name))
                boxes.append(view.bbox_xywh_px)
                labels.append(self._label(person))
                xy.append(person.xy_m)
            elif view.full_bbox_xywh_px is not None:
                hidden.append(view.full_bbox_xywh_px)
        self.stamps_s.append(output.tracker.stamp_s)
        if self.ptz is not None:
            seen = {}
            for name, person in truth.people.items():
                view = person.views.get(self.ptz)
                if view is not None:
                    seen[self.names.index(name)] = (view.bbox_xywh_px, view.visible_fraction)
            self.ptz_frames.append((output.ptz_target, seen))
        self.truth_boxes.append(BoxFrame(np.array(ids, np.int64), np.array(boxes, np.float64).reshape(-1, 4),
                                         tuple(labels)))
        self.truth_points.append(PointFrame(np.array(ids, np.int64), np.array(xy, np.float64).reshape(-1, 2)))
        for suffix, out in (("", output.tracker), (BASELINE, output.baseline)):
            tracks = [t for t in out.tracks
                      if not hidden or box_iou([t.box_xywh_px], hidden).max() < 0.5]
            h = self.hyp[suffix]
            h.boxes.append(BoxFrame(np.array([t.track_id for t in tracks], np.int64),
                                    np.array([t.box_xywh_px for t in tracks], np.float64).reshape(-1, 4),
                                    tuple(t.activity for t in tracks)))
            h.points.append(PointFrame(np.array([t.track_id for t in tracks], np.int64),
                                       np.array([t.xy_ground_m for t in tracks], np.float64).reshape(-1, 2)))
            h.alerts.extend(out.alerts)
        return {"people_in_view": float(len(ids)), "tracks": float(len(output.tracker.tracks))}

    def _episodes(self) -> list[Episode]:
        """Runs of one alerting activity per person, from the per-frame truth labels."""
        episodes = []
        open_: dict[int, tuple[Activity, float]] = {}
        for stamp, frame in zip(self.stamps_s, self.truth_boxes):
            now = dict(zip(frame.ids.tolist(), frame.activities or ()))
            for pid in set(open_) | set(now):
                current = now.get(pid)
                current = current if current is not None and current.priority >= self.alert_level.priority else None
                if pid in open_ and open_[pid][0] != current:
                    episodes.append(Episode(pid, open_[pid][0], open_.pop(pid)[1], stamp))
                if current is not None and pid not in open_:
                    open_[pid] = (current, stamp)
        end = self.stamps_s[-1] if self.stamps_s else 0.0
        episodes += [Episode(pid, a, start, end) for pid, (a, start) in open_.items()]
        return episodes

    def _scores(self, h: _Hypotheses, suffix: str, episodes: list[Episode]) -> dict[str, float]:
        image = clear_mot_image(self.truth_boxes, h.boxes)
        ground = clear_mot_ground(self.truth_points, h.points)
        hi, hg = hota_image(self.truth_boxes, h.boxes), hota_ground(self.truth_points, h.points)
        matches = image_matches(self.truth_boxes, h.boxes)
        errors = []
        for t, p, match in zip(self.truth_points, h.points, matches):
            where_t = dict(zip(t.ids.tolist(), t.xy_m))
            where_h = dict(zip(p.ids.tolist(), p.xy_m))
            errors += [float(np.linalg.norm(where_h[hid] - where_t[tid])) for hid, tid in match.items()]
        m = {"mota": image.mota, "idf1": image.idf1, "hota": hi.hota, "deta": hi.det_a, "assa": hi.ass_a,
             "mean_iou": 1.0 - image.motp, "id_switches": float(image.num_switches),
             "fragmentations": float(image.num_fragmentations),
             "mostly_tracked": image.mostly_tracked / image.num_unique_objects if image.num_unique_objects else math.nan,
             "mota_ground": ground.mota, "idf1_ground": ground.idf1, "hota_ground": hg.hota,
             "ground_error_cm": 100.0 * float(np.mean(errors)) if errors else math.nan}
        shown = {a for f in self.truth_boxes for a in (f.activities or ())}
        classes = activity_scores(self.truth_boxes, h.boxes)
        f1 = [c.f1 for c in classes if c.activity in shown and math.isfinite(c.f1)]
        m["activity_f1_macro"] = float(np.mean(f1)) if f1 else math.nan
        alerts = attribute_alerts(h.alerts, self.stamps_s, matches)
        latencies = alert_latencies_s(episodes, alerts)
        m["alerts_missed"] = float(sum(1 for x in latencies if not math.isfinite(x)))
        m["false_alerts"] = float(sum(1 for a in alerts if not any(
            e.person_id == a.person_id and e.activity == a.activity and a.stamp_s >= e.start_s for e in episodes)))
        out = {f"{k}{suffix}": v for k, v in m.items()}
        if not suffix:
            for c in classes:
                out[f"activity_precision_{c.activity.value}"] = c.precision
                out[f"activity_recall_{c.activity.value}"] = c.recall
                out[f"activity_f1_{c.activity.value}"] = c.f1
            for a in Activity:
                found = [x for e, x in zip(episodes, latencies) if e.activity == a and math.isfinite(x)]
                out[f"alert_latency_s_{a.value}"] = float(np.mean(found)) if found else math.nan
        return out

    def _ptz_scores(self) -> dict[str, float]:
        """Table 3 on the PTZ images: the followed person (the target track's person in the wide camera's matching
        at that frame) against the image centre; time in view; the zoom; changes of target and their latency."""
        W, H = self.ptz_size
        matches = image_matches(self.truth_boxes, self.hyp[""].boxes)
        errors, heights, designated, in_view = [], [], 0, 0
        changes, latencies = 0, []
        current, changed_at = None, None
        for stamp, (target, seen), match in zip(self.stamps_s, self.ptz_frames, matches):
            person = match.get(target) if target is not None else None
            if person is None:
                continue
            if person != current:
                changes, current, changed_at = changes + 1, person, stamp
            designated += 1
            box, fraction = seen.get(person, (None, 0.0))
            if box is None or fraction < MIN_VISIBLE:
                continue
            in_view += 1
            ex, ey = box[0] + 0.5 * box[2] - 0.5 * W, box[1] + 0.5 * box[3] - 0.5 * H
            if changed_at is not None and abs(ex) <= 0.1 * W and abs(ey) <= 0.1 * H:
                latencies.append(stamp - changed_at)
                changed_at = None
            if fraction >= 0.5:
                errors.append((abs(ex), abs(ey)))
                heights.append(box[3] / H)
        e = np.array(errors).reshape(-1, 2)
        out = {"centring_frames": float(len(e)), "target_changes": float(changes),
               "time_on_target": in_view / designated if designated else math.nan,
               "handover_latency_s": float(np.mean(latencies)) if latencies else math.nan}
        if len(e):
            out.update({"centring_error_x_px_mean": float(e[:, 0].mean()), "centring_error_y_px_mean": float(e[:, 1].mean()),
                        "centring_error_x_px_std": float(e[:, 0].std()), "centring_error_y_px_std": float(e[:, 1].std()),
                        "target_height_fraction": float(np.mean(heights))})
        return out

    def finish(self, out_dir: Path | None = None) -> dict[str, float]:
        if not self.stamps_s:
            raise RuntimeError(f"camera {self.camera!r} delivered no frame to track")
        episodes = self._episodes()
        metrics: dict[str, float] = {"truth_frames": float(len(self.stamps_s)),
                                     "people": float(len({i for f in self.truth_boxes for i in f.ids.tolist()})),
                                     "alerting_episodes": float(len(episodes)), "homography_rmse_px": self.rmse_px}
        for suffix, h in self.hyp.items():
            metrics.update(self._scores(h, suffix, episodes))
        if self.ptz is not None:
            metrics.update(self._ptz_scores())
        if out_dir is not None:
            write_mot(out_dir / "gt.txt", mot_rows(self.truth_boxes))
            for suffix, h in self.hyp.items():
                write_mot(out_dir / f"tracks{suffix}.txt", mot_rows(h.boxes))
        # A ratio of nothing (an activity the run never shows, a latency without an alert) is left out: a criterion
        # that asks for it fails as missing.
        return {k: v for k, v in metrics.items() if math.isfinite(v)}

"""Scoring of camera placement runs (paper 002 sections 4.3 and 5.4, Fig. 19 - 20, 26 - 29, Table 2) against what
only the simulator knows: where the people walked, where the cameras really are, and what their frames show.

Per round of `surveillance.placement`:
- the true paths: one total-least-squares line per person through their true positions in the observe window
  (algorithms/placement/paths.py's fit), against which the host's paths (from its tracks) are matched: the angle
  and the offset of each estimated path from its nearest true line, and the share of true lines recovered;
- eq. 6's V on the true lines, normalised by their number (1: every line seen at its best), for the cameras' true
  poses in the observe window (the initial views), for the host's planned poses, for the true poses in the verify
  window (where the cameras got to), and for an installer's baseline: as many cameras at the region's corners
  farthest apart, each looking at the middle of the estimated paths (what one would do without the method);
- arrival: each mount's true pose in the verify window, once it has stood still for SETTLED_S, against its
  planned pose; only frames from then on are the placed views;
- on the rendered frames, per person and the camera placed for their line (the planned camera that best observes
  the estimated path nearest it, by the host's own objective): the pixels on
  target (the horizontal extent of the person's box centre in that camera over the window, frames where at least
  MIN_VISIBLE of them shows), and the eye chart's characters recognised (eye_chart_reader.py: the best frame of the
  window, as Fig. 29 crops the best view), at the initial views (observe window) and at the placed ones (verify).
Writes `placement.json`: each round's estimated and true paths, planned and reached poses, and the counts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rigbench.algorithms.placement import PathError, PathSegment, fit_path, observability_2d, observability_3d, \
    paths_array, total_objective
from rigbench.algorithms.types import CameraIntrinsics, Observation
from rigbench.scenarios.atomic import write_json
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.surveillance.eye_chart_reader import read_chart
from rigbench.scenarios.families.surveillance.placement_host import PlacementOutput, RoundPlan
from rigbench.sim.conventions import intrinsics_from_fovy
from rigbench.sim.ground_truth import Truth
from rigbench.sim.people.eye_chart import layout
from rigbench.sim.people.figure import chart_geom

MIN_VISIBLE = 0.25  # as the tracking scorer's (scorer.py)
# A placed camera is scored once its mount has stood still this long (its true pose within 1 cm and 0.5 deg): a
# cart still turning onto its heading when the verify window opens is not yet the placement (ours).
SETTLED_S = 1.0
SETTLED_M = 0.01
SETTLED_RAD = math.radians(0.5)
# A true line counts as recovered by an estimated path within 10 deg (cos 10 deg = 0.985 of eq. 3's cosines) and
# 0.5 m of it (a pedestrian's width and the tracker's ground noise; ours).
RECOVERED_DEG = 10.0
RECOVERED_M = 0.5


@dataclass(slots=True)
class _View:
    """One (phase, person, camera): the best chart count and the extent of the box centre."""

    chart: int = 0
    u_min: float = math.inf
    u_max: float = -math.inf

    @property
    def span_px(self) -> float:
        return max(0.0, self.u_max - self.u_min)


@dataclass(slots=True)
class _Round:
    truth_xy: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    stamps: dict[str, list[float]] = field(default_factory=dict)
    poses: dict[str, dict[str, np.ndarray]] = field(default_factory=lambda: {"initial": {}, "final": {}})
    moved_s: dict[str, float] = field(default_factory=dict)  # when each camera last moved, in the verify window
    still: dict[str, np.ndarray] = field(default_factory=dict)  # its pose since then
    views: dict[tuple[str, str, str], _View] = field(default_factory=dict)
    plan: RoundPlan | None = None


def camera_params(T_world_camera: np.ndarray, focal_px: float) -> np.ndarray:
    """(x, y, z, yaw, tilt, focal) of a camera from its OpenCV pose: the optical axis is the frame's z."""
    forward = T_world_camera[:3, 2]
    return np.array([*T_world_camera[:3, 3], math.atan2(forward[1], forward[0]),
                     math.asin(float(np.clip(forward[2], -1.0, 1.0))), focal_px])


class PlacementScorer:
    def __init__(self, ctx: RunContext) -> None:
        section = ctx.spec.surveillance
        self.placement = section.placement
        self.cameras = self.placement.cameras
        self.lens = {c: ctx.calibration[c].intrinsics for c in self.cameras}
        self.rounds = [_Round() for _ in self.placement.rounds]
        model = ctx.world.model
        self._data = ctx.world.data
        self._model = model
        self._camera_ids = {c: ctx.world.camera_id(c) for c in self.cameras}
        self.charts = {p.name: [model.geom(chart_geom(p.name, side)).id for side in ("left", "right")]
                       for p in ctx.spec.people.persons if p.eye_chart}
        self._region_within: np.ndarray | None = None  # the overhead camera's view the host clipped the region to

    def _phase(self, t: float) -> tuple[int, str] | None:
        for i, r in enumerate(self.placement.rounds):
            if r.observe_s[0] <= t < r.observe_s[1]:
                return i, "initial"
            if r.verify_s[0] <= t < r.verify_s[1]:
                return i, "final"
        return None

    def _intrinsics(self, camera: str) -> CameraIntrinsics:
        """The camera's lens as it is now (a tripod's zoom changes it)."""
        lens = self.lens[camera]
        return intrinsics_from_fovy(float(self._model.cam_fovy[self._camera_ids[camera]]), width_px=lens.width_px,
                                    height_px=lens.height_px)

    def observe(self, obs: Observation, truth: Truth, output: object) -> dict[str, float]:
        if isinstance(output, PlacementOutput) and self._region_within is None and output.view_xy_m is not None:
            self._region_within = output.view_xy_m
        if isinstance(output, PlacementOutput) and output.plan is not None:
            r = self.rounds[output.plan.round_index]
            if r.plan is None:
                r.plan = output.plan
        where = self._phase(truth.stamp_s)
        if where is None:
            return {}
        index, phase = where
        r = self.rounds[index]
        if phase == "initial":
            for name, person in truth.people.items():
                r.truth_xy.setdefault(name, []).append(tuple(person.xy_m))
                r.stamps.setdefault(name, []).append(truth.stamp_s)
        for camera in self.cameras:
            T = truth.T_world_camera.get(camera)
            frame = obs.frames.get(camera)
            if T is None or frame is None:
                continue
            intr = self._intrinsics(camera)
            pose = camera_params(T, intr.fx_px)
            if phase == "final":
                last = r.still.get(camera)
                if last is None or np.hypot(*(pose[:3] - last[:3])[:2]) > SETTLED_M or \
                        abs(pose[2] - last[2]) > SETTLED_M or \
                        abs(math.remainder(pose[3] - last[3], 2 * math.pi)) > SETTLED_RAD or \
                        abs(pose[4] - last[4]) > SETTLED_RAD:
                    r.still[camera], r.moved_s[camera] = pose, truth.stamp_s
                if truth.stamp_s - r.moved_s[camera] < SETTLED_S:
                    continue
            r.poses[phase][camera] = pose
            for name, person in truth.people.items():
                view = r.views.setdefault((phase, name, camera), _View())
                seen = person.views.get(camera)
                if seen is not None and seen.bbox_xywh_px is not None and seen.visible_fraction >= MIN_VISIBLE:
                    x, _, w, _ = seen.bbox_xywh_px
                    view.u_min, view.u_max = min(view.u_min, x + w / 2), max(view.u_max, x + w / 2)
                    for geom in self.charts.get(name, ()):
                        count = read_chart(frame.image, intr, T, self._data.geom_xpos[geom],
                                           self._data.geom_xmat[geom])
                        view.chart = max(view.chart, count)
        return {}

    # -- the end ---------------------------------------------------------------------------------------------------
    def _g(self, params: np.ndarray, s: np.ndarray) -> np.ndarray:
        """G (n, M) of cameras (n, 6) on paths s (M, 4) in the placement's form."""
        width = float(self.lens[self.cameras[0]].width_px)
        if self.placement.form == "2d":
            return observability_2d(params[:, 0], params[:, 1], params[:, 3], s, focal_px=float(params[0, 5]),
                                    width_px=width)
        return observability_3d(params[:, 0], params[:, 1], params[:, 2], params[:, 3], params[:, 4],
                                params[:, 5], s, width_px=width, path_height_m=self.placement.path_height_m,
                                delta_rad=math.radians(self.placement.delta_deg))

    def _baseline(self, plan: RoundPlan) -> np.ndarray:
        """The installer's cameras: at the region's corners farthest apart, looking at the estimated paths' middle."""
        corners = np.vstack(self.placement.region_xy_m).astype(np.float64)
        target = paths_array(plan.paths)[:, 1:3].mean(axis=0)
        chosen = [int(np.argmax(np.linalg.norm(corners - target, axis=1)))]
        while len(chosen) < len(self.cameras):
            d = np.min(np.linalg.norm(corners[:, None] - corners[chosen][None], axis=-1), axis=1)
            chosen.append(int(np.argmax(d)))
        out = []
        for i, k in enumerate(chosen):
            x, y = corners[k]
            pose = plan.poses[i]
            height = pose.z_m
            tilt = math.atan2(self.placement.path_height_m - height, math.dist((x, y), target)) \
                if self.placement.form == "3d" else 0.0
            out.append([x, y, height, math.atan2(target[1] - y, target[0] - x), tilt, pose.focal_px])
        return np.array(out)

    def _true_lines(self, r: _Round) -> dict[str, PathSegment]:
        lines = {}
        for name, xy in r.truth_xy.items():
            try:
                lines[name] = fit_path(np.array(xy), np.array(r.stamps[name]))
            except PathError:
                continue
        return lines

    def finish(self, out_dir: Path | None = None) -> dict[str, float]:
        rows, record = [], []
        for index, r in enumerate(self.rounds):
            rows.append(self._round_metrics(index, r, record))
        m: dict[str, float] = {"rounds": float(len(rows)), "rounds_failed": float(sum(x["failed"] for x in rows)),
                               "chart_characters": float(len(layout()))}
        ok = [x for x in rows if not x["failed"]]

        def agg(key: str, fn) -> float:
            values = [v for x in ok for v in np.atleast_1d(x[key])]
            return float(fn(values)) if values else math.nan

        for key in ("objective_initial", "objective_planned", "objective_final", "objective_baseline",
                    "objective_estimated", "chart_readable_initial", "chart_readable_final",
                    "pixels_on_target_initial", "pixels_on_target_final"):
            m[key] = agg(key, np.mean)
        m["objective_shortfall_max"] = agg("objective_shortfall", np.max)
        m["chart_gain_min"] = agg("chart_gain", np.min)
        m["pixels_on_target_ratio_min"] = agg("pixels_ratio", np.min)
        m["path_recovery_min"] = agg("path_recovery", np.min)
        m["path_angle_error_deg_max"] = agg("path_angle_error_deg", np.max)
        m["path_offset_m_max"] = agg("path_offset_m", np.max)
        m["paths_estimated"] = agg("paths", np.mean)
        m["paths_spurious_max"] = agg("paths_spurious", np.max)
        m["arrival_error_m_max"] = agg("arrival_m", np.max)
        m["arrival_heading_error_deg_max"] = agg("arrival_deg", np.max)
        m["placement_ms_max"] = agg("elapsed_ms", np.max)
        if out_dir is not None:
            write_json(Path(out_dir) / "placement.json", {"rounds": record})
            self._plot(Path(out_dir) / "placement_objective.png", [x.get("plot", {}) for x in rows])
        return m

    def _plot(self, path: Path, rounds: list[dict]) -> None:
        from rigbench.scenarios.families.surveillance.placement_host import placement_search
        from rigbench.scenarios.families.surveillance.placement_plots import plot_rounds
        from rigbench.scenarios.families.surveillance.task import feasible_region

        lens = self.lens[self.cameras[0]]
        region = feasible_region(self.placement)
        if self._region_within is not None:
            region = region.within(self._region_within)
        plot_rounds(path, rounds, region, lens, placement_search(self.placement, lens),
                    lambda params, paths: self._g(np.asarray(params, np.float64).reshape(-1, 6), paths_array(paths)))

    def _round_metrics(self, index: int, r: _Round, record: list) -> dict:
        plan = r.plan
        lines = self._true_lines(r)
        entry = {"round": index, "true_paths": {n: _path_dict(p) for n, p in lines.items()}}
        record.append(entry)
        if plan is None or plan.error or not lines or len(r.poses["initial"]) < len(self.cameras) or \
                len(r.poses["final"]) < len(self.cameras):
            entry["error"] = plan.error if plan is not None and plan.error else "no placement or no frames"
            return {"failed": True}
        names = list(lines)
        s = paths_array([lines[n] for n in names])
        initial = np.array([r.poses["initial"][c] for c in self.cameras])
        final = np.array([r.poses["final"][c] for c in self.cameras])
        planned = np.array([[p.x_m, p.y_m, p.z_m, p.yaw_rad, p.tilt_rad, p.focal_px] for p in plan.poses])
        baseline = self._baseline(plan)

        def v(params: np.ndarray) -> float:
            return total_objective(self._g(params, s)) / len(names)

        out: dict = {"failed": False, "objective_initial": v(initial), "objective_planned": v(planned),
                     "objective_final": v(final), "objective_baseline": v(baseline),
                     "objective_estimated": plan.objective / max(1, len(plan.paths)), "paths": len(plan.paths),
                     "elapsed_ms": plan.elapsed_ms}
        # A difference, not a ratio: eq. 3's optimum lies on its cliff at d = d0, so the plan scored on the true
        # lines can be 0 (a few centimetres inside d0) where the reached pose scores near 1, or the other way.
        out["objective_shortfall"] = out["objective_planned"] - out["objective_final"]
        # Estimated paths against the true lines.
        angles, offsets, recovered, spurious = [], [], set(), 0
        for p in plan.paths:
            best = None
            for n, line in lines.items():
                angle, offset = _angle_offset(p, line)
                if best is None or _match_cost(p, line) < best[0]:
                    best = (_match_cost(p, line), n, angle, offset)
            angles.append(best[2])
            offsets.append(best[3])
            if best[2] <= RECOVERED_DEG and best[3] <= RECOVERED_M:
                recovered.add(best[1])
            else:
                spurious += 1
        out["path_angle_error_deg"], out["path_offset_m"] = max(angles), max(offsets)
        out["path_recovery"] = len(recovered) / len(names)
        out["paths_spurious"] = spurious
        # Arrival: where the placed cameras stood (carts: the camera is above the cart's centre; tripods: placed
        # exactly unless the lens clipped the zoom).
        arrival = final
        out["arrival_m"] = [float(np.hypot(*(arrival[i, :2] - planned[i, :2]))) for i in range(len(planned))]
        out["arrival_deg"] = [math.degrees(abs(math.remainder(arrival[i, 3] - planned[i, 3], 2 * math.pi)))
                              for i in range(len(planned))]
        # Per person: the camera placed for their line (Table 2's "view of path j"): the one whose planned pose
        # observes best the estimated path nearest their true line, by the host's own objective. Not G on the true
        # line: eq. 3's optimum sits on its cliff at d = d0, where the true line's G can be 0 for the very camera
        # placed for it (the estimated path a few per cent shorter).
        g_planned = self._g(planned, paths_array(plan.paths))
        charts, gains, pixels_i, pixels_f, ratios, per_person = [], [], [], [], [], {}
        for j, n in enumerate(names):
            nearest = min(range(len(plan.paths)), key=lambda k: _match_cost(plan.paths[k], lines[n]))
            camera = self.cameras[int(np.argmax(g_planned[:, nearest]))]
            before = r.views.get(("initial", n, camera), _View())
            after = r.views.get(("final", n, camera), _View())
            per_person[n] = {"camera": camera, "chart_initial": before.chart, "chart_final": after.chart,
                             "pixels_initial": before.span_px, "pixels_final": after.span_px}
            pixels_i.append(before.span_px)
            pixels_f.append(after.span_px)
            ratios.append(after.span_px / max(before.span_px, 1.0))
            if n in self.charts:
                charts.append((before.chart, after.chart))
                gains.append(after.chart - before.chart)
        out["plot"] = {"round": index, "estimated": plan.paths, "true": list(lines.values()), "planned": planned,
                       "initial": initial, "reached": final, "baseline": baseline}
        out["pixels_on_target_initial"], out["pixels_on_target_final"] = pixels_i, pixels_f
        out["pixels_ratio"] = ratios
        if charts:
            out["chart_readable_initial"] = [c[0] for c in charts]
            out["chart_readable_final"] = [c[1] for c in charts]
            out["chart_gain"] = gains
        else:
            out["chart_readable_initial"] = out["chart_readable_final"] = out["chart_gain"] = []
        entry.update(estimated_paths=[_path_dict(p) for p in plan.paths],
                     planned=planned.tolist(), reached=arrival.tolist(), initial=initial.tolist(),
                     baseline=baseline.tolist(), people=per_person,
                     objective={k: out[k] for k in ("objective_initial", "objective_planned", "objective_final",
                                                    "objective_baseline")})
        return out


def _angle_offset(p: PathSegment, line: PathSegment) -> tuple[float, float]:
    """Degrees between the directions (either way), and metres from the estimated middle to the true line."""
    angle = math.degrees(abs(math.remainder(p.phi_rad - line.phi_rad, math.pi)))
    (dx, dy), (ex, ey) = line.direction_xy, (p.x_m - line.x_m, p.y_m - line.y_m)
    return angle, abs(dx * ey - dy * ex)


def _match_cost(p: PathSegment, line: PathSegment) -> float:
    angle, offset = _angle_offset(p, line)
    return angle / RECOVERED_DEG + offset / RECOVERED_M


def _path_dict(p: PathSegment) -> dict:
    return {"phi_rad": p.phi_rad, "x_m": p.x_m, "y_m": p.y_m, "length_m": p.length_m}

"""The surveillance views of a Rerun recording (paper 002): the tracker's boxes with their ids and activities over
the tracked camera's image, the tracks on the ground map (the world view) labelled with their activities, and with a
dual camera the PTZ view beside the wide one with the followed track marked; with camera placement the paths, the
planned and estimated poses of the mounts on the ground map and each round's objective as an image (Figs. 21, 27).
Imported only when a recording is asked for.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from rigbench.algorithms.types import Activity
from rigbench.scenarios.context import RunContext

# Table 1's levels from calm to urgent: green, blue, yellow, orange, purple, red.
ACTIVITY_COLOURS = {Activity.WALKING: (60, 200, 80), Activity.STOPPED: (60, 140, 230),
                    Activity.RUNNING: (240, 210, 40), Activity.LOITERING: (245, 140, 30),
                    Activity.IN_AREA_OF_INTEREST: (180, 70, 220), Activity.FALLEN: (230, 40, 40)}
TRAIL_S = 10.0  # the ground map shows each track's last 10 s


class SurveillanceViews:
    def __init__(self, ctx: RunContext) -> None:
        section = ctx.spec.surveillance
        self.camera = section.cameras[0]
        self.ptz = section.ptz.camera if section.ptz is not None else None
        self.area = np.asarray(section.area_of_interest_xy_m, np.float64).reshape(-1, 2)
        self._trails: dict[int, list[tuple[float, np.ndarray]]] = {}
        self._static_logged = False
        self.placement = section.placement
        self._ctx = ctx
        self._plans_logged: set[int] = set()

    def views(self) -> list[Any]:
        views = [rrb.Spatial2DView(name=f"tracks ({self.camera})", origin=f"/world/cameras/{self.camera}")]
        if self.placement is not None:
            views += [rrb.Spatial2DView(name=f"placed ({c})", origin=f"/world/cameras/{c}")
                      for c in self.placement.cameras]
            views.append(rrb.Spatial2DView(name="placement objective", origin="/placement/objective"))
        if self.ptz is not None:
            views.append(rrb.Spatial2DView(name=f"PTZ ({self.ptz})", origin=f"/world/cameras/{self.ptz}"))
        return [rrb.Horizontal(*views)]

    def log(self, rec: rr.RecordingStream, output: Any) -> None:
        tracker = getattr(output, "tracker", None)
        if tracker is None:
            return
        if not self._static_logged and len(self.area):
            ring = np.vstack([self.area, self.area[:1]])
            rec.log("/world/surveillance/area_of_interest", rr.LineStrips3D([np.c_[ring, np.full(len(ring), 0.02)]],
                    colors=[ACTIVITY_COLOURS[Activity.IN_AREA_OF_INTEREST]], radii=0.03), static=True)
            self._static_logged = True
        tracks = tracker.tracks
        colours = [ACTIVITY_COLOURS[t.activity] for t in tracks]
        labels = [f"{t.track_id} {t.activity.value}" for t in tracks]
        rec.log(f"/world/cameras/{self.camera}/image/tracks", rr.Boxes2D(
            array=np.array([t.box_xywh_px for t in tracks], np.float64).reshape(-1, 4),
            array_format=rr.Box2DFormat.XYWH, labels=labels, colors=colours))
        stamp = tracker.stamp_s
        for t in tracks:
            trail = self._trails.setdefault(t.track_id, [])
            trail.append((stamp, np.array([*t.xy_ground_m, 0.05])))
            while trail and stamp - trail[0][0] > TRAIL_S:
                trail.pop(0)
        live = {t.track_id for t in tracks}
        strips = [np.array([p for _, p in self._trails[i]]) for i in sorted(live) if len(self._trails[i]) > 1]
        rec.log("/world/surveillance/trails", rr.LineStrips3D(strips, radii=0.03))
        rec.log("/world/surveillance/tracks", rr.Points3D(
            np.array([[*t.xy_ground_m, 0.1] for t in tracks]).reshape(-1, 3), colors=colours, labels=labels,
            radii=0.15))
        if self.placement is not None:
            self._log_placement(rec, output)
        if self.ptz is not None:
            target = getattr(output, "ptz_target", None)
            followed = [t for t in tracks if t.track_id == target]
            rec.log(f"/world/cameras/{self.camera}/image/ptz_target", rr.Boxes2D(
                array=np.array([t.box_xywh_px for t in followed], np.float64).reshape(-1, 4),
                array_format=rr.Box2DFormat.XYWH, colors=[(255, 255, 255)] * len(followed),
                labels=["PTZ"] * len(followed), radii=2.0))

    def _log_placement(self, rec: rr.RecordingStream, output: Any) -> None:
        estimates = getattr(output, "estimates", {}) or {}
        if estimates:
            names = sorted(estimates)
            rec.log("/world/placement/estimates", rr.Points3D(
                [[estimates[n].x_m, estimates[n].y_m, 0.15] for n in names], labels=names, radii=0.12,
                colors=[(0, 200, 255)] * len(names)))
        plan = getattr(output, "plan", None)
        if plan is None or plan.round_index in self._plans_logged or not plan.paths:
            return
        self._plans_logged.add(plan.round_index)
        rec.log("/world/placement/paths", rr.LineStrips3D(
            [[[*p.start_xy_m, 0.05], [*p.end_xy_m, 0.05]] for p in plan.paths], radii=0.04,
            colors=[(255, 255, 255)] * len(plan.paths)))
        rec.log("/world/placement/planned", rr.Arrows3D(
            origins=[[p.x_m, p.y_m, p.z_m] for p in plan.poses],
            vectors=[[np.cos(p.yaw_rad) * np.cos(p.tilt_rad), np.sin(p.yaw_rad) * np.cos(p.tilt_rad),
                      np.sin(p.tilt_rad)] for p in plan.poses], colors=[(255, 40, 40)] * len(plan.poses)))
        rec.log("/placement/objective", rr.Image(self._objective_image(plan)))

    def _objective_image(self, plan: Any) -> np.ndarray:
        """The first camera's objective (eq. 4) over the region's grid, colour-mapped, north up."""
        from matplotlib import colormaps

        from rigbench.algorithms.placement import objective_map
        from rigbench.scenarios.families.surveillance.placement_host import placement_search
        from rigbench.scenarios.families.surveillance.placement_plots import lattice_grid
        from rigbench.scenarios.families.surveillance.task import feasible_region

        lens = self._ctx.calibration[self.placement.cameras[0]].intrinsics
        xy, values = objective_map(plan.paths, feasible_region(self.placement), lens,
                                   placement_search(self.placement, lens))
        grid, _ = lattice_grid(xy, values)
        top = np.nanmax(grid) if np.isfinite(grid).any() else 1.0
        rgb = colormaps["viridis"](np.nan_to_num(grid / max(top, 1e-12)))[..., :3]
        rgb[~np.isfinite(grid)] = 0.0
        return (255 * rgb[::-1]).astype(np.uint8)

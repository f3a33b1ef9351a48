"""The SLAM views of a Rerun recording (paper 004): the primary back end's pose graph with its loop-closure edges in
the world view beside the true trajectory (the generic recording logs the true robot), the global and the local
free-space maps as images beside the simulator's true grid, and DWA's candidate arcs in the closed loop. Imported
only when a recording is asked for.

The map frame is the odometry frame, which starts at the true spawn pose, so the SLAM graph is drawn in the world
frame as it is: its gap to the true trajectory is the error.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from rigbench.algorithms.slam.types import FREE, OBSTACLE
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.slam.plots import LABEL_COLOURS, label_image
from rigbench.scenarios.families.slam.scorer import true_grid

MAP_EVERY_KEYFRAMES = 10  # a 10 x 10 m map image is 0.25 Mpx at 2 cm: not at every keyframe


class SlamViews:
    def __init__(self, ctx: RunContext) -> None:
        self.ctx = ctx
        self.floor = ctx.spec.slam.floor_cameras
        self.primary = ctx.spec.slam.primary
        self._true_logged = False
        self._keyframes = 0
        self._closures: list[Any] = []
        self._rejected: list[Any] = []

    def views(self) -> list[Any]:
        maps = [rrb.Spatial2DView(name=f"global map ({c})", origin=f"/slam/map/{c}") for c in self.floor]
        return [rrb.Vertical(
            rrb.Horizontal(*maps, rrb.Spatial2DView(name="true grid", origin="/slam/true_grid")),
            rrb.Horizontal(*[rrb.Spatial2DView(name=f"local map ({c})", origin=f"/slam/local/{c}")
                             for c in self.floor]))]

    def log(self, rec: rr.RecordingStream, output: Any) -> None:
        node = getattr(output, "node", None)
        if node is None:
            return
        if not self._true_logged:
            grid = true_grid(self.ctx)
            rec.log("/slam/true_grid", rr.Image(label_image(np.where(grid.occupied, OBSTACLE, FREE))), static=True)
            self._true_logged = True
        for name, local in node.local_maps.items():
            if local is not None:
                rgb = np.full((*local.llr.shape, 3), 150, np.uint8)
                seen = np.isfinite(local.llr)
                rgb[seen & (local.llr > 0)] = LABEL_COLOURS[0]
                rgb[seen & (local.llr <= 0)] = LABEL_COLOURS[1]
                # the base frame's x (forward) up the image, y (left) to the left
                rec.log(f"/slam/local/{name}", rr.Image(np.rot90(rgb, 1)))
        out = node.backends.get(self.primary)
        if out is not None and out.keyframe is not None:
            self._keyframes += 1
            poses = out.poses
            rec.log("/world/slam/graph", rr.LineStrips3D([np.c_[poses[:, :2], np.full(len(poses), 0.02)]],
                                                          colors=[[255, 140, 0]], radii=0.01))
            self._closures.extend(out.closures)
            closures = self._closures
            if closures:
                rec.log("/world/slam/closures", _closure_strips(poses, closures, [220, 30, 30], 0.015))
            self._rejected.extend(r.closure for r in out.rejected)
            if self._rejected:  # detected, refused by the back end's verification: thin, grey
                rec.log("/world/slam/rejected_closures", _closure_strips(poses, self._rejected, [150, 150, 150], 0.006))
            if self._keyframes % MAP_EVERY_KEYFRAMES == 1 or out.relaxed:
                for name, m in node.maps.items():
                    rec.log(f"/slam/map/{name}", rr.Image(label_image(m.labels())))
        nav = getattr(output, "nav", None)
        step = nav.step if nav is not None else None
        dwa = step.dwa if step is not None else None
        if dwa is not None and len(dwa.arcs_xy_m):
            # DWA's candidates, thinned to about 40: kept ones blue, rejected ones (the body would touch) grey
            keep = np.arange(0, len(dwa.arcs_xy_m), max(1, len(dwa.arcs_xy_m) // 40))
            arcs = [np.c_[dwa.arcs_xy_m[k], np.full(dwa.arcs_xy_m.shape[1], 0.04)] for k in keep]
            colors = [[60, 160, 255] if dwa.admissible[k] else [150, 150, 150] for k in keep]
            rec.log("/world/nav/arcs", rr.LineStrips3D(arcs, colors=colors, radii=0.004))


def _closure_strips(poses: np.ndarray, closures: list[Any], colour: list[int], radius_m: float) -> Any:
    """One segment per closure between its two vertices at their current poses (they follow every relaxation)."""
    return rr.LineStrips3D([[[*poses[c.current, :2], 0.03], [*poses[c.previous, :2], 0.03]] for c in closures],
                           colors=[colour], radii=radius_m)

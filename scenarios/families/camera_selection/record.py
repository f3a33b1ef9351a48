"""The camera-selection views of a Rerun recording: features on each image, the main camera framed, the queue
histograms of paper 000 (scrub the timeline to watch them change, as in its Fig. 4 and 6), and the main camera
against the oracle's best as series. Imported only when a recording is asked for."""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from rigbench.algorithms.camera_selection import Selection
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.camera_selection.task import selection_cameras

STATIC_COLOUR = [40, 220, 90]  # static features (|flow| < V_min)
MOVING_COLOUR = [240, 60, 40]
MAIN_COLOUR = [255, 210, 0]


class SelectionViews:
    def __init__(self, ctx: RunContext) -> None:
        self.cameras = selection_cameras(ctx.spec)
        self.calibration = ctx.calibration

    def views(self) -> list[Any]:
        return [
            rrb.Horizontal(
                rrb.TimeSeriesView(name="main camera vs oracle", origin="/metrics/selection"),
                rrb.TimeSeriesView(name="visible static world", origin="/metrics/visibility"),
                rrb.TimeSeriesView(name="oracle score", origin="/metrics/oracle")),
            rrb.Horizontal(*[rrb.BarChartView(name=f"histogram {c}", origin=f"/selection/histograms/{c}")
                             for c in self.cameras]),
        ]

    def log(self, rec: rr.RecordingStream, selection: Selection) -> None:
        """The method's view of this tick: static and moving features on each image, the main camera framed, the
        queue histograms. (The main camera and the oracle's best index, as series, come from the scorer.)"""
        debug = selection.debug or {}
        static_px, moving_px = debug.get("static_px", {}), debug.get("moving_px", {})
        for c in self.cameras:
            path = f"/world/cameras/{c}/image"
            if c in static_px:
                rec.log(f"{path}/static_features", rr.Points2D(static_px[c], colors=STATIC_COLOUR, radii=1.5))
                rec.log(f"{path}/moving_features", rr.Points2D(moving_px[c], colors=MOVING_COLOUR, radii=1.5))
            k = self.calibration[c].intrinsics
            if c == selection.main_camera:
                rec.log(f"{path}/main", rr.Boxes2D(mins=[2, 2], sizes=[k.width_px - 4, k.height_px - 4],
                                                   colors=MAIN_COLOUR, labels="main", radii=2.0))
            else:
                rec.log(f"{path}/main", rr.Clear(recursive=False))
        for c, hist in debug.get("histograms", {}).items():
            rec.log(f"/selection/histograms/{c}", rr.BarChart(np.asarray(hist, dtype=np.float64)))

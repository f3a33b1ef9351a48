"""The recognition views of a Rerun recording: each frame's segmented clusters coloured by track, the tracks in the
odometry frame with the method's current answer as their label, and per track the Viterbi path (the decoded state,
object * n_view + view) beside the true state the scorer logs. Imported only when a recording is asked for.

Clouds and tracks are drawn where the method believes they are (odometry frame, which starts at the true spawn
pose), not where the simulator puts them: the gap between them in the world view is the odometry's drift.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from rigbench.algorithms.recognition.pipeline import RecognitionOutput, decide
from rigbench.scenarios.context import RunContext

PALETTE = np.array([[230, 25, 75], [60, 180, 75], [255, 225, 25], [0, 130, 200], [245, 130, 48], [145, 30, 180],
                    [70, 240, 240], [240, 50, 230], [210, 245, 60], [250, 190, 212], [0, 128, 128], [170, 110, 40]],
                   np.uint8)
MAX_POINTS_PER_CLUSTER = 800


class RecognitionViews:
    def __init__(self, ctx: RunContext) -> None:
        self.camera = ctx.spec.recognition.camera
        self.T_base_camera = ctx.calibration[self.camera].T_base_camera
        from rigbench.scenarios.families.recognition.host import load_database, recognition_params

        self.database = load_database(ctx)
        self.params = recognition_params(ctx)
        self.objects, self.n_view = self.database.objects, self.database.n_view
        self._answer: dict[int, str] = {}
        self._observations: dict[int, list] = {}  # per track, what the node reported (the recording decodes them)

    def views(self) -> list[Any]:
        return [rrb.Horizontal(
            rrb.TimeSeriesView(name="decoded (Viterbi) and true state per track", origin="/metrics/recognition"),
            rrb.TimeSeriesView(name="clusters and tracks", origin="/metrics/counts"))]

    def log(self, rec: rr.RecordingStream, output: RecognitionOutput) -> None:
        if not isinstance(output, RecognitionOutput):
            return
        points, colours = [], []
        for ob in output.observations:
            cloud = ob.cluster.points_cam
            if len(cloud) > MAX_POINTS_PER_CLUSTER:
                cloud = cloud[:: int(np.ceil(len(cloud) / MAX_POINTS_PER_CLUSTER))]
            points.append(cloud)
            colours.append(np.repeat(PALETTE[ob.track_id % len(PALETTE)][None], len(cloud), axis=0))
        if points and output.observations:
            # Clusters are in the camera frame; the camera's pose in the odometry frame is the odometry pose at the
            # frame times the mounting (the sensor position each observation carries is its translation).
            T_odom_camera = output.observations[0].robot_pose.as_matrix() @ self.T_base_camera
            cloud = np.concatenate(points) @ T_odom_camera[:3, :3].T + T_odom_camera[:3, 3]
            rec.log("/world/recognition/clusters", rr.Points3D(cloud, colors=np.concatenate(colours), radii=0.01))
        else:
            rec.log("/world/recognition/clusters", rr.Clear(recursive=False))
        for ob in output.observations:
            self._observations.setdefault(ob.track_id, []).append(ob)
        # multi_odom's answer so far for each track seen in this frame, as the node would give it now
        decisions = {t: decide(self._observations[t], output.track_xy_odom[t], self.database, self.params,
                               "multi_odom") for t in sorted({ob.track_id for ob in output.observations})}
        for track, d in decisions.items():
            self._answer[track] = self.objects[d.object]
        if output.track_xy_odom:
            ids = sorted(output.track_xy_odom)
            xy = np.array([output.track_xy_odom[i] for i in ids])
            rec.log("/world/recognition/tracks", rr.Points3D(
                np.c_[xy, np.full(len(ids), 0.05)], radii=0.08, colors=PALETTE[np.array(ids) % len(PALETTE)],
                labels=[f"track {i}: {self._answer.get(i, '?')}" for i in ids]))
        for track, d in decisions.items():
            state = d.objects[-1] * self.n_view + d.views[-1]
            rec.log(f"/metrics/recognition/decoded_state/track_{track}", rr.Scalars(float(state)))
        rec.log("/metrics/counts/clusters", rr.Scalars(float(len(output.observations))))
        rec.log("/metrics/counts/tracks", rr.Scalars(float(len(output.track_xy_odom))))

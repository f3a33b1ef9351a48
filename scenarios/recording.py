"""Rerun recording of a run: scene geometry, true and odometry trajectories, every camera as a pinhole with its
image, depth and segmentation, and the metrics as time series, on one sim-time timeline, laid out by a blueprint.
A family adds its own views and per-tick logging (`RecordViews`). Written straight to an .rrd file: no viewer
needed."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from typing import Any

from rigbench.algorithms.types import Observation
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.base import RecordViews
from rigbench.sim.ground_truth import GeomClasses, Truth

TIMELINE = "sim_time"


def _quat_xyzw(xmat: np.ndarray) -> np.ndarray:
    q_wxyz = np.zeros(4)
    mujoco.mju_mat2Quat(q_wxyz, np.ascontiguousarray(xmat, dtype=np.float64).ravel())
    return np.array([q_wxyz[1], q_wxyz[2], q_wxyz[3], q_wxyz[0]])


def _rgba_u8(model: mujoco.MjModel, g: int) -> np.ndarray:
    mat = model.geom_matid[g]
    rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g]
    return (np.clip(rgba, 0, 1) * 255).astype(np.uint8)


def blueprint(cameras: list[str], family_views: list[Any] = ()) -> rrb.Blueprint:
    views = [rrb.Spatial2DView(name=c, origin=f"/world/cameras/{c}") for c in cameras]
    right = rrb.Grid(*views) if views else rrb.TextDocumentView(name="summary", origin="/summary")
    if family_views:
        right = rrb.Vertical(right, *family_views, row_shares=[3, *([1.5] * len(family_views))])
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(rrb.Spatial3DView(name="world", origin="/world"),
                         rrb.TimeSeriesView(name="metrics", origin="/metrics"), row_shares=[3, 1]),
            right, column_shares=[2, 3]),
        rrb.TimePanel(state="collapsed"))


class Recording:
    def __init__(self, path: Path, ctx: RunContext, views: RecordViews | None = None) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        spec = ctx.spec
        self.spec = spec
        self.world = ctx.world
        self._views = views
        self._every = spec.record.image_every
        self._seg_every = spec.record.segmentation_every
        self._depth_every = spec.record.depth_every
        self._frame_count: dict[str, int] = {}
        self._true_xyz: list[np.ndarray] = []
        self._odom_xyz: list[np.ndarray] = []
        self._calibration = ctx.calibration
        self.rec = rr.RecordingStream("rigbench", recording_id=f"{spec.name}")
        self.rec.save(str(self.path), default_blueprint=blueprint(list(self._calibration),
                                                                  views.views() if views is not None else []))
        self._log_static()

    def _log_static(self) -> None:
        rec, model, data = self.rec, self.world.model, self.world.data
        rec.log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log("/summary", rr.TextDocument(f"# {self.spec.name}\n\n{self.spec.description}",
                                            media_type="text/markdown"), static=True)
        classes = GeomClasses(model, self.world.names.robot)
        boxes, cyls, ells = [], [], []
        for g in range(model.ngeom):
            if classes.cls[g] != GeomClasses.STATIC or model.geom_group[g] > 2:
                continue
            t = model.geom_type[g]
            item = (data.geom_xpos[g].copy(), _quat_xyzw(data.geom_xmat[g]), model.geom_size[g].copy(),
                    _rgba_u8(model, g))
            if t == mujoco.mjtGeom.mjGEOM_BOX:
                boxes.append(item)
            elif t == mujoco.mjtGeom.mjGEOM_PLANE:
                size = item[2].copy()
                size[:2] = np.where(size[:2] > 0, size[:2], 10.0)
                size[2] = 0.001
                boxes.append((item[0], item[1], size, item[3]))
            elif t in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
                cyls.append(item)
            elif t == mujoco.mjtGeom.mjGEOM_SPHERE:
                ells.append((item[0], item[1], np.full(3, item[2][0]), item[3]))
            elif t == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
                ells.append(item)
        if boxes:
            rec.log("/world/scene/boxes", rr.Boxes3D(
                centers=[b[0] for b in boxes], half_sizes=[b[2] for b in boxes],
                quaternions=[rr.Quaternion(xyzw=b[1]) for b in boxes], colors=[b[3] for b in boxes],
                fill_mode="solid"), static=True)
        if cyls:
            rec.log("/world/scene/cylinders", rr.Cylinders3D(
                centers=[c[0] for c in cyls], radii=[c[2][0] for c in cyls], lengths=[2 * c[2][1] for c in cyls],
                quaternions=[rr.Quaternion(xyzw=c[1]) for c in cyls], colors=[c[3] for c in cyls],
                fill_mode="solid"), static=True)
        if ells:
            rec.log("/world/scene/ellipsoids", rr.Ellipsoids3D(
                centers=[e[0] for e in ells],
                half_sizes=[e[2] for e in ells],
                quaternions=[rr.Quaternion(xyzw=e[1]) for e in ells], colors=[e[3] for e in ells],
                fill_mode="solid"), static=True)
        rec.log("/world/cameras", rr.AnnotationContext(
            [rr.AnnotationInfo(id=g + 1, label=model.geom(g).name or f"geom {g}") for g in range(model.ngeom)]),
            static=True)
        for name, cal in self._calibration.items():
            k = cal.intrinsics
            rec.log(f"/world/cameras/{name}", rr.Pinhole(
                image_from_camera=k.K, resolution=[k.width_px, k.height_px], camera_xyz=rr.ViewCoordinates.RDF,
                image_plane_distance=0.3), static=True)
        rec.log("/metrics/odom_error_m", rr.SeriesLines(names="odometry position error [m]"), static=True)

    def log(self, obs: Observation, truth: Truth, series: dict[str, float], output: Any = None) -> None:
        rec = self.rec
        rec.set_time(TIMELINE, duration=truth.stamp_s)
        if truth.T_world_base is not None and obs.odometry is not None:
            self._true_xyz.append(truth.T_world_base[:3, 3].copy())
            self._odom_xyz.append(obs.odometry.pose.as_matrix()[:3, 3])
            rec.log("/world/robot", rr.Transform3D(translation=truth.T_world_base[:3, 3],
                                                   quaternion=rr.Quaternion(xyzw=_quat_xyzw(truth.T_world_base[:3, :3]))))
            rec.log("/world/odometry_pose", rr.Points3D([self._odom_xyz[-1]], radii=0.04, colors=[[230, 120, 20]]))
        for name, value in series.items():
            rec.log(f"/metrics/{name}", rr.Scalars(value))
        for name, frame in obs.frames.items():
            n = self._frame_count.get(name, 0)
            self._frame_count[name] = n + 1
            if n % self._every:
                continue
            T = truth.T_world_camera[name]
            path = f"/world/cameras/{name}"
            rec.log(path, rr.Transform3D(translation=T[:3, 3], mat3x3=T[:3, :3]))
            # Compressed on the way in: raw frames of a 60 s run would fill about a gigabyte.
            rec.log(f"{path}/image", rr.Image(frame.image, color_model="L" if frame.is_grey else "RGB").compress(
                jpeg_quality=85))
            if frame.depth_m is not None and (n // self._every) % self._depth_every == 0:
                depth_mm = np.minimum(np.rint(frame.depth_m * 1000.0), 65535).astype(np.uint16)
                rec.log(f"{path}/depth", rr.DepthImage(depth_mm, meter=1000.0).compress())
            seg = truth.segmentation.get(name)
            if seg is not None and (n // self._every) % self._seg_every == 0:
                rec.log(f"{path}/segmentation", rr.SegmentationImage((seg + 1).astype(np.uint16), opacity=0.4))
            vis = truth.visibility.get(name)
            if vis is not None:
                rec.log(f"/metrics/visibility/{name}", rr.Scalars(vis.static_fraction))
        if output is not None and self._views is not None:
            self._views.log(rec, output)

    def log_metrics(self, metrics: dict[str, float]) -> None:
        rec = self.rec
        if self._true_xyz:
            rec.log("/world/trajectory/true", rr.LineStrips3D([np.array(self._true_xyz)], colors=[[40, 200, 80]],
                                                              radii=0.015, labels=["truth"]), static=True)
            rec.log("/world/trajectory/odometry", rr.LineStrips3D([np.array(self._odom_xyz)], colors=[[230, 120, 20]],
                                                                  radii=0.015, labels=["odometry"]), static=True)
        table = "\n".join(f"| {k} | {v:.4g} |" for k, v in sorted(metrics.items()))
        rec.log("/summary", rr.TextDocument(f"# {self.spec.name}\n\n{self.spec.description}\n\n| metric | value |\n"
                                            f"|---|---|\n{table}", media_type="text/markdown"), static=True)

    def close(self) -> None:
        self.rec.flush()
        self.rec.disconnect()

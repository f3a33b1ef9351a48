"""Rerun recording of a run: scene geometry, true and odometry trajectories, every camera as a pinhole with its
image, depth and segmentation, and the metrics as time series, on one sim-time timeline, laid out by a blueprint.
A family adds its own views and per-tick logging (`RecordViews`). Written straight to an .rrd file: no viewer
needed."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from rigbench.algorithms.types import Observation
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.base import RecordViews
from rigbench.scenarios.spec import ScenarioSpec
from rigbench.sim.ground_truth import GeomClasses, Truth

TIMELINE = "sim_time"


def _quat_xyzw(xmat: np.ndarray) -> np.ndarray:
    q_wxyz = np.zeros(4)
    mujoco.mju_mat2Quat(q_wxyz, np.ascontiguousarray(xmat, dtype=np.float64).ravel())
    return np.array([q_wxyz[1], q_wxyz[2], q_wxyz[3], q_wxyz[0]])


def _rgba_u8(model: mujoco.MjModel, g: int) -> np.ndarray:
    """A geom's flat colour for the 3-D view: its material's, tinted by the material's texture's mean colour when it
    has one (a patterned shirt's material is white and its colours are in the texture, sim/people/figure.py)."""
    mat = model.geom_matid[g]
    rgba = np.array(model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g], np.float64)
    tex = int(model.mat_texid[mat][mujoco.mjtTextureRole.mjTEXROLE_RGB]) if mat >= 0 else -1
    if tex >= 0 and model.tex_nchannel[tex] >= 3:
        adr, n = model.tex_adr[tex], model.tex_width[tex] * model.tex_height[tex] * model.tex_nchannel[tex]
        pixels = model.tex_data[adr:adr + n].reshape(-1, model.tex_nchannel[tex])
        rgba[:3] *= pixels[:, :3].mean(axis=0) / 255.0
    return (np.clip(rgba, 0, 1) * 255).astype(np.uint8)


TRUE_COLOUR = [40, 200, 80]
ODOM_COLOUR = [230, 120, 20]
CEILING_PATH = "/world/scene/ceiling"
EYE_FOV_DEG = 60.0  # the cone the opening eye must fit the scene into (Rerun's own default is a little narrower,
EYE_MARGIN = 1.15   # which the margin covers)
EYE_ELEVATION_DEG = 60.0
EYE_AZIMUTH_DEG = -135.0  # from the scene centre to the eye: behind (-x) and to one side (-y), on the diagonal


def recording_id(spec: ScenarioSpec, seed: int) -> str:
    """The run's recording id: the scenario name, the seed and a short hash of the resolved spec (family sections
    included: they are extras, which model_dump writes). Deterministic, and different between seeds and between
    resolved scenarios (the same name with other overrides), so recordings of two runs opened together stay two."""
    return f"{spec.name}-seed{seed}-{spec.content_hash()[:10]}"


def eye_for_bounds(lo: np.ndarray, hi: np.ndarray, *, fov_deg: float = EYE_FOV_DEG,
                   elevation_deg: float = EYE_ELEVATION_DEG, azimuth_deg: float = EYE_AZIMUTH_DEG,
                   margin: float = EYE_MARGIN) -> tuple[np.ndarray, np.ndarray]:
    """(eye position, look target) that shows the axis-aligned box [lo, hi] whole: the target is the box centre at
    floor height (its lowest z), the eye looks down on it from `elevation_deg` above the floor and from the
    direction `azimuth_deg`, far enough that the sphere around the target holding every corner fits a cone of
    `fov_deg` (times `margin`)."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    target = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    radius = max(float(np.linalg.norm(corners - target, axis=1).max()), 0.5)
    distance = margin * radius / np.sin(np.radians(fov_deg) / 2)
    el, az = np.radians(elevation_deg), np.radians(azimuth_deg)
    direction = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    return target + distance * direction, target


def blueprint(cameras: list[str], family_views: list[Any] = (),
              eye: tuple[np.ndarray, np.ndarray] | None = None) -> rrb.Blueprint:
    views = [rrb.Spatial2DView(name=c, origin=f"/world/cameras/{c}") for c in cameras]
    right = rrb.Grid(*views) if views else rrb.TextDocumentView(name="summary", origin="/summary")
    if family_views:
        right = rrb.Vertical(right, *family_views, row_shares=[3, *([1.5] * len(family_views))])
    # The world view opens looking down on the scene (eye_for_bounds), so the ceiling would be a lid over it: it is
    # in the recording but left out of this view (add it back in the viewer's entity tree).
    world = rrb.Spatial3DView(
        name="world", origin="/world", contents=["+ $origin/**", f"- {CEILING_PATH}"],
        eye_controls=None if eye is None else rrb.EyeControls3D(
            kind=rrb.Eye3DKind.Orbital, position=eye[0], look_target=eye[1], eye_up=[0.0, 0.0, 1.0]))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(world, rrb.TimeSeriesView(name="metrics", origin="/metrics"), row_shares=[3, 1]),
            right, column_shares=[2, 3]),
        rrb.TimePanel(state="collapsed"))


def _aabb(xpos: np.ndarray, xmat: np.ndarray, half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounds of a box of half sizes `half` (in its own frame) at xpos with rotation xmat."""
    extent = np.abs(np.asarray(xmat, dtype=np.float64).reshape(3, 3)) @ np.asarray(half, dtype=np.float64)
    return xpos - extent, xpos + extent


# OpenCV's encoders, not Rerun's `.compress()` (Pillow): measured here on 640 x 480 frames, JPEG 1.1 ms against
# 21 ms and 16-bit PNG at level 1 28 ms against 144 ms at Pillow's level 6, for files the viewer decodes alike.
JPEG_QUALITY = 85
PNG_LEVEL = 1


def encoded_image(image: np.ndarray) -> rr.EncodedImage:
    """A grey or RGB uint8 frame as a JPEG for the recording."""
    bgr = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_RGB2BGR)
    ok, jpeg = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
    if not ok:
        raise RuntimeError(f"OpenCV could not encode a {image.shape} image as JPEG")
    return rr.EncodedImage(contents=jpeg.tobytes(), media_type="image/jpeg")


def encoded_depth(depth_m: np.ndarray) -> rr.EncodedDepthImage:
    """Depth in metres as a lossless 16-bit PNG of millimetres (the viewer's depth scale: meter=1000)."""
    depth_mm = np.minimum(np.rint(depth_m * 1000.0), 65535).astype(np.uint16)
    ok, png = cv2.imencode(".png", depth_mm, [cv2.IMWRITE_PNG_COMPRESSION, PNG_LEVEL])
    if not ok:
        raise RuntimeError(f"OpenCV could not encode a {depth_m.shape} depth image as PNG")
    return rr.EncodedDepthImage(png.tobytes(), media_type="image/png", meter=1000.0)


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
        self.recording_id = recording_id(spec, ctx.seed)
        self.rec = rr.RecordingStream("rigbench", recording_id=self.recording_id)
        self._collect_static()
        self.rec.save(str(self.path), default_blueprint=blueprint(list(self._calibration),
                                                                  views.views() if views is not None else [],
                                                                  eye=eye_for_bounds(*self.bounds)))
        self._log_static()

    def _collect_static(self) -> None:
        """The static geoms as logged (boxes, with planes as thin boxes; cylinders; ellipsoids; ceilings apart) and
        the bounds of the scene: those geoms (an infinite plane by its position only) and the robot's start."""
        model, data = self.world.model, self.world.data
        classes = GeomClasses(model, self.world.names.robot)
        boxes, cyls, ells, ceilings = [], [], [], []
        lows, highs = [], []
        for g in range(model.ngeom):
            if classes.cls[g] != GeomClasses.STATIC or model.geom_group[g] > 2:
                continue
            t = model.geom_type[g]
            xpos, xmat = data.geom_xpos[g].copy(), data.geom_xmat[g].copy()
            item = (xpos, _quat_xyzw(xmat), model.geom_size[g].copy(), _rgba_u8(model, g))
            half = None
            if t == mujoco.mjtGeom.mjGEOM_BOX:
                boxes.append(item)
                half = item[2]
            elif t == mujoco.mjtGeom.mjGEOM_PLANE:
                size = item[2].copy()
                finite = bool(np.all(size[:2] > 0))
                size[:2] = np.where(size[:2] > 0, size[:2], 10.0)
                size[2] = 0.001
                # A plane facing down (its normal, the geom's z axis, points down) is a ceiling.
                (ceilings if xmat.reshape(3, 3)[2, 2] < -0.5 else boxes).append((item[0], item[1], size, item[3]))
                half = size if finite else np.zeros(3)
            elif t in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
                cyls.append(item)
                r, h = item[2][0], item[2][1]
                half = np.array([r, r, h + (r if t == mujoco.mjtGeom.mjGEOM_CAPSULE else 0.0)])
            elif t == mujoco.mjtGeom.mjGEOM_SPHERE:
                ells.append((item[0], item[1], np.full(3, item[2][0]), item[3]))
                half = np.full(3, item[2][0])
            elif t == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
                ells.append(item)
                half = item[2]
            if half is not None:
                lo, hi = _aabb(xpos, xmat, half)
                lows.append(lo)
                highs.append(hi)
        base = self.world.names.base_body
        if base:
            start = data.xpos[model.body(base).id]  # the base's origin, near the floor: the robot stands on it
            lows.append(start - [0.3, 0.3, 0.0])
            highs.append(start + [0.3, 0.3, 0.5])
        if not lows:
            lows, highs = [np.full(3, -1.0)], [np.full(3, 1.0)]
        self._static = (boxes, cyls, ells, ceilings)
        self.bounds = (np.min(lows, axis=0), np.max(highs, axis=0))

    def _log_static(self) -> None:
        rec, model = self.rec, self.world.model
        rec.log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log("/summary", rr.TextDocument(self._summary(), media_type="text/markdown"), static=True)
        boxes, cyls, ells, ceilings = self._static
        if ceilings:
            rec.log(CEILING_PATH, rr.Boxes3D(
                centers=[b[0] for b in ceilings], half_sizes=[b[2] for b in ceilings],
                quaternions=[rr.Quaternion(xyzw=b[1]) for b in ceilings], colors=[b[3] for b in ceilings],
                fill_mode="solid"), static=True)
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
            rec.log("/world/odometry_pose", rr.Points3D([self._odom_xyz[-1]], radii=0.04, colors=[ODOM_COLOUR]))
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
            rec.log(f"{path}/image", encoded_image(frame.image))
            if frame.depth_m is not None and (n // self._every) % self._depth_every == 0:
                rec.log(f"{path}/depth", encoded_depth(frame.depth_m))
            seg = truth.segmentation.get(name)
            if seg is not None and (n // self._every) % self._seg_every == 0:
                rec.log(f"{path}/segmentation", rr.SegmentationImage((seg + 1).astype(np.uint16), opacity=0.4))
            vis = truth.visibility.get(name)
            if vis is not None:
                rec.log(f"/metrics/visibility/{name}", rr.Scalars(vis.static_fraction))
        if output is not None and self._views is not None:
            self._views.log(rec, output)

    def _summary(self, metrics: dict[str, float] | None = None) -> str:
        text = (f"# {self.spec.name}\n\n{self.spec.description}\n\nrecording `{self.recording_id}`; in the world "
                "view the green line is the true trajectory, the orange line and point the odometry")
        if metrics is not None:
            table = "\n".join(f"| {k} | {v:.4g} |" for k, v in sorted(metrics.items()))
            text += f"\n\n| metric | value |\n|---|---|\n{table}"
        return text

    def log_metrics(self, metrics: dict[str, float]) -> None:
        rec = self.rec
        if self._true_xyz:
            # The two strips start at the same point and run close together, so their labels would sit on each
            # other in the world view: they keep their labels (shown on hover and selection) but do not draw them;
            # the summary says which colour is which.
            rec.log("/world/trajectory/true", rr.LineStrips3D([np.array(self._true_xyz)], colors=[TRUE_COLOUR],
                                                              radii=0.015, labels=["truth"], show_labels=False),
                    static=True)
            rec.log("/world/trajectory/odometry", rr.LineStrips3D([np.array(self._odom_xyz)], colors=[ODOM_COLOUR],
                                                                  radii=0.015, labels=["odometry"],
                                                                  show_labels=False), static=True)
        rec.log("/summary", rr.TextDocument(self._summary(metrics), media_type="text/markdown"), static=True)

    def close(self) -> None:
        self.rec.flush()
        self.rec.disconnect()

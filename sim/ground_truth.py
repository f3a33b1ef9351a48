"""Ground truth: what only the simulator knows. Algorithms never receive any of it.

Per tick: robot pose, every camera's world pose, per-camera segmentation and visibility, object poses, and, when
asked for (`people_truth`), each person's track: position, velocity, activity and their box and visible fraction
in every segmented camera. Per world: an occupancy grid rasterised from the collision geometry.

Decisions:
- A person's position is the floor point below their hips (PersonState.hip_xy_m): where a standing person stands,
  and the middle of the body of one lying down (the script's own origin is at the feet of a fallen person).
- The image box is the visible one, from the segmentation pixels that show the person (what a tracker can see).
- The visible fraction is measured with rays, not rendered: over a grid of pixel centres covering the person's full
  box (the projection of their geoms' bounding boxes, MuJoCo's geom_aabb), the rays that hit the person's own
  primitives (exact boxes, capsules and ellipsoids, unoccluded) are the pixels they would cover; the share of those
  whose first hit in the whole scene (mj_multiRay) is the person, inside the image, is the fraction. Both counts
  come from the same exact geometry, so an unoccluded person in view scores exactly 1, and the image border counts
  like an occluder (as MOT16's visibility does). The grid is every pixel up to MAX_RAYS_PER_VIEW rays, then coarser.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING

import mujoco
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import Activity, Pose2D
from rigbench.sim.conventions import T_world_cvcamera, intrinsics_from_fovy
from rigbench.sim.people import person_of_body

if TYPE_CHECKING:
    from rigbench.sim.people import People

# Rays per person per camera for the visible fraction: about 1 ms of mj_multiRay in a courtyard (1 - 2.5 us a ray
# over its 140 geoms, measured), and a resolution of a few tenths of a percent on a person of a few hundred pixels.
MAX_RAYS_PER_VIEW = 1024
# The cameras' geom groups (sim/render.py sensor_scene_option: MuJoCo's default 0, 1 and 2): rays see what they see.
_CAMERA_GEOMGROUP = np.array([1, 1, 1, 0, 0, 0], np.uint8)
# A ray's first hit counts as the person when it is no nearer than the person's own surface by this much: 0.1 mm, far
# above floating-point differences and far below any gap between a person and what they stand on or behind.
_TIE_M = 1e-4
_BOX, _CAPSULE, _ELLIPSOID, _SPHERE = (int(t) for t in (mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CAPSULE,
                                                        mujoco.mjtGeom.mjGEOM_ELLIPSOID, mujoco.mjtGeom.mjGEOM_SPHERE))


@dataclass(frozen=True, slots=True, eq=False)
class CameraVisibility:
    """What one camera's image shows, by pixel fraction."""

    static_fraction: float  # the static world (scene geometry)
    dynamic_fraction: float  # people and other moving things (not the robot itself)
    self_fraction: float  # the robot carrying the camera
    occluder: str | None  # the moving thing (actor) covering most of the image, if any
    actors: Mapping[str, float] = field(default_factory=dict)  # per moving thing (actor name): its pixel fraction


@dataclass(frozen=True, slots=True)
class PersonView:
    """One person in one camera's image (a camera with segmentation at that tick)."""

    bbox_xywh_px: tuple[int, int, int, int] | None  # the visible box: the pixels showing them; None when none does
    visible_px: int  # segmentation pixels showing the person
    visible_fraction: float  # 0 .. 1: the share of the silhouette they would have unoccluded that the image shows
    # The projection of the person's geoms' bounding boxes (unclipped, may reach outside the image); None when part of
    # the person is behind the camera.
    full_bbox_xywh_px: tuple[float, float, float, float] | None


@dataclass(frozen=True, slots=True, eq=False)
class PersonTruth:
    """One person at one tick: where they are, how they move, what they do, how each camera sees them."""

    name: str
    xy_m: tuple[float, float]  # the floor point below the hips (see the module docstring)
    velocity_xy_m_s: tuple[float, float]  # of xy_m
    yaw_rad: float
    activity: Activity  # the truth label (sim/people/activity.py); the area of interest is the scorer's to apply
    action: str  # the script's finer label (walking, sitting_down, lying, ...)
    views: Mapping[str, PersonView]  # sensor name -> view, for the cameras segmented at this tick


@dataclass(frozen=True, slots=True, eq=False)
class Truth:
    stamp_s: float
    tick: int
    T_world_base: npt.NDArray[np.float64] | None  # (4, 4)
    base_pose: Pose2D | None
    T_world_camera: Mapping[str, npt.NDArray[np.float64]]  # sensor name -> (4, 4), OpenCV camera frame
    segmentation: Mapping[str, npt.NDArray[np.int32]]  # sensor name -> (H, W) geom id, -1 background
    visibility: Mapping[str, CameraVisibility]
    T_world_object: Mapping[str, npt.NDArray[np.float64]]  # body name -> (4, 4), for free bodies not the robot
    # Noise-free renders, only when the suite is asked for them (oracles): sensor name -> (H, W) metres along the
    # optical axis (0 where nothing is within the far plane), and the clean image before any sensor noise.
    depth_m: Mapping[str, npt.NDArray[np.float32]] = field(default_factory=dict)
    image_clean: Mapping[str, npt.NDArray[np.uint8]] = field(default_factory=dict)
    # sensor name -> (H, W) bool: the pixel shows static scene geometry (with segmentation only)
    static_mask: Mapping[str, npt.NDArray[np.bool_]] = field(default_factory=dict)
    # (N, 2) geom ids of the contacts at this instant (collision scoring)
    contacts: npt.NDArray[np.int32] = field(default_factory=lambda: np.zeros((0, 2), np.int32))
    # (N, 3) where those contacts are, world frame, metres (what a collision log reports); (0, 3) when not recorded
    contact_pos_m: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    # person name -> their truth, when the scorer asks for people (people_truth); empty otherwise
    people: Mapping[str, PersonTruth] = field(default_factory=dict)


def actor_name(body_name: str, mocap: bool) -> str:
    """The actor a moving root body belongs to: the parts of a person are mocap bodies named
    `person.<name>.<part>` (sim.people), grouped as `person.<name>`; any other moving body is its own actor."""
    person = person_of_body(body_name) if mocap else None
    return f"person.{person}" if person is not None else body_name


class GeomClasses:
    """Which geoms are static world, which belong to the robot, and which to moving things (grouped into actors)."""

    STATIC, ROBOT, DYNAMIC = 0, 1, 2

    def __init__(self, model: mujoco.MjModel, robot_prefix: str | None) -> None:
        body_of_geom = model.geom_bodyid
        root = model.body_rootid[body_of_geom]
        robot_root = -1
        if robot_prefix:
            robot_root = model.body(robot_prefix).id  # the attachment frame, which carries the free joint
        weld = model.body_weldid[body_of_geom]
        cls = np.full(model.ngeom, self.DYNAMIC, np.int8)
        cls[weld == 0] = self.STATIC
        cls[root == robot_root] = self.ROBOT
        # Moving things may be mocap bodies (kinematic actors): those are welded to the world in the tree but move.
        mocap = model.body_mocapid[root] >= 0
        cls[mocap & (cls == self.STATIC)] = self.DYNAMIC
        self.cls = cls
        self.root_body = root
        self.root_names = [model.body(i).name for i in range(model.nbody)]
        actors = sorted({actor_name(self.root_names[r], model.body_mocapid[r] >= 0)
                         for r, c in zip(root, cls) if c == self.DYNAMIC})
        self.actor_names = actors
        index = {name: i for i, name in enumerate(actors)}
        actor_of_geom = np.full(model.ngeom, -1, np.int32)
        for g in np.flatnonzero(cls == self.DYNAMIC):
            r = root[g]
            actor_of_geom[g] = index[actor_name(self.root_names[r], model.body_mocapid[r] >= 0)]
        self.actor_of_geom = actor_of_geom
        # LUT over geom id + 1 so that -1 (background) maps to index 0.
        self._lut = np.concatenate([[self.STATIC], cls]).astype(np.int8)

    def visibility(self, segmentation: npt.NDArray[np.int32]) -> CameraVisibility:
        ids = segmentation.ravel()
        classes = self._lut[ids + 1]
        n = max(ids.size, 1)
        background = ids < 0  # nothing within the far plane: counts as neither static texture nor an occluder
        static = float(np.count_nonzero((classes == self.STATIC) & ~background)) / n
        robot = float(np.count_nonzero(classes == self.ROBOT)) / n
        dyn_mask = classes == self.DYNAMIC
        dynamic = float(np.count_nonzero(dyn_mask)) / n
        occluder = None
        actors: dict[str, float] = {}
        if dynamic > 0:
            values, counts = np.unique(self.actor_of_geom[ids[dyn_mask]], return_counts=True)
            actors = {self.actor_names[int(v)]: float(c) / n for v, c in zip(values, counts)}
            occluder = self.actor_names[int(values[np.argmax(counts)])]
        return CameraVisibility(static, dynamic, robot, occluder, MappingProxyType(actors))

    def static_mask(self, segmentation: npt.NDArray[np.int32]) -> npt.NDArray[np.bool_]:
        """Pixels showing static scene geometry (background excluded)."""
        return (self._lut[segmentation + 1] == self.STATIC) & (segmentation >= 0)


def camera_poses(model: mujoco.MjModel, data: mujoco.MjData,
                 cameras: Mapping[str, str]) -> dict[str, npt.NDArray[np.float64]]:
    """World pose (OpenCV camera frame) of each sensor camera; `cameras` maps sensor name to MuJoCo name."""
    out = {}
    for sensor, mj_name in cameras.items():
        cid = model.camera(mj_name).id
        out[sensor] = T_world_cvcamera(data.cam_xpos[cid], data.cam_xmat[cid])
    return out


def free_body_poses(model: mujoco.MjModel, data: mujoco.MjData,
                    robot_prefix: str | None) -> dict[str, npt.NDArray[np.float64]]:
    """Poses of bodies that move on their own (free joints or mocap), except the robot's."""
    out = {}
    for b in range(1, model.nbody):
        name = model.body(b).name
        if robot_prefix and name.startswith(robot_prefix):
            continue
        jnt = model.body_jntadr[b]
        free = jnt >= 0 and model.jnt_type[jnt] == mujoco.mjtJoint.mjJNT_FREE
        if free or model.body_mocapid[b] >= 0:
            T = np.eye(4)
            T[:3, :3] = data.xmat[b].reshape(3, 3)
            T[:3, 3] = data.xpos[b]
            out[name] = T
    return out


@dataclass(frozen=True, slots=True, eq=False)
class OccupancyGrid:
    """Boolean occupancy of the plane, row = y, column = x; cell (0, 0) has its lower-left corner at origin_xy_m."""

    occupied: npt.NDArray[np.bool_]  # (rows, cols)
    resolution_m: float
    origin_xy_m: tuple[float, float]

    def cell_of(self, x_m: float, y_m: float) -> tuple[int, int]:
        return (int((y_m - self.origin_xy_m[1]) // self.resolution_m),
                int((x_m - self.origin_xy_m[0]) // self.resolution_m))

    def is_occupied(self, x_m: float, y_m: float) -> bool:
        r, c = self.cell_of(x_m, y_m)
        if not (0 <= r < self.occupied.shape[0] and 0 <= c < self.occupied.shape[1]):
            return False
        return bool(self.occupied[r, c])


def occupancy_grid(model: mujoco.MjModel, data: mujoco.MjData, *, resolution_m: float = 0.05,
                   z_band_m: tuple[float, float] = (0.05, 1.8), bounds_xy_m: tuple[float, float, float, float] | None = None,
                   robot_prefix: str | None = None) -> OccupancyGrid:
    """Rasterise the static collision geometry (geom group 0, contype or conaffinity set) cutting a height band.

    A cell is occupied when its centre lies inside a geom's footprint and the geom spans part of the band. Boxes use
    their exact oriented footprint; cylinders, capsules, spheres and ellipsoids their circular/elliptic one; planes
    (the floor) are skipped. Moving things and the robot are excluded: this is the map of the scene.
    """
    classes = GeomClasses(model, robot_prefix)
    keep = [g for g in range(model.ngeom)
            if classes.cls[g] == GeomClasses.STATIC and model.geom_group[g] == 0
            and (model.geom_contype[g] or model.geom_conaffinity[g])
            and model.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE]
    if bounds_xy_m is None:
        pts = [data.geom_xpos[g, :2] for g in keep]
        rad = [model.geom_rbound[g] for g in keep]
        lo = np.min([p - r for p, r in zip(pts, rad)], axis=0)
        hi = np.max([p + r for p, r in zip(pts, rad)], axis=0)
        bounds_xy_m = (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
    x0, y0, x1, y1 = bounds_xy_m
    cols = int(np.ceil((x1 - x0) / resolution_m))
    rows = int(np.ceil((y1 - y0) / resolution_m))
    occ = np.zeros((rows, cols), bool)
    for g in keep:
        R = data.geom_xmat[g].reshape(3, 3)
        c = data.geom_xpos[g]
        size = model.geom_size[g]
        gtype = model.geom_type[g]
        if gtype == mujoco.mjtGeom.mjGEOM_BOX:
            half = size
        elif gtype in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
            half = np.array([size[0], size[0], size[1] + (size[0] if gtype == mujoco.mjtGeom.mjGEOM_CAPSULE else 0)])
        elif gtype == mujoco.mjtGeom.mjGEOM_SPHERE:
            half = np.array([size[0]] * 3)
        elif gtype == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
            half = size.copy()
        else:  # meshes and others: fall back to the bounding sphere
            half = np.array([model.geom_rbound[g]] * 3)
        # Vertical extent of the geom in the world (oriented box extent along z).
        z_half = float(np.abs(R[2, :]) @ half)
        if c[2] + z_half < z_band_m[0] or c[2] - z_half > z_band_m[1]:
            continue
        r_xy = float(np.linalg.norm(half))
        c0 = max(int((c[0] - r_xy - x0) // resolution_m), 0)
        c1 = min(int((c[0] + r_xy - x0) // resolution_m) + 1, cols)
        r0 = max(int((c[1] - r_xy - y0) // resolution_m), 0)
        r1 = min(int((c[1] + r_xy - y0) // resolution_m) + 1, rows)
        if c0 >= c1 or r0 >= r1:
            continue
        xs = x0 + (np.arange(c0, c1) + 0.5) * resolution_m
        ys = y0 + (np.arange(r0, r1) + 0.5) * resolution_m
        X, Y = np.meshgrid(xs, ys)
        # Cell centres at the band's middle height, in the geom frame. A tilted geom is approximated by this slice.
        z_mid = float(np.clip(c[2], *z_band_m))
        P = np.stack([X - c[0], Y - c[1], np.full_like(X, z_mid - c[2])], axis=-1) @ R
        if gtype == mujoco.mjtGeom.mjGEOM_BOX:
            inside = (np.abs(P[..., 0]) <= half[0]) & (np.abs(P[..., 1]) <= half[1])
        else:
            inside = (P[..., 0] / half[0]) ** 2 + (P[..., 1] / half[1]) ** 2 <= 1.0
        occ[r0:r1, c0:c1] |= inside
    return OccupancyGrid(occ, resolution_m, (x0, y0))


# -- people ---------------------------------------------------------------------------------------------------------
def people_truth(model: mujoco.MjModel, data: mujoco.MjData, people: People,
                 segmentation: Mapping[str, npt.NDArray[np.int32]],
                 cameras: Mapping[str, str]) -> dict[str, PersonTruth]:
    """Every person's truth at this instant, with a view in each camera of `segmentation`.

    Args:
      model, data: the world, its kinematics current (as the segmentation was rendered).
      people: the scripts being played (their last update is this instant).
      segmentation: sensor name -> (H, W) int32 geom ids, -1 background (sim/render.py); the image size is taken from
        it and the intrinsics from the camera's current fovy (a PTZ zoom changes it).
      cameras: sensor name -> MuJoCo camera name, for at least the cameras of `segmentation`.

    Returns:
      person name -> PersonTruth, in People's order.
    """
    person_of_geom = people.person_ids(model)
    geoms = [np.flatnonzero(person_of_geom == i) for i in range(len(people.names))]
    views: list[dict[str, PersonView]] = [{} for _ in people.names]
    for sensor, seg in segmentation.items():
        cid = model.camera(cameras[sensor]).id
        h, w = seg.shape
        intr = intrinsics_from_fovy(float(model.cam_fovy[cid]), width_px=w, height_px=h)
        T_world_cam = T_world_cvcamera(data.cam_xpos[cid], data.cam_xmat[cid])
        ids = np.concatenate([[-1], person_of_geom]).astype(np.int32)[seg + 1]  # (H, W) person id, -1 none
        rows, cols = np.nonzero(ids >= 0)
        who = ids[rows, cols]
        for i, mine in enumerate(geoms):
            sel = who == i
            n = int(np.count_nonzero(sel))
            box = None
            if n:
                r, c = rows[sel], cols[sel]
                box = (int(c.min()), int(r.min()), int(c.max() - c.min() + 1), int(r.max() - r.min() + 1))
            full = _projected_box(model, data, mine, T_world_cam, intr.K)
            fraction = _visible_fraction(model, data, mine, T_world_cam, intr.K, (w, h), full)
            views[i][sensor] = PersonView(box, n, fraction, full)
    out = {}
    for state, view in zip(people.states(), views):
        out[state.name] = PersonTruth(state.name, state.hip_xy_m, state.velocity_xy_m_s, state.yaw_rad, state.activity,
                                      state.action, MappingProxyType(view))
    return out


def _geom_corners_world(model: mujoco.MjModel, data: mujoco.MjData, geoms: npt.NDArray[np.int64]) -> np.ndarray:
    """(8 len(geoms), 3) world corners of the geoms' bounding boxes (geom_aabb: centre and half sizes, geom frame)."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], np.float64)
    aabb = model.geom_aabb[geoms]  # (G, 6)
    local = aabb[:, None, :3] + signs[None] * aabb[:, None, 3:]  # (G, 8, 3)
    R = data.geom_xmat[geoms].reshape(-1, 3, 3)
    return (np.einsum("gij,gkj->gki", R, local) + data.geom_xpos[geoms][:, None, :]).reshape(-1, 3)


def _projected_box(model: mujoco.MjModel, data: mujoco.MjData, geoms: npt.NDArray[np.int64],
                   T_world_cam: np.ndarray, K: np.ndarray) -> tuple[float, float, float, float] | None:
    p_cam = (_geom_corners_world(model, data, geoms) - T_world_cam[:3, 3]) @ T_world_cam[:3, :3]
    if np.any(p_cam[:, 2] <= 1e-6):
        return None
    uv = (p_cam @ K.T)[:, :2] / p_cam[:, 2:3]
    x0, y0 = uv.min(axis=0)
    x1, y1 = uv.max(axis=0)
    return (float(x0), float(y0), float(x1 - x0), float(y1 - y0))


def _visible_fraction(model: mujoco.MjModel, data: mujoco.MjData, geoms: npt.NDArray[np.int64],
                      T_world_cam: np.ndarray, K: np.ndarray, size_px: tuple[int, int],
                      full: tuple[float, float, float, float] | None) -> float:
    """See the module docstring. 0 when no ray of the grid hits the person (far out of view, or under a pixel)."""
    w, h = size_px
    if full is None:  # partly behind the camera: sample the image itself
        x0, y0, x1, y1 = 0, 0, w, h
    else:
        x0, y0 = math.floor(full[0]), math.floor(full[1])
        x1, y1 = math.ceil(full[0] + full[2]), math.ceil(full[1] + full[3])
    stride = max(1, math.ceil(math.sqrt((x1 - x0) * (y1 - y0) / MAX_RAYS_PER_VIEW)))
    u, v = np.meshgrid(np.arange(x0, x1, stride) + 0.5, np.arange(y0, y1, stride) + 0.5)
    u, v = u.ravel(), v.ravel()
    rays_cam = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], axis=1)
    rays = rays_cam @ T_world_cam[:3, :3].T
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    origin = T_world_cam[:3, 3]
    t_person = np.full(len(u), np.inf)
    for g in geoms:
        t_person = np.minimum(t_person, _ray_primitive(model, data, int(g), origin, rays))
    hit = np.isfinite(t_person)
    if not np.any(hit):
        return 0.0
    rays_hit = np.ascontiguousarray(rays[hit])
    first_geom = np.zeros(len(rays_hit), np.int32)
    first_m = np.zeros(len(rays_hit))
    mujoco.mj_multiRay(model, data, origin.astype(np.float64), rays_hit.ravel(), _CAMERA_GEOMGROUP, 1, -1,
                       first_geom, first_m, None, len(rays_hit), mujoco.mjMAXVAL)
    # Nothing hit (-1) cannot happen for a ray that meets the person, but would mean nothing is in front of them.
    shown = (first_geom < 0) | np.isin(first_geom, geoms) | (first_m >= t_person[hit] - _TIE_M)
    inside = (u[hit] >= 0) & (u[hit] < w) & (v[hit] >= 0) & (v[hit] < h)
    return float(np.count_nonzero(shown & inside)) / float(len(rays_hit))


def _ray_primitive(model: mujoco.MjModel, data: mujoco.MjData, g: int, origin: np.ndarray,
                   rays: np.ndarray) -> np.ndarray:
    """(N,) distance along each unit ray from `origin` to geom g's surface (inf where it misses), for the primitives a
    person is made of (sim/people/figure.py: boxes, capsules, ellipsoids, spheres). Vectorised over the rays: MuJoCo's
    mju_rayGeom takes one ray at a time, and mj_multiRay cannot be limited to one person's geoms. Written by hand
    for that reason: the classic slab test for boxes, a unit sphere after scaling for ellipsoids, a cylinder and two
    caps for capsules."""
    R = data.geom_xmat[g].reshape(3, 3)
    p = (origin - data.geom_xpos[g]) @ R  # the ray origin in the geom frame
    d = rays @ R  # (N, 3) directions in the geom frame
    size = model.geom_size[g]
    kind = int(model.geom_type[g])
    if kind == _BOX:
        with np.errstate(divide="ignore", invalid="ignore"):
            t0 = (-size - p) / d
            t1 = (size - p) / d
        near = np.nanmax(np.minimum(t0, t1), axis=1)
        far = np.nanmin(np.maximum(t0, t1), axis=1)
        return np.where((far >= near) & (far >= 0.0), np.maximum(near, 0.0), np.inf)
    if kind in (_ELLIPSOID, _SPHERE):
        radii = size if kind == _ELLIPSOID else np.full(3, size[0])
        return _ray_unit_sphere(p / radii, d / radii)
    if kind == _CAPSULE:
        r, half = float(size[0]), float(size[1])
        # The side: |(p + t d)_xy| = r with the hit's z within the segment.
        a = d[:, 0] ** 2 + d[:, 1] ** 2
        b = 2.0 * (p[0] * d[:, 0] + p[1] * d[:, 1])
        c = p[0] ** 2 + p[1] ** 2 - r * r
        disc = b * b - 4.0 * a * c
        with np.errstate(divide="ignore", invalid="ignore"):
            t_side = (-b - np.sqrt(disc)) / (2.0 * a)
        z = p[2] + t_side * d[:, 2]
        t_side = np.where((disc >= 0) & (a > 1e-12) & (t_side >= 0) & (np.abs(z) <= half), t_side, np.inf)
        caps = [_ray_unit_sphere((p - [0.0, 0.0, zc]) / r, d / r) for zc in (-half, half)]
        return np.minimum(t_side, np.minimum(*caps))
    raise ValueError(f"geom {model.geom(g).name!r}: people truth handles boxes, capsules, ellipsoids and spheres, "
                     f"not geom type {kind}")


def _ray_unit_sphere(p: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(N,) ray parameter t of the first hit of p + t d (t >= 0) on the unit sphere at the origin, inf if none; p (3,)
    and d (N, 3) in a frame scaled so the surface is the unit sphere (t is unchanged by the scaling)."""
    a = np.einsum("ij,ij->i", d, d)
    b = 2.0 * (d @ p)
    c = float(p @ p) - 1.0
    disc = b * b - 4.0 * a * c
    root = np.sqrt(np.maximum(disc, 0.0))
    t_near, t_far = (-b - root) / (2.0 * a), (-b + root) / (2.0 * a)
    t = np.where(t_near >= 0.0, t_near, t_far)  # from inside, the way out
    return np.where((disc >= 0.0) & (t >= 0.0), t, np.inf)

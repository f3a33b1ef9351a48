"""Ground truth: what only the simulator knows. Algorithms never receive any of it.

Per tick: robot pose, every camera's world pose, per-camera segmentation and visibility, object poses. Per world:
an occupancy grid rasterised from the collision geometry.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import mujoco
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import Pose2D
from rigbench.sim.conventions import T_world_cvcamera
from rigbench.sim.people import person_of_body


@dataclass(frozen=True, slots=True, eq=False)
class CameraVisibility:
    """What one camera's image shows, by pixel fraction."""

    static_fraction: float  # the static world (scene geometry)
    dynamic_fraction: float  # people and other moving things (not the robot itself)
    self_fraction: float  # the robot carrying the camera
    occluder: str | None  # the moving thing (actor) covering most of the image, if any
    actors: Mapping[str, float] = field(default_factory=dict)  # per moving thing (actor name): its pixel fraction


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

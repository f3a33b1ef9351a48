"""Headless rendering of a robot's cameras through MuJoCo's classic OpenGL renderer.

`TiledRenderer` is the production path (the fastest correct design measured on Mesa llvmpipe; README.md,
"Measured on this machine"): one GL context and one `MjrContext` per process, every requested camera
packed into one offscreen buffer, one `mjv_updateScene` per tick, exact per-camera frustum culling, one
`mjr_readPixels` of colour (as RGBA) for all viewports and one of depth for those that ask for it,
OpenCV / float32 post-processing. `NaiveRenderer` is the reference it is checked and benchmarked
against: one `mujoco.Renderer` per camera, depth and segmentation as extra renders.

Both return `View`s in image convention: row 0 is the top of the image, depth is metres along the optical
axis (z-depth, not ray length) with 0 where nothing lies within zfar, segmentation is the geom id (-1 for
background and for anything that is not a geom).

A GL context belongs to the thread that made it: create, use and close a renderer in one thread. Never
fork a process that holds one (spawn or forkserver instead). MUJOCO_GL is chosen by the entry point
(tests/conftest.py, the CLI) before mujoco is imported; this module never sets it.

Imports mujoco, numpy and OpenCV (and PyOpenGL, which mujoco depends on, for `trilinear=False` only).
"""

from __future__ import annotations

import ctypes
import logging
import math
import os
import threading
import time
from collections.abc import Collection, Sequence
from dataclasses import dataclass

import cv2
import mujoco
import numpy as np
import numpy.typing as npt

_LOG = logging.getLogger(__name__)

_FIXED = mujoco.mjtCamera.mjCAMERA_FIXED
_GEOM_NONE = int(mujoco.mjtGeom.mjGEOM_NONE)
_OBJ_GEOM = int(mujoco.mjtObj.mjOBJ_GEOM)
_CAT_ALL = int(mujoco.mjtCatBit.mjCAT_ALL)
_RND_SEGMENT = int(mujoco.mjtRndFlag.mjRND_SEGMENT)
_RND_IDCOLOR = int(mujoco.mjtRndFlag.mjRND_IDCOLOR)
_MAX_GEOM = 10000  # same scene capacity as mujoco.Renderer
_MAX_BUFFER_PX = 8192  # keep the packed buffer well inside llvmpipe's and drivers' framebuffer limits
# mjr_readPixels' colour format (MjrContext.readPixelFormat; the value of GL_RGBA in GL/gl.h). The
# framebuffer is RGBA8: llvmpipe copies it out as RGBA about 10x faster than it repacks it into RGB
# (0.1 against 1.2 ms for 960 x 720 here), and OpenCV drops the alpha in the grey / RGB conversion
# that runs anyway.
_GL_RGBA = 0x1908


# The stages of a TiledRenderer.render call, the keys of `TiledRenderer.seconds`:
# scene_update: mjv_updateScene and the geom fields culling reads;
# draw: per camera, its frustum culling and mjr_render, i.e. submitting the geometry (with Mesa llvmpipe the
#     calling thread also transforms and bins it here; the pixels are filled later, in llvmpipe's threads);
# raster_readback: mjr_readPixels, which waits for the pixels to be filled (llvmpipe rasterises here);
# post_process: grey / RGB conversion, the vertical flip and depth to metres;
# segmentation: the segment-id pass for the cameras that ask for it (its draw, read-back and decoding),
#     and putting the scene back for the next call.
RENDER_STAGES = ("scene_update", "draw", "raster_readback", "post_process", "segmentation")


class RenderBackendError(RuntimeError):
    """No OpenGL context could be created for offscreen rendering."""


@dataclass(frozen=True, slots=True)
class ViewRequest:
    """What to render for one camera of the model."""

    camera: str
    width_px: int
    height_px: int
    grey: bool = False  # (H, W) uint8 instead of (H, W, 3) RGB
    depth: bool = False
    segmentation: bool = False

    def __post_init__(self) -> None:
        if self.width_px <= 0 or self.height_px <= 0:
            raise ValueError(f"camera {self.camera!r}: size must be positive, got {self.width_px} x {self.height_px}")


@dataclass(frozen=True, slots=True, eq=False)
class View:
    """One rendered camera. Arrays are read-only and belong to this view."""

    camera: str
    image: npt.NDArray[np.uint8]  # (H, W) grey or (H, W, 3) RGB, row 0 = top
    depth_m: npt.NDArray[np.float32] | None  # (H, W) z-depth along the optical axis, metres; 0 = nothing within zfar
    segmentation: npt.NDArray[np.int32] | None  # (H, W) geom id, -1 = background or not a geom


def sensor_scene_option() -> mujoco.MjvOption:
    """What a camera sees: the model's visible geom groups, but no sites.

    MuJoCo's default option draws sites (groups 0-2) as small solids; those mark sensors and mounts and
    are not physical, so a simulated camera must not see them.
    """
    option = mujoco.MjvOption()
    option.sitegroup[:] = 0
    return option


def _create_gl_context(width: int, height: int) -> mujoco.GLContext:
    """Makes the process's offscreen GL context (the backend MUJOCO_GL chose at `import mujoco`)."""
    try:
        return mujoco.GLContext(width, height)
    except Exception as err:  # noqa: BLE001 - every backend fails differently (ImportError, EGLError, ...)
        raise _backend_error(err) from err


def _backend_error(err: BaseException) -> RenderBackendError:
    seen = os.environ.get("MUJOCO_GL")
    return RenderBackendError(
        f"cannot create an OpenGL context for offscreen rendering (MUJOCO_GL={seen!r}): "
        f"{type(err).__name__}: {err}. Fix: use EGL, MUJOCO_GL=egl (Debian packages libegl1 libegl-mesa0 "
        "libgl1-mesa-dri; on a GPU the NVIDIA driver's EGL), or OSMesa, MUJOCO_GL=osmesa (Debian package "
        "libosmesa6). Set MUJOCO_GL before mujoco is first imported."
    )


# ---------------------------------------------------------------------------------------------------
# Packing


@dataclass(frozen=True, slots=True)
class _Tile:
    request: ViewRequest
    camera_id: int
    x_px: int  # left column in the packed image (top-left origin)
    y_px: int  # top row in the packed image
    gl_left: int  # viewport in GL framebuffer coordinates (bottom-left origin)
    gl_bottom: int


def _shelf_pack(sizes: Sequence[tuple[int, int]], max_width: int) -> tuple[list[tuple[int, int]], int, int]:
    """Shelf packing, tallest first; a shelf stacks shorter images in columns. Returns top-left corners."""
    order = sorted(range(len(sizes)), key=lambda i: (-sizes[i][1], -sizes[i][0], i))
    shelves: list[list[int]] = []  # [y, height, x_end, column_x, column_width, column_used]
    corners: list[tuple[int, int]] = [(0, 0)] * len(sizes)
    for i in order:
        w, h = sizes[i]
        for shelf in shelves:
            y, shelf_h, x_end, col_x, col_w, col_used = shelf
            if w <= col_w and col_used + h <= shelf_h:
                corners[i] = (col_x, y + col_used)
                shelf[5] += h
                break
            if x_end + w <= max_width and h <= shelf_h:
                corners[i] = (x_end, y)
                shelf[2:6] = [x_end + w, x_end, w, h]
                break
        else:
            y = sum(s[1] for s in shelves)
            shelves.append([y, h, w, 0, w, h])
            corners[i] = (0, y)
    width = max(s[2] for s in shelves)
    height = sum(s[1] for s in shelves)
    return corners, width, height


def _pack(sizes: Sequence[tuple[int, int]]) -> tuple[list[tuple[int, int]], int, int]:
    """The smallest shelf packing over a few shelf widths (area, then the squarer one)."""
    widths = sorted((w for w, _ in sizes), reverse=True)
    candidates = {widths[0], *np.cumsum(widths).tolist()}
    best = None
    for max_width in sorted(candidates):
        corners, w, h = _shelf_pack(sizes, int(max_width))
        key = (w * h, max(w, h))
        if w <= _MAX_BUFFER_PX and h <= _MAX_BUFFER_PX and (best is None or key < best[0]):
            best = (key, corners, w, h)
    if best is None:
        raise ValueError(f"cannot pack {len(sizes)} images of sizes {list(sizes)} into {_MAX_BUFFER_PX} px")
    return best[1], best[2], best[3]


# ---------------------------------------------------------------------------------------------------
# Direct access to the scene's geoms


# The fields of mjvGeom that culling and segmentation read (mujoco/include/mujoco/mjvisualize.h, 4.0).
# `_GeomArrays` checks these offsets against the bindings at run time and falls back to per-geom access
# if a future layout differs.
_MJVGEOM_FIELDS = {
    "type": (np.int32, 0),
    "objtype": (np.int32, 8),
    "objid": (np.int32, 12),
    "segid": (np.int32, 36),
    "size": ((np.float32, 3), 40),
    "pos": ((np.float32, 3), 52),
    "modelrbound": (np.float32, 248),
}


class _GeomArrays:
    """numpy views of the fields of `scene.geoms` (one write of a type array instead of N Python calls)."""

    def __init__(self, scene: mujoco.MjvScene) -> None:
        self._scene = scene  # keeps the memory the views point into alive
        self._geoms = scene.geoms  # tuple of wrappers, built once
        self._array: np.ndarray | None = None
        self.records: np.ndarray | None = None  # whole mjvGeom records, for reordering the scene
        if len(self._geoms) >= 2:
            addr0 = self._geoms[0].size.__array_interface__["data"][0]
            stride = self._geoms[1].size.__array_interface__["data"][0] - addr0
            names = list(_MJVGEOM_FIELDS)
            dtype = np.dtype(
                {
                    "names": names,
                    "formats": [_MJVGEOM_FIELDS[n][0] for n in names],
                    "offsets": [_MJVGEOM_FIELDS[n][1] for n in names],
                    "itemsize": stride,
                }
            )
            base = addr0 - _MJVGEOM_FIELDS["size"][1]
            if stride >= dtype.itemsize and all(
                getattr(self._geoms[0], f).__array_interface__["data"][0] - base == _MJVGEOM_FIELDS[f][1]
                for f in ("size", "pos")
            ):
                raw = (ctypes.c_uint8 * (stride * len(self._geoms))).from_address(base)
                self._array = np.frombuffer(raw, dtype=dtype, count=len(self._geoms))
                self.records = np.frombuffer(raw, dtype=np.dtype((np.void, stride)), count=len(self._geoms))

    def verify(self) -> None:
        """Checks the views against the bindings on a filled scene; drops them on any mismatch."""
        if self._array is None:
            return
        n = min(self._scene.ngeom, 16)
        for i in range(n):
            g, a = self._geoms[i], self._array[i]
            same = (
                int(a["type"]) == g.type
                and int(a["objtype"]) == g.objtype
                and int(a["objid"]) == g.objid
                and int(a["segid"]) == g.segid
                and float(a["modelrbound"]) == float(g.modelrbound)
                and np.array_equal(a["pos"], g.pos)
            )
            if not same:
                _LOG.warning("mjvGeom layout differs from the expected one; using slower per-geom access")
                self._array = None
                self.records = None
                return

    def fields(self, n: int) -> dict[str, np.ndarray]:
        """Copies of type, objtype, objid, segid, pos and modelrbound of the first n scene geoms."""
        if self._array is not None:
            a = self._array[:n]
            return {k: np.array(a[k]) for k in ("type", "objtype", "objid", "segid", "pos", "modelrbound")}
        gs = self._geoms[:n]
        return {
            "type": np.array([g.type for g in gs], np.int32),
            "objtype": np.array([g.objtype for g in gs], np.int32),
            "objid": np.array([g.objid for g in gs], np.int32),
            "segid": np.array([g.segid for g in gs], np.int32),
            "pos": np.array([g.pos for g in gs], np.float32).reshape(n, 3),
            "modelrbound": np.array([g.modelrbound for g in gs], np.float32),
        }

    def set_types(self, index: np.ndarray, types: np.ndarray) -> None:
        if self._array is not None:
            self._array["type"][index] = types
            return
        for i, t in zip(index.tolist(), types.tolist(), strict=True):
            self._geoms[i].type = t


def _frustum_planes(glcam: mujoco.MjvGLCamera, aspect: float) -> np.ndarray | None:
    """The camera's view frustum as (4, 6) planes in the world frame; None for orthographic cameras (no culling).

    Column k is (n, d) of plane k with n its inward unit normal: a point p is on the inner side where
    p . n + d >= 0. The frustum is the one mjr_render builds: near/far/bottom/top from the scene camera,
    left and right from `frustum_center` and the viewport aspect ratio. Plain float arithmetic: numpy's
    per-call overhead on 3-vectors cost more than the culling it serves (0.1 ms a camera).
    """
    if glcam.orthographic:
        return None
    px, py, pz = glcam.pos.tolist()
    fx, fy, fz = glcam.forward.tolist()
    ux, uy, uz = glcam.up.tolist()
    rx, ry, rz = fy * uz - fz * uy, fz * ux - fx * uz, fx * uy - fy * ux  # right = forward x up
    near, far = glcam.frustum_near, glcam.frustum_far
    bottom, top = glcam.frustum_bottom, glcam.frustum_top
    half_w = 0.5 * aspect * (top - bottom)
    left, right = glcam.frustum_center - half_w, glcam.frustum_center + half_w
    planes = []
    # Side planes through the eye; inward normals in camera coordinates (x right, y up, z forward).
    for a, b, c in ((near, 0.0, -left), (-near, 0.0, right), (0.0, near, -bottom), (0.0, -near, top)):
        scale = 1.0 / math.sqrt(a * a + b * b + c * c)
        nx = (a * rx + b * ux + c * fx) * scale
        ny = (a * ry + b * uy + c * fy) * scale
        nz = (a * rz + b * uz + c * fz) * scale
        planes.append((nx, ny, nz, -(nx * px + ny * py + nz * pz)))
    eye_along_forward = fx * px + fy * py + fz * pz
    planes.append((fx, fy, fz, -eye_along_forward - near))
    planes.append((-fx, -fy, -fz, eye_along_forward + far))
    return np.array(planes).T


def _frustum_visible(
    glcam: mujoco.MjvGLCamera, aspect: float, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray | None:
    """Which bounding spheres touch the camera's view frustum; None for orthographic cameras (no culling).

    A sphere is culled only when it lies entirely on the outer side of one plane, so culling never removes
    a geom that could cover a pixel.
    """
    planes = _frustum_planes(glcam, aspect)
    if planes is None:
        return None
    margin = radii * (1.0 + 1e-5) + 1e-6  # float32 centres and radii: never cull on rounding
    return (centres @ planes[:3] + planes[3]).min(axis=1) >= -margin


# ---------------------------------------------------------------------------------------------------
# Renderers


def _sample_nearest_mipmap(con: mujoco.MjrContext) -> None:
    """Sets GL_LINEAR_MIPMAP_NEAREST minification on every texture of `con` (the context must be current).

    MuJoCo offers no setting for this; the call goes through PyOpenGL (a dependency of the mujoco package),
    imported here, after a context exists, so that its platform is the one MUJOCO_GL gave mujoco.
    """
    from OpenGL import GL

    for texture, kind in zip(con.texture[: con.ntexture], con.textureType[: con.ntexture], strict=True):
        target = GL.GL_TEXTURE_2D if kind == mujoco.mjtTexture.mjTEXTURE_2D else GL.GL_TEXTURE_CUBE_MAP
        GL.glBindTexture(target, int(texture))
        GL.glTexParameteri(target, GL.GL_TEXTURE_MIN_FILTER, GL.GL_LINEAR_MIPMAP_NEAREST)


def _check_requests(model: mujoco.MjModel, requests: Sequence[ViewRequest]) -> list[int]:
    if not requests:
        raise ValueError("no cameras requested")
    names = [r.camera for r in requests]
    if len(set(names)) != len(names):
        raise ValueError(f"each camera may be requested once, got {names}")
    ids = []
    for r in requests:
        cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, r.camera)
        if cid < 0:
            known = [model.camera(i).name for i in range(model.ncam)]
            raise ValueError(f"camera {r.camera!r} is not in the model; cameras: {known}")
        ids.append(cid)
    return ids


def _depth_near_far(model: mujoco.MjModel) -> tuple[np.float32, np.float32]:
    # The clip planes glFrustum receives (mjv_updateCamera: znear and zfar scaled by the model extent).
    extent = model.stat.extent
    return np.float32(model.vis.map.znear * extent), np.float32(model.vis.map.zfar * extent)


class TiledRenderer:
    """All requested cameras through one GL context, one offscreen buffer and one read-back per tick.

    The model's offscreen buffer (`<visual><global offwidth offheight>`) must be at least
    `TiledRenderer.offscreen_size(requests)`; `sim.visual.set_offscreen_size` sets it. Depth needs
    `offsamples=0` (`sim.visual.apply_sensor_visuals`): with MSAA the depth read from the colour pass is
    resolved across object edges and wrong by up to hundreds of metres there.

    Frustum culling (`cull`) is exact (identical images) as long as shadows and reflections are off, which
    the sensor visual settings guarantee; with them on, off-screen geoms can cast shadows or reflect into
    view. `front_to_back` draws each camera's geoms nearest first, which saves llvmpipe shading hidden
    fragments; it changes pixels only where surfaces are exactly coplanar (z-fighting).

    `trilinear=False` samples minified textures from the nearer mipmap level only (GL_LINEAR_MIPMAP_NEAREST)
    instead of blending the two nearest levels (GL_LINEAR_MIPMAP_LINEAR, MuJoCo's choice). Texturing is about
    half of llvmpipe's work in the office and this makes a rig step about 1.2x faster there, but it changes
    pixels where textures are minified (office rig: RMS 1.8 grey levels, 5 % of pixels by more than 3) and
    shows where the level changes as a step in sharpness. Geometry and depth are unchanged.

    `seconds` sums the wall time of every `render` call by stage (`RENDER_STAGES`).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        requests: Sequence[ViewRequest],
        *,
        cull: bool = True,
        front_to_back: bool = True,
        trilinear: bool = True,
        scene_option: mujoco.MjvOption | None = None,
    ) -> None:
        self._gl = None
        self._con = None
        camera_ids = _check_requests(model, requests)
        corners, self._width, self._height = _pack([(r.width_px, r.height_px) for r in requests])
        offwidth, offheight = model.vis.global_.offwidth, model.vis.global_.offheight
        if offwidth < self._width or offheight < self._height:
            raise ValueError(
                f"the model's offscreen buffer is {offwidth} x {offheight} but the {len(requests)} cameras pack "
                f"into {self._width} x {self._height}; set <visual><global offwidth=\"{self._width}\" "
                f"offheight=\"{self._height}\"/> (sim.visual.set_offscreen_size)"
            )
        if any(r.depth for r in requests) and model.vis.quality.offsamples > 0:
            raise ValueError(
                f"depth requested but the model multisamples (offsamples={model.vis.quality.offsamples}): depth "
                "read from an MSAA colour pass is wrong at object edges; set <visual><quality offsamples=\"0\"/> "
                "(sim.visual.apply_sensor_visuals)"
            )
        if cull and (np.any(model.light_castshadow) or np.any(model.mat_reflectance > 0)):
            _LOG.warning("culling with shadows or reflections on is not exact; apply sim.visual.apply_sensor_visuals")

        self._model = model
        self._cull = cull
        self._front_to_back = front_to_back
        self._tiles = [
            _Tile(r, cid, x, y, x, self._height - y - r.height_px)
            for r, cid, (x, y) in zip(requests, camera_ids, corners, strict=True)
        ]
        self._by_name = {t.request.camera: t for t in self._tiles}
        self._near, self._far = _depth_near_far(model)
        self._thread = threading.get_ident()

        self._gl = _create_gl_context(self._width, self._height)
        try:
            self._gl.make_current()
            self._con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        except Exception as err:  # noqa: BLE001 - a context that cannot run MuJoCo's renderer
            self._gl.free()
            self._gl = None
            raise _backend_error(err) from err
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._con)
        # Reversed Z (1 at near, 0 at far): what mujoco.Renderer uses, and the most precise far away.
        self._con.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._con.readPixelFormat = _GL_RGBA
        if not trilinear:
            _sample_nearest_mipmap(self._con)

        self._scene = mujoco.MjvScene(model, maxgeom=_MAX_GEOM)
        self._option = scene_option if scene_option is not None else sensor_scene_option()
        self._camera = mujoco.MjvCamera()
        self._camera.type = _FIXED
        self._geoms = _GeomArrays(self._scene)
        self._geoms_verified = False
        self.seconds = dict.fromkeys(RENDER_STAGES, 0.0)

        # Read-back buffers for the whole packed image, reused every tick (sub-rectangles use a prefix).
        self._rgba_buffer = np.empty(self._width * self._height * 4, np.uint8)
        self._depth_buffer = np.empty(self._width * self._height, np.float32)
        # Per camera, the grey or RGB image before its flip (OpenCV drops the alpha into it).
        self._scratch = {t.request.camera: np.empty(_image_shape(t.request), np.uint8) for t in self._tiles}

    @staticmethod
    def offscreen_size(requests: Sequence[ViewRequest]) -> tuple[int, int]:
        """(width, height) of the packed buffer: what offwidth/offheight must be at least."""
        _, width, height = _pack([(r.width_px, r.height_px) for r in requests])
        return width, height

    @property
    def layout(self) -> dict[str, tuple[int, int, int, int]]:
        """camera -> (x, y, width, height) of its image in the packed buffer, top-left origin."""
        return {t.request.camera: (t.x_px, t.y_px, t.request.width_px, t.request.height_px) for t in self._tiles}

    def render(self, data: mujoco.MjData, cameras: Collection[str] | None = None,
               segmentation: Collection[str] | None = None) -> dict[str, View]:
        """Renders the requested cameras (all, or only `cameras`: those due this tick) at `data`'s state.

        `data` must have had its kinematics computed (mj_forward or mj_step). Camera fovy is read from the
        model on every call, so zooming by editing `model.cam_fovy` takes effect at the next render.
        `segmentation`: the cameras whose segment-id pass to render this time (default: every rendered camera
        whose request asks for it; a camera whose request does not is never segmented).
        """
        self._check_usable()
        tiles = self._select(cameras)
        if not tiles:
            return {}
        m, scn, cam = self._model, self._scene, self._camera
        t_start = time.perf_counter()
        self._gl.make_current()

        cam.fixedcamid = tiles[0].camera_id
        mujoco.mjv_updateScene(m, data, self._option, None, cam, _CAT_ALL, scn)
        if not self._geoms_verified:
            self._geoms.verify()
            self._geoms_verified = True
        fields = self._geoms.fields(scn.ngeom)
        culler = (
            _Culler(scn, self._geoms, fields, cull=self._cull, front_to_back=self._front_to_back)
            if (self._cull or self._front_to_back)
            else None
        )

        t_scene = time.perf_counter()
        try:
            for tile in tiles:
                self._render_tile(data, tile, culler)
            t_drawn = time.perf_counter()
            colour_rect = _union_rect(tiles)
            # Depth only where it is asked for: its read-back costs about 1 ns a pixel, colour's 0.15.
            depth_tiles = [t for t in tiles if t.request.depth]
            depth_rect = _union_rect(depth_tiles) if depth_tiles else None
            rgba, z = self._read(colour_rect, depth_rect)
            t_read = time.perf_counter()
            views = {t.request.camera: self._post_process(t, colour_rect, rgba, depth_rect, z) for t in tiles}
            t_post = time.perf_counter()

            seg_tiles = [t for t in tiles if t.request.segmentation
                         and (segmentation is None or t.request.camera in segmentation)]
            if seg_tiles:
                segmentations = self._render_segmentation(data, seg_tiles, culler, fields)
                views = {
                    name: View(v.camera, v.image, v.depth_m, segmentations.get(name)) for name, v in views.items()
                }
        finally:
            if culler is not None:
                culler.restore()
        t_end = time.perf_counter()
        for stage, seconds in zip(
            RENDER_STAGES,
            (t_scene - t_start, t_drawn - t_scene, t_read - t_drawn, t_post - t_read, t_end - t_post),
            strict=True,
        ):
            self.seconds[stage] += seconds
        return views

    def _render_tile(self, data: mujoco.MjData, tile: _Tile, culler: _Culler | None) -> None:
        m, scn, cam = self._model, self._scene, self._camera
        cam.fixedcamid = tile.camera_id
        mujoco.mjv_updateCamera(m, data, cam, scn)
        # The headlight follows the camera: without this it stays where the first camera put it.
        mujoco.mjv_makeLights(m, data, scn)
        r = tile.request
        if culler is not None:
            culler.apply(tile.request.camera, scn.camera[0], r.width_px / r.height_px)
        mujoco.mjr_render(mujoco.MjrRect(tile.gl_left, tile.gl_bottom, r.width_px, r.height_px), scn, self._con)

    def _read(
        self, colour_rect: mujoco.MjrRect, depth_rect: mujoco.MjrRect | None
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """RGBA of `colour_rect` and depth of `depth_rect` into the reused buffers; rows are bottom-up (GL)."""
        n = colour_rect.width * colour_rect.height
        rgba = self._rgba_buffer[: 4 * n].reshape(colour_rect.height, colour_rect.width, 4)
        mujoco.mjr_readPixels(rgba, None, colour_rect, self._con)
        if depth_rect is None:
            return rgba, None
        n = depth_rect.width * depth_rect.height
        z = self._depth_buffer[:n].reshape(depth_rect.height, depth_rect.width)
        mujoco.mjr_readPixels(None, z, depth_rect, self._con)
        return rgba, z

    def _post_process(
        self,
        tile: _Tile,
        colour_rect: mujoco.MjrRect,
        rgba: np.ndarray,
        depth_rect: mujoco.MjrRect | None,
        z: np.ndarray | None,
    ) -> View:
        r = tile.request
        rgba_gl = rgba[_tile_slices(tile, colour_rect)]  # strided view, bottom-up
        scratch = self._scratch[r.camera]
        cv2.cvtColor(rgba_gl, cv2.COLOR_RGBA2GRAY if r.grey else cv2.COLOR_RGBA2RGB, dst=scratch)
        image = cv2.flip(scratch, 0)
        image.setflags(write=False)
        depth_m = None
        if r.depth and z is not None and depth_rect is not None:
            depth_m = self._linear_depth(z[_tile_slices(tile, depth_rect)])
        return View(r.camera, image, depth_m, None)

    def _linear_depth(self, z_gl: np.ndarray) -> np.ndarray:
        """Reversed-Z buffer values (mjDEPTH_ZEROFAR, rows bottom-up) to metres along the optical axis,
        top-down, in float32.

        Perspective: depth = near far / (near + z (far - near)); z = 0 is the cleared buffer (nothing
        nearer than far), reported as 0. The flip comes first: numpy's arithmetic on the contiguous copy
        runs twice as fast as on the negative-stride view.
        """
        near, far = self._near, self._far
        depth = cv2.flip(z_gl, 0)
        cleared = depth == 0.0
        depth *= far - near
        depth += near
        np.divide(near * far, depth, out=depth)
        depth[cleared] = 0.0
        depth.setflags(write=False)
        return depth

    def _render_segmentation(
        self, data: mujoco.MjData, tiles: list[_Tile], culler: _Culler | None, fields: dict[str, np.ndarray]
    ) -> dict[str, np.ndarray]:
        """A second pass with segment-id colours for the tiles that ask for it; returns geom ids."""
        scn = self._scene
        # MuJoCo 4 colours a scene geom by segid + 1 (0 = background). The table maps that colour to the
        # geom id, -1 for the background and for scene geoms that are not model geoms. Slot n + 1 is a
        # sentinel for codes outside the scene.
        n = len(fields["segid"])
        lut = np.full(n + 2, -1, np.int32)
        shown = (fields["segid"] >= 0) & (fields["objtype"] == _OBJ_GEOM)
        lut[fields["segid"][shown] + 1] = fields["objid"][shown]
        saved = (int(scn.flags[_RND_SEGMENT]), int(scn.flags[_RND_IDCOLOR]))
        scn.flags[_RND_SEGMENT] = 1
        scn.flags[_RND_IDCOLOR] = 1
        try:
            for tile in tiles:
                self._render_tile(data, tile, culler)
        finally:
            scn.flags[_RND_SEGMENT], scn.flags[_RND_IDCOLOR] = saved
        rect = _union_rect(tiles)
        rgba, _ = self._read(rect, None)
        out = {}
        for tile in tiles:
            # An RGBA pixel read as a little-endian uint32 is r | g << 8 | b << 16 | a << 24.
            code = rgba[_tile_slices(tile, rect)][::-1].view("<u4")[..., 0] & 0xFFFFFF
            np.minimum(code, n + 1, out=code)
            seg = lut[code]
            seg.setflags(write=False)
            out[tile.request.camera] = seg
        return out

    def _select(self, cameras: Collection[str] | None) -> list[_Tile]:
        if cameras is None:
            return self._tiles
        unknown = [c for c in cameras if c not in self._by_name]
        if unknown:
            raise KeyError(f"cameras {unknown} were not requested; requested: {list(self._by_name)}")
        wanted = set(cameras)
        return [t for t in self._tiles if t.request.camera in wanted]

    def _check_usable(self) -> None:
        if self._con is None:
            raise RuntimeError("render() called after close()")
        if threading.get_ident() != self._thread:
            raise RuntimeError(
                "a GL context belongs to the thread that created it: create and use the renderer in one thread"
            )

    def close(self) -> None:
        """Frees the GL resources. Idempotent; must run in the creating thread."""
        if self._con is not None and self._gl is not None and threading.get_ident() == self._thread:
            self._gl.make_current()
            self._con.free()
        self._con = None
        if self._gl is not None and threading.get_ident() == self._thread:
            self._gl.free()
        self._gl = None

    def __enter__(self) -> TiledRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown may have torn down the GL library
            pass


class _Culler:
    """Per-camera frustum culling of one scene update, and front-to-back drawing order.

    With direct access to the scene's mjvGeom records, each camera gets a scene holding only the geoms
    whose bounding sphere meets its frustum (all of them without culling), nearest first when
    `front_to_back`, then the geoms that are never culled (planes, whose rbound 0 means infinite, and
    decor); `scene.ngeom` is cut to match. Drawing near geoms first lets llvmpipe's early depth test skip
    shading hidden fragments. The order changes the output only where two surfaces are exactly coplanar
    (z-fighting, ill-defined either way); culling changes nothing. MuJoCo still sorts transparent geoms
    itself. Without direct access, culled geoms get type mjGEOM_NONE and the order stays MuJoCo's.
    """

    def __init__(
        self,
        scene: mujoco.MjvScene,
        geoms: _GeomArrays,
        fields: dict[str, np.ndarray],
        *,
        cull: bool,
        front_to_back: bool,
    ) -> None:
        self._scene = scene
        self._cull = cull
        self._front_to_back = front_to_back
        self._geoms = geoms
        self._n = len(fields["type"])
        cullable = (fields["modelrbound"] > 0) & (fields["objtype"] == _OBJ_GEOM) & (fields["type"] != _GEOM_NONE)
        self._index = np.flatnonzero(cullable)
        self._always = np.flatnonzero(~cullable)
        self._types = fields["type"][self._index]
        self._centres = fields["pos"][self._index].astype(np.float64)
        self._radii = fields["modelrbound"][self._index].astype(np.float64)
        self._records = geoms.records
        self._original = None if self._records is None else self._records[: self._n].copy()
        self._orders: dict[str, np.ndarray | None] = {}
        self._dirty = False

    def apply(self, camera: str, glcam: mujoco.MjvGLCamera, aspect: float) -> None:
        if camera not in self._orders:  # the segmentation pass reuses the colour pass's selection
            visible = _frustum_visible(glcam, aspect, self._centres, self._radii) if self._cull else None
            if self._records is None:
                self._orders[camera] = visible  # a mask for mjGEOM_NONE, or None: draw everything
            else:
                if visible is None:
                    visible = np.ones(len(self._index), bool)
                shown = self._index[visible]
                if self._front_to_back:
                    offsets = self._centres[visible] - glcam.pos
                    dist2 = np.einsum("ij,ij->i", offsets, offsets)
                    order = np.concatenate([shown[np.argsort(dist2, kind="stable")], self._always])
                else:
                    order = np.sort(np.concatenate([shown, self._always]))  # MuJoCo's own order
                self._orders[camera] = order
        order = self._orders[camera]
        if order is None:
            self.restore()
        elif self._records is not None:
            self._records[: len(order)] = self._original[order]
            self._scene.ngeom = len(order)
            self._dirty = True
        else:
            self._geoms.set_types(self._index, np.where(order, self._types, _GEOM_NONE).astype(np.int32))
            self._dirty = True

    def restore(self) -> None:
        """Puts the scene back as mjv_updateScene left it."""
        if not self._dirty:
            return
        if self._records is not None:
            self._records[: self._n] = self._original
            self._scene.ngeom = self._n
        else:
            self._geoms.set_types(self._index, self._types)
        self._dirty = False


def _image_shape(request: ViewRequest) -> tuple[int, ...]:
    """(H, W) for a grey image, (H, W, 3) for RGB."""
    size = (request.height_px, request.width_px)
    return size if request.grey else (*size, 3)


def _tile_slices(tile: _Tile, rect: mujoco.MjrRect) -> tuple[slice, slice]:
    """Rows and columns of `tile` in an image read back from `rect` (GL coordinates, rows bottom-up)."""
    r = tile.request
    bottom, left = tile.gl_bottom - rect.bottom, tile.gl_left - rect.left
    return slice(bottom, bottom + r.height_px), slice(left, left + r.width_px)


def _union_rect(tiles: Sequence[_Tile]) -> mujoco.MjrRect:
    """The GL rectangle covering all tiles: what one read-back must fetch."""
    left = min(t.gl_left for t in tiles)
    bottom = min(t.gl_bottom for t in tiles)
    right = max(t.gl_left + t.request.width_px for t in tiles)
    top = max(t.gl_bottom + t.request.height_px for t in tiles)
    return mujoco.MjrRect(left, bottom, right - left, top - bottom)


class NaiveRenderer:
    """The reference: one `mujoco.Renderer` (and GL context) per camera, depth and segmentation as extra renders.

    Same interface and output convention as `TiledRenderer`; used to check it and to benchmark against.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        requests: Sequence[ViewRequest],
        *,
        scene_option: mujoco.MjvOption | None = None,
    ) -> None:
        self._renderers: dict[str, tuple[ViewRequest, int, mujoco.Renderer]] = {}
        camera_ids = _check_requests(model, requests)
        self._option = scene_option if scene_option is not None else sensor_scene_option()
        _, self._far = _depth_near_far(model)
        for r, cid in zip(requests, camera_ids, strict=True):
            try:
                renderer = mujoco.Renderer(model, height=r.height_px, width=r.width_px)
            except ValueError:
                raise
            except Exception as err:  # noqa: BLE001 - GL backend failures come in many types
                self.close()
                raise _backend_error(err) from err
            self._renderers[r.camera] = (r, cid, renderer)

    @staticmethod
    def offscreen_size(requests: Sequence[ViewRequest]) -> tuple[int, int]:
        """(width, height) the model's offscreen buffer must be at least: the largest camera."""
        return max(r.width_px for r in requests), max(r.height_px for r in requests)

    def render(self, data: mujoco.MjData, cameras: Collection[str] | None = None) -> dict[str, View]:
        names = list(self._renderers) if cameras is None else [c for c in self._renderers if c in set(cameras)]
        if cameras is not None and len(names) != len(set(cameras)):
            unknown = sorted(set(cameras) - set(self._renderers))
            raise KeyError(f"cameras {unknown} were not requested; requested: {list(self._renderers)}")
        views = {}
        for name in names:
            r, cid, renderer = self._renderers[name]
            renderer.update_scene(data, cid, self._option)
            image = renderer.render()
            if r.grey:
                image = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
            image.setflags(write=False)
            depth_m = None
            if r.depth:
                renderer.enable_depth_rendering()
                renderer.update_scene(data, cid, self._option)
                depth_m = renderer.render()
                renderer.disable_depth_rendering()
                # mujoco.Renderer reports the cleared buffer as zfar; the View convention is 0.
                depth_m[depth_m >= self._far * np.float32(1.0 - 1e-6)] = 0.0
                depth_m.setflags(write=False)
            segmentation = None
            if r.segmentation:
                renderer.enable_segmentation_rendering()
                renderer.update_scene(data, cid, self._option)
                ids_types = renderer.render()
                renderer.disable_segmentation_rendering()
                segmentation = np.where(ids_types[..., 1] == _OBJ_GEOM, ids_types[..., 0], -1).astype(np.int32)
                segmentation.setflags(write=False)
            views[name] = View(name, image, depth_m, segmentation)
        return views

    def close(self) -> None:
        for _, _, renderer in self._renderers.values():
            renderer.close()
        self._renderers = {}

    def __enter__(self) -> NaiveRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

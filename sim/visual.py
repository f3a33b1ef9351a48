"""Visual settings chosen for simulated sensors rather than for pretty pictures.

Edits a dm_control `mjcf.RootElement` before it is compiled. The settings follow rendering measurements on
software OpenGL (Mesa llvmpipe; README.md, "Measured on this machine"): shadows, multisampling and reflections
cost up to 20x there, and MSAA also corrupts depth read from the colour pass at object edges.

Imports dm_control only; touches no physics (plane grid spacing and tessellation are rendering-only).
"""

from __future__ import annotations

from dm_control import mjcf

# <visual><quality>: no MSAA (exact depth from the colour pass, 1.9x faster), low tessellation
# (the classic renderer lights per vertex, so fewer quads are exact on flat faces with directional light).
SENSOR_QUALITY = {"offsamples": 0, "numquads": 1, "numslices": 12, "numstacks": 6}

# Ambient-only headlight: keeps images about as bright as MuJoCo's defaults while the lighting stays
# independent of the camera pose (the headlight moves with each camera; ambient has no direction).
SENSOR_HEADLIGHT = {"ambient": (0.3, 0.3, 0.3), "diffuse": (0.0, 0.0, 0.0), "specular": (0.0, 0.0, 0.0)}

# Spacing of the rendered grid of plane geoms, metres: a coarse grid means fewer quads per plane.
PLANE_GRID_M = 1.0


def apply_sensor_visuals(
    root: mjcf.RootElement, *, keep_skybox: bool = False, make_directional: bool = False
) -> None:
    """Sets the sensor visual settings on `root` in place (the list below; rationale in the module docstring).

    * every light gets castshadow="false" (shadow maps are 5-26x per camera on llvmpipe); lights keep
      their position and direction;
    * `<quality offsamples="0" numquads="1" numslices="12" numstacks="6">`;
    * headlight on, ambient .3 .3 .3, diffuse and specular 0;
    * reflectance 0 on every material (a reflective floor is a second scene pass);
    * skybox textures removed unless `keep_skybox` (a closed room never shows the sky);
    * the rendered grid of explicitly sized planes made at least `PLANE_GRID_M` coarse.

    Args:
      root: the model to edit, including anything attached to it.
      keep_skybox: keep skybox textures, for scenes where the sky is visible.
      make_directional: turn every light into a directional light (same pos and dir). Scenes that want
        camera-independent, tessellation-independent lighting declare directional lights themselves;
        this is for scenes that do not.
    """
    for light in root.find_all("light"):
        light.castshadow = "false"
        if make_directional:
            light.directional = None
            light.type = "directional"
    # Explicit attributes on every element override default classes, attached models' included.

    quality = root.visual.quality
    for key, value in SENSOR_QUALITY.items():
        setattr(quality, key, value)
    headlight = root.visual.headlight
    headlight.active = "true"
    for key, value in SENSOR_HEADLIGHT.items():
        setattr(headlight, key, value)

    for material in root.find_all("material"):
        material.reflectance = 0.0

    if not keep_skybox:
        referenced = [m.texture for m in root.find_all("material") if m.texture is not None]
        for texture in root.find_all("texture"):
            if texture.type == "skybox" and not any(texture is t for t in referenced):
                texture.remove()

    for geom in root.find_all("geom"):
        if geom.type == "plane" and geom.size is not None and len(geom.size) == 3:
            geom.size = [geom.size[0], geom.size[1], max(float(geom.size[2]), PLANE_GRID_M)]


def set_offscreen_size(root: mjcf.RootElement, width: int, height: int) -> None:
    """Sets `<visual><global offwidth offheight>`, the offscreen buffer the renderer draws into.

    Keep it exactly the size the renderer needs (`TiledRenderer.offscreen_size`): a larger buffer
    costs a little fill for nothing.
    """
    if width <= 0 or height <= 0:
        raise ValueError(f"offscreen size must be positive, got {width} x {height}")
    global_ = root.visual.get_children("global")
    global_.offwidth = int(width)
    global_.offheight = int(height)

"""How a scenario names its cameras: sensor names ("front/left", "rgbd", "cam_1"), their specs and frame rates.

Light on purpose (no mujoco): the loader uses it to check camera names in a scenario file before anything is built.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Collection

from rigbench.scenarios.spec import CameraEntry, ScenarioSpec
from rigbench.sim import presets
from rigbench.sim.cameras import CameraSpec, camera_from_hfov
from rigbench.sim.rig import RigConfig


def camera_spec(entry: CameraEntry) -> CameraSpec:
    if entry.preset == "xtion":
        # Fields the file gives explicitly override the preset's (a QVGA mode, a slower processing rate, a camera
        # turned to the side); the others keep the device's values.
        given = {k: getattr(entry, k) for k in ("rate_hz", "pitch_deg", "yaw_deg", "width_px", "height_px")
                 if k in entry.model_fields_set}
        return presets.xtion(entry.name, **given)
    if entry.preset == "floor_camera":
        # A slower rate stands for a node that processes every n-th frame, as for the Xtion.
        given = {"rate_hz": entry.rate_hz} if "rate_hz" in entry.model_fields_set else {}
        return presets.floor_camera(entry.name, preset=entry.floor_preset, **given)
    if entry.preset == "ptz_vcc50i":
        given = {"rate_hz": entry.rate_hz} if "rate_hz" in entry.model_fields_set else {}
        spec = presets.ptz_vcc50i(entry.name, hfov_deg=entry.hfov_deg, **given)
        # the head on another site than the robots' ptz_mount: a scene's rooftop bracket beside a fixed camera
        return dataclasses.replace(spec, mount=entry.mount) if "mount" in entry.model_fields_set else spec
    return camera_from_hfov(entry.name, width_px=entry.width_px, height_px=entry.height_px, hfov_deg=entry.hfov_deg,
                            rate_hz=entry.rate_hz, kind=entry.kind, depth=entry.depth, mount=entry.mount,
                            pos_m=entry.pos_m, yaw_deg=entry.yaw_deg, pitch_deg=entry.pitch_deg)


def rig_config(spec: ScenarioSpec) -> RigConfig | None:
    return RigConfig(**spec.rig.model_dump()) if spec.rig is not None else None


def camera_rates(spec: ScenarioSpec) -> dict[str, float]:
    """Every camera sensor of the scenario and its frame rate (Hz), rig cameras first in rig order."""
    out: dict[str, float] = {}
    rig = rig_config(spec)
    if rig is not None:
        for unit in rig.units:
            out[f"{unit}/left"] = rig.rate_hz
            if rig.renders_right(unit):
                out[f"{unit}/right"] = rig.rate_hz
    for cam in spec.cameras:
        out[cam.name] = camera_spec(cam).rate_hz
    return out


def resolve_camera(spec: ScenarioSpec, name: str) -> str | None:
    """The sensor name a scenario means: `front` is the front unit's left camera; other names are taken as given."""
    return resolve_in(camera_rates(spec), name)


def resolve_in(cameras: Collection[str], name: str) -> str | None:
    """`name` if it is a camera sensor, else the left camera of the rig unit called `name`, else None."""
    if name in cameras:
        return name
    if f"{name}/left" in cameras:
        return f"{name}/left"
    return None

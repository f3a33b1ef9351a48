"""The camera-selection method of a scenario: which cameras it sees, how it is built, and feeding it frames.

A scenario names the method by a registered name (spec.SELECTION_METHODS) or by an import path
`package.module:callable`; either way it is built as `factory(**params)` and must follow
`algorithms.camera_selection.SelectionPolicy`. The host hands it, at every tick where its cameras were captured,
exactly those frames: what a robot's selection node would receive.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from rigbench.algorithms.camera_selection import Selection, SelectionPolicy, load_policy
from rigbench.algorithms.types import Observation
from rigbench.scenarios.build import camera_spec, rig_config
from rigbench.scenarios.spec import ScenarioSpec
from rigbench.sim.assets import scenes_dir

DEFAULT_WINDOW_S = 2.0


def camera_rates(spec: ScenarioSpec) -> dict[str, float]:
    """Every camera sensor of the scenario and its frame rate (Hz)."""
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
    rates = camera_rates(spec)
    if name in rates:
        return name
    if f"{name}/left" in rates:
        return f"{name}/left"
    return None


def selection_cameras(spec: ScenarioSpec) -> tuple[str, ...]:
    """The cameras the method chooses among, in rig order (ties are broken in this order)."""
    sel = spec.selection
    if sel is not None and sel.cameras is not None:
        resolved = [resolve_camera(spec, c) for c in sel.cameras]
        return tuple(c for c in resolved if c is not None)
    if spec.rig is not None:
        return tuple(f"{u}/left" for u in spec.rig.units)
    return tuple(c.name for c in spec.cameras)


def selection_rate_hz(spec: ScenarioSpec) -> float:
    cameras = selection_cameras(spec)
    rates = camera_rates(spec)
    return min(rates[c] for c in cameras) if cameras else 0.0


def method_params(spec: ScenarioSpec) -> dict[str, Any]:
    """The method's parameters, with a relative template_path resolved against scenes/ (where templates live)."""
    params = dict(spec.selection.params) if spec.selection is not None else {}
    template = params.get("template_path")
    if isinstance(template, str) and not Path(template).is_absolute():
        params["template_path"] = str(scenes_dir() / template)
    return params


def window_s(spec: ScenarioSpec) -> float:
    """The time window the oracle averages over: the scenario's, else the method's own, else 2 s."""
    if spec.oracle.window_s is not None:
        return spec.oracle.window_s
    params = spec.selection.params if spec.selection is not None else {}
    return float(params.get("window_s", DEFAULT_WINDOW_S))


def segment_s(spec: ScenarioSpec) -> float:
    if spec.oracle.segment_s is not None:
        return spec.oracle.segment_s
    params = spec.selection.params if spec.selection is not None else {}
    return float(params.get("segment_s", DEFAULT_WINDOW_S))


def build_policy(spec: ScenarioSpec) -> SelectionPolicy:
    return load_policy(spec.selection.import_path, method_params(spec))


class SelectionHost:
    """Feeds the method the frames of its cameras, tick by tick, and keeps what it decided."""

    def __init__(self, spec: ScenarioSpec) -> None:
        self.cameras = selection_cameras(spec)
        self.main_camera = resolve_camera(spec, spec.selection.main_camera)
        self.rate_hz = selection_rate_hz(spec)
        self.policy = build_policy(spec)
        self.policy.reset(self.cameras, self.main_camera, self.rate_hz)

    def step(self, obs: Observation) -> Selection | None:
        frames: Mapping = {c: obs.frames[c] for c in self.cameras if c in obs.frames}
        if not frames:
            return None
        selection = self.policy.step(frames)
        self.main_camera = selection.main_camera
        return selection

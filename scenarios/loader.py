"""Loading scenario files: one place, strict. Every error names the file and the field."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from scenarios.errors import ScenarioError
from scenarios.scoring import SCORER_METRICS
from scenarios.spec import ScenarioSpec
from sim.assets import AssetError, scene_path
from sim.rig import RigConfig, RigConfigError

SUITES_DIR = Path(__file__).resolve().parent / "suites"


def scenario_names() -> list[str]:
    return sorted(p.relative_to(SUITES_DIR).with_suffix("").as_posix() for p in SUITES_DIR.rglob("*.yaml"))


def resolve(name_or_path: str) -> Path:
    """A scenario name (`drive/office_loop`) or a path to a YAML file."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        return path
    candidate = SUITES_DIR / f"{name_or_path}.yaml"
    if candidate.is_file():
        return candidate
    raise ScenarioError(name_or_path, "scenario", f"no such scenario file or name; known: {', '.join(scenario_names())}")


def _field(loc: Sequence[Any]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def apply_overrides(data: dict[str, Any], overrides: Sequence[str], file: str) -> dict[str, Any]:
    """`key.sub=value` assignments; the value is parsed as YAML (numbers, lists, booleans)."""
    for item in overrides:
        if "=" not in item:
            raise ScenarioError(file, item, "an override must look like key.subkey=value")
        key, raw = item.split("=", 1)
        parts = key.strip().split(".")
        node = data
        for part in parts[:-1]:
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                raise ScenarioError(file, key, f"{part!r} is not a mapping, cannot set a key inside it")
            node = child
        node[parts[-1]] = yaml.safe_load(raw)
    return data


def _scene_sites(scene: str) -> set[str]:
    root = ET.parse(scene_path(scene)).getroot()
    return {el.get("name") for el in root.iter("site") if el.get("name")}


def load(name_or_path: str, overrides: Sequence[str] = ()) -> ScenarioSpec:
    path = resolve(name_or_path)
    file = str(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ScenarioError(file, "(yaml)", f"not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise ScenarioError(file, "(top level)", "expected a mapping of fields")
    data = apply_overrides(data, overrides, file)
    try:
        spec = ScenarioSpec.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        raise ScenarioError(file, _field(err["loc"]), f"{msg} (got {err.get('input')!r})"[:400]) from None
    _check_semantics(spec, file)
    return spec


def _check_semantics(spec: ScenarioSpec, file: str) -> None:
    try:
        scene_path(spec.world.scene)
    except AssetError as exc:
        raise ScenarioError(file, "world.scene", str(exc)) from None
    if spec.rig is not None:
        try:
            RigConfig(**spec.rig.model_dump())
        except RigConfigError as exc:
            raise ScenarioError(file, "rig", str(exc)) from None
        if spec.world.robot is None:
            raise ScenarioError(file, "rig", "a rig needs a robot (world.robot is null)")
    known = SCORER_METRICS[spec.scorer]
    for i, criterion in enumerate(spec.criteria):
        if criterion.metric not in known:
            raise ScenarioError(file, f"criteria[{i}].metric",
                                f"{criterion.metric!r} is not a metric of scorer {spec.scorer!r}; known: {sorted(known)}")
    motion = spec.motion
    if motion.kind == "waypoints" and isinstance(motion.waypoints, str):
        sites = sorted(s for s in _scene_sites(spec.world.scene) if s.startswith(motion.waypoints))
        if not sites:
            raise ScenarioError(file, "motion.waypoints",
                                f"scene {spec.world.scene!r} has no sites starting with {motion.waypoints!r}")
    if motion.kind != "stand" and spec.world.robot is None:
        raise ScenarioError(file, "motion.kind", "a moving scenario needs a robot")

"""Loading scenario files: one place, strict. Every error names the file and the field."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.scoring import SCORER_METRICS
from rigbench.scenarios.spec import SELECTION_METHODS, ScenarioSpec
from rigbench.sim.assets import AssetError, scene_path
from rigbench.sim.rig import RigConfig, RigConfigError

SUITES_DIR = Path(__file__).resolve().parent / "suites"  # package data of rigbench.scenarios


def scenario_names() -> list[str]:
    # `<name>.suite.yaml` files are batch suites (scenarios.batch.plan), not scenarios.
    return sorted(p.relative_to(SUITES_DIR).with_suffix("").as_posix() for p in SUITES_DIR.rglob("*.yaml")
                  if not p.name.endswith(".suite.yaml"))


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


def _override_path(key: str) -> list[str | int]:
    """`people.persons[0].start_s` or `people.persons.0.start_s` -> ["people", "persons", 0, "start_s"]."""
    out: list[str | int] = []
    for part in key.strip().split("."):
        name, *indices = part.replace("]", "").split("[")
        if name:
            out.append(int(name) if name.isdigit() else name)
        out += [int(i) for i in indices]
    return out


def apply_overrides(data: dict[str, Any], overrides: Sequence[str], file: str) -> dict[str, Any]:
    """`key.sub=value` assignments (list items by index: `key[0].sub` or `key.0.sub`); the value is parsed as YAML
    (numbers, lists, booleans)."""
    for item in overrides:
        if "=" not in item:
            raise ScenarioError(file, item, "an override must look like key.subkey=value")
        key, raw = item.split("=", 1)
        try:
            parts = _override_path(key)
        except ValueError:
            raise ScenarioError(file, key, "list indices must be integers, as in key[0].sub") from None
        node: Any = data
        for part in parts[:-1]:
            if isinstance(part, int):
                if not isinstance(node, list) or not -len(node) <= part < len(node):
                    raise ScenarioError(file, key, f"no list item [{part}] to set a key inside")
                node = node[part]
                continue
            if not isinstance(node, dict):
                raise ScenarioError(file, key, f"{part!r} is not a mapping, cannot set a key inside it")
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            node = child
        last = parts[-1]
        if isinstance(last, int) != isinstance(node, list):
            raise ScenarioError(file, key, "an index needs a list, a name needs a mapping")
        if isinstance(last, int) and not -len(node) <= last < len(node):
            raise ScenarioError(file, key, f"no list item [{last}]")
        node[last] = yaml.safe_load(raw)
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
    _check_selection(spec, file)
    _check_people(spec, file)


def _scene_bodies(scene: str) -> set[str]:
    root = ET.parse(scene_path(scene)).getroot()
    return {el.get("name") for el in root.iter("body") if el.get("name")}


def _check_people(spec: ScenarioSpec, file: str) -> None:
    from rigbench.scenarios.selection import resolve_camera

    sites = _scene_sites(spec.world.scene)
    bodies = _scene_bodies(spec.world.scene)
    names = set()
    for i, person in enumerate(spec.people.persons):
        where = f"people.persons[{i}]"
        if person.name in names:
            raise ScenarioError(file, f"{where}.name", f"person name {person.name!r} is used twice")
        names.add(person.name)
        if isinstance(person.start, str) and person.start not in sites:
            raise ScenarioError(file, f"{where}.start", f"scene {spec.world.scene!r} has no site {person.start!r}; "
                                f"sites: {sorted(sites)}")
        for j, action in enumerate(person.actions):
            field = f"{where}.actions[{j}]"
            to = getattr(action, "to", None)
            if isinstance(to, str) and to not in sites:
                raise ScenarioError(file, f"{field}.to", f"scene {spec.world.scene!r} has no site {to!r}")
            for key in ("to_camera", "face_camera", "camera"):
                camera = getattr(action, key, None)
                if camera is not None and resolve_camera(spec, camera) is None:
                    raise ScenarioError(file, f"{field}.{key}", f"the scenario has no camera {camera!r}")
            body = getattr(action, "body", None)
            if body is not None and body not in bodies:
                raise ScenarioError(file, f"{field}.body", f"scene {spec.world.scene!r} has no body {body!r}; "
                                    f"bodies: {sorted(bodies)}")


def _check_selection(spec: ScenarioSpec, file: str) -> None:
    from rigbench.algorithms.camera_selection import PolicyLoadError, load_policy, resolve_factory
    from rigbench.scenarios.selection import camera_rates, method_params, resolve_camera, selection_cameras, selection_rate_hz

    sel = spec.selection
    if spec.scorer in ("camera_switch", "camera_select") and sel is None:
        raise ScenarioError(file, "selection", f"scorer {spec.scorer!r} scores a camera-selection method: give "
                            "selection.method (a registered name or package.module:callable)")
    if sel is None:
        return
    known = sorted(camera_rates(spec))
    for i, camera in enumerate(sel.cameras or ()):
        if resolve_camera(spec, camera) is None:
            raise ScenarioError(file, f"selection.cameras[{i}]", f"the scenario has no camera {camera!r}; "
                                f"cameras: {known}")
    cameras = selection_cameras(spec)
    main = resolve_camera(spec, sel.main_camera)
    if main is None or main not in cameras:
        raise ScenarioError(file, "selection.main_camera", f"{sel.main_camera!r} is not one of the selection's "
                            f"cameras {list(cameras)} (the rig has units {list(spec.rig.units) if spec.rig else []})")
    try:
        resolve_factory(sel.import_path)
    except PolicyLoadError as exc:
        raise ScenarioError(file, "selection.method", f"{exc}; registered methods: {sorted(SELECTION_METHODS)}") \
            from None
    rate_hz = selection_rate_hz(spec)
    frame_s = 1.0 / rate_hz
    params = method_params(spec)
    for key in ("segment_s", "window_s"):
        value = params.get(key)
        if value is not None and (not isinstance(value, (int, float)) or value < frame_s):
            raise ScenarioError(file, f"selection.params.{key}", f"{value!r} is shorter than one frame "
                                f"({frame_s:.4g} s at {rate_hz:g} Hz)")
    for key, value in (("oracle.segment_s", spec.oracle.segment_s), ("oracle.window_s", spec.oracle.window_s)):
        if value is not None and value < frame_s:
            raise ScenarioError(file, key, f"{value!r} is shorter than one frame ({frame_s:.4g} s at {rate_hz:g} Hz)")
    template = params.get("template_path")
    if template is not None and not Path(template).is_file():
        raise ScenarioError(file, "selection.params.template_path", f"no template image at {template} "
                            "(relative paths are taken from scenes/)")
    try:  # building the method checks its parameters (names, types, ranges) before anything runs
        load_policy(sel.import_path, params)
    except (PolicyLoadError, ValueError, TypeError) as exc:
        raise ScenarioError(file, "selection.params", str(exc)) from None


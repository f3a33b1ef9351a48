"""Loading scenario files: one place, strict. Every error names the file and the field."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from rigbench.scenarios import yamlsafe
from rigbench.scenarios.cameras import resolve_camera
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families import FAMILIES, Family, FamilyRegistry, UnknownScorerError
from rigbench.scenarios.families.base import LoadOptions
from rigbench.scenarios.spec import ScenarioSpec
from rigbench.scenarios.yamlsafe import short_repr
from rigbench.sim.assets import AssetError, scene_path
from rigbench.sim.rig import RigConfig, RigConfigError

SUITES_DIR = Path(__file__).resolve().parent / "suites"  # package data of rigbench.scenarios


def scenario_names() -> list[str]:
    # `<name>.suite.yaml` files are batch suites (scenarios.batch.plan), not scenarios.
    return sorted(p.relative_to(SUITES_DIR).with_suffix("").as_posix() for p in SUITES_DIR.rglob("*.yaml")
                  if not p.name.endswith(".suite.yaml"))


def resolve(name_or_path: str) -> Path:
    """A scenario name (its path under scenarios/suites/ without .yaml) or a path to a YAML file."""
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
    (numbers, lists, booleans). An error names the override (`--set key=...`), not a line of the file."""
    for item in overrides:
        where = f"--set {short_repr(item)[1:-1]}"
        key, sep, raw = item.partition("=")
        if not sep or not key.strip():
            raise ScenarioError(file, where, "an override must look like key.subkey=value")
        if any(not segment.strip() for segment in key.split(".")):
            raise ScenarioError(file, where, "empty key between dots; an override must look like key.subkey=value")
        try:
            parts = _override_path(key)
        except ValueError:
            raise ScenarioError(file, where, "list indices must be integers, as in key[0].sub") from None
        try:
            value = yamlsafe.load_text(raw)
        except yaml.YAMLError as exc:
            raise ScenarioError(file, where, f"the value is not valid YAML: {short_repr(str(exc))}") from None
        node: Any = data
        for part in parts[:-1]:
            if isinstance(part, int):
                if not isinstance(node, list) or not -len(node) <= part < len(node):
                    raise ScenarioError(file, where, f"no list item [{part}] to set a key inside")
                node = node[part]
                continue
            if not isinstance(node, dict):
                raise ScenarioError(file, where, f"{part!r} is inside a {type(node).__name__}, not a mapping")
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            node = child
        last = parts[-1]
        if isinstance(last, int):
            if not isinstance(node, list) or not -len(node) <= last < len(node):
                raise ScenarioError(file, where, f"no list item [{last}] to set")
        elif not isinstance(node, dict):
            raise ScenarioError(file, where, f"cannot set {last!r} inside a {type(node).__name__}: not a mapping")
        node[last] = value
    return data


def _non_finite(value: Any, path: tuple[Any, ...] = ()) -> tuple[Any, ...] | None:
    """The path of the first NaN or infinite number anywhere in the data, or None."""
    if isinstance(value, float) and not math.isfinite(value):
        return path
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, (list, tuple)):
        items = enumerate(value)
    else:
        return None
    for key, child in items:
        found = _non_finite(child, (*path, key))
        if found is not None:
            return found
    return None


def _scene_sites(scene: str) -> set[str]:
    root = ET.parse(scene_path(scene)).getroot()
    return {el.get("name") for el in root.iter("site") if el.get("name")}


def _validation_error(file: str, exc: ValidationError, prefix: Sequence[Any] = ()) -> ScenarioError:
    err = exc.errors()[0]
    msg = err["msg"]
    if err["type"] == "extra_forbidden":
        msg = "unknown key"
    return ScenarioError(file, _field([*prefix, *err["loc"]]), f"{msg} (got {short_repr(err.get('input'))})")


def _sections(spec: ScenarioSpec, family: Family, file: str) -> dict[str, Any]:
    """The family's sections validated with its models; a top-level key no section claims is an unknown key."""
    raw = spec.sections
    for key in raw:
        if key not in family.sections:
            raise ScenarioError(file, key, f"unknown key (got {short_repr(raw[key])})"
                                + (f"; family {family.name!r} has sections {sorted(family.sections)}"
                                   if family.sections else ""))
    out: dict[str, Any] = {}
    for key, section in family.sections.items():
        if key not in raw or raw[key] is None:
            out[key] = None if section.required else section.model()
            continue
        try:
            out[key] = section.model.model_validate(raw[key])
        except ValidationError as exc:
            raise _validation_error(file, exc, (key,)) from None
    return out


def load(name_or_path: str, overrides: Sequence[str] = (), *, families: FamilyRegistry = FAMILIES,
         allow_plugins: bool = True) -> ScenarioSpec:
    """A scenario file (or name) with `--set` overrides, validated: the common sections, then the family's.

    With allow_plugins=False a file naming a module outside rigbench (a user's method) is refused without importing
    it; with True that module is imported, which runs its code (as running a Python script that imports it would).

    Raises:
      ScenarioError: names the file, the field and what was expected (exit code 2 at the command line).
    """
    path = resolve(name_or_path)
    file = str(path)
    try:
        data = yamlsafe.load_bytes(path.read_bytes())
    except OSError as exc:
        raise ScenarioError(file, "(file)", f"cannot be read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(file, "(file)", f"not UTF-8 text (byte {exc.start}: {exc.object[exc.start:exc.start + 1]!r})"
                            ) from None
    except yaml.YAMLError as exc:
        raise ScenarioError(file, "(yaml)", f"not valid YAML: {short_repr(str(exc))}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ScenarioError(file, "(top level)", "expected a mapping of fields")
    data = apply_overrides(data, overrides, file)
    bad = _non_finite(data)
    if bad is not None:
        raise ScenarioError(file, _field(bad), "NaN and infinite numbers are not allowed")
    try:
        spec = ScenarioSpec.model_validate(data)
    except ValidationError as exc:
        raise _validation_error(file, exc) from None
    try:
        family = families.for_scorer(spec.scorer)
    except UnknownScorerError as exc:
        raise ScenarioError(file, "scorer", str(exc)) from None
    spec = spec.with_sections(_sections(spec, family, file))
    _check_semantics(spec, file, family)
    family.validate(spec, file, LoadOptions(allow_plugins=allow_plugins))
    _check_people(spec, file)
    return spec


def _check_semantics(spec: ScenarioSpec, file: str, family: Family) -> None:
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
    known = {m.name for m in family.metrics(spec.scorer)}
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


def _scene_bodies(scene: str) -> set[str]:
    root = ET.parse(scene_path(scene)).getroot()
    return {el.get("name") for el in root.iter("body") if el.get("name")}


def _check_people(spec: ScenarioSpec, file: str) -> None:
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

"""Loading scenario files: one place, strict. Every error names the file and the field.

The structural stage (pydantic: the common sections, then every section of the scenario's family) reports every
mistake at once, as one ScenarioErrors: each with the file, the line and column where the field is written (or the
`--set` override it came from), the field path, what was expected and what was found. The semantic checks after it
(the scene exists, criteria name metrics, the family's cross-section checks) stop at the first.
"""

from __future__ import annotations

import functools
import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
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


MAX_LISTED = 50  # distinct mistakes that str(ScenarioErrors) lists (all are in .errors)
_INDEX = re.compile(r"\[\d+\]")


@dataclass(frozen=True, slots=True)
class FieldError:
    """One mistake of a scenario file. line and column (1-based) say where the field is written, or are None when
    the value came from an override (`location` is then `--set key=value`) or has no place in the file."""

    file: str
    field: str
    message: str
    line: int | None = None
    column: int | None = None
    location: str | None = None  # "12:5", "--set key=value", or None
    expected: str | None = None
    got: str | None = None

    def __str__(self) -> str:
        where = f"{self.file}:{self.location}" if self.line is not None else (
            f"{self.file}: {self.location}" if self.location else self.file)
        return f"{where}: {self.field}: {self.message}"


class ScenarioErrors(ScenarioError):
    """Several mistakes of one file, all listed (str: one per line, after a line naming the file and how many).
    `.field` and `.message` are the first's, as for a single ScenarioError."""

    def __init__(self, file: str, errors: Sequence[FieldError]) -> None:
        self.errors = list(errors)
        first = self.errors[0]
        ValueError.__init__(self)
        self.file, self.field, self.message = file, first.field, first.message
        self.line, self.column, self.location = first.line, first.column, first.location

    def __reduce__(self):  # noqa: ANN204 - picklable (a batch worker may send it to its parent)
        return type(self), (self.file, self.errors)

    def __str__(self) -> str:
        # Bounded whatever the file: the same mistake repeated (a list of 100,000 bad items) is listed once, with a
        # count, and at most MAX_LISTED distinct mistakes are listed.
        groups: dict[tuple[str, str, str | None], list[FieldError]] = {}
        for error in self.errors:
            key = (_INDEX.sub("[*]", error.field), error.message.split(" (", 1)[0], error.expected)
            groups.setdefault(key, []).append(error)
        n = len(self.errors)
        lines = [f"{self.file}: {n} error{'s' if n > 1 else ''}:"]
        for (pattern, _, _), similar in list(groups.items())[:MAX_LISTED]:
            lines.append(str(similar[0]))
            if len(similar) > 1:
                lines.append(f"  ... and {len(similar) - 1} more like it ({short_repr(pattern)[1:-1]})")
        if len(groups) > MAX_LISTED:
            lines.append(f"  ... and {sum(len(g) for g in list(groups.values())[MAX_LISTED:])} more errors")
        return "\n".join(lines)


def apply_overrides(data: dict[str, Any], overrides: Sequence[str], file: str,
                    sources: dict[tuple[Any, ...], str] | None = None) -> dict[str, Any]:
    """`key.sub=value` assignments (list items by index: `key[0].sub` or `key.0.sub`); the value is parsed as YAML
    (numbers, lists, booleans). An error names the override (`--set key=...`), not a line of the file.

    sources, when given, receives path -> `--set key=value` for every value set, so that a later error in one is
    named as that override."""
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
        if sources is not None:
            sources[tuple(parts)] = where
    return data


def _non_finite(value: Any, path: tuple[Any, ...] = (), found: list | None = None) -> list[tuple[Any, ...]]:
    """The paths of every NaN or infinite number anywhere in the data, in document order."""
    found = [] if found is None else found
    if isinstance(value, float) and not math.isfinite(value):
        found.append(path)
    elif isinstance(value, dict):
        for key, child in value.items():
            _non_finite(child, (*path, key), found)
    elif isinstance(value, (list, tuple)):
        for i, child in enumerate(value):
            _non_finite(child, (*path, i), found)
    return found


def _scene_sites(scene: str) -> frozenset[str]:
    return _scene_names(scene)[0]


def _scene_bodies(scene: str) -> frozenset[str]:
    return _scene_names(scene)[1]


def _scene_geoms(scene: str) -> frozenset[str]:
    return _scene_names(scene)[2]


def _scene_lights(scene: str) -> frozenset[str]:
    return _scene_names(scene)[3]


def _scene_names(scene: str) -> tuple[frozenset[str], ...]:
    """(site, body, geom, light) names of a scene's MJCF: parsed once per file version, not once per check."""
    path = scene_path(scene)
    return _parse_scene_names(str(path), path.stat().st_mtime_ns)


@functools.lru_cache(maxsize=32)
def _parse_scene_names(path: str, mtime_ns: int) -> tuple[frozenset[str], ...]:
    root = ET.parse(path).getroot()
    return tuple(frozenset(el.get("name") for el in root.iter(tag) if el.get("name"))
                 for tag in ("site", "body", "geom", "light"))


class _Places:
    """Where a data path is written: a line and column of the file (the nearest written ancestor), or the `--set`
    override that set it (or one of its ancestors; the last override wins)."""

    def __init__(self, text: str | None, sources: dict[tuple[Any, ...], str]) -> None:
        self._text, self._marks = text, None
        self._sources = sources

    def _data_path(self, data: Any, loc: Sequence[Any]) -> tuple[Any, ...]:
        # pydantic's loc holds union and tag names ('str', 'tuple[float, float]', 'stand') that are not in the data
        path: list[Any] = []
        node = data
        for part in loc:  # a part the data does not have (a union member's name, a missing key) is skipped
            if isinstance(node, dict) and part in node:
                node = node[part]
            elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
                node = node[part]
            else:
                continue
            path.append(part)
        return tuple(path)

    def error(self, file: str, data: Any, loc: Sequence[Any], field: str, message: str, *,
              expected: str | None = None, got: str | None = None) -> FieldError:
        path = self._data_path(data, loc)
        for n in range(len(path), -1, -1):
            if path[:n] in self._sources:
                return FieldError(file, field, message, location=self._sources[path[:n]], expected=expected, got=got)
        if self._marks is None:
            try:
                self._marks = yamlsafe.compose_marks(self._text) if self._text is not None else {}
            except yaml.YAMLError:
                self._marks = {}
        for n in range(len(path), -1, -1):
            if path[:n] in self._marks:
                line, column = self._marks[path[:n]]
                return FieldError(file, field, message, line, column, f"{line}:{column}", expected, got)
        return FieldError(file, field, message, expected=expected, got=got)


_EXPECTED_PREFIX = "Input should be "


def _pydantic_errors(file: str, exc: ValidationError, data: Any, places: _Places,
                     prefix: Sequence[Any] = ()) -> list[FieldError]:
    """Every error of a pydantic validation, each placed in the file (or on its override)."""
    out = []
    for err in exc.errors():
        loc = [*prefix, *err["loc"]]
        got = short_repr(err.get("input"))
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg, expected = "unknown key", "a key the section defines"
        elif msg.startswith(_EXPECTED_PREFIX):
            expected = msg[len(_EXPECTED_PREFIX):]
            kind = err["type"]
            msg = ("wrong type" if kind.endswith(("_type", "_parsing")) or kind in ("dict_type", "list_type")
                   else "not one of the choices" if kind in ("literal_error", "enum")
                   else "out of range" if kind.startswith(("greater_than", "less_than")) else "invalid value")
        else:
            expected = None
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        message = f"{msg} (expected {expected}, got {got})" if expected else f"{msg} (got {got})"
        out.append(places.error(file, data, loc, _field(loc), message, expected=expected, got=got))
    return out


def _sections(spec: ScenarioSpec, family: Family, file: str) -> dict[str, Any]:
    """The family's sections validated with its models; a top-level key no section claims is an unknown key."""
    out, errors = _family_sections(spec.sections, family, file, _Places(None, {}))
    if errors:
        raise ScenarioErrors(file, errors)
    return out


def _family_sections(raw: dict[str, Any], family: Family, file: str,
                     places: _Places) -> tuple[dict[str, Any], list[FieldError]]:
    """The family's sections validated, and every error found in them (unknown top-level keys first)."""
    errors: list[FieldError] = []
    for key in raw:
        if key not in family.sections:
            expected = (f"a common section or one of family {family.name!r}'s {sorted(family.sections)}"
                        if family.sections else f"a common section (family {family.name!r} adds none)")
            errors.append(places.error(file, raw, [key], key,
                                       f"unknown key (expected {expected}, got {short_repr(raw[key])})",
                                       expected=expected, got=short_repr(raw[key])))
    out: dict[str, Any] = {}
    for key, section in family.sections.items():
        if key not in raw or raw[key] is None:
            out[key] = None if section.required else section.model()
            continue
        try:
            out[key] = section.model.model_validate(raw[key])
        except ValidationError as exc:
            errors += _pydantic_errors(file, exc, raw, places, (key,))
    return out, errors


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
        raw_bytes = path.read_bytes()
        data = yamlsafe.load_bytes(raw_bytes)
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
    sources: dict[tuple[Any, ...], str] = {}
    data = apply_overrides(data, overrides, file, sources)
    places = _Places(raw_bytes.decode("utf-8"), sources)
    bad = _non_finite(data)
    if bad:
        raise ScenarioErrors(file, [places.error(file, data, p, _field(p), "NaN and infinite numbers are not allowed",
                                                 expected="a finite number") for p in bad])
    spec, sections, errors = _validate_structure(data, families, file, places)
    if errors:
        raise ScenarioErrors(file, errors)
    family = families.for_scorer(spec.scorer)
    spec = spec.with_sections(sections)
    _check_semantics(spec, file, family)
    family.validate(spec, file, LoadOptions(allow_plugins=allow_plugins))
    _check_people(spec, file)
    _check_lighting(spec, file)
    _check_objects(spec, file)
    return spec


def _validate_structure(data: dict[str, Any], families: FamilyRegistry, file: str, places: _Places
                        ) -> tuple[ScenarioSpec | None, dict[str, Any], list[FieldError]]:
    """The pydantic stage, every error at once: the common sections, the scorer, and the family's sections (those
    of the family the scorer names, checked even when the common sections have mistakes)."""
    errors: list[FieldError] = []
    spec = None
    try:
        spec = ScenarioSpec.model_validate(data)
    except ValidationError as exc:
        errors += _pydantic_errors(file, exc, data, places)
    scorer = data.get("scorer", ScenarioSpec.model_fields["scorer"].default)
    if not isinstance(scorer, str):
        return spec, {}, errors  # pydantic said so
    try:
        family = families.for_scorer(scorer)
    except UnknownScorerError as exc:
        errors.append(places.error(file, data, ["scorer"], "scorer", str(exc),
                                   expected=f"one of {families.scorers()}", got=short_repr(scorer)))
        return spec, {}, errors
    common = set(ScenarioSpec.model_fields)
    raw = {k: v for k, v in data.items() if k not in common}
    sections, section_errors = _family_sections(raw, family, file, places)
    return spec, sections, errors + section_errors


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


def _check_objects(spec: ScenarioSpec, file: str) -> None:
    if not spec.objects:
        return
    from rigbench.sim.objects import OBJECT_KINDS  # dm_control: paid only by scenarios that place objects

    names: set[str] = set()
    for i, obj in enumerate(spec.objects):
        if obj.kind not in OBJECT_KINDS:
            raise ScenarioError(file, f"objects[{i}].kind",
                                f"no object kind {obj.kind!r}; kinds: {', '.join(OBJECT_KINDS)}")
        if obj.name in names:
            raise ScenarioError(file, f"objects[{i}].name", f"object name {obj.name!r} is used twice")
        names.add(obj.name)


def _check_lighting(spec: ScenarioSpec, file: str) -> None:
    lights = _scene_lights(spec.world.scene)
    for i, step in enumerate(spec.world.lighting):
        if step.light not in lights:
            raise ScenarioError(file, f"world.lighting[{i}].light", f"scene {spec.world.scene!r} has no light "
                                f"{step.light!r}; its named lights: {sorted(lights) or 'none'}")
        if step.at_s >= spec.duration_s:
            raise ScenarioError(file, f"world.lighting[{i}].at_s", f"{step.at_s:g} s is not within the run "
                                f"({spec.duration_s:g} s)")


def _check_people(spec: ScenarioSpec, file: str) -> None:
    sites = _scene_sites(spec.world.scene)
    bodies = _scene_bodies(spec.world.scene)
    geoms = _scene_geoms(spec.world.scene)
    names = set()
    for i, person in enumerate(spec.people.persons):
        where = f"people.persons[{i}]"
        if person.name in names:
            raise ScenarioError(file, f"{where}.name", f"person name {person.name!r} is used twice")
        names.add(person.name)
        if isinstance(person.start, str) and person.start not in sites:
            raise ScenarioError(file, f"{where}.start", f"scene {spec.world.scene!r} has no site {person.start!r}; "
                                f"sites: {sorted(sites)}")
        down: int | None = None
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
            if action.do == "lie_down" and action.bench not in geoms:
                benches = sorted(g for g in geoms if g.startswith("bench"))
                raise ScenarioError(file, f"{field}.bench", f"scene {spec.world.scene!r} has no geom {action.bench!r}; "
                                    f"benches: {benches or 'none'}")
            # sim/people/script.py check_sequence's rule, here so that a file breaking it exits 2 before any build
            if down is not None and action.do not in ("stand", "wait_until", "get_up"):
                raise ScenarioError(file, f"{field}.do", f"the person is lying down (action {down}); only stand, "
                                    "wait_until or get_up can follow")
            if action.do in ("fall", "lie_down"):
                down = j
            elif action.do == "get_up":
                if down is None:
                    raise ScenarioError(file, f"{field}.do", "get_up needs a fall or a lie_down before it")
                down = None

"""A batch plan: suite (or scenario files) x seeds x overrides, expanded into runs with stable ids.

Nothing here loads a scenario: a file that fails to load is an errored run, found by the worker that runs it,
not a reason to abort the plan. Only bad command-line input (an unknown suite, bad seed syntax, a bad suite file)
raises PlanError, which the CLI turns into exit code 2.

Everything that ends up in a path, a table column or junit.xml is checked here, before anything runs: seeds are
0 <= s < 2**32 (they are int64 columns, and every RNG takes them), a plan has at most MAX_RUNS runs (counted before
one is built: `--seeds 0-1000000000` is refused, not allocated), scenario names are printable and at most
MAX_NAME_CHARS long, and run ids are bounded (every path component well under the 255 bytes file systems allow)
and distinct for distinct runs by construction (scenario_slug).
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from rigbench.scenarios.atomic import write_json
from rigbench.scenarios.loader import SUITES_DIR  # the loader imports no simulator: a worker may unpickle a plan first

SUITE_SUFFIX = ".suite.yaml"
_SAFE = re.compile(r"[^A-Za-z0-9._-]+")
_MAX_VARIANT_CHARS = 96

SEED_LIMIT = 2**32  # seeds are 0 <= s < SEED_LIMIT
MAX_RUNS = 100_000  # runs in one plan; more is a typo (a range too long), refused before anything is allocated
MAX_NAME_CHARS = 1000  # a scenario name (its id is bounded whatever the name: scenario_slug)
_MAX_SLUG_CHARS = 100  # the scenario part of a run id (one path component)
# A name component that maps to its id unchanged: starts with a letter or digit, no "__" (the separator that
# stands for "/"), no trailing "_". Such names map to ids one-to-one; every other name gets a hash (scenario_slug).
_PLAIN_PART = re.compile(r"[A-Za-z0-9](?:[A-Za-z0-9.-]|_(?=[A-Za-z0-9.-]))*")
_HASH_MARK = "~"  # never in a plain id: an id with a hash cannot equal a plain one

Seed = Annotated[int, Field(ge=0, lt=SEED_LIMIT, strict=True)]


class PlanError(ValueError):
    """Bad batch input (unknown suite, bad --seeds, invalid suite file). Exit code 2."""


class SuiteEntry(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    scenario: str = Field(description="scenario name (drive/office_loop) or a YAML file relative to the suite file")
    set: tuple[str, ...] = ()
    seeds: tuple[Seed, ...] | None = None


class SuiteFile(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    # The name picks the batch's default folder (out/batch/<name>) and the baseline's (scenarios/baselines/<name>.json):
    # one plain word, so neither can lead out of its folder.
    name: str = Field(pattern=r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$", max_length=64)
    description: str = ""
    seeds: tuple[Seed, ...] = (0,)
    runs: tuple[SuiteEntry, ...] = Field(min_length=1)


@dataclass(frozen=True, slots=True)
class PlannedRun:
    """One run of a batch. `source` is what scenarios.loader.load is given (a name or a file path)."""

    run_id: str
    scenario: str
    seed: int
    variant: str
    overrides: tuple[str, ...]  # effective `key=value` assignments, in the order they are applied
    source: str

    @property
    def parameters(self) -> dict[str, str]:
        """The overrides as {key: raw value}, as `rigbench run` records them in metrics.json."""
        return dict(o.split("=", 1) for o in self.overrides)

    def to_json(self) -> dict[str, Any]:
        return {"run_id": self.run_id, "scenario": self.scenario, "seed": self.seed, "variant": self.variant,
                "overrides": list(self.overrides), "source": self.source}


@dataclass(frozen=True, slots=True)
class Plan:
    suite: str | None
    runs: tuple[PlannedRun, ...]

    def to_json(self) -> dict[str, Any]:
        return {"suite": self.suite, "runs": [r.to_json() for r in self.runs]}

    def write(self, out_dir: Path) -> None:
        write_json(Path(out_dir) / "plan.json", self.to_json())


def _seed_value(digits: str, part: str) -> int:
    # Checked on the text first: int() of a 5,000-digit string raises a ValueError of its own.
    digits = digits.lstrip("0") or "0"
    value = int(digits) if len(digits) <= len(str(SEED_LIMIT)) else SEED_LIMIT
    if value >= SEED_LIMIT:
        raise PlanError(f"--seeds: {part!r}: a seed is 0 <= seed < 2**32 ({SEED_LIMIT - 1} at most)")
    return value


def parse_seeds(text: str) -> tuple[int, ...]:
    """`0-9`, `3`, `0,2,5` or `0-4,7` -> sorted distinct seeds. Raises PlanError on anything else.

    Seeds are 0 <= s < 2**32, and at most MAX_RUNS of them: ranges are merged and counted before one seed is made.
    """
    ranges: list[tuple[int, int]] = []
    for part in text.split(","):
        part = part.strip()
        m = re.fullmatch(r"([0-9]+)(?:-([0-9]+))?", part)
        if not m:
            raise PlanError(f"--seeds: {part!r} is not a seed or a range; expected e.g. 0-9, 3 or 0,2,5")
        lo = _seed_value(m.group(1), part)
        hi = _seed_value(m.group(2), part) if m.group(2) is not None else lo
        if hi < lo:
            raise PlanError(f"--seeds: range {part!r} runs backwards; write {hi}-{lo}")
        ranges.append((lo, hi))
    merged: list[list[int]] = []
    for lo, hi in sorted(ranges):
        if merged and lo <= merged[-1][1] + 1:
            merged[-1][1] = max(merged[-1][1], hi)
        else:
            merged.append([lo, hi])
    count = sum(hi - lo + 1 for lo, hi in merged)
    if count > MAX_RUNS:
        raise PlanError(f"--seeds {text.strip()!r} is {count} seeds; a batch has at most {MAX_RUNS} runs")
    return tuple(seed for lo, hi in merged for seed in range(lo, hi + 1))


def check_seeds(seeds: Iterable[object], where: str) -> tuple[int, ...]:
    """Seeds given programmatically (expand(seeds=...)): ints (not bools), 0 <= s < 2**32."""
    out = []
    for seed in seeds:
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < SEED_LIMIT:
            raise PlanError(f"{where}: seed {seed!r}: a seed is an integer, 0 <= seed < 2**32")
        out.append(int(seed))
    return tuple(out)


def check_name(name: str, where: str) -> str:
    """A scenario name that can go into ids, CSV and junit.xml: non-empty, printable, at most MAX_NAME_CHARS."""
    if not name.strip():
        raise PlanError(f"{where}: name: empty scenario name")
    if len(name) > MAX_NAME_CHARS:
        raise PlanError(f"{where}: name: {len(name)} characters; a scenario name has at most {MAX_NAME_CHARS}")
    if not name.isprintable():
        bad = next(c for c in name if not c.isprintable())
        raise PlanError(f"{where}: name: {name[:60]!r} holds the control character {bad!r}")
    return name


def effective_overrides(overrides: Sequence[str]) -> tuple[str, ...]:
    """Later assignments to the same key win (as the loader applies them); keeps first-seen key order."""
    by_key: dict[str, str] = {}
    for item in overrides:
        if "=" not in item:
            raise PlanError(f"--set {item!r}: an override must look like key.subkey=value")
        key, value = item.split("=", 1)
        by_key.pop(key.strip(), None)
        by_key[key.strip()] = value.strip()
    return tuple(f"{k}={v}" for k, v in by_key.items())


def variant_slug(overrides: Sequence[str]) -> str:
    """A short, stable, filesystem-safe name for a set of overrides ("" for none).

    `rig.rate_hz=10` -> `rig.rate_hz-10`; several are joined with `_` in key order. A value that is not a plain
    word or number (a list, a mapping) is left out and only its key kept; then, or when the slug is long, a hash of
    the exact overrides is appended, so two different variants never share a name.
    """
    if not overrides:
        return ""
    canonical = sorted(overrides)
    parts, lossy = [], False
    for item in canonical:
        key, value = item.split("=", 1)
        if _SAFE.search(key):
            key, lossy = _SAFE.sub("-", key), True
        if value and not _SAFE.search(value) and len(value) <= 24:
            parts.append(f"{key}-{value}")
        else:
            parts.append(key)
            lossy = True
    slug = "_".join(parts)
    if lossy or len(slug) > _MAX_VARIANT_CHARS:
        digest = hashlib.sha1(json.dumps(canonical).encode()).hexdigest()[:8]
        slug = slug[:_MAX_VARIANT_CHARS - 9].rstrip("-_.") + "-" + digest
    return slug


def scenario_slug(name: str) -> str:
    """The scenario part of a run id: one path component, at most _MAX_SLUG_CHARS, distinct for distinct names.

    A plain name (components of letters, digits, `.`, `-` and single `_`, each starting with a letter or digit)
    keeps its readable id, `/` written as `__`: `drive/office_loop` -> `drive__office_loop`. Those map one-to-one.
    Any other name (a space, a colon, `..`, `a__b`, a leading dot, non-ASCII, too long) is sanitised, shortened and
    given `~` and a hash of the exact name: `t/a b` -> `t__a-b~1f0c...`; `~` never appears in a plain id, so a
    hashed id never equals a plain one, and two names that sanitise alike still get two ids.
    """
    parts = name.split("/")
    plain = "__".join(parts)
    if all(_PLAIN_PART.fullmatch(p) for p in parts) and len(plain) <= _MAX_SLUG_CHARS:
        return plain
    digest = hashlib.sha256(name.encode("utf-8", "surrogatepass")).hexdigest()[:12]
    lossy = _SAFE.sub("-", name.replace("/", "__")).strip("-_.")
    lossy = lossy[: _MAX_SLUG_CHARS - len(digest) - 1].rstrip("-_.") or "scenario"
    return f"{lossy}{_HASH_MARK}{digest}"


def run_id(scenario: str, seed: int, variant: str) -> str:
    base = f"{scenario_slug(scenario)}/seed_{seed}"
    return f"{base}__{variant}" if variant else base


def suite_names() -> list[str]:
    return sorted(p.name[: -len(SUITE_SUFFIX)] for p in SUITES_DIR.glob(f"*{SUITE_SUFFIX}"))


def suite_path(name_or_path: str) -> Path | None:
    """The suite file for a suite name (`smoke`) or a path ending in .suite.yaml; None when it is neither."""
    path = Path(name_or_path)
    if name_or_path.endswith(SUITE_SUFFIX):
        if not path.is_file():
            raise PlanError(f"suite file {name_or_path!r} does not exist")
        return path
    candidate = SUITES_DIR / f"{name_or_path}{SUITE_SUFFIX}"
    return candidate if candidate.is_file() else None


def load_suite(path: Path) -> SuiteFile:
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise PlanError(f"{path}: not valid YAML: {exc}") from None
    try:
        return SuiteFile.model_validate(data or {})
    except ValidationError as exc:
        err = exc.errors()[0]
        where = ".".join(str(p) for p in err["loc"]) or "(top level)"
        raise PlanError(f"{path}: {where}: {err['msg']} (got {err.get('input')!r})"[:400]) from None


def _scenario_ref(ref: str, base_dir: Path | None) -> tuple[str, str]:
    """(scenario name, loader source) for a scenario name or a YAML file, without validating the file.

    A file's name is its `name:` field when that reads as a string (so run ids match `rigbench run`), else its stem.
    The name is checked (check_name): one that cannot be written into the batch's files is refused up front.
    """
    path = Path(ref)
    if base_dir is not None and not path.is_absolute() and path.suffix in (".yaml", ".yml"):
        path = base_dir / path
    if path.suffix in (".yaml", ".yml"):
        if not path.is_file():
            raise PlanError(f"scenario file {str(path)!r} does not exist")
        try:
            data = yaml.safe_load(path.read_text())
            name = data.get("name") if isinstance(data, dict) else None
        except yaml.YAMLError:
            name = None
        name = name if isinstance(name, str) and name.strip() else path.stem
        return check_name(name, str(path)), str(path)
    from rigbench.scenarios.loader import scenario_names

    if ref not in scenario_names():
        raise PlanError(f"{ref!r} is neither a suite ({', '.join(suite_names()) or 'none'}) nor a scenario "
                        f"name or YAML file; `rigbench list` shows the scenarios")
    return ref, ref


def expand(targets: Sequence[str], *, seeds: Sequence[int] | None = None,
           overrides: Sequence[str] = ()) -> Plan:
    """Expand suites and scenario files into runs, sorted by run id.

    Args:
      targets: suite names or .suite.yaml files, scenario names or YAML files (in any mix).
      seeds: replaces every suite's and entry's seeds when given; scenarios named directly default to seed 0.
      overrides: `key=value` assignments applied to every run after the suite entry's own `set`.

    Raises:
      PlanError: on unknown names, missing files, bad suite files, bad seeds, more than MAX_RUNS runs, or the same
        run twice (the same scenario name, seed and overrides).
    """
    if not targets:
        raise PlanError("name a suite or at least one scenario")
    if seeds is not None:
        seeds = check_seeds(seeds, "seeds")
    entries: list[tuple[str, str, tuple[int, ...], tuple[str, ...]]] = []
    suites: list[str] = []
    for target in targets:
        path = suite_path(target)
        if path is not None:
            suite = load_suite(path)
            suites.append(suite.name)
            for entry in suite.runs:
                name, source = _scenario_ref(entry.scenario, path.parent)
                entry_seeds = tuple(seeds) if seeds is not None else (entry.seeds or suite.seeds)
                entries.append((name, source, entry_seeds, tuple(entry.set) + tuple(overrides)))
        else:
            name, source = _scenario_ref(target, None)
            entries.append((name, source, tuple(seeds) if seeds is not None else (0,), tuple(overrides)))
    total = sum(len(entry_seeds) for _, _, entry_seeds, _ in entries)  # counted before one run is built
    if total > MAX_RUNS:
        raise PlanError(f"the plan has {total} runs ({len(entries)} scenario entries x their seeds); a batch has "
                        f"at most {MAX_RUNS} runs: split it, or give fewer --seeds")
    runs: dict[str, PlannedRun] = {}
    for name, source, entry_seeds, entry_overrides in entries:
        effective = effective_overrides(entry_overrides)
        variant = variant_slug(effective)
        for seed in entry_seeds:
            rid = run_id(name, seed, variant)
            if rid in runs:
                raise PlanError(_duplicate(rid, runs[rid], name, seed, effective, source))
            runs[rid] = PlannedRun(rid, name, int(seed), variant, effective, source)
    suite_name = suites[0] if len(suites) == 1 and len(targets) == 1 else None
    return Plan(suite_name, tuple(runs[k] for k in sorted(runs)))


def _duplicate(rid: str, first: PlannedRun, name: str, seed: int, overrides: tuple[str, ...], source: str) -> str:
    """The message for a run id planned twice. Ids are distinct for distinct runs, so this is the same run twice
    (or two files that claim one scenario name); the last branch would take a hash collision or a crafted value."""
    if (first.scenario, first.seed, sorted(first.overrides)) == (name, seed, sorted(overrides)):
        where = (f"both from {source}" if first.source == source else
                 f"from {first.source} and {source}, which both name the scenario {name!r}: scenario names must be "
                 f"unique in a batch")
        return f"two runs would share the id {rid!r} (same scenario, seed and overrides; {where})"
    return (f"two different runs would share the id {rid!r}: {first.scenario!r} seed {first.seed} "
            f"{list(first.overrides)} and {name!r} seed {seed} {list(overrides)}; rename one of them")

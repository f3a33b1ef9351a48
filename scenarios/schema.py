"""JSON Schemas of the scenario and suite files, generated from their pydantic models and committed under
scenarios/schemas/ (package data), so that an editor completes and checks the files: every scenario and suite file
starts with a `# yaml-language-server: $schema=<relative path>` line naming its schema.

The scenario schema is the common sections (ScenarioSpec) plus every family's sections (`selection`, `oracle`, ...),
with `scorer` an enum of the registered scorers and no other top-level key allowed. It checks structure only: what
the loader checks beyond it (the scene exists, criteria name the scorer's metrics, a section a family requires is
there, cross-section rules) an editor cannot know.

Regenerate after changing a model: `python -m rigbench.scenarios.schema --write` (a test fails while the committed
files are stale). `python -m rigbench.scenarios.schema scenario` prints one.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any, Optional, Union

from pydantic import create_model

from rigbench.scenarios.families import FAMILIES, FamilyRegistry
from rigbench.scenarios.spec import ScenarioSpec

SCHEMAS_DIR = Path(__file__).resolve().parent / "schemas"  # package data of rigbench.scenarios
SUITES_DIR = Path(__file__).resolve().parent / "suites"
DIALECT = "https://json-schema.org/draft/2020-12/schema"
HEADER_PREFIX = "# yaml-language-server: $schema="


def scenario_schema(families: FamilyRegistry = FAMILIES) -> dict[str, Any]:
    """The JSON Schema of a scenario file: common sections, every family's sections, scorer an enum."""
    models: dict[str, list[type]] = {}
    for family in families:
        for name, section in family.sections.items():
            if section.model not in models.setdefault(name, []):
                models[name].append(section.model)
    fields: dict[str, Any] = {}
    for name in sorted(models):
        if name in ScenarioSpec.model_fields:
            raise ValueError(f"a family section {name!r} has the name of a common section")
        kinds = models[name]
        fields[name] = (Optional[Union[tuple(kinds)]] if len(kinds) > 1 else Optional[kinds[0]], None)  # noqa: UP007
    model = create_model("ScenarioFile", __base__=ScenarioSpec, **fields)
    schema = model.model_json_schema(mode="validation")
    schema["additionalProperties"] = False  # ScenarioSpec allows extras only for the family sections listed here
    scorer = schema["properties"]["scorer"]
    scorer.pop("type", None)
    scorer["enum"] = families.scorers()
    return {"$schema": DIALECT, "title": "rigbench scenario file",
            **{k: v for k, v in schema.items() if k != "title"}}


def suite_schema() -> dict[str, Any]:
    """The JSON Schema of a suite file (`<name>.suite.yaml`: scenarios.batch.plan.SuiteFile)."""
    from rigbench.scenarios.batch.plan import SuiteFile

    schema = SuiteFile.model_json_schema(mode="validation")
    return {"$schema": DIALECT, "title": "rigbench suite file", **{k: v for k, v in schema.items() if k != "title"}}


SCHEMAS = {"scenario": scenario_schema, "suite": suite_schema}


def schema_path(name: str) -> Path:
    return SCHEMAS_DIR / f"{name}.schema.json"


def render(name: str) -> str:
    """The committed text of a schema: indented JSON with a final newline."""
    return json.dumps(SCHEMAS[name](), indent=2) + "\n"


def header_line(yaml_file: Path) -> str:
    """The `# yaml-language-server: $schema=...` line a scenario or suite file starts with (a path relative to it)."""
    name = "suite" if yaml_file.name.endswith(".suite.yaml") else "scenario"
    rel = os.path.relpath(schema_path(name), Path(yaml_file).resolve().parent)
    return HEADER_PREFIX + Path(rel).as_posix()


def write() -> list[Path]:
    """Write both schemas into scenarios/schemas/; returns the files written."""
    SCHEMAS_DIR.mkdir(exist_ok=True)
    out = []
    for name in SCHEMAS:
        path = schema_path(name)
        path.write_text(render(name))
        out.append(path)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rigbench.scenarios.schema", description=__doc__.split("\n")[0])
    parser.add_argument("name", nargs="?", choices=sorted(SCHEMAS), help="print this schema")
    parser.add_argument("--write", action="store_true", help="write both schemas into scenarios/schemas/")
    args = parser.parse_args(argv)
    if args.write:
        for path in write():
            print(f"wrote {path}")
    elif args.name:
        print(render(args.name), end="")
    else:
        parser.error("give a schema name or --write")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

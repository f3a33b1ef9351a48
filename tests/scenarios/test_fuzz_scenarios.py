"""Fuzzing the scenario files (Hypothesis): mutated copies of the committed scenarios never crash the command line.

Every case must exit 0, 1 or 2 with no traceback; exit 2 must name a field; nothing may be written on exit 2. The
simulation itself is replaced by a stub (the fuzz is about input handling, and a real run per example would take
seconds): a valid file reaches the stub, which writes the metrics.json a run would. Bounded example count and a
fixed seed (derandomize), so the test is deterministic and its cost fixed; it is not timed.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import rigbench.scenarios.runner as runner
from rigbench.scenarios.cli import app
from rigbench.scenarios.loader import SUITES_DIR, scenario_names

SCENARIOS = {name: yaml.safe_load((SUITES_DIR / f"{name}.yaml").read_text()) for name in scenario_names()}

WEIRD_NUMBERS = [0, -1, 1e308, -1e308, 1e-300, 2**63, 2**64 + 1, math.nan, math.inf, -math.inf, 0.5, 3600, 1e9]
WEIRD_STRINGS = ["", " ", "../../etc/passwd", "/", "os:system", "x" * 300, "é", "\x00", "{a: 1}", "[1, 2", "*x",
                 "true", "1e308", "nan", "-", "a/b/../../c"]
WEIRD_VALUES = st.one_of(st.sampled_from(WEIRD_NUMBERS), st.sampled_from(WEIRD_STRINGS), st.booleans(), st.none(),
                         st.just([]), st.just({}), st.just([1, "a", None]), st.just({"k": math.nan}))


def _paths(node, prefix=()):
    """Every (path, value) of a nested document."""
    yield prefix, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, (*prefix, i))


def _set(doc, path, value):
    node = doc
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value


def _drop(doc, path):
    node = doc
    for part in path[:-1]:
        node = node[part]
    del node[path[-1]]


@st.composite
def mutated_scenario(draw) -> str:
    """A committed scenario with a few keys dropped, added or retyped, as YAML text (sometimes with an alias)."""
    name = draw(st.sampled_from(sorted(SCENARIOS)))
    doc = copy.deepcopy(SCENARIOS[name])
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p, _ in _paths(doc) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        action = draw(st.sampled_from(["drop", "retype", "add"]))
        try:
            if action == "drop":
                _drop(doc, path)
            elif action == "retype":
                _set(doc, path, draw(WEIRD_VALUES))
            else:
                parent = path[:-1]
                node = doc
                for part in parent:
                    node = node[part]
                if isinstance(node, dict):
                    node[draw(st.sampled_from(["typo_key", "seed", "name", "scorer", "selection", "toy"]))] = \
                        draw(WEIRD_VALUES)
        except (KeyError, IndexError, TypeError):
            pass
    text = yaml.safe_dump(doc, allow_unicode=True)
    if draw(st.booleans()) and draw(st.booleans()):
        text = "x: &a [1, 2, 3]\ny: *a\n" + text  # aliases at the top level: an unknown key, refused by name
    return text


@pytest.fixture
def stub_run(monkeypatch):
    """The runner replaced by a stub that writes what a run would; records that it was reached."""
    calls = []

    def fake_run(spec, *, seed=None, out_dir=None, rerun_path=None, parameters=None, families=None, **_):
        calls.append(spec.name)
        result = runner.RunResult(spec.name, spec.seed if seed is None else seed, True, "passed", scorer=spec.scorer)
        if out_dir is not None:
            Path(out_dir).mkdir(parents=True, exist_ok=True)
            (Path(out_dir) / "metrics.json").write_text(json.dumps(result.to_json()))
        return result

    monkeypatch.setattr(runner, "run", fake_run)
    return calls


@settings(max_examples=120, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(text=mutated_scenario())
def test_mutated_scenarios_exit_cleanly(tmp_path_factory, stub_run, text: str) -> None:
    work = tmp_path_factory.mktemp("fuzz")
    path = work / "case.yaml"
    path.write_text(text)
    out = work / "out"
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(out), "--no-plugins"])
    output = " ".join(result.output.split())
    assert result.exit_code in (0, 1, 2), f"exit {result.exit_code}: {output}\n{result.exception!r}\n{text}"
    # An exception the command line did not turn into an exit code is a crash (CliRunner keeps it here).
    assert result.exception is None or isinstance(result.exception, SystemExit), f"{result.exception!r}\n{text}"
    assert "Traceback" not in output, output
    if result.exit_code == 2:
        # "error: <file>: <field>: <message>": a field is named
        assert output.startswith("error: ") and f"{path}: " in output, output
        assert not out.exists(), "nothing may be written on exit 2"

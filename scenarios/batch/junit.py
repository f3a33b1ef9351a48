"""JUnit XML of a batch, for CI systems that read it: one testsuite, one testcase per run.

classname = scenario, name = run_id; a run that failed its criteria is a <failure> listing them, a run that
errored is an <error> with its message and traceback.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.batch.plan import PlannedRun


def _criterion_line(c: dict[str, Any]) -> str:
    bound = f"success {c.get('success')}" + (f", acceptable {c['acceptable']}" if c.get("acceptable") else "")
    return f"{c.get('metric')} = {c.get('actual')} ({bound}): {c.get('level', 'failed')}"


def junit_xml(suite: str | None, results: Sequence[tuple[PlannedRun, dict[str, Any]]]) -> bytes:
    ordered = sorted(results, key=lambda pair: pair[0].run_id)
    statuses = [doc["status"] for _, doc in ordered]
    root = ET.Element("testsuites")
    ts = ET.SubElement(root, "testsuite", name=f"rigbench.{suite or 'batch'}", tests=str(len(ordered)),
                       failures=str(statuses.count("failed")), errors=str(statuses.count("error")), skipped="0",
                       time=f"{sum(float(d.get('wall_s', 0.0)) for _, d in ordered):.3f}")
    for run, doc in ordered:
        case = ET.SubElement(ts, "testcase", classname=run.scenario, name=run.run_id,
                             time=f"{float(doc.get('wall_s', 0.0)):.3f}")
        if doc["status"] == "error":
            err = ET.SubElement(case, "error", message=str(doc.get("error") or "error"), type="RunError")
            err.text = doc.get("traceback") or str(doc.get("error") or "")
        elif doc["status"] == "failed":
            failed = [c for c in doc.get("criteria", []) if not c.get("passed")]
            fail = ET.SubElement(case, "failure", type="CriteriaFailed",
                                 message="failed criteria: " + ", ".join(str(c.get("metric")) for c in failed))
            fail.text = "\n".join(_criterion_line(c) for c in failed)
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def write_junit(out_dir: Path, suite: str | None, results: Sequence[tuple[PlannedRun, dict[str, Any]]]) -> Path:
    path = Path(out_dir) / "junit.xml"
    write_bytes(path, junit_xml(suite, results))
    return path

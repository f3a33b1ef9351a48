"""The README's bring-your-own-method example works as printed: loaded by import path, scored like the papers'."""

from __future__ import annotations

import re
import sys
from pathlib import Path

from rigbench.scenarios.loader import load
from rigbench.scenarios.runner import run

README = Path(__file__).resolve().parents[2] / "README.md"
# At the rig's own 320 x 240: the ORB corner counts the example thresholds are those of the full-size images.
SHORT = ["duration_s=10"]


def _example() -> str:
    text = README.read_text()
    section = text[text.index("### Bring your own method"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_policy_is_short_and_runs_on_static_block(tmp_path: Path, monkeypatch) -> None:
    code = _example()
    assert len([line for line in code.splitlines() if line.strip()]) <= 14
    (tmp_path / "mypolicies.py").write_text(code)
    monkeypatch.syspath_prepend(str(tmp_path))
    spec = load("camera_switch/static_block",
                SHORT + ["selection.method=mypolicies:MostCorners", "selection.params={min_corners: 80}"])
    result = run(spec, out_dir=tmp_path / "out")
    sys.modules.pop("mypolicies", None)
    assert result.error is None, result.traceback
    assert result.metrics["occluded"] == 1 and result.metrics["switched"] == 1
    assert result.metrics["chose_oracle_best"] == 1 and result.metrics["false_switches"] == 0
    assert (tmp_path / "out" / "timeline.csv").exists()

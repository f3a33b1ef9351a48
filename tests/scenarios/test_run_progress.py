"""A run reports its progress as it goes (for the terminal's bar), and the bar stays silent off a terminal or in CI."""

from __future__ import annotations

import io

import pytest
from rich.console import Console

from rigbench.scenarios.loader import load
from rigbench.scenarios.run_progress import RunProgress
from rigbench.scenarios.runner import PROGRESS_EVERY_S, run


def test_the_runner_reports_sim_time_as_it_goes() -> None:
    spec = load("drive/office_loop", ["duration_s=2", "rig=null", "cameras=[]"])
    calls = []
    result = run(spec, progress=lambda sim_s, duration_s, wall_s: calls.append((sim_s, duration_s, wall_s)))
    assert result.status != "error", result.traceback
    sims = [c[0] for c in calls]
    assert sims[0] == 0.0 and sims[-1] == pytest.approx(2.0)
    assert sims == sorted(sims) and len(calls) >= 2.0 / PROGRESS_EVERY_S
    assert all(c[1] == 2.0 for c in calls) and all(b >= a for a, b in zip([c[2] for c in calls], [c[2] for c in
                                                                                               calls][1:]))


def test_the_bar_is_silent_off_a_terminal_and_in_ci(monkeypatch) -> None:
    buffer = io.StringIO()
    with RunProgress("x", console=Console(file=buffer, force_terminal=False)) as bar:
        bar(1.0, 2.0, 0.5)
    assert buffer.getvalue() == "" and not bar.enabled
    monkeypatch.setenv("CI", "true")
    assert not RunProgress("x", console=Console(file=io.StringIO(), force_terminal=True)).enabled
    monkeypatch.delenv("CI")
    terminal = io.StringIO()
    with RunProgress("x", console=Console(file=terminal, force_terminal=True, width=100)) as bar:
        bar(1.0, 2.0, 0.5)
    assert bar.enabled and "rtf" in terminal.getvalue()

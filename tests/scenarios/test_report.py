"""The HTML report of a batch: self-contained page, plots, criteria colours, failures, determinism."""

from __future__ import annotations

import base64
import io
import json
import re
from pathlib import Path

import pytest

from rigbench.scenarios.batch.contract import load_runs
from rigbench.scenarios.report import write_report
from tests.scenarios.test_gate import TINY, drive_docs, invoke, run_doc, write_batch

def _criterion(metric: str, actual: float, level: str, success: str = "<= 2.5",
               acceptable: str | None = "<= 4") -> dict:
    return {"name": metric, "metric": metric, "success": success, "acceptable": acceptable, "actual": actual,
            "level": level, "passed": level != "failed"}


def switch_docs(levels: tuple[str, ...]) -> list[dict]:
    docs = []
    for seed, level in enumerate(levels):
        latency_s = {"success": 1.0, "acceptable": 3.0, "failed": 6.0}[level]
        docs.append(run_doc("camera_switch/static_block", seed,
                            {"switch_latency_s": latency_s, "false_switches": float(seed), "rtf": 3.0},
                            status="passed" if level != "failed" else "failed",
                            criteria=[_criterion("switch_latency_s", latency_s, level)]))
        # The run says it drew a timeline (the camera-selection family's figure); write_figure puts one there.
        docs[-1]["figures"] = ["selection_timeline.png", "../escape.png"]
    return docs


def write_figure(run_dir: Path, seed: int) -> bytes:
    """A small PNG as a run's scorer would have drawn it, different per seed."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(2, 1))
    FigureCanvasAgg(fig)
    fig.add_subplot().plot([0, 1, 2], [0, seed, 1])
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    (run_dir / "selection_timeline.png").write_bytes(buf.getvalue())
    return buf.getvalue()


@pytest.fixture(scope="module")
def batch(tmp_path_factory) -> Path:
    """Passed, failed and errored runs, two timelines, and a planned run that wrote no result."""
    error = run_doc("drive/office_loop", 7, {}, status="error",
                    error='RuntimeError: renderer fell over in File "<module>" & friends')
    docs = drive_docs() + [error] + switch_docs(("success", "acceptable", "failed"))
    batch_dir = write_batch(tmp_path_factory.mktemp("report") / "batch", docs)
    write_figure(batch_dir / "runs" / "camera_switch__static_block" / "seed_0", 0)
    write_figure(batch_dir / "runs" / "camera_switch__static_block" / "seed_2", 2)
    (batch_dir / "runs" / "escape.png").write_bytes(b"not a figure of any run")
    plan = json.loads((batch_dir / "plan.json").read_text())
    plan["runs"].append({"run_id": "drive__office_loop/seed_9", "scenario": "drive/office_loop", "seed": 9,
                         "variant": "", "overrides": []})
    (batch_dir / "plan.json").write_text(json.dumps(plan))
    return batch_dir


@pytest.fixture(scope="module")
def page(batch: Path) -> str:
    return write_report(batch).read_text()


def _embedded_pngs(page: str) -> list[bytes]:
    return [base64.b64decode(m) for m in re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)]


def test_the_page_is_self_contained_and_its_plots_are_also_files(batch: Path, page: str) -> None:
    assert (batch / "report.html").read_text() == page
    # Every image is inline; nothing refers to another file or the network.
    assert re.findall(r'src="(?!data:)', page) == [] and "<link" not in page and "<script" not in page
    files = sorted((batch / "plots").glob("*.png"))
    assert [f.name for f in files] == ["camera_switch.png", "drive.png"]
    # The report's own plots, and the figures the runs wrote (embedded as they are, not drawn again).
    run_figures = sorted((batch / "runs").rglob("selection_timeline.png"))
    assert len(run_figures) == 2
    assert sorted(_embedded_pngs(page)) == sorted(f.read_bytes() for f in files + run_figures)
    assert "smoke" in page and "7 runs: 5 passed, 1 failed, 1 errors" in page


def test_summary_cells_are_coloured_by_the_worst_criteria_level(page: str, tmp_path: Path) -> None:
    def cell_class(metric: str) -> str | None:
        m = re.search(rf'<td class="name">{metric}</td><td(?: class="(\w+)")?>', page)
        assert m, metric
        return m.group(1)

    assert cell_class("odom_ate_m") == "success"  # all three drive runs at level success
    assert cell_class("switch_latency_s") == "failed"  # one run of three failed
    assert cell_class("false_switches") is None  # no criterion: no colour
    # With the failed seed gone, the worst level left is acceptable.
    amber = write_batch(tmp_path / "amber", switch_docs(("success", "acceptable")))
    amber_page = write_report(amber).read_text()
    assert re.search(r'<td class="name">switch_latency_s</td><td class="acceptable">', amber_page)
    # mean ± std of switch_latency_s over seeds (1, 3): 2 ± 1.414.
    assert "2 ± 1.414" in amber_page


def test_failures_show_errors_tracebacks_and_failed_criteria_escaped(page: str) -> None:
    failures = page.split("<h2>Failures</h2>", 1)[1]
    assert "drive__office_loop/seed_7: error" in failures
    assert "&quot;&lt;module&gt;&quot; &amp; friends" in failures and "<module>" not in page
    assert "Traceback (most recent call last)" in failures
    assert "camera_switch__static_block/seed_2: failed" in failures
    assert "switch_latency_s = 6: needs &lt;= 4 (failed)" in failures
    assert "drive__office_loop/seed_9: missing" in failures and "no readable metrics.json" in failures
    assert "seed_0: passed" not in failures


def test_the_figures_a_run_wrote_are_embedded_as_they_are(batch: Path) -> None:
    page = (batch / "report.html").read_text() if (batch / "report.html").is_file() else \
        write_report(batch).read_text()
    embedded = re.findall(r'alt="([^"]+)" src="data:image/png;base64,([^"]+)"', page)
    figures = {alt: base64.b64decode(data) for alt, data in embedded if "selection_timeline" in alt}
    for seed in (0, 2):
        run_dir = batch / "runs" / "camera_switch__static_block" / f"seed_{seed}"
        assert figures[f"camera_switch__static_block/seed_{seed} selection_timeline"] == \
            (run_dir / "selection_timeline.png").read_bytes()
    # Seed 1 lists the figure but never wrote it; a name leading out of the run folder is not followed.
    assert "camera_switch__static_block/seed_1 selection_timeline" not in figures
    assert not any("escape" in alt for alt, _ in embedded)


def test_two_reports_of_a_batch_are_identical(tmp_path: Path) -> None:
    docs = [d for s in range(5) for d in drive_docs(seeds=(3 * s, 3 * s + 1, 3 * s + 2))][:14]
    docs += switch_docs(("success", "acceptable", "failed", "success", "success", "acceptable"))
    batch_dir = write_batch(tmp_path / "b", docs)
    for seed in range(6):
        write_figure(batch_dir / "runs" / "camera_switch__static_block" / f"seed_{seed}", seed)
    first = write_report(batch_dir, out=tmp_path / "a.html", generated_at="2024-01-01 00:00:00 UTC").read_bytes()
    second = write_report(batch_dir, out=tmp_path / "b.html", generated_at="2024-01-01 00:00:00 UTC").read_bytes()
    assert first == second
    assert len(load_runs(batch_dir)) == 20


def test_the_command_writes_the_page_of_a_real_runner_batch(tmp_path: Path) -> None:
    from rigbench.scenarios.loader import load
    from rigbench.scenarios.runner import run

    batch_dir = tmp_path / "batch"
    run_dir = batch_dir / "runs" / "drive__office_loop" / "seed_0"
    result = run(load("drive/office_loop", TINY), seed=0, out_dir=run_dir)
    assert result.error is None, result.traceback
    write_batch(batch_dir, [json.loads((run_dir / "metrics.json").read_text())])
    out = invoke("report", batch_dir)
    assert out.exit_code == 0, out.output
    page = (batch_dir / "report.html").read_text()
    # A 1 s drive cannot meet office_loop's path_length_m >= 15: its cell is red and the run is listed as failed.
    assert re.search(r'<td class="name">path_length_m</td><td class="failed">', page)
    assert re.search(r'<td class="name">frames_ratio_min</td><td class="success">', page)
    assert "drive__office_loop/seed_0: failed" in page and "path_length_m = 0.1" in page


def test_long_variant_keys_are_numbered_in_the_plot_and_listed_below(tmp_path: Path) -> None:
    variant = "rig.height_px-48_rig.rate_hz-10_rig.width_px-64"
    docs = drive_docs() + drive_docs()
    batch_dir = write_batch(tmp_path / "b", docs, variants=[""] * 3 + [variant] * 3)
    page = write_report(batch_dir).read_text()
    assert f"<li>1: drive/office_loop</li><li>2: drive/office_loop[{variant}]</li>" in page

"""The HTML report of a batch: one self-contained page, DIR/report.html, with its plots also under DIR/plots/.

Reads the batch contract (scenarios/batch/contract.py): `summary.json` (required), `plan.json` (run ids and
variants; optional), `runs/<run_id>/metrics.json` (one per run) and the figures each run lists there.

The page holds:
- a header: suite, number of runs, passed / failed / errored counts;
- the summary table, per scenario key and metric: mean ± std, min, max and the 95 % CI from summary.json, coloured
  by the criteria levels the runs reached (green: every run met `success`; amber: some only `acceptable`; red: some
  failed or lacked the metric); metrics without a criterion stay uncoloured;
- per scenario group (first path component of the name) one figure: for every metric a box plot over seeds per
  scenario key, with each run drawn as a point, the success bound as a dashed line, and the metric's unit (from
  its MetricDef) in the panel title;
- every figure a run wrote (metrics.json `figures`: the family's timelines, histograms, segment scores), embedded
  as the run drew it, never redrawn here;
- the failures: each errored or failed run with its error, traceback and failed criteria, HTML-escaped; runs the
  plan lists but that wrote no result are listed too.

Plots use matplotlib's object API on the Agg canvas (no pyplot state) and PNGs are saved without the software
tag, so two reports of the same batch differ only in the generation timestamp of the header.
"""

from __future__ import annotations

import base64
import datetime as dt
import html
import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.batch.contract import RunRecord, load_runs, load_summary
from rigbench.scenarios.families import FAMILIES, FamilyRegistry

PLOT_DPI = 80
PLOT_COLUMNS = 4
MAX_TICK_CHARS = 24


# ----------------------------------------------------------------------------------------------------- plots


def _png(fig: Figure) -> bytes:
    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    # No "Software" tag: the bytes then depend only on the data (and the matplotlib that drew them).
    fig.savefig(buf, format="png", dpi=PLOT_DPI, metadata={"Software": None})
    return buf.getvalue()


def _float(value: Any) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _bound(comparison: str | None) -> float | None:
    if not comparison:
        return None
    value = _float(comparison.strip().lstrip("<>=").strip())
    return value if math.isfinite(value) else None


def _scored(runs: Sequence[RunRecord]) -> list[RunRecord]:
    return [r for r in runs if r.doc is not None and r.status != "error"]


def family_labels(runs: Sequence[RunRecord]) -> list[tuple[str, str]]:
    """(tick label, scenario key) per box of a family plot. Variant keys are long: those get numbers."""
    keys = sorted({r.key for r in _scored(runs)})
    short = [k.split("/", 1)[1] if "/" in k else k for k in keys]
    if any(len(s) > MAX_TICK_CHARS for s in short):
        short = [str(i + 1) for i in range(len(keys))]
    return list(zip(short, keys))


def _unit(runs: Sequence[RunRecord], metric: str, families: FamilyRegistry) -> str:
    scorer = next((str(r.doc["scorer"]) for r in runs if r.doc and r.doc.get("scorer")), None)
    definition = families.metric(scorer, metric)
    return f" [{definition.unit}]" if definition is not None and definition.unit not in ("", "1") else ""


def family_plot(family: str, runs: Sequence[RunRecord], families: FamilyRegistry = FAMILIES) -> bytes | None:
    """Box plot (with the runs as points) of every metric over seeds, one box per scenario key of the family.

    The success bound of a metric's criterion is drawn as a dashed line when it falls inside the data's range, and
    named in the panel title either way (a far-away bound would squash the spread over seeds to a line).
    """
    scored = _scored(runs)
    metrics = sorted({m for r in scored for m in (r.doc.get("metrics") or {})})
    if not metrics:
        return None
    labels, keys = zip(*family_labels(runs))
    ncols = min(PLOT_COLUMNS, len(metrics))
    nrows = math.ceil(len(metrics) / ncols)
    fig = Figure(figsize=(3.2 * ncols, 2.6 * nrows + 0.4), layout="constrained")
    fig.suptitle(f"{family}: metrics over seeds")
    for i, metric in enumerate(metrics):
        ax = fig.add_subplot(nrows, ncols, i + 1)
        series, success = [], None
        for k in keys:
            values = [_float((r.doc.get("metrics") or {}).get(metric)) for r in scored if r.key == k]
            series.append([v for v in values if math.isfinite(v)])
            for c in (r.doc.get("criteria") or [] for r in scored if r.key == k):
                for crit in c:
                    if crit.get("metric") == metric and success is None:
                        success = crit.get("success")
        positions = np.arange(1, len(keys) + 1)
        ax.boxplot([s if s else [math.nan] for s in series], positions=positions, widths=0.5, showfliers=False)
        for pos, values in zip(positions, series):
            # Spread the points across the box by their order (not randomly), so the picture is reproducible.
            offsets = np.linspace(-0.15, 0.15, len(values)) if len(values) > 1 else np.zeros(len(values))
            ax.plot(pos + offsets, values, "o", ms=3, color="tab:blue", alpha=0.7)
        bound = _bound(success)
        low, high = ax.get_ylim()
        if bound is not None and low <= bound <= high:
            ax.axhline(bound, color="tab:green", ls="--", lw=1)
        label = f"{metric}{_unit(scored, metric, families)}"
        ax.set_title(f"{label} ({success})" if success else label, fontsize=9)
        ax.set_xticks(positions, labels, fontsize=7, rotation=20 if len(keys) > 1 else 0)
        ax.tick_params(axis="y", labelsize=7)
    return _png(fig)


# ------------------------------------------------------------------------------------------------------ html

_CSS = """
body{font-family:sans-serif;margin:1.5em;color:#222} table{border-collapse:collapse;font-size:13px}
td,th{border:1px solid #ccc;padding:2px 6px;text-align:right} th{background:#eee}
td.name{text-align:left} tr.scenario td{background:#f6f6f6;font-weight:bold;text-align:left}
.success{background:#c8efc8} .acceptable{background:#f7e3a6} .failed{background:#f4b6b6}
pre{background:#f4f4f4;padding:.6em;overflow-x:auto;font-size:12px} img{max-width:100%}
"""


def _fmt(value: Any) -> str:
    v = _float(value)
    return "nan" if not math.isfinite(v) else f"{v:.4g}"


def _levels(runs: Sequence[RunRecord], metric: str) -> tuple[str | None, str]:
    """The worst criteria level any run of a scenario key reached on a metric, and the criterion's text."""
    levels, text = [], ""
    for r in runs:
        for c in (r.doc or {}).get("criteria") or []:
            if c.get("metric") == metric:
                levels.append(str(c.get("level") or ("success" if c.get("passed") else "failed")))
                text = f"{c.get('success')}" + (f" (acceptable {c['acceptable']})" if c.get("acceptable") else "")
    if not levels:
        return None, ""
    if any(level not in ("success", "acceptable") for level in levels):
        return "failed", text
    return ("acceptable" if "acceptable" in levels else "success"), text


def _summary_table(summary: Mapping[str, Any], runs: Sequence[RunRecord]) -> str:
    rows = ["<table><tr><th>scenario / metric</th><th>mean ± std</th><th>min</th><th>max</th><th>95 % CI</th>"
            "<th>n</th><th>criterion</th></tr>"]
    for key in sorted(summary["scenarios"]):
        entry = summary["scenarios"][key]
        pass_rate = _float(entry.get("pass_rate"))
        cls = "success" if pass_rate == 1.0 else "failed"
        rows.append(f'<tr class="scenario"><td colspan="7">{html.escape(key)}: {entry.get("runs", "?")} runs, '
                    f'{entry.get("passed", "?")} passed, {entry.get("errors", 0)} errors, '
                    f'<span class="{cls}">pass rate {_fmt(pass_rate)}</span></td></tr>')
        key_runs = [r for r in runs if r.key == key]
        for metric in sorted(entry.get("metrics") or {}):
            s = entry["metrics"][metric]
            level, text = _levels(key_runs, metric)
            attr = f' class="{level}"' if level else ""
            rows.append(f'<tr><td class="name">{html.escape(metric)}</td><td{attr}>{_fmt(s.get("mean"))} ± '
                        f'{_fmt(s.get("std"))}</td><td>{_fmt(s.get("min"))}</td><td>{_fmt(s.get("max"))}</td>'
                        f'<td>[{_fmt(s.get("ci95_low"))}, {_fmt(s.get("ci95_high"))}]</td><td>{s.get("n", "")}</td>'
                        f'<td{attr}>{html.escape(text)}</td></tr>')
    rows.append("</table>")
    return "\n".join(rows)


def _failures(runs: Sequence[RunRecord]) -> str:
    bad = [r for r in runs if r.status != "passed"]
    if not bad:
        return "<p>None: every run passed.</p>"
    parts = []
    for r in bad:
        parts.append(f"<h3>{html.escape(r.run_id)}: {html.escape(r.status)}</h3>")
        if r.doc is None:
            parts.append(f"<p>no readable metrics.json in {html.escape(str(r.run_dir))}</p>")
            continue
        if r.doc.get("error"):
            parts.append(f"<p><b>error:</b> {html.escape(str(r.doc['error']))}</p>")
        if r.doc.get("traceback"):
            parts.append(f"<pre>{html.escape(str(r.doc['traceback']))}</pre>")
        failed = [c for c in r.doc.get("criteria") or [] if not c.get("passed")]
        if failed:
            items = "".join(f"<li>{html.escape(str(c.get('metric')))} = {_fmt(c.get('actual'))}: needs "
                            f"{html.escape(str(c.get('acceptable') or c.get('success')))} "
                            f"({html.escape(str(c.get('level')))})</li>" for c in failed)
            parts.append(f"<ul>{items}</ul>")
    return "\n".join(parts)


def _img(png: bytes, alt: str) -> str:
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{base64.b64encode(png).decode("ascii")}">'


def write_report(batch_dir: Path, *, out: Path | None = None, generated_at: str | None = None) -> Path:
    """Write DIR/report.html (and DIR/plots/*.png) for a batch and return the page's path.

    Args:
      batch_dir: a batch directory (summary.json required; plan.json and runs/ read when present).
      out: where the page goes (default DIR/report.html); the plots always go to DIR/plots/.
      generated_at: the timestamp printed in the header (default: now, UTC); fixed in tests for byte equality.

    Raises:
      GateInputError: no readable summary.json (or an unreadable plan.json) in batch_dir.
    """
    batch_dir = Path(batch_dir)
    summary = load_summary(batch_dir)
    runs = load_runs(batch_dir)
    plots_dir = batch_dir / "plots"
    generated_at = generated_at or dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")
    suite = summary.get("suite") or "(no suite)"
    n_runs = summary.get("runs", len(runs))
    body = [f"<h1>rigbench batch: {html.escape(str(suite))}</h1>",
            f"<p>{n_runs} runs: {summary.get('passed', '?')} passed, {summary.get('failed', '?')} failed, "
            f"{summary.get('errors', '?')} errors. rigbench {html.escape(str(summary.get('rigbench', '?')))}; "
            f"from {html.escape(str(batch_dir))}; generated {html.escape(generated_at)}.</p>",
            "<h2>Summary</h2>", _summary_table(summary, runs)]
    for family in sorted({r.family for r in runs}):
        family_runs = [r for r in runs if r.family == family]
        body.append(f"<h2>{html.escape(family)}</h2>")
        png = family_plot(family, family_runs)
        if png is not None:
            write_bytes(plots_dir / f"{family}.png", png)
            body.append(_img(png, f"{family} metrics"))
            labels = family_labels(family_runs)
            if any(label != key.split("/", 1)[-1] for label, key in labels):
                body.append("<ul>" + "".join(f"<li>{html.escape(label)}: {html.escape(key)}</li>"
                                             for label, key in labels) + "</ul>")
        for r in family_runs:
            figures = r.figures
            if figures:
                body.append(f"<h3>{html.escape(r.run_id)}</h3>"
                            + "".join(_img(path.read_bytes(), f"{r.run_id} {path.stem}") for path in figures))
    body += ["<h2>Failures</h2>", _failures(runs)]
    page = (f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>rigbench {html.escape(str(suite))}"
            f"</title><style>{_CSS}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")
    out = Path(out) if out is not None else batch_dir / "report.html"
    write_bytes(out, page.encode())
    return out


__all__ = ["write_report", "family_plot", "family_labels"]

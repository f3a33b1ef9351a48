"""The recognition rate against the number of observations (paper 003, Fig. 5), as a PNG.

Dashed: mono (each view alone); solid: multi (eq. 2 averaged) and multi_odom (the HMM with odometry); objects in
one panel, views in the other. Drawn on its own matplotlib Figure (no pyplot) and written atomically.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

from rigbench.scenarios.atomic import write_bytes

STYLE = {"mono": ("--", "tab:grey"), "multi": ("-", "tab:blue"), "multi_odom": ("-", "tab:red")}


def plot_curve(table: Sequence[dict], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 3.6), dpi=100, layout="constrained")
    axes = fig.subplots(1, 2, sharey=True)
    k = [row["observations"] for row in table]
    for ax, what in zip(axes, ("object", "view")):
        for method, (line, colour) in STYLE.items():
            ax.plot(k, [row[f"{method}_{what}"] for row in table], line, color=colour, label=method.replace("_", "+"))
        ax.set_title(f"{what} recognition")
        ax.set_xlabel("observations in the track")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("correct rate")
    axes[1].legend(loc="lower right")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    write_bytes(Path(path), buffer.getvalue())
    return Path(path)

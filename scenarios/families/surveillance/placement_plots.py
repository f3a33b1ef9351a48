"""`placement_objective.png`: each round's objective over the ground, one panel per camera in placement order (as
paper 002's Figs. 21 and 27 plot it), with the estimated paths (white), the people's true lines (green), and the
cameras' initial (grey), planned (red), reached (cyan) and the installer baseline's (yellow) poses, each an arrow
along the optical axis."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rigbench.algorithms.placement import (FeasibleRegion, PathSegment, Search2D, Search3D,  # noqa: E402
                                           coverage_weights, objective_map)
from rigbench.algorithms.types import CameraIntrinsics  # noqa: E402

POSES = (("initial", "0.6", "initial"), ("planned", "red", "planned"), ("reached", "cyan", "reached"),
         ("baseline", "gold", "baseline"))


def lattice_grid(xy: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, list[float]]:
    """The values at lattice positions (P, 2) as a (rows = y, columns = x) grid, NaN where no position is, and its
    extent [x0, x1, y0, y1] for imshow."""
    xs, ys = np.unique(np.round(xy[:, 0], 6)), np.unique(np.round(xy[:, 1], 6))
    grid = np.full((len(ys), len(xs)), np.nan)
    grid[np.searchsorted(ys, np.round(xy[:, 1], 6)), np.searchsorted(xs, np.round(xy[:, 0], 6))] = values
    step = (xs[1] - xs[0]) / 2 if len(xs) > 1 else 0.5
    return grid, [xs[0] - step, xs[-1] + step, ys[0] - step, ys[-1] + step]


def _draw_paths(ax, paths: Sequence[PathSegment], colour: str, width: float) -> None:
    for p in paths:
        a, b = p.start_xy_m, p.end_xy_m
        ax.plot([a[0], b[0]], [a[1], b[1]], color=colour, lw=width)


def plot_rounds(path: Path, rounds: Sequence[dict], region: FeasibleRegion, lens: CameraIntrinsics,
                search: Search2D | Search3D, g_of: Callable[[np.ndarray, Sequence[PathSegment]], np.ndarray]) -> None:
    """`rounds`: per round, its estimated and true paths and the (n, 6) poses named in POSES; `g_of(params, paths)`
    gives G (n, M) of cameras on paths (the run's form)."""
    rounds = [r for r in rounds if r.get("estimated")]
    if not rounds:
        return
    n = len(rounds[0]["planned"])
    fig, axes = plt.subplots(len(rounds), n, figsize=(5.5 * n, 4.2 * len(rounds)), squeeze=False)
    for row, r in zip(axes, rounds):
        planned = np.asarray(r["planned"])
        for i, ax in enumerate(row):
            before = g_of(planned[:i], r["estimated"]) if i else np.zeros((0, len(r["estimated"])))
            xy, values = objective_map(r["estimated"], region, lens, search,
                                       coverage_weights(before, len(r["estimated"])))
            grid, extent = lattice_grid(xy, values)
            image = ax.imshow(grid, origin="lower", extent=extent, cmap="viridis", interpolation="nearest")
            fig.colorbar(image, ax=ax, shrink=0.8, label="best V_i over the heading")
            _draw_paths(ax, r["true"], "limegreen", 4.0)
            _draw_paths(ax, r["estimated"], "white", 1.5)
            for key, colour, label in POSES:
                poses = np.asarray(r.get(key, []))
                if len(poses) > i:
                    x, y, yaw = poses[i, 0], poses[i, 1], poses[i, 3]
                    ax.annotate("", xy=(x + 0.8 * np.cos(yaw), y + 0.8 * np.sin(yaw)), xytext=(x, y),
                                arrowprops=dict(arrowstyle="->", color=colour, lw=2))
                    ax.plot([x], [y], "o", color=colour, ms=5, label=label)
            ax.set_title(f"round {r['round'] + 1}, camera {i + 1}")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            ax.set_aspect("equal")
            if i == 0:
                ax.legend(loc="lower left", fontsize=7)
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    tmp.replace(path)

"""PNG plots of camera selection runs: paper 000's histograms over time (Fig. 4 / 6), the selection timeline
against the oracle, and paper 001's per-segment scores (Fig. 4).

Each function draws on its own matplotlib `Figure` (no pyplot, so no global figure registry to leak between
runs), renders it to PNG in memory and writes it atomically (scenarios.atomic), then returns the path.
matplotlib is imported inside the functions: importing this module costs nothing for runs without plots.
"""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.families.camera_selection.metrics import SwitchParams, SwitchTimeline, handovers

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DPI = 100


def _figure(width_in: float, height_in: float, layout: str | None = "constrained") -> Figure:
    import matplotlib

    matplotlib.use("Agg")  # headless; a no-op when already selected
    from matplotlib.figure import Figure

    return Figure(figsize=(width_in, height_in), dpi=DPI, layout=layout)


def _save(fig: Figure, path: Path | str) -> Path:
    path = Path(path)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    write_bytes(path, buffer.getvalue())
    return path


def plot_histograms_over_time(
    stamps_s: npt.ArrayLike,
    histograms: Mapping[str, npt.ArrayLike],
    switch_stamps_s: Sequence[float],
    path: Path | str,
) -> Path:
    """Paper 000 Fig. 4 / 6: per camera, the histogram of its static-feature queue at every frame.

    Args:
      stamps_s: (T,) frame stamps, seconds.
      histograms: camera -> (T, bins) counts (the method's H_i at each frame; zeros before the queue fills).
      switch_stamps_s: stamps where the main camera changed: a red horizontal line each.
      path: the PNG to write.
    One panel per camera, time running down (the paper's layout), bins across, colour = frequency (jet: high
    red, low blue, as in the paper).
    """
    stamps = np.asarray(stamps_s, np.float64)
    if not histograms:
        raise ValueError("no histograms to plot")
    # Fixed margins, in inches, not the constrained layout: nothing here grows with the data but the panel count
    # (the time ticks, the bin ticks, the colour bar), and the layout engine doubled the figure's cost (0.8 against
    # 0.4 s for camera_switch/dynamic_forward's four panels on the project's 2-core machine).
    width_in, height_in = 2.2 * len(histograms) + 0.8, 4.5
    left_in, right_in, bottom_in, top_in = 0.6, 0.1, 0.5, 1.15  # time label and ticks; bin label and ticks; bar
    fig = _figure(width_in, height_in, layout=None)
    axes = fig.subplots(1, len(histograms), sharey=True, squeeze=False,
                        gridspec_kw={"left": left_in / width_in, "right": 1.0 - right_in / width_in,
                                     "bottom": bottom_in / height_in, "top": 1.0 - top_in / height_in,
                                     "wspace": 0.06})[0]
    t0, t1 = (float(stamps[0]), float(stamps[-1])) if stamps.size else (0.0, 1.0)
    if t1 <= t0:
        t1 = t0 + 1.0
    vmax = max(float(np.max(np.asarray(h))) for h in histograms.values()) or 1.0
    image = None
    for ax, (camera, hist) in zip(axes, histograms.items()):
        hist = np.asarray(hist, np.float64)
        if hist.ndim != 2 or hist.shape[0] != stamps.size:
            raise ValueError(f"histograms[{camera!r}] has shape {hist.shape}, expected ({stamps.size}, bins)")
        bins = hist.shape[1]
        # extent puts bin b at x = b and row 0 (the first frame) at the top: time runs down.
        image = ax.imshow(hist, aspect="auto", cmap="jet", vmin=0.0, vmax=vmax, interpolation="nearest",
                          extent=(-0.5, bins - 0.5, t1, t0))
        for stamp in switch_stamps_s:
            ax.axhline(float(stamp), color="red", linewidth=2.0)
        ax.set_title(camera, fontsize=9)
        ax.set_xticks(range(bins))
        ax.set_xlabel("bin")
    axes[0].set_ylabel("time (s)")
    if image is not None:
        # Centred over the panels, 0.6 of their width, its ticks and label above it.
        panels_frac = 1.0 - (left_in + right_in) / width_in
        bar = fig.add_axes((left_in / width_in + 0.2 * panels_frac, 1.0 - 0.68 / height_in, 0.6 * panels_frac,
                            0.18 / height_in))
        fig.colorbar(image, cax=bar, orientation="horizontal", label="frames in bin")
        bar.xaxis.set_ticks_position("top")
        bar.xaxis.set_label_position("top")
    return _save(fig, path)


def plot_selection_timeline(timeline: SwitchTimeline, path: Path | str, params: SwitchParams = SwitchParams()) -> Path:
    """The method's main camera and the oracle's best over time (stairs), the oracle's scores below.

    The onset of each owed hand-over (as `switch_metrics` defines it) is a dotted vertical line; frames the method
    judged blocked are shaded.
    """
    cameras = timeline.cameras
    index = {name: i for i, name in enumerate(cameras)}
    t = timeline.stamps_s
    fig = _figure(8.0, 5.0)
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(1.0, 1.2))
    top.step(t, [index[name] for name in timeline.main_camera], where="post", linewidth=2.0, label="method main")
    oracle_best = [index[name] for name in timeline.trailing_best(params.window_s)]
    top.step(t, oracle_best, where="post", linestyle="--", linewidth=1.5, label="oracle best")
    top.set_yticks(range(len(cameras)), cameras)
    top.set_ylim(-0.5, len(cameras) - 0.5)
    top.set_ylabel("camera")
    blocked = np.asarray(timeline.blocked, bool)
    if blocked.any():
        top.fill_between(t, -0.5, len(cameras) - 0.5, where=blocked, step="post", color="grey", alpha=0.25,
                         label="blocked (method)")
    for name in cameras:
        bottom.plot(t, timeline.oracle_score[name], label=name)
    bottom.set_ylim(bottom=0.0)
    bottom.set_ylabel("oracle score")
    bottom.set_xlabel("time (s)")
    for h in handovers(timeline, params):
        onset = t[h.onset_frame]
        for ax in (top, bottom):
            ax.axvline(onset, color="red", linestyle=":", linewidth=1.5)
        top.annotate("onset", (onset, len(cameras) - 0.5), color="red", fontsize=8, va="top", ha="left")
    top.legend(fontsize=7, loc="lower right")
    bottom.legend(fontsize=7, loc="lower right", ncols=min(len(cameras), 4))
    return _save(fig, path)


def plot_segment_scores(
    segment_index: npt.ArrayLike,
    scores: Mapping[str, npt.ArrayLike],
    chosen: Sequence[str],
    oracle_best: Sequence[str] | None,
    path: Path | str,
    title: str = "",
) -> Path:
    """Paper 001 Fig. 4: one line per camera of its score per segment; the chosen camera is marked per segment.

    Args:
      segment_index: (S,) segment numbers.
      scores: camera -> (S,) the method's score per segment.
      chosen: (S,) the camera the method chose for each segment (a filled dot on its line).
      oracle_best: (S,) the oracle's best camera per segment (a red open square on that camera's line), or
        None to leave it out. Its scores are the method's, so a square off the dot shows a disagreement.
      path: the PNG to write.
      title: the figure title.
    """
    x = np.asarray(segment_index, np.float64)
    if len(chosen) != x.size or (oracle_best is not None and len(oracle_best) != x.size):
        raise ValueError(f"chosen ({len(chosen)}) and oracle_best must have one entry per segment ({x.size})")
    series = {name: np.asarray(values, np.float64) for name, values in scores.items()}
    for name, values in series.items():
        if values.shape != x.shape:
            raise ValueError(f"scores[{name!r}] has shape {values.shape}, expected {x.shape}")
    fig = _figure(8.0, 3.5)
    ax = fig.subplots()
    colours = {}
    for name, values in series.items():
        (line,) = ax.plot(x, values, marker=".", markersize=3, linewidth=1.0, label=name)
        colours[name] = line.get_color()
    at = np.arange(x.size)
    ax.scatter(x, [series[name][i] for i, name in zip(at, chosen)], s=40, c=[colours[n] for n in chosen],
               edgecolors="black", zorder=3, label="chosen")
    if oracle_best is not None:
        ax.scatter(x, [series[name][i] for i, name in zip(at, oracle_best)], s=90, marker="s",
                   facecolors="none", edgecolors="red", zorder=4, label="oracle best")
    ax.set_xlabel("segment")
    ax.set_ylabel("score")
    if title:
        ax.set_title(title)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    return _save(fig, path)

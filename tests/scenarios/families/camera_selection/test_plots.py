"""Each plot writes a real PNG and draws what it is given: changing the data changes the picture where it should."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from rigbench.scenarios.families.camera_selection.metrics import SwitchTimeline
from rigbench.scenarios.families.camera_selection.plots import (
    plot_histograms_over_time,
    plot_segment_scores,
    plot_selection_timeline,
)

CAMERAS = ("front", "right", "back", "left")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def read_png(path: Path) -> np.ndarray:
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC and len(data) > 2000
    image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
    assert image is not None and image.shape[0] > 100 and image.shape[1] > 100
    return image


def histograms(n: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    return {name: rng.integers(0, 36, (n, 5)) for name in CAMERAS}


def test_histograms_over_time_writes_a_png_with_the_switch_lines(tmp_path: Path) -> None:
    stamps = np.arange(60) / 18.0
    with_line = plot_histograms_over_time(stamps, histograms(60), [1.5], tmp_path / "hist.png")
    without = plot_histograms_over_time(stamps, histograms(60), [], tmp_path / "plain.png")
    assert with_line == tmp_path / "hist.png"
    a, b = read_png(with_line), read_png(without)
    assert a.shape == b.shape and np.count_nonzero(np.any(a != b, axis=2)) > 100  # the red lines
    assert not list(tmp_path.glob(".*"))  # the atomic write left no temporary file behind


def _timeline(switch_at: int, n: int = 50) -> SwitchTimeline:
    main = ("front",) * switch_at + ("back",) * (n - switch_at)
    scores = {name: np.full(n, 0.2) for name in CAMERAS}
    scores["front"][15:] = 0.0
    return SwitchTimeline(
        stamps_s=np.arange(n) / 10.0, main_camera=main, blocked=np.arange(n) >= 18, oracle_score=scores,
        initial_main="front", cameras=CAMERAS)


def test_selection_timeline_draws_the_switch_where_it_happened(tmp_path: Path) -> None:
    early = read_png(plot_selection_timeline(_timeline(20), tmp_path / "sub" / "early.png"))
    late = read_png(plot_selection_timeline(_timeline(40), tmp_path / "sub" / "late.png"))
    assert early.shape == late.shape
    # Only the main camera's stairs moved (t = 2 s against 4 s): the pictures differ, in a band of columns between
    # the two switch times, not all over.
    changed_columns = np.flatnonzero(np.any(early != late, axis=(0, 2)))
    assert changed_columns.size > 10
    assert changed_columns.max() - changed_columns.min() < 0.6 * early.shape[1]


def test_segment_scores_draw_the_oracles_choice(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    scores = {name: rng.uniform(0, 50, 12) for name in CAMERAS}
    chosen = [max(CAMERAS, key=lambda name: scores[name][i]) for i in range(12)]
    oracle = [CAMERAS[i % 4] for i in range(12)]
    with_oracle = read_png(plot_segment_scores(np.arange(12), scores, chosen, oracle, tmp_path / "segments.png",
                                               "tracking"))
    without = read_png(plot_segment_scores(np.arange(12), scores, chosen, None, tmp_path / "no_oracle.png", "tracking"))
    assert with_oracle.shape == without.shape
    assert np.count_nonzero(np.any(with_oracle != without, axis=2)) > 50  # the oracle's choices are drawn

"""Each plot writes a real, non-empty PNG of the expected size, quickly, and draws what it is given."""

from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np

from rigbench.scenarios.families.camera_selection.plots import plot_histograms_over_time, plot_segment_scores, plot_selection_timeline
from rigbench.scenarios.families.camera_selection.metrics import SwitchTimeline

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
    start = time.perf_counter()
    with_line = plot_histograms_over_time(stamps, histograms(60), [1.5], tmp_path / "hist.png")
    elapsed = time.perf_counter() - start
    without = plot_histograms_over_time(stamps, histograms(60), [], tmp_path / "plain.png")
    assert with_line == tmp_path / "hist.png"
    a, b = read_png(with_line), read_png(without)
    assert a.shape == b.shape and np.count_nonzero(np.any(a != b, axis=2)) > 100  # the red lines
    assert elapsed < 3.0  # includes matplotlib's first import; later plots are well under 1 s
    assert not list(tmp_path.glob(".*"))  # the atomic write left no temporary file behind


def test_selection_timeline_writes_a_png(tmp_path: Path) -> None:
    n = 50
    main = ("front",) * 20 + ("back",) * 30
    dynamic = {name: np.zeros(n) for name in CAMERAS}
    dynamic["front"][15:] = 0.8
    static = {name: np.linspace(0.2, 0.8, n) for name in CAMERAS}
    timeline = SwitchTimeline(
        stamps_s=np.arange(n) / 10.0, main_camera=main, blocked=np.arange(n) >= 18,
        oracle_ranking=(("back", "left", "front", "right"),) * n,
        oracle_ranking_excl_main=(("back", "left", "right"),) * n,
        static_fraction=static, dynamic_fraction=dynamic, initial_main="front", cameras=CAMERAS)
    start = time.perf_counter()
    path = plot_selection_timeline(timeline, tmp_path / "sub" / "timeline.png")
    assert time.perf_counter() - start < 1.5
    read_png(path)


def test_segment_scores_writes_a_png(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    scores = {name: rng.uniform(0, 50, 12) for name in CAMERAS}
    chosen = [max(CAMERAS, key=lambda name: scores[name][i]) for i in range(12)]
    oracle = [CAMERAS[i % 4] for i in range(12)]
    start = time.perf_counter()
    path = plot_segment_scores(np.arange(12), scores, chosen, oracle, tmp_path / "segments.png", "tracking")
    assert time.perf_counter() - start < 1.5
    read_png(path)
    read_png(plot_segment_scores(np.arange(12), scores, chosen, None, tmp_path / "no_oracle.png"))

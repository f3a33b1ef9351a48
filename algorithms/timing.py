"""Time windows counted in frames: the one definition that methods and their oracles share (numpy-free)."""

from __future__ import annotations


def frames_per_window(rate_hz: float, window_s: float) -> int:
    """NF = round(rate_hz * window_s), at least 1 (paper 000: 18 fps x 2 s = 36 frames).

    Every method that keeps a window of frames (the velocity map's queues, the feature-lifetime segments) and every
    oracle or scorer that averages over "the same window" calls this, so the two cannot disagree by a frame.
    """
    if not rate_hz > 0 or not window_s > 0:
        raise ValueError(f"a window needs a positive rate and length, got rate_hz={rate_hz}, window_s={window_s}")
    return max(1, round(rate_hz * window_s))

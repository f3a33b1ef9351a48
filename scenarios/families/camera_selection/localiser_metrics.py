"""The localiser's metric names (localiser_eval.py computes them); light, so the family can list them without
importing OpenCV or evo."""

from __future__ import annotations

from collections.abc import Sequence

from rigbench.scenarios.families.base import MetricDef

DEFAULT_TRACKS = ("method", "keep_main", "oracle")
METHOD_TRACK = "method"


def ate_metric_name(track: str) -> str:
    return "vo_ate_m" if track == METHOD_TRACK else f"vo_ate_{track}_m"


def localiser_metric_defs(track_names: Sequence[str] = DEFAULT_TRACKS) -> tuple[MetricDef, ...]:
    """The metrics `LocaliserTracks.metrics` reports for these tracks, for the family's metric list."""
    defs = [MetricDef(ate_metric_name(t), "higher", "m",
                      f"fused VO + wheels on the {t} track's cameras: position RMSE against truth (evo APE, "
                      "no alignment)") for t in track_names]
    defs.append(MetricDef("odom_ate_m", "higher", "m", "wheel odometry alone, same stamps (evo APE, no alignment)"))
    defs.append(MetricDef("vo_used_fraction", "lower", "1",
                          "frames of the method track whose VO increment was fused (not failed, gated or a switch)"))
    defs.append(MetricDef("vo_gated_fraction", "both", "1",
                          "frames of the method track whose VO increment the chi-square gate rejected"))
    return tuple(defs)

"""The metrics of surveillance scenarios (paper 002: the courtyard sequences of section 3.3).

Tracking in the image of the first surveillance camera (CLEAR-MOT and identity scores with motmetrics, HOTA from its
published definition, track_metrics.py) and on the ground (the same with metres), the ground position error, the
activity classes per frame against the scripted labels, and the operator's alerts. Every tracking number is also
given for the nearest-neighbour baseline (suffix `_baseline`, algorithms/tracking/baseline.py) on the same frames.
"""

from __future__ import annotations

from rigbench.algorithms.types import Activity
from rigbench.scenarios.families.base import MetricDef

BASELINE = "_baseline"


def _tracking(suffix: str, who: str) -> tuple[MetricDef, ...]:
    return (
        MetricDef(f"mota{suffix}", "lower", "1", f"MOTA in the image ({who})"),
        MetricDef(f"idf1{suffix}", "lower", "1", f"IDF1 in the image ({who})"),
        MetricDef(f"hota{suffix}", "lower", "1", f"HOTA in the image ({who})"),
        MetricDef(f"deta{suffix}", "lower", "1", f"HOTA's detection accuracy DetA ({who})"),
        MetricDef(f"assa{suffix}", "lower", "1", f"HOTA's association accuracy AssA ({who})"),
        MetricDef(f"mean_iou{suffix}", "lower", "1", f"mean IoU of the matched boxes, 1 - MOTP ({who})"),
        MetricDef(f"id_switches{suffix}", "higher", "1", f"identity switches ({who})"),
        MetricDef(f"fragmentations{suffix}", "higher", "1", f"track fragmentations ({who})"),
        MetricDef(f"mostly_tracked{suffix}", "lower", "1", f"share of people tracked in >= 80 % of their frames ({who})"),
        MetricDef(f"mota_ground{suffix}", "lower", "1", f"MOTA on the ground, 1 m gate ({who})"),
        MetricDef(f"idf1_ground{suffix}", "lower", "1", f"IDF1 on the ground ({who})"),
        MetricDef(f"hota_ground{suffix}", "lower", "1", f"HOTA on the ground, similarity 0 at 2 m ({who})"),
        MetricDef(f"ground_error_cm{suffix}", "higher", "cm",
                  f"mean ground distance of the image-matched tracks from the people ({who})"),
        MetricDef(f"activity_f1_macro{suffix}", "lower", "1",
                  f"activity F1 averaged over the classes the truth shows ({who})"),
        MetricDef(f"alerts_missed{suffix}", "higher", "1", f"alerting episodes without an alert ({who})"),
        MetricDef(f"false_alerts{suffix}", "higher", "1", f"alerts on no one or outside an episode of their class ({who})"),
    )


def _per_class() -> tuple[MetricDef, ...]:
    out = []
    for a in Activity:
        out += [MetricDef(f"activity_precision_{a.value}", "lower", "1", f"per-frame precision of {a.value}"),
                MetricDef(f"activity_recall_{a.value}", "lower", "1", f"per-frame recall of {a.value}"),
                MetricDef(f"activity_f1_{a.value}", "lower", "1", f"per-frame F1 of {a.value}"),
                MetricDef(f"alert_latency_s_{a.value}", "higher", "s",
                          f"mean delay from a {a.value} episode's start to its first alert (episodes alerted)")]
    return tuple(out)


TRACK_METRICS: tuple[MetricDef, ...] = (
    *_tracking("", "the paper's tracker"),
    *_tracking(BASELINE, "the nearest-neighbour baseline"),
    *_per_class(),
    MetricDef("people", "both", "1", "people the camera saw (truth)"),
    MetricDef("truth_frames", "both", "1", "frames of the scored camera"),
    MetricDef("homography_rmse_px", "higher", "px", "reprojection error of the ground markers in the calibration"),
    MetricDef("alerting_episodes", "both", "1", "scripted episodes of an alerting activity (truth)"),
)

# The dual camera (paper 002 section 6, Table 3), on the PTZ camera's images.
PTZ_METRICS: tuple[MetricDef, ...] = (
    MetricDef("centring_error_x_px_mean", "higher", "px",
              "mean |x| of the followed person's centroid from the PTZ image centre (Table 3: 4.14 px)"),
    MetricDef("centring_error_y_px_mean", "higher", "px", "the same in y (Table 3: 8.77 px)"),
    MetricDef("centring_error_x_px_std", "higher", "px", "its standard deviation in x (Table 3: 2.91 px)"),
    MetricDef("centring_error_y_px_std", "higher", "px", "its standard deviation in y (Table 3: 5.11 px)"),
    MetricDef("centring_frames", "both", "1", "PTZ frames the centring error is measured on (target >= half in view)"),
    MetricDef("time_on_target", "lower", "1", "share of frames with a target in which it is in the PTZ view"),
    MetricDef("target_height_fraction", "both", "1", "the followed person's height over the PTZ image's (zoom)"),
    MetricDef("target_changes", "both", "1", "times the PTZ camera changed the person it follows"),
    MetricDef("handover_latency_s", "higher", "s",
              "mean time from a change of target to the new person centred within a tenth of the image"),
)

# Camera placement (paper 002 sections 4.3 and 5.4, Table 2), per round, aggregated over rounds (placement_scorer.py).
PLACEMENT_METRICS: tuple[MetricDef, ...] = (
    MetricDef("rounds", "both", "1", "placement rounds (observe, place, verify)"),
    MetricDef("rounds_failed", "higher", "1", "rounds without a placement (no path, an infeasible region) or frames"),
    MetricDef("paths_estimated", "both", "1", "paths the host fitted to its tracks, mean per round"),
    MetricDef("path_recovery_min", "lower", "1", "share of the people's true lines an estimated path recovers "
              "(within 10 deg and 0.5 m), worst round"),
    MetricDef("path_angle_error_deg_max", "higher", "deg", "largest angle of an estimated path from its true line"),
    MetricDef("paths_spurious_max", "higher", "1", "estimated paths near no true line (beyond 10 deg or 0.5 m), worst "
              "round"),
    MetricDef("path_offset_m_max", "higher", "m", "largest offset of an estimated path's middle from its true line"),
    MetricDef("objective_initial", "both", "1", "eq. 6's V per true line of the cameras at their initial views"),
    MetricDef("objective_planned", "lower", "1", "V per true line of the host's planned poses"),
    MetricDef("objective_final", "lower", "1", "V per true line of the cameras where they got to"),
    MetricDef("objective_baseline", "both", "1", "V per true line of the installer's baseline (corners, aimed at the "
              "paths' middle)"),
    MetricDef("objective_estimated", "both", "1", "V per estimated path, as the host computed it"),
    MetricDef("objective_shortfall_max", "higher", "1", "V per true line planned minus V where the cameras got to, "
              "worst round (negative: they got somewhere better)"),
    MetricDef("arrival_error_m_max", "higher", "m", "largest distance of a mount from its planned place"),
    MetricDef("arrival_heading_error_deg_max", "higher", "deg", "largest heading error of a mount at its place"),
    MetricDef("pixels_on_target_initial", "both", "px", "horizontal extent of a person's image track in the camera "
              "that sees their line best, at the initial views (rendered), mean"),
    MetricDef("pixels_on_target_final", "lower", "px", "the same at the placed views, mean"),
    MetricDef("pixels_on_target_ratio_min", "lower", "1", "placed over initial pixels on target, worst person"),
    MetricDef("chart_readable_initial", "both", "1", "eye-chart characters recognised at the initial view "
              "(Table 2: 5 and 6 of 35), mean over the people carrying a chart"),
    MetricDef("chart_readable_final", "lower", "1", "the same at the placed view (Table 2: 15 and 17 of 35)"),
    MetricDef("chart_gain_min", "lower", "1", "placed minus initial characters, worst person (Table 2: +10, +11)"),
    MetricDef("chart_characters", "both", "1", "characters on the chart (Table 2: 35)"),
    MetricDef("placement_ms_max", "higher", "ms", "the longest placement computation of a round"),
)

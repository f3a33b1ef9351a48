"""The metrics of the recognition scorer (paper 003, III-B and III-C), declared once.

Per observation, an observation counts as right when the answer the method gives at that moment (from the track's
observations so far) names the observed object (and, for views, its true view); per track, the answer from the whole
track. `mono` answers each observation alone (per track: the fraction of its observations right), `multi` averages
eq. 2 over the sequence, `multi_odom` is the HMM with odometry. The true view is the database bearing nearest to the
camera's true bearing around the object, in the object's frame.
"""

from __future__ import annotations

from rigbench.scenarios.families.base import MetricDef

METHODS = ("mono", "multi", "multi_odom")
GAIN_AT = 25  # paper 003, III-B: "with 25 or more observations"


def _accuracy_defs() -> tuple[MetricDef, ...]:
    out = []
    for m in METHODS:
        for what in ("object", "view"):
            out.append(MetricDef(f"{what}_accuracy_{m}", "lower", "1",
                                 f"{m}: fraction of observations whose {what} is right, answered online"))
            out.append(MetricDef(f"{what}_accuracy_{m}_track", "lower", "1",
                                 f"{m}: per track (whole sequence), the {what} accuracy, averaged over tracks"))
    return tuple(out)


RECOGNITION_METRICS: tuple[MetricDef, ...] = (
    *_accuracy_defs(),
    MetricDef("gain_object_at_25", "lower", "1",
              "object rate of multi_odom minus mono's, over prefixes of 25 or more observations (Fig. 5: ~0.30)"),
    MetricDef("gain_view_at_25", "lower", "1",
              "view rate of multi_odom minus mono's, over prefixes of 25 or more observations (Fig. 5: ~0.40)"),
    MetricDef("gain_odom_at_25", "lower", "1",
              "object rate of multi_odom minus multi's, over prefixes of 25 or more observations (paper: ~0.07)"),
    MetricDef("object_accuracy_mono_near_view", "lower", "1",
              "mono: object accuracy of views within 1/6 of the view spacing of a database bearing (7.5 deg of 45)"),
    MetricDef("object_accuracy_mono_between_views", "lower", "1",
              "mono: object accuracy of views at least 1/3 of the spacing away from every database bearing"),
    MetricDef("tracks_scored", "lower", "1", "tracks of an object with at least min_track_observations observations"),
    MetricDef("observations_scored", "lower", "1", "observations of the scored tracks"),
    MetricDef("objects_never_tracked", "higher", "1", "objects seen within 3 m that no scored track follows"),
    MetricDef("split_tracks", "higher", "1", "extra scored tracks of an object already tracked"),
    MetricDef("merged_tracks", "higher", "1", "scored tracks with a second object in >= 20 % of their observations"),
    MetricDef("background_tracks", "higher", "1", "scored tracks whose observations are mostly floor or walls"),
    MetricDef("invalid_database_views", "higher", "1", "database views whose segmentation found no object"),
    MetricDef("segmentation_ms", "higher", "ms", "mean segmentation time per frame", timing=True),
    MetricDef("descriptor_ms", "higher", "ms", "mean VFH + K-NN time per frame", timing=True),
)
# Driven by the host (drive: active | forward).
ACTIVE_METRICS: tuple[MetricDef, ...] = (
    MetricDef("passes_completed", "lower", "1", "orbit passes the driver finished within their path budget"),
    MetricDef("orbit_path_m", "both", "m", "distance the robot truly travelled on its orbits"),
    MetricDef("orbit_reversals", "both", "1", "times the driver turned back on an orbit (active: 0 for forward)"),
    MetricDef("collisions", "higher", "1", "control ticks with the robot touching an object"),
)

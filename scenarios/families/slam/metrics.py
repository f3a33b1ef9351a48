"""The metrics of SLAM and navigation scenarios (paper 004: Fig. 5, Fig. 6, Table I).

Trajectory metrics are at the keyframes (the vertices of the topological map), in the map frame, which is the
odometry frame, which starts at the true spawn pose (sim/odometry.py). ATE is evo's APE aligned at the first pose
only (`evo_ape tum true.txt slam.txt --align_origin` on the TUM files a run writes gives the same number). Map metrics carry the floor-camera preset (`_near`, `_far`) of the map they score.
"""

from __future__ import annotations

from rigbench.scenarios.families.base import MetricDef
from rigbench.scenarios.families.slam.task import VARIANT_NAMES

BACKENDS = ("odometry", *VARIANT_NAMES)  # the odometry-only back end (no loop closure) always runs
PRESETS = ("near", "far")


def _per_backend() -> tuple[MetricDef, ...]:
    out = []
    for b in BACKENDS:
        out.append(MetricDef(f"ate_m_{b}", "higher", "m", f"ATE (evo APE at the keyframes, aligned at the first pose) of the {b} back end"))
        if b != "odometry":
            out.append(MetricDef(f"loop_closures_{b}", "both", "1", f"loop closures the {b} back end accepted"))
            out.append(MetricDef(f"lc_recall_{b}", "lower", "1",
                                 f"fraction of true revisit events the {b} back end closed"))
            out.append(MetricDef(f"lc_vertex_recall_{b}", "lower", "1",
                                 f"fraction of truly revisiting keyframes the {b} back end closed"))
            out.append(MetricDef(f"true_revisit_events_{b}", "both", "1", f"true revisit events of the {b} back end"))
            out.append(MetricDef(f"lc_precision_{b}", "lower", "1",
                                 f"fraction of the {b} back end's closures that are true revisits"))
            out.append(MetricDef(f"lc_rejected_{b}", "both", "1",
                                 f"closures the {b} back end detected and its verification refused"))
            out.append(MetricDef(f"lc_rejected_true_{b}", "higher", "1",
                                 f"refused closures of the {b} back end that were true revisits"))
    return tuple(out)


def _per_preset() -> tuple[MetricDef, ...]:
    out = []
    for p in PRESETS:
        out += [
            MetricDef(f"map_iou_{p}", "lower", "1", f"free-space IoU against the true grid in the explored area ({p})"),
            MetricDef(f"obstacle_precision_{p}", "lower", "1",
                      f"map obstacle-boundary cells within tolerance of a true obstacle ({p})"),
            MetricDef(f"obstacle_recall_{p}", "lower", "1",
                      f"true obstacle-boundary cells in the explored area found by the map ({p})"),
            MetricDef(f"boundary_error_cm_{p}", "higher", "cm",
                      f"mean distance of the map's obstacle boundary from the true obstacles ({p})"),
            MetricDef(f"boundary_error_p95_cm_{p}", "higher", "cm",
                      f"95th percentile of that distance ({p})"),
            MetricDef(f"unsafe_pose_{p}", "higher", "1", f"positions where the robot's disc fits the map's free "
                      f"space but truly touches an obstacle ({p})"),
            MetricDef(f"unsafe_free_{p}", "higher", "1", f"fraction of the map's free cells truly occupied ({p})"),
            MetricDef(f"explored_area_m2_{p}", "lower", "m2", f"area the map knows, inside the room ({p})"),
            *(MetricDef(f"colour_{m}_{a}_as_{b}_{p}", "higher", "1",
                        f"{a} pixels a floor model {how} fitted to the true floor colours calls {b} (with "
                        f"sensors.segmentation; colour_bound.py) ({p})")
              for m, how in (("gmm", "of the classifier's L Gaussians"), ("hist", "of 32^3 colour bins"))
              for a, b in (("obstacle", "floor"), ("floor", "obstacle"))),
            *(MetricDef(f"colour_method_{a}_as_{b}_{p}", "higher", "1",
                        f"{a} pixels the run's classifier calls {b}, of those it gives evidence to (with "
                        f"sensors.segmentation; colour_bound.py) ({p})")
              for a, b in (("obstacle", "floor"), ("floor", "obstacle"))),
        ]
    return tuple(out)


SLAM_METRICS: tuple[MetricDef, ...] = (
    MetricDef("keyframes", "both", "1", "vertices of the primary back end's topological map"),
    MetricDef("ate_m", "higher", "m", "ATE of the primary back end at its keyframes (evo APE, aligned at the first pose)"),
    MetricDef("rpe_m_per_m", "higher", "m", "RPE of the primary back end per metre travelled (evo, delta 1 m)"),
    MetricDef("ate_ratio_to_odometry", "higher", "1", "the primary ATE over the odometry-only ATE (below 1: the "
              "loop closures helped)"),
    MetricDef("checkpoint_mean_cm", "higher", "cm", "Table I: mean 2-D error at the seeded checkpoints"),
    MetricDef("checkpoint_max_cm", "higher", "cm", "Table I: largest 2-D error at the seeded checkpoints"),
    MetricDef("loop_closures", "both", "1", "loop closures the primary back end accepted"),
    MetricDef("lc_precision", "lower", "1", "fraction of the primary closures that are true revisits (absent without closures)"),
    MetricDef("lc_recall", "lower", "1", "fraction of true revisit events with a correct closure"),
    MetricDef("lc_vertex_recall", "lower", "1", "fraction of truly revisiting keyframes with a correct closure "
              "within 3 keyframes"),
    MetricDef("true_revisit_events", "both", "1", "runs of keyframes that truly revisit an earlier place"),
    MetricDef("collisions", "higher", "1", "contact episodes between the robot and the scene (contact resuming "
              "within 1 s is the same episode)"),
    MetricDef("contact_time_s", "higher", "s", "time the robot spent touching the scene"),
    MetricDef("path_length_m", "lower", "m", "distance the robot truly travelled"),
    MetricDef("slam_ms_per_keyframe", "higher", "ms", "wall time of the SLAM node per keyframe (all back ends)",
              timing=True),
    MetricDef("closures_front_back_over_front", "lower", "1", "Fig. 5: loop closures with two cameras over those "
              "with the front one only (both variants run)"),
    MetricDef("ate_front_back_over_front", "higher", "1", "Fig. 5: ATE with two cameras over that with the front "
              "one only (both variants run)"),
    *_per_backend(),
    *_per_preset(),
)

NAV_METRICS: tuple[MetricDef, ...] = (
    MetricDef("goals_reached", "lower", "1", "goals the navigator reached within tolerance (its own estimate)"),
    MetricDef("goals_given_up", "higher", "1", "goals the navigator gave up (blocked or timed out)"),
    MetricDef("stalls", "higher", "1", "times the navigator stalled (under 5 cm in 8 s of driving) and backed off"),
    MetricDef("goal_error_m", "higher", "m", "mean true distance from a goal when the navigator said reached"),
    MetricDef("explored_fraction", "lower", "1", "fraction of the room's truly free floor the primary map knows"),
    MetricDef("explored_area_m2_60s", "lower", "m2", "explored area after 60 s (the area-over-time curve)"),
    MetricDef("time_between_collisions_s", "lower", "s", "run time over (collisions + 1)"),
    MetricDef("collisions_unseen", "higher", "1", "collisions whose contact point DWA's obstacle points did not hold "
              "within 5 cm at the first contact (perception misses; collisions.csv has every episode)"),
)

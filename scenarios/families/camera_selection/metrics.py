"""Camera-switching metrics: a selection method's per-frame choices against the oracle and the true visibility.

Pure functions over per-frame series aligned on the method's frame ticks (no scorer state here; the switching
scorer collects the series and calls these at the end of a run). The oracle rankings come from
`oracle_localisation`; the visibility fractions from `sim.ground_truth.CameraVisibility`.

Definitions (T frames, stamps t_0 < ... < t_{T-1}; main_k = the method's main camera after frame k's decision,
main_{-1} = initial_main):
  occlusion onset  first t_k where dynamic_fraction[initial_main][k] >= onset_dynamic_fraction.
                   No onset: nothing blocked the initial view, so no switch is expected: `occluded` = 0,
                   `occlusion_onset_s` = -1, `switched` = 0, `switch_latency_s` = 0, `chose_oracle_*` = 0,
                   `switched_to_index` = -1 (any switch is then counted by `false_switches`).
  the switch       the first k with t_k >= onset and main_k != main_{k-1}; `switched` = 1 and
                   `switch_latency_s` = t_k - onset. Onset without a switch: `switched` = 0 and the latency is
                   the remaining time t_{T-1} - onset (a lower bound of the true latency).
  chose_oracle_*   main_k of the switch against the oracle's ranking at frame k computed WITHOUT the camera the
                   method was leaving (`oracle_ranking_excl_main`): best = its first, top2 = its first two.
  false_switches   changes of main (any k) whose camera switched away from, main_{k-1}, had dynamic_fraction <
                   onset_dynamic_fraction at every frame in [t_k - false_window_s, t_k]: it was not occluded.
                   (A switch away from a view that ego-motion made useless also counts: only occlusion by a
                   moving thing is taken as a reason here.)
  lost_fraction    frames where static_fraction[main_k] < lost_static_fraction while another camera has
                   static_fraction >= lost_static_fraction: localisation lost although a usable view existed.
  oracle_agreement frames where main_k == oracle_ranking[k][0].
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from rigbench.scenarios.families.base import MetricDef

# camera_switch (paper 000): the definitions are in the module docstring.
SWITCH_METRICS: tuple[MetricDef, ...] = (
    MetricDef("occluded", "both", "1", "1 when something moving covered the initial main view"),
    MetricDef("occlusion_onset_s", "both", "s", "when the occlusion began (-1: never)"),
    MetricDef("switched", "lower", "1", "1 when the method switched after the onset"),
    MetricDef("switch_latency_s", "higher", "s", "from the onset to the switch (the rest of the run if none)"),
    MetricDef("chose_oracle_best", "lower", "1", "the camera switched to is the oracle's best of the others"),
    MetricDef("chose_oracle_top2", "lower", "1", "the camera switched to is among the oracle's best two others"),
    MetricDef("switched_to_index", "both", "1", "rig index of the camera switched to (-1: none)"),
    MetricDef("switches", "both", "1", "changes of the main camera over the run"),
    MetricDef("false_switches", "higher", "1", "switches away from a view that was not occluded"),
    MetricDef("lost_fraction", "higher", "1", "frames on a view without static world while another had some"),
    MetricDef("oracle_agreement", "lower", "1", "frames whose main camera is the oracle's best"),
    MetricDef("oracle_best_index", "both", "1", "rig index of the oracle's best other camera at the end of the run"),
)
# What switch_metrics() returns; the scorer adds oracle_best_index.
SWITCH_METRIC_NAMES = frozenset(m.name for m in SWITCH_METRICS) - {"oracle_best_index"}

# Stamps are float seconds from a fixed-step clock; a window edge that falls on a frame keeps that frame.
_STAMP_EPS_S = 1e-9


def _read_only_float(values: npt.ArrayLike) -> npt.NDArray[np.float64]:
    array = np.array(values, dtype=np.float64)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True, eq=False)
class SwitchTimeline:
    """Per-frame series of one run, aligned on the method's frame ticks (T frames)."""

    stamps_s: npt.NDArray[np.float64]  # (T,) strictly increasing
    main_camera: tuple[str, ...]  # (T,) the method's main camera after each frame's decision
    blocked: npt.NDArray[np.bool_]  # (T,) the method's blocked flag
    oracle_ranking: tuple[tuple[str, ...], ...]  # (T,) oracle ranking, best first, nothing excluded
    # (T,) oracle ranking excluding the method's main camera before that frame's decision
    oracle_ranking_excl_main: tuple[tuple[str, ...], ...]
    static_fraction: Mapping[str, npt.NDArray[np.float64]]  # camera -> (T,) truth
    dynamic_fraction: Mapping[str, npt.NDArray[np.float64]]  # camera -> (T,) truth
    initial_main: str
    cameras: tuple[str, ...] = field(default=())  # rig order; () = the keys of static_fraction

    def __post_init__(self) -> None:
        set_ = object.__setattr__  # frozen: normalise the inputs once, here
        stamps = _read_only_float(self.stamps_s)
        n = stamps.shape[0] if stamps.ndim == 1 else -1
        if n < 1 or (n > 1 and not np.all(np.diff(stamps) > 0)):
            raise ValueError(f"stamps_s must be a non-empty, strictly increasing (T,) array, got shape {stamps.shape}")
        set_(self, "stamps_s", stamps)
        set_(self, "main_camera", tuple(self.main_camera))
        blocked = np.array(self.blocked, dtype=bool)
        blocked.setflags(write=False)
        set_(self, "blocked", blocked)
        set_(self, "oracle_ranking", tuple(tuple(r) for r in self.oracle_ranking))
        set_(self, "oracle_ranking_excl_main", tuple(tuple(r) for r in self.oracle_ranking_excl_main))
        set_(self, "static_fraction", {k: _read_only_float(v) for k, v in self.static_fraction.items()})
        set_(self, "dynamic_fraction", {k: _read_only_float(v) for k, v in self.dynamic_fraction.items()})
        set_(self, "cameras", tuple(self.cameras) or tuple(self.static_fraction))
        for name, length in (("main_camera", len(self.main_camera)), ("blocked", len(self.blocked)),
                             ("oracle_ranking", len(self.oracle_ranking)),
                             ("oracle_ranking_excl_main", len(self.oracle_ranking_excl_main))):
            if length != n:
                raise ValueError(f"{name} has {length} entries for {n} stamps")
        for kind, series in (("static_fraction", self.static_fraction), ("dynamic_fraction", self.dynamic_fraction)):
            missing = sorted(set(self.cameras) - set(series))
            if missing:
                raise ValueError(f"{kind} lacks cameras {missing}")
            for name, values in series.items():
                if values.shape != (n,):
                    raise ValueError(f"{kind}[{name!r}] has shape {values.shape}, expected ({n},)")
        unknown = sorted(set(self.main_camera) - set(self.cameras))
        if self.initial_main not in self.cameras or unknown:
            raise ValueError(f"main cameras {sorted({self.initial_main, *unknown})} must be among {list(self.cameras)}")

    @property
    def frames(self) -> int:
        return int(self.stamps_s.shape[0])

    def previous_main(self) -> tuple[str, ...]:
        """(T,) main camera before each frame's decision: initial_main, main_camera[0], ..., main_camera[T-2]."""
        return (self.initial_main, *self.main_camera[:-1])

    def change_frames(self) -> list[int]:
        """Frames k where the method changed its main camera (main_k != main_{k-1})."""
        return [k for k, (before, after) in enumerate(zip(self.previous_main(), self.main_camera)) if before != after]


def occlusion_onset_s(timeline: SwitchTimeline, onset_dynamic_fraction: float = 0.5) -> float | None:
    """First stamp where the initial main view is at least `onset_dynamic_fraction` covered by moving things."""
    hits = np.flatnonzero(timeline.dynamic_fraction[timeline.initial_main] >= onset_dynamic_fraction)
    return float(timeline.stamps_s[hits[0]]) if hits.size else None


def count_false_switches(timeline: SwitchTimeline, *, onset_dynamic_fraction: float = 0.5,
                         false_window_s: float = 2.0) -> int:
    """Changes away from a camera that no moving thing covered (>= onset fraction) in the preceding window."""
    stamps = timeline.stamps_s
    previous = timeline.previous_main()
    false = 0
    for k in timeline.change_frames():
        in_window = (stamps >= stamps[k] - false_window_s - _STAMP_EPS_S) & (np.arange(timeline.frames) <= k)
        left = timeline.dynamic_fraction[previous[k]][in_window]
        if np.all(left < onset_dynamic_fraction):
            false += 1
    return false


def switch_metrics(
    timeline: SwitchTimeline,
    *,
    onset_dynamic_fraction: float = 0.5,
    lost_static_fraction: float = 0.3,
    false_window_s: float = 2.0,
) -> dict[str, float]:
    """Flat metrics of one run (definitions in the module docstring); every value is a finite number."""
    stamps = timeline.stamps_s
    changes = timeline.change_frames()
    onset = occlusion_onset_s(timeline, onset_dynamic_fraction)
    out: dict[str, float] = {
        "occluded": 0.0, "occlusion_onset_s": -1.0, "switched": 0.0, "switch_latency_s": 0.0,
        "chose_oracle_best": 0.0, "chose_oracle_top2": 0.0, "switched_to_index": -1.0,
    }
    if onset is not None:
        out["occluded"], out["occlusion_onset_s"] = 1.0, onset
        after = [k for k in changes if stamps[k] >= onset - _STAMP_EPS_S]
        if after:
            k = after[0]
            chosen = timeline.main_camera[k]
            excl = timeline.oracle_ranking_excl_main[k]
            out.update(
                switched=1.0,
                switch_latency_s=float(stamps[k] - onset),
                chose_oracle_best=float(bool(excl) and chosen == excl[0]),
                chose_oracle_top2=float(chosen in excl[:2]),
                switched_to_index=float(timeline.cameras.index(chosen)),
            )
        else:
            out["switch_latency_s"] = float(stamps[-1] - onset)

    main_static = np.array([timeline.static_fraction[name][k] for k, name in enumerate(timeline.main_camera)])
    usable = np.stack([timeline.static_fraction[name] >= lost_static_fraction for name in timeline.cameras])
    main_index = np.array([timeline.cameras.index(name) for name in timeline.main_camera])
    usable_other = (usable & (np.arange(len(timeline.cameras))[:, None] != main_index[None, :])).any(axis=0)
    lost = (main_static < lost_static_fraction) & usable_other
    agree = [main == (ranking[0] if ranking else None)
             for main, ranking in zip(timeline.main_camera, timeline.oracle_ranking)]
    out.update(
        switches=float(len(changes)),
        false_switches=float(count_false_switches(timeline, onset_dynamic_fraction=onset_dynamic_fraction,
                                                  false_window_s=false_window_s)),
        lost_fraction=float(np.mean(lost)),
        oracle_agreement=float(np.mean(agree)),
    )
    return out

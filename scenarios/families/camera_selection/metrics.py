"""Camera-switching metrics: a selection method's per-frame choices against the localisation oracle.

Pure functions over per-frame series aligned on the method's frame ticks (no scorer state here; the switching
scorer collects the series and calls these at the end of a run). The per-frame oracle scores come from
`oracle_localisation.localisation_score` (the fraction of a camera's image that is textured, static world with true
image motion below V_min).

Definitions (T frames, stamps t_0 < ... < t_{T-1}; s_c[k] = camera c's oracle score at frame k; main_k = the
method's main camera after frame k's decision, main_{-1} = initial_main; parameters in `SwitchParams`):
  deficient        camera c is deficient at frame k when the best OTHER camera's score b = max_{c' != c} s_c'[k]
                   beats it by the margin: s_c[k] < deficit_ratio * b and b - s_c[k] >= deficit_min. This is
                   "the main view no longer supports localisation as well as another would", from the oracle's
                   truth, whatever made it so (a person, a hand, ego-motion).
  occlusion        a run of consecutive deficient frames of a camera lasting at least min_occlusion_s (from its
                   first stamp to one frame period past its last). Shorter runs are transient: a localiser bridges
                   them on odometry, so no switch is owed.
  hand-overs       walking along the run: the camera in use is main; the first occlusion of main starting at or
                   after the current frame is owed a hand-over (its onset = the first frame of the run, or the
                   current frame when the run began earlier); the method's next change of main at or after the
                   onset, and no later than false_window_s after the run's last frame, is the hand-over; the new
                   main is then followed the same way. A change of main before the onset, or after that, moves on
                   to the new main without a hand-over made (it may be a false switch).
                   `handovers_owed` and `handovers_made` count them.
  the switch       the first hand-over: `occluded` = 1, `occlusion_onset_s` its onset, `switched` = 1 and
                   `switch_latency_s` = t_switch - onset. Owed but not made: `switched` = 0 and the latency is the
                   remaining time t_{T-1} - onset (a lower bound of the true latency). Nothing owed: `occluded` = 0,
                   `occlusion_onset_s` = -1, latency 0, `switched_to_index` = -1, `chose_oracle_*` = 0.
                   `second_switch_latency_s` is the same for the second hand-over (0 when none is owed).
  chose_oracle_*   at the switch frame, each camera's mean score over the trailing window (the frames with
                   t_k - window_s < t <= t_k: what the method could have seen), WITHOUT the camera the method left: `chose_oracle_best` = 1 when the
                   chosen camera's mean is within `best_margin` (relative) of the best one's, so a near-tie is as
                   good as the best; `chose_oracle_best_strict` = 1 only for the best itself (ties by rig order);
                   `chose_oracle_top2` = 1 for the best two or a camera within the margin of the best.
                   `oracle_best_index`: the rig index of that best at the switch (owed but not made: at the last
                   frame, excluding the view that should have been left; nothing owed: at the last frame, excluding
                   the final main).
  oracle_regret    the oracle score lost by the camera in use against the best one, relative, over the window
                   after the decision: per camera the mean score over frames with t_d <= t < t_d + window_s; regret =
                   (best - chosen) / best, clipped to [0, 1], 0 when best = 0. The decision t_d is the switch (best
                   among the cameras other than the one left); owed but not made, the onset (the kept main against
                   the best other); nothing owed, the first change of main if any (against every camera: nothing
                   was wrong with the view left), else 0.
  false_switches   changes of main away from a camera that had no occlusion (as defined above) overlapping
                   [t_k - false_window_s, t_k]: nothing persistent was wrong with the view left.
  lost_fraction    frames whose main camera is deficient (per frame, no persistence): localisation on a view
                   that another camera would have served better. `lost_s` is that in seconds (frames x the frame
                   period). `lost_per_occluded` is the part of the owed occlusions (the hand-overs' runs, from
                   onset to last frame) spent on the deficient view, in [0, 1], so that it does not shrink with a
                   longer run; 0 when nothing was owed.
  oracle_agreement frames where main_k is the oracle's best by the trailing window mean (nothing excluded).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from rigbench.scenarios.families.base import MetricDef
from rigbench.scenarios.families.camera_selection.ranking import rank_cameras

# camera_switch (paper 000): the definitions are in the module docstring.
SWITCH_METRICS: tuple[MetricDef, ...] = (
    MetricDef("occluded", "both", "1", "1 when the initial main view (or the main at the time) lost to another view"),
    MetricDef("occlusion_onset_s", "both", "s", "when the first owed hand-over's occlusion began (-1: never)"),
    MetricDef("switched", "lower", "1", "1 when the method made the first owed hand-over"),
    MetricDef("switch_latency_s", "higher", "s", "from the onset to the switch (the rest of the run if none)"),
    MetricDef("chose_oracle_best", "lower", "1", "the camera switched to is within the margin of the oracle's best"),
    MetricDef("chose_oracle_best_strict", "lower", "1", "the camera switched to is the oracle's best itself"),
    MetricDef("chose_oracle_top2", "lower", "1", "the camera switched to is among the oracle's best two (or a tie)"),
    MetricDef("oracle_regret", "higher", "1", "relative oracle score lost against the best, over the window after"),
    MetricDef("switched_to_index", "both", "1", "rig index of the camera switched to (-1: none)"),
    MetricDef("oracle_best_index", "both", "1", "rig index of the oracle's best at the switch, without the view left"),
    MetricDef("handovers_owed", "both", "1", "occlusions of the main view in use that owed a hand-over"),
    MetricDef("handovers_made", "lower", "1", "owed hand-overs the method made"),
    MetricDef("second_switch_latency_s", "higher", "s", "latency of the second owed hand-over (0: none owed)"),
    MetricDef("switches", "both", "1", "changes of the main camera over the run"),
    MetricDef("false_switches", "higher", "1", "switches away from a view that had no occlusion"),
    MetricDef("lost_fraction", "higher", "1", "frames on a view that the oracle finds deficient"),
    MetricDef("lost_s", "higher", "s", "seconds on a view that the oracle finds deficient"),
    MetricDef("lost_per_occluded", "higher", "1", "part of the owed occlusions spent on the occluded view"),
    MetricDef("oracle_agreement", "lower", "1", "frames whose main camera is the oracle's best"),
)
# What switch_metrics() returns; the scorer adds the localiser's (localiser_eval.py) when the scenario has a robot.
SWITCH_METRIC_NAMES = frozenset(m.name for m in SWITCH_METRICS)

# Stamps are float seconds from a fixed-step clock; a window edge that falls on a frame keeps that frame.
_STAMP_EPS_S = 1e-9


@dataclass(frozen=True, slots=True)
class SwitchParams:
    """The oracle's margins and windows (the scenario's `oracle` section; defaults documented there)."""

    window_s: float = 2.0  # trailing window of chose_oracle_*, forward window of oracle_regret
    best_margin: float = 0.05  # relative: within this of the best counts as the best
    deficit_ratio: float = 0.5  # deficient: below this fraction of the best other view ...
    deficit_min: float = 0.02  # ... and at least this much below it (score units: fraction of the image)
    min_occlusion_s: float = 1.0  # a deficiency shorter than this is transient
    false_window_s: float = 2.0

    def __post_init__(self) -> None:
        if not (self.window_s > 0 and self.min_occlusion_s > 0 and self.false_window_s > 0):
            raise ValueError("window_s, min_occlusion_s and false_window_s must be positive")
        if not (0 <= self.best_margin < 1 and 0 < self.deficit_ratio <= 1 and self.deficit_min >= 0):
            raise ValueError("best_margin must be in [0, 1), deficit_ratio in (0, 1], deficit_min >= 0")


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
    oracle_score: Mapping[str, npt.NDArray[np.float64]]  # camera -> (T,) the oracle's per-frame score
    initial_main: str
    cameras: tuple[str, ...] = field(default=())  # rig order; () = the keys of oracle_score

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
        set_(self, "oracle_score", {k: _read_only_float(v) for k, v in self.oracle_score.items()})
        set_(self, "cameras", tuple(self.cameras) or tuple(self.oracle_score))
        for name, length in (("main_camera", len(self.main_camera)), ("blocked", len(self.blocked))):
            if length != n:
                raise ValueError(f"{name} has {length} entries for {n} stamps")
        missing = sorted(set(self.cameras) - set(self.oracle_score))
        if missing:
            raise ValueError(f"oracle_score lacks cameras {missing}")
        for name, values in self.oracle_score.items():
            if values.shape != (n,):
                raise ValueError(f"oracle_score[{name!r}] has shape {values.shape}, expected ({n},)")
        unknown = sorted(set(self.main_camera) - set(self.cameras))
        if self.initial_main not in self.cameras or unknown:
            raise ValueError(f"main cameras {sorted({self.initial_main, *unknown})} must be among {list(self.cameras)}")

    @property
    def frames(self) -> int:
        return int(self.stamps_s.shape[0])

    @property
    def frame_period_s(self) -> float:
        """The median interval between frames (0 for a single frame)."""
        return float(np.median(np.diff(self.stamps_s))) if self.frames > 1 else 0.0

    def previous_main(self) -> tuple[str, ...]:
        """(T,) main camera before each frame's decision: initial_main, main_camera[0], ..., main_camera[T-2]."""
        return (self.initial_main, *self.main_camera[:-1])

    def change_frames(self) -> list[int]:
        """Frames k where the method changed its main camera (main_k != main_{k-1})."""
        return [k for k, (before, after) in enumerate(zip(self.previous_main(), self.main_camera)) if before != after]

    def scores(self) -> npt.NDArray[np.float64]:
        """(C, T) oracle scores in rig order."""
        return np.stack([self.oracle_score[c] for c in self.cameras])

    def window_means(self, k: int, window_s: float, *, forward: bool) -> dict[str, float]:
        """Per camera, the mean score over the frames with t_k - window_s < t <= t_k (trailing: round(rate x
        window_s) frames, as WindowedOracle keeps) or t_k <= t < t_k + window_s (forward)."""
        t = self.stamps_s
        if forward:
            sel = (t >= t[k] - _STAMP_EPS_S) & (t < t[k] + window_s - _STAMP_EPS_S)
        else:
            sel = (t > t[k] - window_s + _STAMP_EPS_S) & (t <= t[k] + _STAMP_EPS_S)
        return {c: float(self.oracle_score[c][sel].mean()) for c in self.cameras}

    def trailing_best(self, window_s: float) -> tuple[str, ...]:
        """(T,) the oracle's best camera by its trailing window mean, nothing excluded (ties by rig order)."""
        return tuple(rank_cameras(self.window_means(k, window_s, forward=False), self.cameras)[0]
                     for k in range(self.frames))


def deficient(timeline: SwitchTimeline, params: SwitchParams = SwitchParams()) -> npt.NDArray[np.bool_]:
    """(C, T) bool: camera c's score loses to the best other camera's by the margins (module docstring)."""
    scores = timeline.scores()
    n_cam = scores.shape[0]
    if n_cam < 2:
        return np.zeros_like(scores, dtype=bool)
    best_other = np.stack([np.delete(scores, c, axis=0).max(axis=0) for c in range(n_cam)])
    return (scores < params.deficit_ratio * best_other) & (best_other - scores >= params.deficit_min)


def occlusion_runs(timeline: SwitchTimeline, params: SwitchParams = SwitchParams(),
                   flags: npt.NDArray[np.bool_] | None = None) -> dict[str, list[tuple[int, int]]]:
    """Per camera, its occlusions: runs (first, last frame) of deficient frames lasting >= min_occlusion_s."""
    flags = deficient(timeline, params) if flags is None else flags
    t, period = timeline.stamps_s, timeline.frame_period_s
    out: dict[str, list[tuple[int, int]]] = {}
    for c, name in enumerate(timeline.cameras):
        padded = np.concatenate([[False], flags[c], [False]])
        edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
        runs = [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]
        out[name] = [(a, b) for a, b in runs if t[b] - t[a] + period >= params.min_occlusion_s - _STAMP_EPS_S]
    return out


@dataclass(frozen=True, slots=True)
class Handover:
    """One owed hand-over: the camera that should be left, when, and what the method did."""

    left: str
    onset_frame: int
    run_last_frame: int  # the last frame of the occlusion run
    switch_frame: int | None  # the method's change of main, None when it never came


def handovers(timeline: SwitchTimeline, params: SwitchParams = SwitchParams(),
              runs: Mapping[str, list[tuple[int, int]]] | None = None) -> list[Handover]:
    """The owed hand-overs along the run, in order (definition in the module docstring)."""
    runs = occlusion_runs(timeline, params) if runs is None else runs
    t = timeline.stamps_s
    changes = timeline.change_frames()
    out: list[Handover] = []
    main, k = timeline.initial_main, 0
    while k < timeline.frames:
        onset = next(((max(a, k), b) for a, b in runs[main] if b >= k), None)
        next_change = next((j for j in changes if j >= k), None)
        if onset is None or (next_change is not None and next_change < onset[0]):
            if next_change is None:  # no occlusion of main is left, and main never changes again
                break
            main, k = timeline.main_camera[next_change], next_change + 1  # follow the method to its new main
            continue
        if next_change is not None and t[next_change] > t[onset[1]] + params.false_window_s + _STAMP_EPS_S:
            # A change long after the occlusion ended is no hand-over of it (count_false_switches judges it): the
            # occlusion was not answered, and main's next occlusion may be the one that change answers.
            out.append(Handover(main, onset[0], onset[1], None))
            k = onset[1] + 1
            continue
        out.append(Handover(main, onset[0], onset[1], next_change))
        if next_change is None:
            break
        main, k = timeline.main_camera[next_change], next_change + 1
    return out


def count_false_switches(timeline: SwitchTimeline, params: SwitchParams = SwitchParams(),
                         runs: Mapping[str, list[tuple[int, int]]] | None = None) -> int:
    """Changes away from a camera with no occlusion overlapping the preceding false_window_s."""
    runs = occlusion_runs(timeline, params) if runs is None else runs
    t = timeline.stamps_s
    previous = timeline.previous_main()
    false = 0
    for k in timeline.change_frames():
        start = t[k] - params.false_window_s - _STAMP_EPS_S
        if not any(t[b] >= start and a <= k for a, b in runs[previous[k]]):
            false += 1
    return false


def _regret(means: Mapping[str, float], chosen: str, candidates: Sequence[str]) -> float:
    best = max(means[c] for c in candidates)
    return float(np.clip((best - means[chosen]) / best, 0.0, 1.0)) if best > 0 else 0.0


def oracle_follow(scores: Mapping[str, Sequence[float]], cameras: Sequence[str], initial_main: str,
                  params: SwitchParams = SwitchParams()) -> list[str]:
    """The camera a switcher that follows the oracle uses at each frame: it leaves the main view at the first frame
    where it is deficient (per frame: causal, it needs no future) for the best other camera of that frame, and stays
    otherwise. What the localiser scores as the oracle's switching."""
    cameras = tuple(cameras)
    main, out = initial_main, []
    for k in range(len(scores[initial_main])):
        s = {c: float(scores[c][k]) for c in cameras}
        others = [c for c in cameras if c != main]
        if others:
            best = rank_cameras(s, cameras, exclude=(main,))[0]
            if s[main] < params.deficit_ratio * s[best] and s[best] - s[main] >= params.deficit_min:
                main = best
        out.append(main)
    return out


def switch_metrics(timeline: SwitchTimeline, params: SwitchParams = SwitchParams()) -> dict[str, float]:
    """Flat metrics of one run (definitions in the module docstring); every value is a finite number."""
    t = timeline.stamps_s
    cameras = timeline.cameras
    flags = deficient(timeline, params)
    runs = occlusion_runs(timeline, params, flags)
    owed = handovers(timeline, params, runs)
    changes = timeline.change_frames()
    out: dict[str, float] = {
        "occluded": 0.0, "occlusion_onset_s": -1.0, "switched": 0.0, "switch_latency_s": 0.0,
        "chose_oracle_best": 0.0, "chose_oracle_best_strict": 0.0, "chose_oracle_top2": 0.0, "oracle_regret": 0.0,
        "switched_to_index": -1.0, "second_switch_latency_s": 0.0,
    }

    def latency(h: Handover) -> float:
        return float(t[h.switch_frame] - t[h.onset_frame]) if h.switch_frame is not None else float(t[-1] - t[h.onset_frame])

    if owed:
        first = owed[0]
        out.update(occluded=1.0, occlusion_onset_s=float(t[first.onset_frame]), switch_latency_s=latency(first))
        others = [c for c in cameras if c != first.left]
        if first.switch_frame is not None:
            k = first.switch_frame
            chosen = timeline.main_camera[k]
            trailing = timeline.window_means(k, params.window_s, forward=False)
            ranked = rank_cameras(trailing, cameras, exclude=(first.left,))
            near_best = trailing[chosen] >= (1.0 - params.best_margin) * trailing[ranked[0]]
            out.update(
                switched=1.0,
                chose_oracle_best=float(near_best),
                chose_oracle_best_strict=float(chosen == ranked[0]),
                chose_oracle_top2=float(near_best or chosen in ranked[:2]),
                oracle_regret=_regret(timeline.window_means(k, params.window_s, forward=True), chosen, others),
                switched_to_index=float(cameras.index(chosen)),
                oracle_best_index=float(cameras.index(ranked[0])),
            )
        else:
            out["oracle_regret"] = _regret(timeline.window_means(first.onset_frame, params.window_s, forward=True),
                                           first.left, cameras)
            last = timeline.window_means(timeline.frames - 1, params.window_s, forward=False)
            out["oracle_best_index"] = float(cameras.index(rank_cameras(last, cameras, exclude=(first.left,))[0]))
        if len(owed) > 1:
            out["second_switch_latency_s"] = latency(owed[1])
    else:
        if changes:
            k = changes[0]
            out["oracle_regret"] = _regret(timeline.window_means(k, params.window_s, forward=True),
                                           timeline.main_camera[k], cameras)
        last = timeline.window_means(timeline.frames - 1, params.window_s, forward=False)
        out["oracle_best_index"] = float(cameras.index(
            rank_cameras(last, cameras, exclude=(timeline.main_camera[-1],))[0])) if len(cameras) > 1 else 0.0

    main_index = np.array([cameras.index(name) for name in timeline.main_camera])
    lost = flags[main_index, np.arange(timeline.frames)]
    period = timeline.frame_period_s
    lost_s = float(np.count_nonzero(lost)) * period
    # Within each owed occlusion: the frames still on the view it occludes.
    occluded = sum(h.run_last_frame - h.onset_frame + 1 for h in owed)
    stayed = sum(sum(timeline.main_camera[j] == h.left for j in range(h.onset_frame, h.run_last_frame + 1))
                 for h in owed)
    best = timeline.trailing_best(params.window_s)
    out.update(
        handovers_owed=float(len(owed)),
        handovers_made=float(sum(h.switch_frame is not None for h in owed)),
        switches=float(len(changes)),
        false_switches=float(count_false_switches(timeline, params, runs)),
        lost_fraction=float(np.mean(lost)),
        lost_s=lost_s,
        lost_per_occluded=stayed / occluded if occluded else 0.0,
        oracle_agreement=float(np.mean([m == b for m, b in zip(timeline.main_camera, best)])),
    )
    return out

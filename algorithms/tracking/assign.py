"""Data association and track life cycle (paper 002, section 3.2, step 3c: "tracking each foreground region").

Per frame, between the tracks predicted to the frame's stamp and the frame's blobs (foot points on the ground):
  1. Crossings: a blob that covers the predicted image boxes of two or more confirmed tracks is two people
     merged into one silhouette (one passing behind the other). Its foot point belongs to neither, so those
     tracks coast on their constant-velocity prediction and the blob is used for nothing else this frame.
  2. Gate: a blob may join a track when the squared Mahalanobis distance of its foot point from the predicted
     position (innovation covariance S = P_xy + R) is within the chi-square quantile of `gate_probability` for
     2 degrees of freedom, or when it is within `min_gate_m` metres.
  3. One-to-one assignment minimising the summed squared Mahalanobis distances within the gate
     (scipy.optimize.linear_sum_assignment).
  4. Life cycle: a new blob opens a tentative track; it is confirmed (given an id) after `birth_s` of consecutive
     matches and dropped at its first miss; a confirmed track dies after `death_s` of misses. Frames inside a
     crossing's shared blob are not misses: a slow crossing (two walkers at the same depth passing at a relative
     1 m/s stay merged for over a second) must not end either track.

Decisions:
- The metric floor of the gate: a blob's foot point can jump by half a body width when a limb, a bag or a
  fragment of shadow joins or leaves the blob, which the pixel noise model does not cover.
- Pairs outside the gate get a cost above any sum of gated costs, so the assignment first maximises the number of
  gated matches, then minimises their distances; the out-of-gate pairs it is forced into are dropped.

numpy and scipy only; nothing here reads ground truth.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np
import numpy.typing as npt
from scipy.optimize import linear_sum_assignment
from scipy.stats import chi2

from rigbench.algorithms.timing import frames_per_window


class AssociationError(ValueError):
    """Association parameters or inputs of the wrong shape."""


@dataclass(frozen=True, slots=True)
class AssociationParams:
    """Gate, crossing test and life cycle. The paper gives none of these; our choices, justified inline."""

    # A track's own foot point falls outside the gate once in a hundred frames (chi-square, 2 dof: 9.21).
    gate_probability: float = 0.99
    # Half a body width either side (0.25 m), module docstring: 0.5 m.
    min_gate_m: float = 0.5
    # Confirmation after 0.2 s of consecutive matches (6 frames at the paper's 30 fps): noise blobs (a leaf, a
    # flicker) seldom persist that long in one gated place, and a walker covers only 0.28 m meanwhile.
    birth_s: float = 0.2
    # Death after 1 s of misses (30 frames): a person hidden behind a tree or a lamp post (a 0.5 m trunk is passed
    # at 1.4 m/s in 0.36 s; a bench or a group, longer) is kept, while the coasting prediction (q = 1 m^2/s^3)
    # spreads by only sqrt(q t^3 / 3) = 0.58 m. Crossings do not count (module docstring).
    death_s: float = 1.0
    # A track is inside a blob when more than half of its predicted box lies in the blob's box.
    crossing_cover: float = 0.5

    # the chi-square quantile of gate_probability, 2 dof (derived once here: scipy's ppf costs 0.3 ms a call)
    gate_chi2: float = field(init=False)

    def __post_init__(self) -> None:
        if not 0 < self.gate_probability < 1 or not 0 < self.crossing_cover <= 1:
            raise AssociationError(f"gate_probability must be in (0, 1) and crossing_cover in (0, 1], got "
                                   f"{self.gate_probability}, {self.crossing_cover}")
        if not self.min_gate_m >= 0 or not self.birth_s >= 0 or not self.death_s > 0:
            raise AssociationError(f"min_gate_m and birth_s must be >= 0 and death_s > 0, got {self.min_gate_m}, "
                                   f"{self.birth_s}, {self.death_s}")
        object.__setattr__(self, "gate_chi2", float(chi2.ppf(self.gate_probability, df=2)))


@dataclass(frozen=True, slots=True)
class Lifecycle:
    """The life cycle in frames at one frame rate."""

    birth_hits: int  # consecutive matches to confirm a track
    death_misses: int  # consecutive misses that end a confirmed track

    @classmethod
    def at_rate(cls, params: AssociationParams, rate_hz: float) -> Lifecycle:
        return cls(birth_hits=frames_per_window(rate_hz, params.birth_s) if params.birth_s > 0 else 1,
                   death_misses=frames_per_window(rate_hz, params.death_s))


class Outcome(Enum):
    """What a frame did for a track."""

    MATCHED = "matched"  # its own blob updated it
    OCCLUDED = "occluded"  # it is inside a blob shared with another track (a crossing): seen, not measured
    MISSED = "missed"  # no blob


@dataclass(frozen=True, slots=True)
class TrackCounts:
    """A track's standing in the life cycle."""

    hits: int = 1  # consecutive matches (a new track has its first)
    misses: int = 0  # consecutive frames missed, occluded frames not counted (they end no track)
    confirmed: bool = False


def advance(counts: TrackCounts, outcome: Outcome, lifecycle: Lifecycle) -> TrackCounts | None:
    """The counts after one frame; None when the track ends: a tentative track's first miss or occlusion, or a
    confirmed track's death_misses-th miss. A confirmed track coasts through an occlusion however long it lasts:
    the shared blob shows that it is still there, and the crossing test lets it go when its prediction leaves
    the blob."""
    if outcome is Outcome.MATCHED:
        hits = counts.hits + 1
        return TrackCounts(hits=hits, misses=0, confirmed=counts.confirmed or hits >= lifecycle.birth_hits)
    if not counts.confirmed:
        return None
    if outcome is Outcome.OCCLUDED:
        return TrackCounts(hits=0, misses=counts.misses, confirmed=True)
    if counts.misses + 1 >= lifecycle.death_misses:
        return None
    return TrackCounts(hits=0, misses=counts.misses + 1, confirmed=True)


@dataclass(frozen=True, slots=True)
class Association:
    """Indices into the frame's tracks and blobs."""

    matches: tuple[tuple[int, int], ...]  # (track, blob)
    unmatched_tracks: tuple[int, ...]
    unmatched_blobs: tuple[int, ...]


def crossing_blobs(track_boxes_xywh_px: npt.ArrayLike, blob_boxes_xywh_px: npt.ArrayLike,
                   cover: float) -> dict[int, tuple[int, ...]]:
    """{blob: tracks} for each blob whose box holds more than `cover` of the predicted boxes of two or more tracks.

    Args:
      track_boxes_xywh_px: (T, 4) predicted image boxes of the (confirmed) tracks.
      blob_boxes_xywh_px: (B, 4) boxes of the frame's blobs.
    """
    t = _boxes(track_boxes_xywh_px, "track_boxes_xywh_px")
    b = _boxes(blob_boxes_xywh_px, "blob_boxes_xywh_px")
    if not len(t) or not len(b):
        return {}
    ix = np.minimum(t[:, None, 0] + t[:, None, 2], b[None, :, 0] + b[None, :, 2]) - np.maximum(t[:, None, 0],
                                                                                               b[None, :, 0])
    iy = np.minimum(t[:, None, 1] + t[:, None, 3], b[None, :, 1] + b[None, :, 3]) - np.maximum(t[:, None, 1],
                                                                                               b[None, :, 1])
    inter = np.clip(ix, 0, None) * np.clip(iy, 0, None)
    inside = inter > cover * np.maximum(t[:, 2] * t[:, 3], 1e-9)[:, None]  # (T, B)
    return {int(j): tuple(int(i) for i in np.flatnonzero(inside[:, j]))
            for j in np.flatnonzero(inside.sum(axis=0) >= 2)}


def gated_distances(track_xy_m: npt.ArrayLike, track_P_xy_m2: npt.ArrayLike, blob_xy_m: npt.ArrayLike,
                    blob_R_m2: npt.ArrayLike, params: AssociationParams) -> tuple[npt.NDArray[np.float64],
                                                                                    npt.NDArray[np.bool_]]:
    """Squared Mahalanobis distances (T, B) of the blobs' foot points from the tracks' predictions, and the gate.

    Args:
      track_xy_m: (T, 2) predicted ground positions. track_P_xy_m2: (T, 2, 2) their covariances.
      blob_xy_m: (B, 2) the blobs' foot points on the ground. blob_R_m2: (B, 2, 2) their covariances.
    Returns:
      d2: (T, B) nu^T S^-1 nu with S = P_xy + R. inside: (T, B) bool, the pair passes the gate.
    """
    x = _array(track_xy_m, "track_xy_m", (2,))
    P = _array(track_P_xy_m2, "track_P_xy_m2", (2, 2))
    z = _array(blob_xy_m, "blob_xy_m", (2,))
    R = _array(blob_R_m2, "blob_R_m2", (2, 2))
    if len(P) != len(x) or len(R) != len(z):
        raise AssociationError(f"{len(x)} track positions with {len(P)} covariances, {len(z)} blob positions "
                               f"with {len(R)} covariances")
    nu = z[None, :, :] - x[:, None, :]  # (T, B, 2)
    S = P[:, None] + R[None, :]  # (T, B, 2, 2)
    a, b, d = S[..., 0, 0], S[..., 0, 1], S[..., 1, 1]
    det = a * d - b * b
    # nu^T S^-1 nu with the closed-form inverse of a symmetric 2 x 2
    d2 = (d * nu[..., 0] ** 2 - 2 * b * nu[..., 0] * nu[..., 1] + a * nu[..., 1] ** 2) / det
    inside = (d2 <= params.gate_chi2) | (np.linalg.norm(nu, axis=-1) <= params.min_gate_m)
    return d2, inside


def associate(d2: npt.NDArray[np.float64], inside: npt.NDArray[np.bool_]) -> Association:
    """One-to-one matches within the gate that minimise the summed squared Mahalanobis distance."""
    n_tracks, n_blobs = d2.shape
    matches: list[tuple[int, int]] = []
    if n_tracks and n_blobs and inside.any():
        outside_cost = 1.0 + float(np.sum(d2[inside]))  # above any sum of gated costs
        rows, cols = linear_sum_assignment(np.where(inside, d2, outside_cost))
        matches = [(int(r), int(c)) for r, c in zip(rows, cols) if inside[r, c]]
    matched_tracks = {r for r, _ in matches}
    matched_blobs = {c for _, c in matches}
    return Association(matches=tuple(matches),
                       unmatched_tracks=tuple(i for i in range(n_tracks) if i not in matched_tracks),
                       unmatched_blobs=tuple(j for j in range(n_blobs) if j not in matched_blobs))


def _boxes(a: npt.ArrayLike, name: str) -> npt.NDArray[np.float64]:
    boxes = np.asarray(a, dtype=np.float64).reshape(-1, 4) if np.size(a) == 0 else np.asarray(a, dtype=np.float64)
    if boxes.ndim != 2 or boxes.shape[1] != 4:
        raise AssociationError(f"{name} must be (N, 4) [x, y, w, h], got shape {boxes.shape}")
    return boxes


def _array(a: npt.ArrayLike, name: str, tail: tuple[int, ...]) -> npt.NDArray[np.float64]:
    arr = np.asarray(a, dtype=np.float64)
    if arr.size == 0:
        arr = arr.reshape((0, *tail))
    if arr.shape[1:] != tail:
        raise AssociationError(f"{name} must be (N, {', '.join(map(str, tail))}), got shape {arr.shape}")
    return arr

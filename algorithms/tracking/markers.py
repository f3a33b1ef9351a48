"""Ground markers found in a camera's image, for the homography of paper 002 section 3.2.1 (ground.py fits it).

The courtyards' markers are 2 x 2 checkers on the ground whose centres are surveyed (scenes/README.md): the centre
is the saddle point where the four squares meet, which OpenCV's corner refinement locates to a fraction of a pixel.
Which saddle is which marker comes from where the installer's nominal camera pose predicts each. An estimate off by
a degree moves every prediction by about the same ten or more pixels (more than a distant marker's size), so the
predictions are first shifted as one: the image's checker saddles are detected, and the shift that puts the most
predictions onto a saddle wins (a vote over all prediction - saddle differences). Then each marker's saddle is
refined from its shifted prediction and from each saddle candidate near it, and the refined point whose
neighbourhood is most centrally symmetric (a checker's centre) is kept.

Decisions:
- Saddle candidates: Shi-Tomasi corners (cv2.goodFeaturesToTrack) that pass the ring test below at a radius of a
  third of the markers' median predicted half-size. Paving joints make corners too, but rarely black-and-white
  saddles of checker contrast.
- The vote counts, for a candidate shift, the predictions with a saddle on their checker after it (within 0.75 of
  the marker's half size), ties going to the closer fit; shifts up to `max_shift_px`.
- cv2.cornerSubPix on the grey image: its fixed point is where the image gradient is orthogonal to the vector from
  the point in every pixel of the window, which a checker's saddle satisfies exactly. The search window is half
  the marker's predicted half-size (so it holds the saddle's four squares and nothing beyond the marker), and at
  least 2 px.
- A marker is refused (left out, reported) when its window leaves the image, when the refinement moves farther
  than `max_shift_fraction` of the window (it slid onto an edge of something else), or when the saddle's contrast
  is too low to be a checker (an occluded or unlit marker): on a circle around the saddle the grey levels must
  cross their mean exactly four times (two light and two dark squares). The caller fits the homography from the
  markers kept (four at least).

numpy and cv2 only; nothing here reads ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt


class MarkerError(ValueError):
    """Marker predictions or an image that cannot be searched."""


@dataclass(frozen=True, slots=True)
class MarkerSearchParams:
    # The refinement may move at most this share of the window from the prediction (our choice: a prediction off by
    # more than half the marker finds another corner as easily as this one).
    max_shift_fraction: float = 0.9
    # Mean absolute difference between the light and the dark quadrants, grey levels: a printed checker in daylight
    # gives well over 50; shade on plain paving a few. 20: chosen.
    min_contrast: float = 20.0
    min_window_px: int = 2
    # The installer's error in pixels: a degree is f / 57 px (11 px at f = 620), decimetres of position a few more.
    max_shift_px: float = 80.0
    vote_radius_px: float = 3.0
    max_candidates: int = 400
    # Agreement: every saddle found within max(1.5 px, a fifth of the marker's half size) of the homography of them
    # all; a wrong corner of the same checker is at least half the half size away.
    loo_min_px: float = 1.5
    loo_fraction: float = 0.2
    # Saddle candidates within this many half sizes of a prediction (shifted or not) are each refined and judged
    # (ours: the pose error's residual after the common shift reaches twice a marker's size far away; the symmetry
    # test below, not the distance, tells the checker's centre from other corners, and markers are metres apart).
    candidate_radius: float = 3.0
    # Central symmetry: a 2 x 2 checker in its border looks the same turned half a turn about its centre, and any
    # affine view (a small marker under perspective) keeps that; an edge, a paving joint's corner or one corner of a
    # square does not. The patch of SYMMETRY_HALF_SIZES half sizes around the point against its half-turn must
    # correlate at least this much (ours: 0.9 - 1.0 measured at the checkers' centres, below 0.5 beside them).
    min_symmetry: float = 0.7


@dataclass(frozen=True, slots=True)
class MarkerFix:
    name: str
    uv_px: tuple[float, float] | None  # None: not found (see `reason`)
    reason: str = ""


def _grey(image: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
    if image.dtype != np.uint8 or image.ndim not in (2, 3):
        raise MarkerError(f"expected an (H, W) or (H, W, 3) uint8 image, got {image.dtype} {image.shape}")
    return cv2.cvtColor(image, cv2.COLOR_RGB2GRAY) if image.ndim == 3 else image


def locate_markers(image: npt.NDArray[np.uint8], predicted_px: dict[str, tuple[float, float]],
                   half_size_px: dict[str, float], params: MarkerSearchParams = MarkerSearchParams(),
                   ground_m: dict[str, tuple[float, float]] | None = None) -> list[MarkerFix]:
    """Each marker's saddle near its predicted pixel (this module's pixel convention: pixel centres at +0.5).

    half_size_px: half the marker's side as it appears in the image (predicted too; the foreshortened one), per
    marker. ground_m: the markers' surveyed ground positions; with them, once four are found, the others are
    predicted again through the homography of those found and searched for there (a distant marker is smaller than
    what a pose error's rotation about the optical axis leaves of its prediction after the common shift).
    """
    grey = _grey(image)
    shift, saddles = _common_shift(grey, predicted_px, half_size_px, params)
    start = {name: (u + shift[0], v + shift[1]) for name, (u, v) in predicted_px.items()}
    fixes = {f.name: f for f in _refine(grey, start, half_size_px, (0.0, 0.0), params, saddles, predicted_px)}
    while ground_m is not None:
        found = [n for n, f in fixes.items() if f.uv_px is not None]
        missing = [n for n, f in fixes.items() if f.uv_px is None and n in ground_m]
        if len(found) < 4 or not missing:
            break
        H, _ = cv2.findHomography(np.array([ground_m[n] for n in found], np.float64),
                                  np.array([fixes[n].uv_px for n in found], np.float64), 0)
        if H is None:
            break
        xy = np.array([[*ground_m[n], 1.0] for n in missing]) @ H.T
        again = {n: (float(q[0] / q[2]), float(q[1] / q[2])) for n, q in zip(missing, xy) if q[2] > 0}
        new = [f for f in _refine(grey, again, half_size_px, (0.0, 0.0), params, saddles) if f.uv_px is not None]
        if not new:
            break
        fixes.update({f.name: f for f in new})
    if ground_m is not None:
        _drop_inconsistent(fixes, ground_m, half_size_px, params)
    return [fixes[n] for n in predicted_px]


def _drop_inconsistent(fixes: dict[str, MarkerFix], ground_m: dict[str, tuple[float, float]],
                       half_size_px: dict[str, float], params: MarkerSearchParams) -> None:
    """While the markers found do not all lie within `max(loo_min_px, loo_fraction * half size)` of the homography
    fitted to them, the one whose removal leaves the best-agreeing rest slid onto a wrong corner and is dropped (down
    to five). RANSAC alone cannot tell: with six markers a homography bends to fit two wrong ones within a few
    pixels."""

    def disagreement(names: list[str]) -> float:
        H, _ = cv2.findHomography(np.array([ground_m[m] for m in names], np.float64),
                                  np.array([fixes[m].uv_px for m in names], np.float64), 0)
        if H is None:
            return math.inf
        q = np.array([[*ground_m[m], 1.0] for m in names]) @ H.T
        uv = np.array([fixes[m].uv_px for m in names])
        error = np.hypot(q[:, 0] / q[:, 2] - uv[:, 0], q[:, 1] / q[:, 2] - uv[:, 1])
        allowed = np.array([max(params.loo_min_px, params.loo_fraction * half_size_px[m]) for m in names])
        return float(np.max(error / allowed))

    while True:
        found = [n for n, f in fixes.items() if f.uv_px is not None and n in ground_m]
        if len(found) < 5 or disagreement(found) <= 1.0:
            return
        rest = {n: disagreement([m for m in found if m != n]) for n in found}
        worst = min(rest, key=rest.get)
        fixes[worst] = MarkerFix(worst, None, "not where the homography of the other markers puts it "
                                              f"({rest[worst]:.1f} of the tolerance without it)")


SYMMETRY_HALF_SIZES = 0.8


def _symmetry(grey: npt.NDArray[np.uint8], x: float, y: float, half_px: float) -> float:
    """NCC of the patch around (x, y) (cv2's pixel convention) against itself turned by half a turn."""
    r = max(2, int(round(SYMMETRY_HALF_SIZES * half_px)))
    patch = cv2.getRectSubPix(grey, (2 * r + 1, 2 * r + 1), (float(x), float(y))).astype(np.float64)
    a = patch - patch.mean()
    b = a[::-1, ::-1]
    norm = float(np.sqrt((a * a).sum() * (b * b).sum()))
    return float((a * b).sum() / norm) if norm > 0 else 0.0


def _refine(grey: npt.NDArray[np.uint8], predicted_px: dict[str, tuple[float, float]], half_size_px: dict[str, float],
            shift: tuple[float, float], params: MarkerSearchParams,
            saddles: npt.NDArray[np.float64] | None = None,
            unshifted_px: dict[str, tuple[float, float]] | None = None) -> list[MarkerFix]:
    """Each marker's saddle: from its prediction and from every saddle candidate near it or near its unshifted
    prediction (cv2 convention), the refined point that passes the tests with the most central symmetry."""
    h, w = grey.shape
    fixes: list[MarkerFix] = []
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 0.01)
    for name, (u, v) in predicted_px.items():
        win = max(params.min_window_px, int(0.5 * half_size_px[name]))
        # cv2's pixel centres are at integers: shift by half a pixel into and out of its convention
        x, y = u - 0.5 + shift[0], v - 0.5 + shift[1]
        if not (np.isfinite(x) and np.isfinite(y)) or x - 2 * win < 0 or y - 2 * win < 0 or x + 2 * win >= w \
                or y + 2 * win >= h:
            fixes.append(MarkerFix(name, None, "predicted outside the image"))
            continue
        starts = [(x, y)]
        if saddles is not None and len(saddles):
            centres = [(x, y)]
            if unshifted_px is not None and name in unshifted_px:
                centres.append((unshifted_px[name][0] - 0.5, unshifted_px[name][1] - 0.5))
            d = np.min([np.hypot(saddles[:, 0] - px, saddles[:, 1] - py) for px, py in centres], axis=0)
            near = np.argsort(d)[:12]
            starts += [tuple(saddles[i]) for i in near if d[i] <= params.candidate_radius * half_size_px[name]]
        best: tuple[float, float, float] | None = None
        reason = ""
        for sx, sy in starts:
            corner = np.array([[[sx, sy]]], np.float32)
            cv2.cornerSubPix(grey, corner, (win, win), (-1, -1), criteria)
            cx, cy = (float(c) for c in corner[0, 0])
            if np.hypot(cx - sx, cy - sy) > params.max_shift_fraction * win:
                reason = reason or f"the refinement moved {np.hypot(cx - sx, cy - sy):.1f} px"
                continue
            if not (2 * win <= cx < w - 2 * win and 2 * win <= cy < h - 2 * win):
                continue
            if _contrast(grey, cx, cy, win) < params.min_contrast:
                reason = "no checker saddle there (occluded or too little contrast)"
                continue
            symmetry = _symmetry(grey, cx, cy, half_size_px[name])
            if symmetry < params.min_symmetry:
                reason = f"no centrally symmetric checker there (symmetry {symmetry:.2f})"
                continue
            if best is None or symmetry > best[2]:
                best = (cx, cy, symmetry)
        if best is None:
            fixes.append(MarkerFix(name, None, reason or "no checker saddle there"))
        else:
            fixes.append(MarkerFix(name, (best[0] + 0.5, best[1] + 0.5)))
    return fixes


def _common_shift(grey: npt.NDArray[np.uint8], predicted_px: dict[str, tuple[float, float]],
                  half_size_px: dict[str, float], params: MarkerSearchParams
                  ) -> tuple[tuple[float, float], npt.NDArray[np.float64]]:
    """The image shift that puts the most predictions onto checker saddles ((0, 0) when none does), and the saddle
    candidates (cv2 pixel convention)."""
    halves = [h for n, h in half_size_px.items() if np.all(np.isfinite(predicted_px[n])) and h > 0]
    none = np.zeros((0, 2))
    if not halves:
        return (0.0, 0.0), none
    radius = max(params.min_window_px, int(np.median(halves) / 3))
    corners = cv2.goodFeaturesToTrack(grey, params.max_candidates, 0.01, max(3, radius))
    if corners is None:
        return (0.0, 0.0), none
    saddles = np.array([c for c in corners.reshape(-1, 2) if _contrast(grey, c[0], c[1], radius) >= params.min_contrast],
                       np.float64).reshape(-1, 2)
    P = np.array([p for p in predicted_px.values() if np.all(np.isfinite(p))], np.float64) - 0.5
    if len(saddles) == 0 or len(P) == 0:
        return (0.0, 0.0), saddles
    d = (saddles[None, :, :] - P[:, None, :]).reshape(-1, 2)
    d = d[np.hypot(d[:, 0], d[:, 1]) <= params.max_shift_px]
    if len(d) == 0:
        return (0.0, 0.0), saddles
    # A prediction votes when a saddle lies on its own checker after the shift: within 0.75 of its half size (the
    # checker's extent, scenes/textures/ground_marker.png), at least vote_radius_px. The pose error is not a pure
    # shift (a rotation about the axis, a scale from the height), so the tolerance follows the marker's size.
    tolerance = np.array([max(params.vote_radius_px, 0.75 * half_size_px[n]) for n, p in predicted_px.items()
                          if np.all(np.isfinite(p))])
    best, best_key = (0.0, 0.0), (0, 0.0)
    for t in d:
        moved = P + t
        dist = np.hypot(moved[:, None, 0] - saddles[None, :, 0], moved[:, None, 1] - saddles[None, :, 1]).min(axis=1)
        hit = dist <= tolerance
        key = (int(np.count_nonzero(hit)), -float(np.sum(dist[hit] / tolerance[hit])))
        if key > best_key:
            best, best_key = (float(t[0]), float(t[1])), key
    return (best if best_key[0] >= 2 else (0.0, 0.0)), saddles


def _contrast(grey: npt.NDArray[np.uint8], x: float, y: float, win: int) -> float:
    """A saddle's contrast: on a circle around it a checker's centre shows two light and two dark arcs (four sign
    changes about the mean, at any rotation and under perspective); the contrast is the mean absolute deviation
    there. Anything else (an edge: two changes; flat paving: noise) gives 0."""
    angles = np.linspace(0.0, 2 * np.pi, 32, endpoint=False)
    r = 0.7 * win
    xs = np.clip(np.round(x + r * np.cos(angles)).astype(int), 0, grey.shape[1] - 1)
    ys = np.clip(np.round(y + r * np.sin(angles)).astype(int), 0, grey.shape[0] - 1)
    ring = grey[ys, xs].astype(np.float64)
    deviation = ring - ring.mean()
    signs = np.sign(deviation)
    changes = int(np.count_nonzero(signs != np.roll(signs, 1)))
    return float(np.abs(deviation).mean()) if changes == 4 else 0.0


def strongest_saddle(image: npt.NDArray[np.uint8], near_px: tuple[float, float], radius_px: float, window_px: int,
                     params: MarkerSearchParams = MarkerSearchParams()) -> tuple[float, float] | None:
    """The checker saddle of highest contrast within `radius_px` of `near_px`, refined (this module's pixel
    convention), or None. For a view zoomed onto one marker (the PTZ camera's cross-calibration), where the marker's
    centre is the only black-and-white saddle near the image centre."""
    grey = _grey(image)
    corners = cv2.goodFeaturesToTrack(grey, params.max_candidates, 0.01, max(3, window_px // 2))
    if corners is None:
        return None
    x0, y0 = near_px[0] - 0.5, near_px[1] - 0.5
    best, best_contrast = None, params.min_contrast
    for cx, cy in corners.reshape(-1, 2):
        if math.hypot(cx - x0, cy - y0) > radius_px:
            continue
        contrast = _contrast(grey, cx, cy, window_px)
        if contrast >= best_contrast:
            best, best_contrast = (float(cx), float(cy)), contrast
    if best is None:
        return None
    corner = np.array([[best]], np.float32)
    cv2.cornerSubPix(grey, corner, (window_px, window_px), (-1, -1),
                     (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 0.01))
    return (float(corner[0, 0, 0]) + 0.5, float(corner[0, 0, 1]) + 0.5)

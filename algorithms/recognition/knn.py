"""Single-view recognition: the chi-squared K-NN of paper 003, eq. 1, and its distances turned into view likelihoods
(eq. 2), vectorised over the whole database of views (../shared/papers/003_*.txt, section II-D.1).

Eq. 1 is the asymmetric chi-squared distance of an observation O to a stored view s:

    d(O, s) = sum_i (H_O(i) - H_s(i))^2 / H_O(i)

It divides by the observation's bins only, so a bin the observation leaves empty (H_O(i) = 0, frequent in a VFH:
f2 and f3 use only 15 of their 45 bins) would divide by zero. Such a bin contributes H_s(i) instead: the limit of
the symmetric form (H_O - H_s)^2 / (H_O + H_s) at H_O = 0, and the natural price of mass the view has where the
observation has none (a bin empty in both contributes 0).

Eq. 2 as printed, P(O | s_k) = d(O, s_k) / d_max, grows with the distance, so a farther view would be the more
likely one; read as a likelihood it must fall with the distance. `view_likelihoods` uses
clip(1 - d / d_max, floor, 1), normalised over the K neighbours so that they form a distribution: linear in d as
the paper's ratio is, 1 for a perfect match, and `floor` (not 0) at and beyond d_max, because an observation may lie
farther from a view than any two views of the database lie from each other, and a zero would veto that view for
good in the HMM's products. d_max is, as the paper defines it, the largest distance between two views of the
database (`d_max_of`); eq. 1 is not symmetric, so the maximum runs over ordered pairs.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

DEFAULT_FLOOR = 1e-3  # the likelihood of a neighbour at or beyond d_max, before normalisation


class Neighbours(NamedTuple):
    """The K nearest views of one observation, nearest first (a tuple: `indices, distances = knn(...)`)."""

    indices: npt.NDArray[np.intp]  # (K,) rows of the database
    distances: npt.NDArray[np.float64]  # (K,) eq. 1 distances, non-decreasing


def _histograms(observation: npt.ArrayLike, database: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """float64 copies: an observation (B,) and a database (M, B) of finite, non-negative histograms."""
    obs = np.asarray(observation, dtype=np.float64)
    views = np.asarray(database, dtype=np.float64)
    if obs.ndim != 1 or views.ndim != 2 or views.shape[1] != obs.shape[0]:
        raise ValueError(f"need an observation (B,) and a database (M, B), got {obs.shape} and {views.shape}")
    for name, array in (("observation", obs), ("database", views)):
        if not np.isfinite(array).all() or (array < 0).any():
            raise ValueError(f"the {name} must hold finite, non-negative histogram bins")
    return obs, views


def chi2_distances(observation: npt.ArrayLike, database: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Eq. 1, d(O, s) for every view s: observation (B,) (B = 308 for a VFH), database (M, B) -> (M,).

    A bin empty in the observation contributes the view's bin H_s(i) (see the module docstring)."""
    obs, views = _histograms(observation, database)
    filled = obs > 0
    diff = views[:, filled] - obs[filled]
    return (diff * diff / obs[filled]).sum(axis=1) + views[:, ~filled].sum(axis=1)


def knn(observation: npt.ArrayLike, database: npt.ArrayLike, k: int) -> Neighbours:
    """The k views of the database nearest to the observation by eq. 1, nearest first; equal distances keep the
    database's order (the lower index first). ValueError unless 1 <= k <= M."""
    distances = chi2_distances(observation, database)
    if not 1 <= k <= len(distances):
        raise ValueError(f"k must lie in 1..{len(distances)} (the database's views), got {k}")
    order = np.argsort(distances, kind="stable")[:k]  # stable: ties broken by index
    return Neighbours(order.astype(np.intp), distances[order])


def view_likelihoods(distances: npt.ArrayLike, d_max: float, floor: float = DEFAULT_FLOOR) -> npt.NDArray[np.float64]:
    """Eq. 2 as a likelihood over the K neighbours: clip(1 - d / d_max, floor, 1), normalised to sum 1.

    distances: (K,) eq. 1 distances of one observation to its neighbours; d_max: `d_max_of(database)`, > 0;
    floor: in (0, 1], the weight of a neighbour at or beyond d_max (see the module docstring for the choice)."""
    d = np.asarray(distances, dtype=np.float64)
    if d.ndim != 1 or len(d) == 0 or not np.isfinite(d).all() or (d < 0).any():
        raise ValueError(f"distances must be a non-empty (K,) array of finite, non-negative numbers, got {d!r}")
    if not (np.isfinite(d_max) and d_max > 0):
        raise ValueError(f"d_max must be finite and positive, got {d_max}")
    if not 0 < floor <= 1:
        raise ValueError(f"floor must lie in (0, 1], got {floor}")
    weights = np.clip(1.0 - d / d_max, floor, 1.0)
    return weights / weights.sum()


def d_max_of(database: npt.ArrayLike) -> float:
    """The paper's d_max: the largest eq. 1 distance d(s_a, s_b) over ordered pairs of distinct views (a != b).

    Vectorised without an (M, M, B) array: for a bin with s_a(i) > 0, (s_a - s_b)^2 / s_a = s_a - 2 s_b + s_b^2 / s_a,
    and an empty bin of s_a adds s_b(i), so the whole (M, M) matrix is three matrix products (M up to a few
    thousand). ValueError for fewer than 2 views."""
    views = np.asarray(database, dtype=np.float64)
    if views.ndim != 2 or len(views) < 2:
        raise ValueError(f"d_max needs a database (M, B) of at least 2 views, got shape {views.shape}")
    _histograms(views[0], views)
    filled = (views > 0).astype(np.float64)
    inverse = np.divide(1.0, views, out=np.zeros_like(views), where=views > 0)
    # Row a, column b: d(s_a, s_b) = sum_i s_a(i) + sum_i (1 - 3 [s_a(i) > 0]) s_b(i) + sum_i s_b(i)^2 / s_a(i).
    distances = views.sum(axis=1)[:, None] + (1.0 - 3.0 * filled) @ views.T + inverse @ (views * views).T
    np.fill_diagonal(distances, -np.inf)
    return float(distances.max())

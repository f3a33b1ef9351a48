"""Paper 003, section II-D.3 (../shared/papers/003_*.txt, eq. 4-9): the HMM over every view of every database
object, decoded with Viterbi, and the paper's two comparisons (section III-B): `mono` (nearest neighbour per
image) and `multi` (eq. 2 averaged over the sequence, no odometry).

States: one per (object, view), ordered object * n_view + view. Every object has its views at the same bearings
(the polar aspect graph, section II-C.2: eight equally spaced views in the paper).

Transitions (eq. 4, 5), per step k with the displacement delta_{k-1,k} of eq. 3:
  A[i, j] = P(V_k = s_j | V_{k-1} = s_i): 1 if theta_ij <= 2 |delta| else epsilon_1, between views of one object;
  0 between objects. Rows are from-states here; the paper's eq. 4 names the indices the other way round, which
  does not matter before normalisation (theta is symmetric).
  - "<=" where the paper prints "<": with delta = 0 (the robot did not move) "<" would make even staying in the
    same view unlikely, which cannot be meant. A tolerance of _ANGLE_TOL_RAD absorbs rounding, so that a
    displacement of exactly half the view spacing allows the neighbouring views.
  - Only |delta| is used: eq. 5 compares a distance with a distance; the direction of travel is not used.
  - Rows are normalised (each block row sums to 1). Viterbi maximises P(S | O), i.e. P(S, O), and only with a
    stochastic A is the path score a log joint probability, comparable between tracks and with other decoders.
    With equally spaced bearings every row of a block has the same sum, so normalising shifts all path scores by
    the same amount per step and never changes the decoded path or object; it only matters for uneven bearings.
Observations (eq. 6): b_j^k = the probability the K-NN gives state j (eq. 2) for the K nearest neighbours,
  epsilon_2 for every other state. Initial distribution: uniform over all N states.
Viterbi (eq. 7-9) runs in log space. A is block diagonal (no transition between objects), so the recursion runs
on all objects at once as (n_obj, n_view, n_view) arrays: O(T n_obj n_view^2) instead of O(T N^2) for the plain
dense form (`viterbi_dense`, kept as the reference and the naive baseline). Ties go to the lowest index.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

# Two angles closer than this compare as equal in eq. 5 (rounding of bearings and displacements).
_ANGLE_TOL_RAD = 1e-9

KnnObservation = tuple[npt.ArrayLike, npt.ArrayLike]  # (neighbour state indices (K,), their probabilities (K,))


@dataclass(frozen=True, slots=True)
class HmmParams:
    epsilon_1: float = 1e-3  # eq. 5: an unlikely transition between views of one object (before normalisation)
    epsilon_2: float = 1e-4  # eq. 6: the observation probability of a state outside the K nearest neighbours
    k_neighbours: int = 8  # eq. 6: K; the paper gives no value. Observations with more neighbours keep their best K

    def __post_init__(self) -> None:
        if not 0 < self.epsilon_1 <= 1 or not 0 < self.epsilon_2 <= 1 or self.k_neighbours < 1:
            raise ValueError(f"need 0 < epsilon <= 1 and k_neighbours >= 1: {self}")


@dataclass(frozen=True, slots=True, eq=False)
class HmmResult:
    """A track's recognition: its object and the view of each observation.

    object: the recognised object, the argmax of object_log_scores (ties to the lowest index).
    views: the view index of each observation, in that object for decode and multi.
    objects: the object of each observation: all `object` for decode and multi; per image for mono.
    log_likelihood: decode: log P(V, O | lambda) of the Viterbi path (prior, transitions, observations);
      mono and multi: sum_k log b^k of the returned states (no prior, no transitions).
    object_log_scores: (n_obj,) decode: the log score of each object's best path; multi: the log of each
      object's best mean b (the quantity multi ranks by); mono: the log of the fraction of observations whose
      nearest neighbour is of that object (-inf for none).
    """

    object: int
    views: tuple[int, ...]
    objects: tuple[int, ...]
    log_likelihood: float
    object_log_scores: npt.NDArray[np.float64]


# --- the model ---------------------------------------------------------------------------------------------------

def view_distances_rad(bearings_rad: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """(n_view, n_view) theta_ij: the absolute wrapped angular distance between the bearings of views i and j."""
    b = np.asarray(bearings_rad, np.float64).reshape(-1)
    return np.abs(np.pi - np.mod(np.pi - (b[:, None] - b[None, :]), 2 * np.pi))


def transition_log_blocks(deltas_rad: npt.ArrayLike, bearings_rad: npt.ArrayLike,
                          params: HmmParams) -> npt.NDArray[np.float64]:
    """(T-1, n_view, n_view) log A within one object (eq. 5, rows normalised), one block per displacement."""
    theta = view_distances_rad(bearings_rad)
    reach_rad = 2 * np.abs(np.asarray(deltas_rad, np.float64).reshape(-1, 1, 1)) + _ANGLE_TOL_RAD
    a = np.where(theta <= reach_rad, 1.0, params.epsilon_1)
    return np.log(a / a.sum(axis=2, keepdims=True))


def transition_log_block(delta_rad: float, bearings_rad: npt.ArrayLike, params: HmmParams) -> npt.NDArray[np.float64]:
    """(n_view, n_view) log A within one object for one step."""
    return transition_log_blocks([delta_rad], bearings_rad, params)[0]


def transition_log_dense(delta_rad: float, n_obj: int, bearings_rad: npt.ArrayLike,
                         params: HmmParams) -> npt.NDArray[np.float64]:
    """(N, N) log A over all states: the block on the diagonal, -inf (probability 0) between objects."""
    block = transition_log_block(delta_rad, bearings_rad, params)
    n_view = len(block)
    out = np.full((n_obj * n_view, n_obj * n_view), -np.inf)
    for o in range(n_obj):
        out[o * n_view:(o + 1) * n_view, o * n_view:(o + 1) * n_view] = block
    return out


def observation_log(observations: Sequence[KnnObservation], n_states: int,
                    params: HmmParams) -> npt.NDArray[np.float64]:
    """(T, N) log b_j^k (eq. 6): the neighbours' probabilities, epsilon_2 elsewhere."""
    out = np.full((len(observations), n_states), np.log(params.epsilon_2))
    for k, (states, probs) in enumerate(observations):
        states, probs = _neighbours(states, probs, n_states)
        keep = _best_first(states, probs)[: params.k_neighbours]
        with np.errstate(divide="ignore"):  # a probability of 0 is a log of -inf, which Viterbi handles
            out[k, states[keep]] = np.log(probs[keep])
    return out


def _neighbours(states: npt.ArrayLike, probs: npt.ArrayLike, n_states: int) -> tuple[np.ndarray, np.ndarray]:
    s = np.asarray(states).reshape(-1)
    p = np.asarray(probs, np.float64).reshape(-1)
    if s.shape != p.shape or not len(s):
        raise ValueError(f"an observation needs as many probabilities as neighbours, at least one: {s}, {p}")
    if not np.issubdtype(s.dtype, np.integer) or s.min() < 0 or s.max() >= n_states or len(set(s.tolist())) != len(s):
        raise ValueError(f"neighbour states must be distinct integers in [0, {n_states}): {s}")
    if not np.all(np.isfinite(p)) or p.min() < 0:
        raise ValueError(f"neighbour probabilities must be finite and >= 0: {p}")
    return s.astype(np.int64), p


def _best_first(states: np.ndarray, probs: np.ndarray) -> np.ndarray:
    """Indices ordering the neighbours by probability, highest first, ties to the lowest state."""
    return np.lexsort((states, -probs))


def _check_model(observations: Sequence[KnnObservation], deltas_rad: npt.ArrayLike | None,
                 n_obj: int, n_view: int) -> None:
    if not len(observations):
        raise ValueError("a track needs at least one observation")
    if n_obj < 1 or n_view < 1:
        raise ValueError(f"need at least one object and one view, got {n_obj} x {n_view}")
    if deltas_rad is not None and np.asarray(deltas_rad).reshape(-1).shape != (len(observations) - 1,):
        raise ValueError(f"{len(observations)} observations need {len(observations) - 1} displacements")


# --- Viterbi -----------------------------------------------------------------------------------------------------

def viterbi_block(log_pi: npt.NDArray, log_A: npt.NDArray, log_b: npt.NDArray) -> tuple[int, list[int], np.ndarray]:
    """Viterbi over independent objects (a block-diagonal A), all objects at once.

    log_pi: (n_obj, n_view); log_A: (T-1, n_view, n_view), shared by every object, or (T-1, n_obj, n_view, n_view),
    rows = from-view; log_b: (T, n_obj, n_view). Returns (object, view path (T,), (n_obj,) best final log score
    per object). Ties go to the lowest view and then the lowest object, as `viterbi_dense` on the flattened states.
    """
    n_steps = len(log_b)
    score = log_pi + log_b[0]  # (n_obj, n_view)
    back = np.empty((max(n_steps - 1, 0), *score.shape), np.int64)
    for k in range(1, n_steps):
        candidates = score[:, :, None] + log_A[k - 1]  # (n_obj, from, to)
        back[k - 1] = np.argmax(candidates, axis=1)  # argmax: the first (lowest) index among ties
        score = candidates.max(axis=1) + log_b[k]
    per_object = score.max(axis=1)
    obj = int(np.argmax(per_object))
    path = [int(np.argmax(score[obj]))]
    for k in range(n_steps - 2, -1, -1):
        path.append(int(back[k, obj, path[-1]]))
    return obj, path[::-1], per_object


def viterbi_dense(log_pi: npt.NDArray, log_A: npt.NDArray, log_b: npt.NDArray) -> tuple[list[int], np.ndarray]:
    """Plain Viterbi (eq. 8, 9) over all N states: log_pi (N,), log_A (T-1, N, N) rows = from-state, log_b (T, N).
    Returns (state path (T,), (N,) the best log score of a path ending in each state; the path's own score is
    the entry of its last state). O(T N^2): the naive baseline of the block form."""
    n_steps = len(log_b)
    score = log_pi + log_b[0]
    back = np.empty((max(n_steps - 1, 0), len(score)), np.int64)
    for k in range(1, n_steps):
        candidates = score[:, None] + log_A[k - 1]  # (from, to)
        back[k - 1] = np.argmax(candidates, axis=0)
        score = candidates[back[k - 1], np.arange(len(score))] + log_b[k]
    path = [int(np.argmax(score))]
    for k in range(n_steps - 2, -1, -1):
        path.append(int(back[k, path[-1]]))
    return path[::-1], score


# --- the three recognisers ---------------------------------------------------------------------------------------

def decode(observations: Sequence[KnnObservation], deltas_rad: npt.ArrayLike, n_obj: int,
           bearings_rad: npt.ArrayLike, params: HmmParams | None = None) -> HmmResult:
    """The paper's recognition (eq. 4-9): the most likely (object, view sequence) of a track, from its K-NN
    observations and its T-1 angular displacements (eq. 3)."""
    params = params or HmmParams()
    bearings = np.asarray(bearings_rad, np.float64).reshape(-1)
    n_view = len(bearings)
    deltas = np.asarray(deltas_rad, np.float64).reshape(-1)
    _check_model(observations, deltas, n_obj, n_view)
    log_b = observation_log(observations, n_obj * n_view, params).reshape(-1, n_obj, n_view)
    log_pi = np.full((n_obj, n_view), -np.log(n_obj * n_view))
    log_A = transition_log_blocks(deltas, bearings, params)
    obj, views, per_object = viterbi_block(log_pi, log_A, log_b)
    return _result(obj, views, [obj] * len(views), float(per_object[obj]), per_object)


def decode_dense(observations: Sequence[KnnObservation], deltas_rad: npt.ArrayLike, n_obj: int,
                 bearings_rad: npt.ArrayLike, params: HmmParams | None = None) -> HmmResult:
    """`decode` the naive way: the full (N, N) transition matrix per step and `viterbi_dense`. Same answer: with no
    transition between objects, the best path ending in a state never leaves that state's object, so each
    object's best path score is the best final score among its states."""
    params = params or HmmParams()
    bearings = np.asarray(bearings_rad, np.float64).reshape(-1)
    n_view = len(bearings)
    deltas = np.asarray(deltas_rad, np.float64).reshape(-1)
    _check_model(observations, deltas, n_obj, n_view)
    n_states = n_obj * n_view
    log_b = observation_log(observations, n_states, params)
    log_pi = np.full(n_states, -np.log(n_states))
    log_A = np.array([transition_log_dense(d, n_obj, bearings, params) for d in deltas]).reshape(-1, n_states,
                                                                                                 n_states)
    path, final = viterbi_dense(log_pi, log_A, log_b)
    obj = path[-1] // n_view
    return _result(obj, [s % n_view for s in path], [s // n_view for s in path], float(final[path[-1]]),
                   final.reshape(n_obj, n_view).max(axis=1))


def mono(observations: Sequence[KnnObservation], n_obj: int, n_view: int) -> HmmResult:
    """The paper's single-view recognition (section II-D.1): each observation's nearest neighbour (the highest
    probability, ties to the lowest state). `object` is the most frequent one (ties to the lowest object)."""
    _check_model(observations, None, n_obj, n_view)
    n_states = n_obj * n_view
    nearest, log_likelihood = [], 0.0
    for states, probs in observations:
        states, probs = _neighbours(states, probs, n_states)
        best = _best_first(states, probs)[0]
        nearest.append(int(states[best]))
        log_likelihood += float(np.log(probs[best])) if probs[best] > 0 else -np.inf
    objects = [s // n_view for s in nearest]
    with np.errstate(divide="ignore"):
        per_object = np.log(np.bincount(objects, minlength=n_obj) / len(objects))
    return _result(int(np.argmax(per_object)), [s % n_view for s in nearest], objects, log_likelihood, per_object)


def multi(observations: Sequence[KnnObservation], n_obj: int, n_view: int,
          params: HmmParams | None = None) -> HmmResult:
    """The paper's 'multi obj' comparison (section III-B): eq. 2 averaged over the sequence, without odometry.
    Per state the mean of b_j^k over the observations; the object whose best state has the highest mean; per
    observation the view of that object with the highest b^k (ties to the lowest index)."""
    params = params or HmmParams()
    _check_model(observations, None, n_obj, n_view)
    log_b = observation_log(observations, n_obj * n_view, params).reshape(-1, n_obj, n_view)
    b = np.exp(log_b)
    mean_b = b.mean(axis=0)  # (n_obj, n_view)
    with np.errstate(divide="ignore"):
        per_object = np.log(mean_b.max(axis=1))
    obj = int(np.argmax(per_object))
    views = np.argmax(log_b[:, obj, :], axis=1)
    log_likelihood = float(log_b[np.arange(len(views)), obj, views].sum())
    return _result(obj, views.tolist(), [obj] * len(views), log_likelihood, per_object)


def _result(obj: int, views: Sequence[int], objects: Sequence[int], log_likelihood: float,
            per_object: npt.NDArray[np.float64]) -> HmmResult:
    scores = np.asarray(per_object, np.float64).copy()
    scores.setflags(write=False)
    return HmmResult(int(obj), tuple(int(v) for v in views), tuple(int(o) for o in objects), float(log_likelihood),
                     scores)

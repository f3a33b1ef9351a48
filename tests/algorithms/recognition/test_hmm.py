"""Paper 003's HMM (eq. 4-9) and its two comparisons, on planted K-NN observations with known answers."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from rigbench.algorithms.recognition.hmm import (
    HmmParams,
    decode,
    decode_dense,
    mono,
    multi,
    observation_log,
    transition_log_block,
    transition_log_dense,
    view_distances_rad,
    viterbi_block,
    viterbi_dense,
)

DEG = np.pi / 180
N_OBJ, N_VIEW = 3, 8
BEARINGS = 45.0 * DEG * np.arange(N_VIEW)  # the paper's eight equally spaced views
PARAMS = HmmParams(epsilon_1=1e-3, epsilon_2=1e-4, k_neighbours=8)


def state(obj: int, view: int) -> int:
    return obj * N_VIEW + view % N_VIEW


# --- the planted track --------------------------------------------------------------------------------------------
# The robot circles object 1 in 30 deg steps from bearing 0: the nearest database view at step k is round(2k / 3)
# (bearing 30k over a 45 deg spacing; never a half), so the true views advance by 0 or 1 and eq. 3 gives -30 deg.
# Each observation gives the true view and its mirror (+180 deg, VFH's symmetry confusion) the same probability,
# except at UNAMBIGUOUS steps (no mirror), which is what lets odometry pick the true branch: a path following the
# mirrors has the same observations everywhere else and the same displacements (eq. 5 uses |delta| only).
# At OTHER_OBJECT steps another object's view scores slightly higher, and at the JUMP step a far view of object 1
# does (a view that odometry rules out).
TRUE_OBJ = 1
T = 12
TRUE_VIEWS = [round(2 * k / 3) % N_VIEW for k in range(T)]
TRUE_DELTAS = np.full(T - 1, -30.0 * DEG)
UNAMBIGUOUS = (0, 6)
OTHER_OBJECT = {3: 2, 8: 2}  # step: object whose view (the same view index) scores 0.55
JUMP = {4: 6}  # step: view of object 1 that scores 0.55


def planted_observations() -> list[tuple[np.ndarray, np.ndarray]]:
    out = []
    for k, v in enumerate(TRUE_VIEWS):
        neighbours = {state(TRUE_OBJ, v): 0.5, state(0, v + 2): 0.2}
        if k not in UNAMBIGUOUS:
            neighbours[state(TRUE_OBJ, v + 4)] = 0.5
        if k in OTHER_OBJECT:
            neighbours[state(OTHER_OBJECT[k], v)] = 0.55
        if k in JUMP:
            neighbours[state(TRUE_OBJ, JUMP[k])] = 0.55
        out.append((np.array(list(neighbours)), np.array(list(neighbours.values()))))
    return out


def test_the_planted_truth_is_what_the_comment_says() -> None:
    assert TRUE_VIEWS == [0, 1, 1, 2, 3, 3, 4, 5, 5, 6, 7, 7]
    assert set(np.diff(TRUE_VIEWS)) == {0, 1}


def test_decode_recovers_the_object_and_every_view_where_mono_fails() -> None:
    observations = planted_observations()
    result = decode(observations, TRUE_DELTAS, N_OBJ, BEARINGS, PARAMS)
    assert result.object == TRUE_OBJ
    assert list(result.views) == TRUE_VIEWS
    assert result.objects == (TRUE_OBJ,) * T
    assert int(np.argmax(result.object_log_scores)) == TRUE_OBJ
    assert result.log_likelihood == pytest.approx(result.object_log_scores[TRUE_OBJ])

    single = mono(observations, N_OBJ, N_VIEW)
    for k in OTHER_OBJECT:
        assert single.objects[k] == OTHER_OBJECT[k]  # the other object's 0.55 wins on its own
    for k, view in JUMP.items():
        assert (single.objects[k], single.views[k]) == (TRUE_OBJ, view)
    # an ambiguous step ties the true view and its mirror: the lowest state wins, the mirror for views >= 4
    assert single.views[7] == TRUE_VIEWS[7] - 4
    assert single.object == TRUE_OBJ  # the vote still finds the object, not the views


def test_the_log_likelihood_of_the_decoded_path_is_its_joint_probability() -> None:
    """log P(V, O) = log(1/N) + sum of log b of the path's states + sum of log A: the true path's own value."""
    observations = planted_observations()
    result = decode(observations, TRUE_DELTAS, N_OBJ, BEARINGS, PARAMS)
    log_b = observation_log(observations, N_OBJ * N_VIEW, PARAMS)
    log_A = transition_log_block(30.0 * DEG, BEARINGS, PARAMS)
    expected = -np.log(N_OBJ * N_VIEW) + sum(log_b[k, state(TRUE_OBJ, v)] for k, v in enumerate(TRUE_VIEWS)) + \
        sum(log_A[a, b] for a, b in itertools.pairwise(TRUE_VIEWS))
    # each allowed step has probability 1/3 (stay, +-1 of a row [1, 1, e, e, e, e, e, 1] / (3 + 5e))
    assert log_A[0, 1] == pytest.approx(np.log(1 / (3 + 5e-3)))
    assert result.log_likelihood == pytest.approx(expected, abs=1e-9)


def test_displacements_that_contradict_the_views_change_the_decoded_path() -> None:
    """Deltas of 180 deg (every view reachable) take the transitions out: each step then takes its own best view
    of the object, the lowest of true and mirror when they tie and the far JUMP view, as multi does."""
    observations = planted_observations()
    free = decode(observations, np.full(T - 1, np.pi), N_OBJ, BEARINGS, PARAMS)
    per_step_best = [min(v, (v + 4) % N_VIEW) if k not in UNAMBIGUOUS else v for k, v in enumerate(TRUE_VIEWS)]
    for k, view in JUMP.items():
        per_step_best[k] = view
    assert free.object == TRUE_OBJ
    assert list(free.views) == per_step_best
    assert list(free.views) != TRUE_VIEWS
    assert multi(observations, N_OBJ, N_VIEW, PARAMS).views == free.views


def test_multi_averages_eq2_without_odometry() -> None:
    """2 objects x 2 views, eps2 = 1e-4. Means: state 0 (0.6 + 1e-4) / 2, state 1 (1e-4 + 0.2) / 2, state 2 1e-4,
    state 3 0.5: object 1 (0.5 > 0.30005), view 1 at both observations. Mono votes 1:1 and takes object 0."""
    params = HmmParams(epsilon_1=1e-3, epsilon_2=1e-4, k_neighbours=2)
    observations = [(np.array([0, 3]), np.array([0.6, 0.5])), (np.array([3, 1]), np.array([0.5, 0.2]))]
    averaged = multi(observations, 2, 2, params)
    assert (averaged.object, averaged.views, averaged.objects) == (1, (1, 1), (1, 1))
    np.testing.assert_allclose(averaged.object_log_scores, np.log([(0.6 + 1e-4) / 2, 0.5]))
    assert averaged.log_likelihood == pytest.approx(2 * np.log(0.5))

    single = mono(observations, 2, 2)
    assert (single.object, single.views, single.objects) == (0, (0, 1), (0, 1))
    np.testing.assert_allclose(single.object_log_scores, np.log([0.5, 0.5]))
    assert single.log_likelihood == pytest.approx(np.log(0.6) + np.log(0.5))


def test_mono_breaks_ties_to_the_lowest_state() -> None:
    result = mono([(np.array([13, 5, 9]), np.array([0.4, 0.4, 0.1]))], N_OBJ, N_VIEW)
    assert (result.object, result.views) == (0, (5,))


def test_transitions_between_objects_are_never_taken() -> None:
    """Object 0 fits the first two observations, object 1 the last two (view 0, 0.9; robot still). Jumping
    objects would explain all four; the HMM must pick one object and pay epsilon_2 twice. Both objects then
    score log(1/N) + 2 log 0.9 + 2 log eps2 + 3 log P(stay), and the tie goes to object 0."""
    n_obj, n_view = 2, 8
    observations = [(np.array([0]), np.array([0.9]))] * 2 + [(np.array([8]), np.array([0.9]))] * 2
    result = decode(observations, np.zeros(3), n_obj, BEARINGS, PARAMS)
    p_stay = 1 / (1 + 7 * PARAMS.epsilon_1)
    expected = -np.log(16) + 2 * np.log(0.9) + 2 * np.log(PARAMS.epsilon_2) + 3 * np.log(p_stay)
    assert (result.object, result.views, result.objects) == (0, (0, 0, 0, 0), (0, 0, 0, 0))
    np.testing.assert_allclose(result.object_log_scores, [expected, expected], rtol=1e-12)

    dense = transition_log_dense(0.3, n_obj, BEARINGS, PARAMS)
    assert np.all(np.isneginf(dense[:n_view, n_view:])) and np.all(np.isneginf(dense[n_view:, :n_view]))
    path, _ = viterbi_dense(np.full(16, -np.log(16)), np.array([dense] * 3), observation_log(observations, 16, PARAMS))
    assert len({s // n_view for s in path}) == 1


def test_a_single_observation_gives_the_mono_answer() -> None:
    rng = np.random.default_rng(5)
    for _ in range(20):
        states = rng.choice(N_OBJ * N_VIEW, size=5, replace=False)
        observation = [(states, rng.uniform(0.01, 1.0, 5))]
        got, want = decode(observation, [], N_OBJ, BEARINGS, PARAMS), mono(observation, N_OBJ, N_VIEW)
        assert (got.object, got.views) == (want.object, want.views)


def test_transition_blocks_follow_eq5() -> None:
    e = PARAMS.epsilon_1
    np.testing.assert_allclose(np.exp(transition_log_block(0.0, BEARINGS, PARAMS)),
                               (np.eye(8) + e * (1 - np.eye(8))) / (1 + 7 * e))  # delta = 0: staying is likely
    neighbours = np.eye(8) + np.roll(np.eye(8), 1, axis=1) + np.roll(np.eye(8), -1, axis=1)
    expected = (neighbours + e * (1 - neighbours)) / (3 + 5 * e)
    for delta_deg in (22.5, 30.0, -30.0, 44.9):  # 2 |delta| in [45, 90): the adjacent views, either direction
        np.testing.assert_allclose(np.exp(transition_log_block(delta_deg * DEG, BEARINGS, PARAMS)), expected)
    np.testing.assert_allclose(np.exp(transition_log_block(np.pi, BEARINGS, PARAMS)), np.full((8, 8), 1 / 8))
    np.testing.assert_allclose(view_distances_rad([0.0, 350 * DEG, 180 * DEG]),
                               np.array([[0, 10, 180], [10, 0, 170], [180, 170, 0]]) * DEG, atol=1e-12)


def test_observation_probabilities_follow_eq6_and_keep_the_best_k() -> None:
    params = HmmParams(epsilon_2=1e-4, k_neighbours=2)
    log_b = observation_log([(np.array([4, 1, 2]), np.array([0.3, 0.5, 0.2]))], 6, params)
    np.testing.assert_allclose(np.exp(log_b), [[1e-4, 0.5, 1e-4, 1e-4, 0.3, 1e-4]])
    with pytest.raises(ValueError, match="distinct"):
        observation_log([(np.array([1, 1]), np.array([0.3, 0.5]))], 6, params)
    with pytest.raises(ValueError, match="displacements"):
        decode([(np.array([1]), np.array([0.3]))] * 3, [0.1], 1, BEARINGS[:6], params)


def random_instance(rng: np.random.Generator):
    n_obj, n_view, n_steps = int(rng.integers(1, 5)), int(rng.integers(1, 7)), int(rng.integers(1, 11))
    bearings = np.sort(rng.uniform(-np.pi, np.pi, n_view))  # uneven on purpose: the general case
    deltas = rng.uniform(-np.pi, np.pi, n_steps - 1)
    observations = []
    for _ in range(n_steps):
        k = int(rng.integers(1, n_obj * n_view + 1))
        observations.append((rng.choice(n_obj * n_view, size=k, replace=False), rng.uniform(0.01, 1.0, k)))
    params = HmmParams(epsilon_1=float(rng.uniform(1e-4, 0.2)), epsilon_2=float(rng.uniform(1e-5, 1e-2)),
                       k_neighbours=int(rng.integers(1, 6)))
    return observations, deltas, n_obj, bearings, params


def test_block_viterbi_equals_dense_viterbi_on_random_instances() -> None:
    rng = np.random.default_rng(11)
    for _ in range(200):
        observations, deltas, n_obj, bearings, params = random_instance(rng)
        block = decode(observations, deltas, n_obj, bearings, params)
        dense = decode_dense(observations, deltas, n_obj, bearings, params)
        assert (block.object, block.views, block.objects) == (dense.object, dense.views, dense.objects)
        assert block.log_likelihood == pytest.approx(dense.log_likelihood, abs=1e-9)
        np.testing.assert_allclose(block.object_log_scores, dense.object_log_scores, atol=1e-9)


def test_dense_viterbi_finds_the_best_of_all_paths() -> None:
    """The reference itself, against exhaustive enumeration: N = 4 states, T = 4 steps, 256 paths."""
    rng = np.random.default_rng(2)
    n, n_steps = 4, 4
    for _ in range(30):
        log_pi = np.log(rng.dirichlet(np.ones(n)))
        log_A = np.log(rng.dirichlet(np.ones(n), size=(n_steps - 1, n)))
        log_A[rng.random(log_A.shape) < 0.2] = -np.inf  # forbidden transitions, as between objects
        log_b = np.log(rng.uniform(0.01, 1.0, (n_steps, n)))

        def score(path: tuple[int, ...]) -> float:
            return log_pi[path[0]] + sum(log_b[k, s] for k, s in enumerate(path)) + \
                sum(log_A[k, a, b] for k, (a, b) in enumerate(itertools.pairwise(path)))

        best = max(itertools.product(range(n), repeat=n_steps), key=score)
        path, final = viterbi_dense(log_pi, log_A, log_b)
        if np.isfinite(score(best)):
            assert tuple(path) == best
            assert final[path[-1]] == pytest.approx(score(best))


def test_block_viterbi_accepts_one_block_per_object() -> None:
    """(T-1, n_obj, n_view, n_view) blocks: each object's own transitions, same as the dense block diagonal."""
    rng = np.random.default_rng(4)
    n_obj, n_view, n_steps = 3, 4, 6
    log_A = np.log(rng.dirichlet(np.ones(n_view), size=(n_steps - 1, n_obj, n_view)))
    log_b = np.log(rng.uniform(0.01, 1.0, (n_steps, n_obj, n_view)))
    log_pi = np.full((n_obj, n_view), -np.log(n_obj * n_view))
    dense_A = np.full((n_steps - 1, n_obj * n_view, n_obj * n_view), -np.inf)
    for o in range(n_obj):
        dense_A[:, o * n_view:(o + 1) * n_view, o * n_view:(o + 1) * n_view] = log_A[:, o]
    obj, views, per_object = viterbi_block(log_pi, log_A, log_b)
    path, final = viterbi_dense(log_pi.reshape(-1), dense_A, log_b.reshape(n_steps, -1))
    assert [obj * n_view + v for v in views] == path
    np.testing.assert_allclose(per_object, final.reshape(n_obj, n_view).max(axis=1))


def test_row_normalisation_never_changes_the_path_for_equally_spaced_views() -> None:
    """Every row of an equally spaced block has the same sum, so normalising shifts all paths equally."""
    rng = np.random.default_rng(8)
    n_states = N_OBJ * N_VIEW
    for _ in range(50):
        n_steps = 8
        deltas = rng.uniform(-np.pi / 2, np.pi / 2, n_steps - 1)
        observations = [(rng.choice(n_states, size=4, replace=False), rng.uniform(0.01, 1.0, 4))
                        for _ in range(n_steps)]
        normalised = np.array([transition_log_dense(d, N_OBJ, BEARINGS, PARAMS) for d in deltas])
        theta = view_distances_rad(BEARINGS)
        raw_block = [np.log(np.where(theta <= 2 * abs(d) + 1e-9, 1.0, PARAMS.epsilon_1)) for d in deltas]
        raw = np.where(np.isneginf(normalised), -np.inf, np.array([np.kron(np.ones((N_OBJ, N_OBJ)), b)
                                                                    for b in raw_block]))
        log_pi, log_b = np.full(n_states, -np.log(n_states)), observation_log(observations, n_states, PARAMS)
        assert viterbi_dense(log_pi, normalised, log_b)[0] == viterbi_dense(log_pi, raw, log_b)[0]

"""The ground-plane constant-velocity filter: exact on noise-free motion, P and M against their steady states."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are, solve_discrete_lyapunov

from rigbench.algorithms.tracking.kalman import (KalmanError, KalmanParams, measurement_covariance, predict,
                                                 start_track, update)

PARAMS = KalmanParams()
DT = 1.0 / 30.0
SIGMA_M = 0.03
R = SIGMA_M**2 * np.eye(2)
SIZE = np.array([20.0, 60.0])


def _run(positions_m: np.ndarray) -> list:
    state = start_track(0.0, positions_m[0], R, SIZE, PARAMS)
    states = [state]
    for k, z in enumerate(positions_m[1:], start=1):
        state = update(predict(state, k * DT, PARAMS), z, R, SIZE, PARAMS)
        states.append(state)
    return states


def test_noise_free_constant_velocity_is_recovered() -> None:
    v_true = np.array([1.4, -0.3])
    t = np.arange(120) * DT
    states = _run(np.array([2.0, 10.0]) + t[:, None] * v_true)
    final = states[-1]
    # the prior (v = 0) is forgotten as the gain converges; after 4 s nothing of it is left at this precision
    np.testing.assert_allclose(final.v_ground_m_s, v_true, atol=1e-3)
    np.testing.assert_allclose(final.xy_ground_m, [2.0, 10.0] + t[-1] * v_true, atol=1e-4)
    assert final.speed_m_s == pytest.approx(math.hypot(1.4, -0.3), abs=1e-3)


def _steady_state_1d(q: float, sigma_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(posterior P, noise-only M) of one axis at steady state, by scipy's Riccati and Lyapunov solvers."""
    F = np.array([[1.0, DT], [0.0, 1.0]])
    Q = q * np.array([[DT**3 / 3, DT**2 / 2], [DT**2 / 2, DT]])
    H = np.array([[1.0, 0.0]])
    prior = solve_discrete_are(F.T, H.T, Q, np.array([[sigma_m**2]]))
    K = prior @ H.T / (H @ prior @ H.T + sigma_m**2)
    I_KH = np.eye(2) - K @ H
    posterior = I_KH @ prior @ I_KH.T + sigma_m**2 * K @ K.T
    # the measurement noise alone through the steady-state filter: M = A M A^T + K R K^T, A = (I - K H) F
    M = solve_discrete_lyapunov(I_KH @ F, sigma_m**2 * K @ K.T)
    return posterior, M


def test_covariances_reach_their_steady_states() -> None:
    states = _run(np.tile([0.0, 12.0], (600, 1)))  # 20 s of a person standing still
    P_expected, M_expected = _steady_state_1d(PARAMS.accel_psd_m2_s3, SIGMA_M)
    final = states[-1]
    for axis in range(2):
        block = np.ix_([axis, axis + 2], [axis, axis + 2])
        np.testing.assert_allclose(final.P[block], P_expected, rtol=1e-6)
        np.testing.assert_allclose(final.M[block], M_expected, rtol=1e-3)
    np.testing.assert_allclose(final.still_velocity_cov_m2_s2, M_expected[1, 1] * np.eye(2), rtol=1e-3, atol=1e-12)
    # M is the noise-only part of P: smaller, since P also carries the process noise
    assert M_expected[1, 1] < P_expected[1, 1]


def test_still_velocity_noise_matches_a_monte_carlo_of_still_people() -> None:
    # M's claim, checked directly: the velocity estimates of 150 still people with white position noise
    rng = np.random.default_rng(0)
    n_people, n_frames = 150, 45
    v_final = [_run(np.array([0.0, 12.0]) + rng.normal(0.0, SIGMA_M, (n_frames, 2)))[-1].v_ground_m_s
               for _ in range(n_people)]
    predicted_var = _run(np.tile([0.0, 12.0], (n_frames, 1)))[-1].M[2, 2]
    # the variance of 300 samples (two axes) has a standard error of sqrt(2 / 300) = 8 %: 25 % is 3 of them
    assert np.var(v_final) == pytest.approx(predicted_var, rel=0.25)


def test_predict_to_the_same_stamp_changes_nothing_and_backwards_is_refused() -> None:
    state = start_track(1.0, [0.0, 10.0], R, SIZE, PARAMS)
    assert predict(state, 1.0, PARAMS) is state
    with pytest.raises(KalmanError, match="stamps must not decrease"):
        predict(state, 0.5, PARAMS)


def test_box_size_is_low_passed_with_its_time_constant() -> None:
    state = start_track(0.0, [0.0, 10.0], R, SIZE, PARAMS)
    later = predict(state, PARAMS.size_time_constant_s, PARAMS)
    updated = update(later, [0.0, 10.0], R, [40.0, 60.0], PARAMS)
    # one time constant: 1 - 1/e of the step
    assert updated.size_px[0] == pytest.approx(20.0 + 20.0 * (1.0 - math.exp(-1.0)))
    assert updated.size_px[1] == 60.0


def test_measurement_covariance_is_the_pixel_noise_through_the_jacobian() -> None:
    J = np.array([[[0.02, 0.0], [0.01, 0.05]]])
    np.testing.assert_allclose(measurement_covariance(J, 2.0), 4.0 * J @ J.transpose(0, 2, 1))


def test_bad_measurements_and_parameters_are_refused() -> None:
    with pytest.raises(KalmanError, match="xy_ground_m must be finite"):
        start_track(0.0, [np.nan, 1.0], R, SIZE, PARAMS)
    with pytest.raises(KalmanError, match="accel_psd_m2_s3 must be > 0"):
        KalmanParams(accel_psd_m2_s3=0.0)

"""A constant-velocity Kalman filter per pedestrian on the ground plane (paper 002, sections 3.2.1 and 3.2.3).

The paper smooths each foreground object's attributes and its velocity "through the use of a Kalman filter" and
classifies activities on the position and velocity in world coordinates. Here the filter runs on the ground:
state [x, y, vx, vy] (metres, m/s, the ground frame of the homography), measurement the blob's foot point
projected through eq. 1, measurement noise the foot point's pixel noise carried to the ground by the local
Jacobian of the homography (so a far pedestrian, where a pixel spans more ground, is trusted less).

Decisions:
- numpy, not cv2.KalmanFilter: the time step comes from the frame stamps (a real recording drops frames), so F and
  Q are rebuilt at every step anyway; R changes with every measurement (the Jacobian at the foot point); gating
  needs the innovation covariance; and a frozen state is what the tracker replays and compares. Four states make
  the filter a dozen lines of matrix algebra, which cv2's mutable per-track object would not shorten.
- Process model: continuous white-noise acceleration (acceleration as white noise of power spectral density q),
  whose Q follows any time step.
- Beside P, the filter carries M: the error covariance that the measurement noise alone would leave in the
  estimate of a pedestrian who stands still (propagated with the same gains, without process noise, from an
  exact zero velocity). Its velocity block is the speed noise of a still person at this track's range and
  history: what the activity stage's "stopped" threshold is derived from.
- The box size (width, height in pixels) is smoothed by a first-order low-pass, only to predict the track's image
  box for the crossing test in rigbench/algorithms/tracking/assign.py; the filter itself does not use it.
- Updates use Joseph's form, which keeps P symmetric positive definite over long tracks.

numpy only; nothing here reads ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import WALKING_TOP_SPEED_M_S

_H = np.hstack([np.eye(2), np.zeros((2, 2))])  # the measurement picks the position


class KalmanError(ValueError):
    """Parameters, stamps or measurements the filter cannot use."""


@dataclass(frozen=True, slots=True)
class KalmanParams:
    """The filter's noise model (the paper gives none; our choices, justified inline)."""

    # Acceleration power spectral density q: a pedestrian's velocity changes by about 1 m/s within a second
    # (starting, stopping, or turning 45 deg at 1.4 m/s, a change of 1.07 m/s): q = (1 m/s)^2 / 1 s.
    accel_psd_m2_s3: float = 1.0
    # Velocity prior of a new track, per axis: its direction is unknown and its speed up to the top walking speed
    # (paper 002, section 3.2: 2.25 m/s), so one standard deviation spans every walker.
    initial_speed_sigma_m_s: float = WALKING_TOP_SPEED_M_S
    # Foot point noise per image axis: the box edges are whole pixels (quantisation alone is 0.29 px) and the
    # morphology and the gait move them by about a pixel more.
    foot_noise_px: float = 1.0
    # Box size low-pass time constant: half a gait cycle (about 1 s), so the stride's widening is averaged out.
    size_time_constant_s: float = 0.5

    def __post_init__(self) -> None:
        for name in ("accel_psd_m2_s3", "initial_speed_sigma_m_s", "foot_noise_px", "size_time_constant_s"):
            if not getattr(self, name) > 0:
                raise KalmanError(f"{name} must be > 0, got {getattr(self, name)}")


@dataclass(frozen=True, slots=True, eq=False)
class GroundTrackState:
    """One pedestrian's filter at `stamp_s`.

    x: (4,) [x_m, y_m, vx_m_s, vy_m_s] on the ground plane. P: (4, 4) its covariance. M: (4, 4) the covariance the
    measurement noise alone leaves for a person standing still (module docstring). size_px: (2,) smoothed box
    (width, height), pixels, as of `size_stamp_s`.
    """

    stamp_s: float
    x: npt.NDArray[np.float64]
    P: npt.NDArray[np.float64]
    M: npt.NDArray[np.float64]
    size_px: npt.NDArray[np.float64]
    size_stamp_s: float

    def __post_init__(self) -> None:
        for a in (self.x, self.P, self.M, self.size_px):
            a.setflags(write=False)

    @property
    def xy_ground_m(self) -> npt.NDArray[np.float64]:
        return self.x[:2]

    @property
    def v_ground_m_s(self) -> npt.NDArray[np.float64]:
        return self.x[2:]

    @property
    def speed_m_s(self) -> float:
        return float(math.hypot(self.x[2], self.x[3]))

    @property
    def still_velocity_cov_m2_s2(self) -> npt.NDArray[np.float64]:
        """(2, 2) covariance of the velocity estimate of a person standing still at this track's range and with
        its history of measurements: M's velocity block."""
        return self.M[2:, 2:]


def measurement_covariance(J_ground_image: npt.NDArray[np.float64], foot_noise_px: float) -> npt.NDArray[np.float64]:
    """(N, 2, 2) ground covariance (m^2) of foot points with isotropic pixel noise, from the (N, 2, 2) Jacobians
    d(xy_ground_m) / d(uv_px): R = sigma^2 J J^T."""
    J = np.asarray(J_ground_image, dtype=np.float64)
    return foot_noise_px**2 * (J @ np.swapaxes(J, -1, -2))


def start_track(stamp_s: float, xy_ground_m: npt.ArrayLike, R_ground_m2: npt.ArrayLike, size_px: npt.ArrayLike,
                params: KalmanParams) -> GroundTrackState:
    """A new track at its first measurement: position as measured, velocity zero with the prior's spread."""
    z, R = _measurement(xy_ground_m, R_ground_m2)
    P = np.zeros((4, 4))
    P[:2, :2] = R
    P[2:, 2:] = params.initial_speed_sigma_m_s**2 * np.eye(2)
    M = np.zeros((4, 4))
    M[:2, :2] = R  # a person standing still: the zero velocity prior is exact, only the position is noisy
    return GroundTrackState(stamp_s=stamp_s, x=np.concatenate([z, np.zeros(2)]), P=P, M=M,
                            size_px=np.asarray(size_px, dtype=np.float64).copy(), size_stamp_s=stamp_s)


def predict(state: GroundTrackState, stamp_s: float, params: KalmanParams) -> GroundTrackState:
    """The state at `stamp_s` (>= the state's stamp) under constant velocity."""
    dt = stamp_s - state.stamp_s
    if dt < 0:
        raise KalmanError(f"stamp_s {stamp_s} is before the track's stamp {state.stamp_s}: stamps must not decrease")
    if dt == 0:
        return state
    F = np.eye(4)
    F[0, 2] = F[1, 3] = dt
    q = params.accel_psd_m2_s3
    Q = np.zeros((4, 4))
    Q[:2, :2] = q * dt**3 / 3 * np.eye(2)
    Q[:2, 2:] = Q[2:, :2] = q * dt**2 / 2 * np.eye(2)
    Q[2:, 2:] = q * dt * np.eye(2)
    return GroundTrackState(stamp_s=stamp_s, x=F @ state.x, P=F @ state.P @ F.T + Q, M=F @ state.M @ F.T,
                            size_px=state.size_px, size_stamp_s=state.size_stamp_s)


def update(state: GroundTrackState, xy_ground_m: npt.ArrayLike, R_ground_m2: npt.ArrayLike,
           size_px: npt.ArrayLike, params: KalmanParams) -> GroundTrackState:
    """The state corrected by a foot-point measurement (2,) with covariance (2, 2), and the box size low-passed."""
    z, R = _measurement(xy_ground_m, R_ground_m2)
    S = state.P[:2, :2] + R
    K = np.linalg.solve(S, state.P[:2, :]).T  # P H^T S^-1 (S and P symmetric)
    I_KH = np.eye(4) - K @ _H
    KRK = K @ R @ K.T
    gain = 1.0 - math.exp(-(state.stamp_s - state.size_stamp_s) / params.size_time_constant_s)
    size = state.size_px + gain * (np.asarray(size_px, dtype=np.float64) - state.size_px)
    return GroundTrackState(stamp_s=state.stamp_s, x=state.x + K @ (z - state.x[:2]),
                            P=I_KH @ state.P @ I_KH.T + KRK, M=I_KH @ state.M @ I_KH.T + KRK,
                            size_px=size, size_stamp_s=state.stamp_s)


def _measurement(xy_ground_m: npt.ArrayLike, R_ground_m2: npt.ArrayLike) -> tuple[npt.NDArray[np.float64],
                                                                                 npt.NDArray[np.float64]]:
    z = np.asarray(xy_ground_m, dtype=np.float64)
    R = np.asarray(R_ground_m2, dtype=np.float64)
    if z.shape != (2,) or R.shape != (2, 2) or not (np.all(np.isfinite(z)) and np.all(np.isfinite(R))):
        raise KalmanError(f"xy_ground_m must be finite (2,) and R_ground_m2 finite (2, 2), got {z.shape}, {R.shape}")
    return z, R

"""A toy family that exists only in the tests: a host that steers the robot and a PTZ camera, and a scorer of the
true trajectory and of where the PTZ camera looks. It lives outside scenarios/families/ and is registered in a
test-only registry, so running it end to end shows that a new family needs no edit of any generic module.

Its scenario section `toy` says what the host commands: a constant wheel set-point (v, omega), and a world point
the PTZ camera should centre (given in the odometry frame, as a robot's map would give it).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict

from rigbench.algorithms.types import Commands, Observation, PtzCommand, WheelCommand
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families.base import Family, LoadOptions, MetricDef, Section, TruthRequest
from rigbench.scenarios.spec import ScenarioSpec
from rigbench.sim.ground_truth import Truth


class ToySpec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    v_m_s: float = 0.0
    omega_rad_s: float = 0.0
    ptz_camera: str | None = None
    look_at_m: tuple[float, float, float] | None = None  # world point, odometry frame (= world at the spawn)


class ToyHost:
    """Commands the section's wheel set-point; points the PTZ camera at `look_at_m` from its nominal mount pose."""

    def __init__(self, ctx: RunContext) -> None:
        self.toy: ToySpec = ctx.spec.toy
        self.pose = None
        self.T_base_ptz = (ctx.calibration[self.toy.ptz_camera].T_base_camera if self.toy.ptz_camera else None)

    def step(self, obs: Observation) -> None:
        if obs.odometry is not None:
            self.pose = obs.odometry.pose
        return None

    def commands(self) -> Commands:
        ptz = {}
        if self.toy.ptz_camera and self.pose is not None:
            # Pan and tilt from the head's nominal position in the base frame (its calibration at rest): what a
            # robot's PTZ driver would do. The head's axes are offset from the lens by a few centimetres, which the
            # test's pixel tolerance accounts for.
            T_world_base = self.pose.as_matrix()
            head_world = (T_world_base @ self.T_base_ptz)[:3, 3]
            d = np.asarray(self.toy.look_at_m) - head_world
            pan = math.atan2(d[1], d[0]) - self.pose.theta_rad
            tilt = math.atan2(d[2], math.hypot(d[0], d[1]))
            ptz[self.toy.ptz_camera] = PtzCommand(pan_rad=pan, tilt_rad=tilt, hfov_deg=30.0)
        return Commands(wheels=WheelCommand(self.toy.v_m_s, self.toy.omega_rad_s), ptz=ptz)


class ToyScorer:
    def __init__(self, ctx: RunContext) -> None:
        self.ctx = ctx
        self.stamps_s: list[float] = []
        self.xy_m: list[np.ndarray] = []
        self.last_frame = None
        self.last_T_world_camera = None

    def observe(self, obs: Observation, truth: Truth, output: object) -> dict[str, float]:
        if truth.T_world_base is not None:
            self.stamps_s.append(truth.stamp_s)
            self.xy_m.append(truth.T_world_base[:2, 3].copy())
        cam = self.ctx.spec.toy.ptz_camera
        if cam and cam in obs.frames:
            self.last_frame = obs.frames[cam]
            self.last_T_world_camera = truth.T_world_camera[cam]
        return {}

    def finish(self, out_dir: Path | None) -> dict[str, float]:
        stamps = np.asarray(self.stamps_s)
        xy = np.asarray(self.xy_m)
        settled = xy[stamps > 2.0]  # after the drive's acceleration ramp
        # Least-squares circle (Kasa): x^2 + y^2 = 2 a x + 2 b y + c.
        A = np.column_stack([2 * settled[:, 0], 2 * settled[:, 1], np.ones(len(settled))])
        a, b, c = np.linalg.lstsq(A, (settled ** 2).sum(axis=1), rcond=None)[0]
        radius = math.sqrt(c + a * a + b * b)
        residual = np.abs(np.hypot(settled[:, 0] - a, settled[:, 1] - b) - radius)
        metrics = {"circle_radius_m": radius, "circle_residual_max_m": float(residual.max()),
                   "circle_centre_x_m": a, "circle_centre_y_m": b}
        if self.last_frame is not None:
            # Where the look-at point lands in the last PTZ frame, from the true camera pose and the frame's own
            # intrinsics (the zoom changed them).
            p_cam = np.linalg.inv(self.last_T_world_camera) @ np.append(self.ctx.spec.toy.look_at_m, 1.0)
            K = self.last_frame.intrinsics.K
            u, v = (K @ (p_cam[:3] / p_cam[2]))[:2]
            metrics.update({"target_u_px": float(u), "target_v_px": float(v),
                            "target_hfov_deg": math.degrees(2 * math.atan(K[0, 2] / K[0, 0]))})
        return metrics


def _validate(spec: ScenarioSpec, file: str, options: LoadOptions) -> None:
    toy = spec.toy
    if (toy.ptz_camera is None) != (toy.look_at_m is None):
        raise ScenarioError(file, "toy.look_at_m", "give ptz_camera and look_at_m together")


METRICS = tuple(MetricDef(name, "both", unit, "toy") for name, unit in (
    ("circle_radius_m", "m"), ("circle_residual_max_m", "m"), ("circle_centre_x_m", "m"), ("circle_centre_y_m", "m"),
    ("target_u_px", "px"), ("target_v_px", "px"), ("target_hfov_deg", "deg")))

FAMILY = Family(name="toy", scorers={"toy_closed_loop": METRICS}, make_scorer=ToyScorer,
                sections={"toy": Section(ToySpec)}, validate=_validate,
                truth_needs=lambda spec: TruthRequest(), make_host=ToyHost)

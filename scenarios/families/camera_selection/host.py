"""The host of a camera-selection method: feeds it the frames of its cameras, tick by tick.

At every tick where its cameras were captured it hands the policy exactly those frames, what a robot's selection
node would receive, and keeps the main camera it chose. It commands nothing (the scenario's motion drives).

A policy with the contract's optional hooks (rigbench.algorithms.camera_selection.base) gets more of what a robot
has: `set_calibration` once after reset, with the nominal calibration of its cameras (ctx.calibration, what a
calibration file holds), and `observe_odometry` with every wheel-odometry reading, before the step() of the same
tick, so a reading stamped with a frame is known when that frame is judged. Neither is ground truth.
"""

from __future__ import annotations

from collections.abc import Mapping

from rigbench.algorithms.camera_selection import Selection, UsesCalibration, UsesOdometry, load_policy
from rigbench.algorithms.types import Commands, Observation
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.camera_selection.task import method_params, selection_cameras, selection_rate_hz


class SelectionHost:
    def __init__(self, ctx: RunContext) -> None:
        spec = ctx.spec
        self.cameras = selection_cameras(spec)
        self.main_camera = ctx.resolve_camera(spec.selection.main_camera)
        self.rate_hz = selection_rate_hz(spec)
        self.policy = load_policy(spec.selection.import_path, method_params(spec))
        self.policy.reset(self.cameras, self.main_camera, self.rate_hz)
        if isinstance(self.policy, UsesCalibration):
            self.policy.set_calibration({c: ctx.calibration[c] for c in self.cameras if c in ctx.calibration})
        self._wants_odometry = isinstance(self.policy, UsesOdometry)

    def step(self, obs: Observation) -> Selection | None:
        if self._wants_odometry and obs.odometry is not None:
            self.policy.observe_odometry(obs.odometry)  # type: ignore[attr-defined]
        frames: Mapping = {c: obs.frames[c] for c in self.cameras if c in obs.frames}
        if not frames:
            return None
        selection = self.policy.step(frames)
        self.main_camera = selection.main_camera
        return selection

    def commands(self) -> Commands:
        return Commands()

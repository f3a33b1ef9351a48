"""The host of a camera-selection method: feeds it the frames of its cameras, tick by tick.

At every tick where its cameras were captured it hands the policy exactly those frames, what a robot's selection
node would receive, and keeps the main camera it chose. It commands nothing (the scenario's motion drives).
"""

from __future__ import annotations

from collections.abc import Mapping

from rigbench.algorithms.camera_selection import Selection, load_policy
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

    def step(self, obs: Observation) -> Selection | None:
        frames: Mapping = {c: obs.frames[c] for c in self.cameras if c in obs.frames}
        if not frames:
            return None
        selection = self.policy.step(frames)
        self.main_camera = selection.main_camera
        return selection

    def commands(self) -> Commands:
        return Commands()

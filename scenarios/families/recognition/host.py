"""The host of the recognition node: hands it the RGB-D frames and the odometry, as a robot's node receives them.

The odometry pose paired with a frame is the latest sample at or before the frame's time (the firmware's 50 Hz
stream; at most one control period old). In the closed loop (`drive: active | forward`) the host also passes on the
orbit driver's wheel commands (algorithms/recognition/active.py), and at the ticks without a frame it returns the
driver's status (DriverStatus): the scorer counts the passes and the true path on the orbits from it.
"""

from __future__ import annotations

from rigbench.algorithms.recognition.active import DriverStatus
from rigbench.algorithms.recognition.database import ViewDatabase
from rigbench.algorithms.recognition.pipeline import RecognitionOutput, RecognitionParams, RecognitionPipeline
from rigbench.algorithms.types import Commands, Observation, Pose2D
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.families.recognition.keys import database_key, database_path


def recognition_params(ctx: RunContext) -> RecognitionParams:
    m = ctx.spec.recognition.method
    return RecognitionParams(k_neighbours=m.k_neighbours, epsilon_1=m.epsilon_1, epsilon_2=m.epsilon_2,
                             likelihood_floor=m.likelihood_floor, normaliser=m.normaliser, gate_m=m.gate_m)


def load_database(ctx: RunContext) -> ViewDatabase:
    return ViewDatabase.load(database_path(ctx.spec), expected=database_key(ctx.spec))


class RecognitionHost:
    def __init__(self, ctx: RunContext) -> None:
        rec = ctx.spec.recognition
        self.camera = rec.camera
        self.database = load_database(ctx)
        self.pipeline = RecognitionPipeline(self.database, ctx.calibration[self.camera], recognition_params(ctx))
        self.pose: Pose2D | None = None
        self.driver = None
        if rec.drive != "script":
            from rigbench.scenarios.families.recognition.mission import orbit_driver

            self.driver = orbit_driver(ctx, self.pipeline)

    def step(self, obs: Observation) -> RecognitionOutput | DriverStatus | None:
        if obs.odometry is not None:
            self.pose = obs.odometry.pose
            if self.driver is not None:
                self.driver.on_odometry(self.pose)
        frame = obs.frames.get(self.camera)
        if frame is None or self.pose is None:
            return self.driver.status() if self.driver is not None else None
        output = self.pipeline.step(frame, self.pose)
        if self.driver is not None:
            self.driver.on_recognition(output)
        return output

    def commands(self) -> Commands:
        if self.driver is None:
            return Commands()
        return Commands(wheels=self.driver.command())

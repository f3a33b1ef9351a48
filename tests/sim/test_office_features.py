"""Texture is what every algorithm here feeds on: drive the robot through the office with the rig and check that
every rig camera keeps a floor of ORB features in nearly all frames."""

from __future__ import annotations

import cv2
import numpy as np

from rigbench.scenarios.loader import load
from rigbench.scenarios.build import sensor_config, waypoints_xy, world_config
from rigbench.scenarios.motion import Motion
from rigbench.sim.sensors import SensorSuite
from rigbench.sim.world import World

MIN_FEATURES = 100  # per 320 x 240 frame


def test_every_rig_camera_keeps_orb_features_around_the_office_loop() -> None:
    # The whole loop, with the rig at 2 Hz (every ~0.2 m of travel) and no extra cameras, to keep the test short.
    spec = load("drive/office_loop", ["rig.rate_hz=2", "cameras=[]", "duration_s=56"])
    world = World.build(world_config(spec))
    suite = SensorSuite(world, sensor_config(spec), scenario=spec.name, seed=0)
    motion = Motion(spec.motion, world, waypoints_xy(spec, world))
    orb = cv2.ORB_create(nfeatures=1000)
    counts: dict[str, list[int]] = {}
    dt = world.model.opt.timestep
    try:
        for step in range(int(spec.duration_s / dt)):
            if step % 10 == 0:
                motion.update(world, 10 * dt)
            obs, _ = suite.capture(step)
            for name, frame in obs.frames.items():
                counts.setdefault(name, []).append(len(orb.detect(frame.image, None)))
            world.step()
    finally:
        suite.close()
    assert motion.metrics()["waypoints_reached"] >= 8  # it did drive around the office
    report = {name: (min(c), int(np.percentile(c, 5)), int(np.median(c)), len(c)) for name, c in counts.items()}
    print("ORB features per frame (min, p5, median, frames):", report)
    assert set(counts) == {"front/left", "back/left", "left/left", "right/left"}
    for name, c in counts.items():
        good = np.mean(np.array(c) >= MIN_FEATURES)
        assert good >= 0.97, f"{name}: only {good:.0%} of frames have >= {MIN_FEATURES} ORB features ({report[name]})"

"""The nearest-neighbour baseline (algorithms/tracking/baseline.py) on the synthetic scenes the tracker's tests use:
it tracks a lone walker as well, and loses identities where the paper's tracker keeps them (a crossing)."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.algorithms.tracking.activity import ActivityParams
from rigbench.algorithms.tracking.baseline import NearestNeighbourTracker
from rigbench.algorithms.tracking.bench import SyntheticCamera, render, textured_background, walker
from rigbench.algorithms.tracking.pipeline import TrackerParams
from rigbench.algorithms.types import Activity

CAMERA = SyntheticCamera(320, 240)
PARAMS = TrackerParams(activity=ActivityParams(loiter_time_s=10.0))
DT = 1.0 / 30.0


def _run(people, n_frames: int):
    rng = np.random.default_rng(0)
    background = textured_background(CAMERA.width_px, CAMERA.height_px, rng)
    tracker = NearestNeighbourTracker(PARAMS, CAMERA.homography())
    return [tracker.step(k * DT, render(CAMERA, background, people, k * DT, rng, noise_levels=3)) for k in range(n_frames)]


def test_a_lone_walker_is_one_track_at_the_right_place_and_speed() -> None:
    person = walker((-5.0, 12.0), (1.4, 0.0), 0.5, 5.0, (200, 40, 40))
    outputs = _run([person], 150)
    ids = {r.track_id for out in outputs[45:] for r in out.tracks}
    assert len(ids) == 1
    errors = [np.linalg.norm(out.tracks[0].xy_ground_m - person.xy_at(out.stamp_s)) for out in outputs[45:] if out.tracks]
    assert np.median(errors) < 0.1
    speeds = [out.tracks[0].speed_m_s for out in outputs[60:] if out.tracks]
    assert np.median(speeds) == pytest.approx(1.4, rel=0.1)
    assert outputs[-1].tracks[0].activity == Activity.WALKING


def test_a_head_on_crossing_costs_the_baseline_an_identity() -> None:
    # the pair the main tracker keeps apart (tests/algorithms/tracking/test_pipeline.py): merged for about 0.6 s
    people = [walker((-4.0, 15.0), (1.4, 0.0), 0.5, 6.0, (200, 40, 40)),
              walker((4.0, 15.5), (-1.4, 0.0), 0.5, 6.0, (40, 60, 200))]
    outputs = _run(people, 180)
    ids = {r.track_id for out in outputs[30:] for r in out.tracks}
    assert len(ids) > 2  # new tracks after the merge: what the Kalman prediction and the crossing rule prevent

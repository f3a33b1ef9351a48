"""`rigbench bench slam` (navigation): one DWA decision with the robot's body (algorithms/navigation/dwa.py), beside
the naive way in the same run.

The scene is the office's kind of clutter as DWA sees it: obstacle-boundary points 1 cm apart (the medium map's
cells) along two walls 1.8 m apart, a row of 5 cm desk legs and the rims of two chair bases, around the robot. Each
decision is taken at a random pose between them (the body at least 2 cm clear) with a random speed in the robot's
limits. The fast way is DWA as
it runs: the nearest point to the axle bounds the body's clearance from both sides (footprint.py), and only the
samples it leaves open are measured exactly. The naive way measures every sample exactly (every point within the
circumscribed radius of every sample, in the body's frame). Both must take the same decision at every pose.
Medians over the decisions, the two ways interleaved.
"""

from __future__ import annotations

import time

import numpy as np

from rigbench.algorithms.navigation.dwa import DynamicWindow
from rigbench.algorithms.navigation.footprint import Footprint
from rigbench.algorithms.types import Pose2D


class _ExactFootprint(Footprint):
    """The same body, every sample measured exactly (the naive way)."""

    def within(self, xy_m, theta_rad, tree, gap_m, axle_m=None):  # noqa: ANN001, ANN201 - as Footprint.within
        if tree is None or not len(xy_m):
            return np.zeros(len(xy_m), bool)
        return self.clearance_m(xy_m, theta_rad, tree, max(gap_m, 0.0) + 1e-9) < gap_m


def _clutter() -> np.ndarray:
    """(M, 2) boundary points 1 cm apart: walls at y = +-0.9 m, legs every 0.7 m along y = 0.5, two chair rims."""
    x = np.arange(-3.0, 3.0, 0.01)
    walls = [np.column_stack([x, np.full_like(x, y)]) for y in (-0.9, 0.9)]
    a = np.linspace(0, 2 * np.pi, 20, endpoint=False)
    legs = [np.column_stack([cx + 0.025 * np.cos(a), 0.5 + 0.025 * np.sin(a)]) for cx in np.arange(-2.8, 3.0, 0.7)]
    b = np.linspace(0, 2 * np.pi, 176, endpoint=False)  # 1 cm along a 0.28 m rim
    chairs = [np.column_stack([cx + 0.28 * np.cos(b), -0.45 + 0.28 * np.sin(b)]) for cx in (-1.0, 1.2)]
    return np.vstack(walls + legs + chairs)


def bench_dwa(decisions: int = 100) -> dict:
    from rigbench.scenarios.provenance import machine

    from scipy.spatial import cKDTree

    rng = np.random.default_rng(2)
    points = _clutter()
    tree = cKDTree(points)
    fast = DynamicWindow()
    naive = DynamicWindow(type(fast.params)(footprint=_ExactFootprint()))
    fast_ms, naive_ms, disagree = [], [], 0
    for _ in range(decisions):
        while True:
            x, y, theta = rng.uniform(-2.0, 2.0), rng.uniform(-0.6, 0.6), rng.uniform(-np.pi, np.pi)
            if fast.params.footprint.clearance_m(np.array([[x, y]]), np.array([theta]), tree, 1.0)[0] >= 0.02:
                break
        pose = Pose2D(x, y, theta)
        velocity = (rng.uniform(0.0, fast.params.max_v_m_s), rng.uniform(-0.5, 0.5))
        target = np.array([rng.uniform(-3.0, 3.0), rng.uniform(-0.5, 0.5)])
        t0 = time.perf_counter()
        a = fast.plan(pose, velocity, target, points, final=False)
        t1 = time.perf_counter()
        b = naive.plan(pose, velocity, target, points, final=False)
        t2 = time.perf_counter()
        fast_ms.append(1e3 * (t1 - t0))
        naive_ms.append(1e3 * (t2 - t1))
        disagree += int(a.chosen != b.chosen or not np.array_equal(a.admissible, b.admissible))
    return {
        "machine": machine(),
        "decisions": decisions,
        "obstacle_points": len(points),
        "dwa_decision_ms": round(float(np.median(fast_ms)), 2),
        "dwa_exact_every_sample_ms": round(float(np.median(naive_ms)), 2),
        "dwa_speedup": round(float(np.median(naive_ms) / np.median(fast_ms)), 1),
        "dwa_decisions_that_differ": disagree,
        # at the 20 Hz control rate one decision must leave most of the 50 ms tick to rendering and SLAM: ours
        "goal_dwa_decision_ms": 10.0,
    }

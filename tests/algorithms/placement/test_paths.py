"""Paths from tracks (rigbench.algorithms.placement.paths): least-squares lines of planted walks at known headings,
midpoints and lengths, splitting at turns, and refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.placement.paths import (
    PathError,
    PathParams,
    PathSegment,
    PlacementError,
    fit_path,
    paths_array,
    paths_from_track,
    paths_from_tracks,
)


def _walk(start, end, n=40, noise_m=0.0, seed=0):
    """Points from start to end at constant speed, with optional noise across the walk; stamps at 30 fps."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    t = np.linspace(0.0, 1.0, n)
    xy = start + t[:, None] * (end - start)
    if noise_m:
        direction = (end - start) / np.linalg.norm(end - start)
        normal = np.array([-direction[1], direction[0]])
        xy = xy + np.random.default_rng(seed).normal(0.0, noise_m, n)[:, None] * normal
    return xy, np.arange(n) / 30.0


@pytest.mark.parametrize("phi_deg", [0.0, 37.0, 90.0, 180.0, -120.0])
def test_fit_recovers_heading_midpoint_and_length(phi_deg):
    phi = math.radians(phi_deg)
    centre, length = np.array([3.0, -2.0]), 5.0
    half = 0.5 * length * np.array([math.cos(phi), math.sin(phi)])
    path = fit_path(*_walk(centre - half, centre + half))
    assert math.isclose(math.remainder(path.phi_rad - phi, 2 * math.pi), 0.0, abs_tol=1e-9)
    assert np.allclose([path.x_m, path.y_m], centre, atol=1e-9)
    assert math.isclose(path.length_m, length, rel_tol=1e-9)
    assert np.allclose(path.start_xy_m, centre - half) and np.allclose(path.end_xy_m, centre + half)


def test_fit_is_total_least_squares_across_noise():
    # Noise across a walk along y (x = const): an ordinary y-on-x regression would be ill-posed here.
    xy, stamps = _walk((1.0, 0.0), (1.0, 8.0), n=400, noise_m=0.1)
    path = fit_path(xy, stamps)
    assert math.isclose(path.phi_rad, math.pi / 2, abs_tol=0.01)
    assert math.isclose(path.x_m, 1.0, abs_tol=0.02) and math.isclose(path.y_m, 4.0, abs_tol=0.05)


def test_midpoint_is_middle_of_extent_not_centroid():
    # The walker lingers near the start: the centroid slides towards it, the midpoint does not.
    xy = np.concatenate([np.zeros((30, 2)) + [0.0, 0.0], _walk((0.0, 0.0), (6.0, 0.0), n=13)[0]])
    stamps = np.arange(len(xy)) / 30.0
    path = fit_path(xy, stamps)
    assert math.isclose(path.x_m, 3.0, abs_tol=1e-9) and math.isclose(path.length_m, 6.0, abs_tol=1e-9)


def test_direction_follows_time():
    xy, stamps = _walk((0.0, 0.0), (4.0, 0.0))
    forward, backward = fit_path(xy, stamps), fit_path(xy[::-1], stamps)
    assert math.isclose(forward.phi_rad, 0.0, abs_tol=1e-9)
    assert math.isclose(abs(backward.phi_rad), math.pi, abs_tol=1e-9)


def test_a_turn_splits_into_two_paths():
    leg1, _ = _walk((0.0, 0.0), (6.0, 0.0), n=31)
    leg2, _ = _walk((6.0, 0.0), (6.0, 4.0), n=21)
    xy = np.concatenate([leg1, leg2[1:]])
    paths = paths_from_track(xy, np.arange(len(xy)) / 30.0)
    assert len(paths) == 2
    assert np.allclose([(p.phi_rad, p.x_m, p.y_m, p.length_m) for p in paths],
                       [(0.0, 3.0, 0.0, 6.0), (math.pi / 2, 6.0, 2.0, 4.0)], atol=1e-6)


def test_pacing_gives_one_path_per_leg_and_noise_does_not_split():
    there, _ = _walk((0.0, 0.0), (5.0, 0.0), n=60, noise_m=0.05, seed=1)
    back, _ = _walk((5.0, 0.0), (0.0, 0.0), n=60, noise_m=0.05, seed=2)
    xy = np.concatenate([there, back])
    paths = paths_from_track(xy, np.arange(len(xy)) / 30.0)
    assert len(paths) == 2
    assert math.isclose(abs(math.remainder(paths[0].phi_rad - paths[1].phi_rad, 2 * math.pi)), math.pi, abs_tol=0.05)


def test_short_runs_are_dropped_from_a_track_and_a_short_track_refused():
    long_leg, _ = _walk((0.0, 0.0), (6.0, 0.0), n=31)
    hook, _ = _walk((6.0, 0.0), (6.0, 1.0), n=8)  # a 1 m hook at the end: below min_length_m = 2 m
    xy = np.concatenate([long_leg, hook[1:]])
    paths = paths_from_track(xy, np.arange(len(xy)) / 30.0)
    assert len(paths) == 1 and math.isclose(paths[0].length_m, 6.0, abs_tol=1e-6)
    with pytest.raises(PathError, match="min_length_m"):
        paths_from_track(*_walk((0.0, 0.0), (1.5, 0.0)))
    with pytest.raises(PathError, match="min_length_m=3.0"):
        fit_path(*_walk((0.0, 0.0), (2.5, 0.0)), PathParams(min_length_m=3.0))


def test_paths_from_tracks_skips_spurious_tracks_and_refuses_when_none_is_left():
    good = _walk((0.0, 0.0), (5.0, 0.0))
    blip = _walk((2.0, 2.0), (2.1, 2.0), n=5)
    single = (np.array([[1.0, 1.0]]), np.array([0.0]))
    paths = paths_from_tracks([good, blip, single])
    assert len(paths) == 1
    with pytest.raises(PathError, match="none of 2 tracks"):
        paths_from_tracks([blip, single])


@pytest.mark.parametrize("xy, stamps, field", [
    (np.array([[0.0, 0.0], [1.0, np.nan], [3.0, 0.0]]), np.array([0.0, 1.0, 2.0]), "xy_ground_m"),
    (np.array([[0.0, 0.0], [3.0, 0.0]]), np.array([0.0, 1.0]), "min_points"),
    (np.zeros((4, 3)), np.arange(4.0), "xy_ground_m"),
    (np.array([[0.0, 0.0], [2.0, 0.0], [4.0, 0.0]]), np.array([0.0, 2.0, 1.0]), "stamps_s"),
    (np.array([[0.0, 0.0], [2.0, 0.0], [4.0, 0.0]]), np.array([0.0, 1.0]), "stamps_s"),
])
def test_bad_tracks_are_refused_naming_the_field(xy, stamps, field):
    with pytest.raises(PathError, match=field):
        fit_path(xy, stamps)
    with pytest.raises(PathError, match=field):
        paths_from_track(xy, stamps)


def test_bad_parameters_and_segments_are_refused():
    with pytest.raises(PathError, match="min_length_m"):
        PathParams(min_length_m=0.0)
    with pytest.raises(PathError, match="min_points"):
        PathParams(min_points=1)
    with pytest.raises(PathError, match="PathSegment.x_m"):
        PathSegment(0.0, float("nan"), 0.0, 2.0)
    with pytest.raises(PathError, match="PathSegment.length_m"):
        PathSegment(0.0, 0.0, 0.0, 0.0)
    with pytest.raises(PlacementError, match="paths"):
        paths_array([])
    assert issubclass(PathError, ValueError)

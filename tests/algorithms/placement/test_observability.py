"""Observability G_ij and the values V_i (rigbench.algorithms.placement.observability) against values derived by
hand from eqs. 2-13 of paper 002 for cameras planted at known distances and angles from a path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.algorithms.placement.observability import (
    Form3D,
    camera_value,
    coverage_weights,
    minimum_distance_m,
    observability_2d,
    observability_3d,
    total_objective,
)
from rigbench.algorithms.placement.paths import PlacementError

FOCAL_PX, WIDTH_PX = 400.0, 320.0
PHI = math.radians(30.0)
CENTRE = np.array([2.0, -1.0])
LENGTH_M = 4.0
D0_M = LENGTH_M * FOCAL_PX / WIDTH_PX  # eq. 2: 5 m
PATH = np.array([[PHI, *CENTRE, LENGTH_M]])
NORMAL = np.array([-math.sin(PHI), math.cos(PHI)])
ALONG = np.array([math.cos(PHI), math.sin(PHI)])


def _camera_at(angle_from_normal_rad: float, distance_m: float, side: float = 1.0):
    """A camera on the circle about the path's centre, looking at the centre: (x, y, yaw)."""
    offset = side * (math.cos(angle_from_normal_rad) * NORMAL + math.sin(angle_from_normal_rad) * ALONG)
    position = CENTRE + distance_m * offset
    return position[0], position[1], math.atan2(-offset[1], -offset[0])


def _g2(x, y, yaw, paths=PATH):
    return observability_2d(x, y, yaw, paths, focal_px=FOCAL_PX, width_px=WIDTH_PX)


def test_minimum_distance_is_eq_2():
    assert math.isclose(float(minimum_distance_m(LENGTH_M, FOCAL_PX, WIDTH_PX)), 5.0)


@pytest.mark.parametrize("distance_factor, expected", [(1.0, 1.0), (2.0, 0.25), (1.25, 0.64), (0.999, 0.0)])
def test_distance_term_and_cut_off(distance_factor, expected):
    g = _g2(*_camera_at(0.0, distance_factor * D0_M))
    assert g.shape == (1,) and math.isclose(float(g[0]), expected, abs_tol=1e-12)


def test_foreshortening_end_on_scores_lower_than_broadside():
    broadside = float(_g2(*_camera_at(0.0, D0_M))[0])
    oblique = float(_g2(*_camera_at(math.radians(60.0), D0_M))[0])
    end_on = float(_g2(*_camera_at(math.pi / 2, D0_M))[0])
    assert end_on < oblique < broadside
    assert math.isclose(oblique, math.cos(math.radians(60.0)) * broadside, rel_tol=1e-12)  # eq. 7's cos theta
    assert end_on == pytest.approx(0.0, abs=1e-12)


def test_either_side_of_a_path_is_seen_alike():
    assert math.isclose(float(_g2(*_camera_at(0.3, 1.5 * D0_M, side=1.0))[0]),
                        float(_g2(*_camera_at(0.3, 1.5 * D0_M, side=-1.0))[0]), rel_tol=1e-12)


def test_view_direction_term_and_a_path_behind_the_camera():
    x, y, yaw = _camera_at(0.0, D0_M)
    turned = float(_g2(x, y, yaw + math.radians(40.0))[0])
    assert math.isclose(turned, math.cos(math.radians(40.0)), rel_tol=1e-12)  # eq. 8's cos phi
    assert float(_g2(x, y, yaw + math.pi)[0]) == 0.0


def test_vectorised_over_positions_headings_and_paths_matches_one_by_one():
    rng = np.random.default_rng(3)
    paths = np.column_stack([rng.uniform(-3, 3, 4), rng.uniform(-5, 5, (4, 2)), rng.uniform(2, 5, 4)])
    xy = rng.uniform(-10, 10, (6, 2))
    yaws = np.linspace(-math.pi, math.pi, 8, endpoint=False)
    g = _g2(xy[:, :1], xy[:, 1:], yaws[None, :], paths)
    assert g.shape == (6, 8, 4)
    for p in range(6):
        for k in range(8):
            assert np.allclose(g[p, k], _g2(xy[p, 0], xy[p, 1], yaws[k], paths), rtol=0, atol=1e-15)
    assert ((g >= 0) & (g <= 1)).all() and (g > 0).any()


@pytest.mark.parametrize("form", list(Form3D))
def test_3d_forms_reduce_to_2d_at_path_height_and_level(form):
    rng = np.random.default_rng(4)
    xy = rng.uniform(-8, 8, (20, 2))
    yaw = rng.uniform(-math.pi, math.pi, 20)
    g3 = observability_3d(xy[:, 0], xy[:, 1], 1.0, yaw, 0.0, FOCAL_PX, PATH, width_px=WIDTH_PX, path_height_m=1.0,
                          form=form)
    assert np.allclose(g3, _g2(xy[:, 0], xy[:, 1], yaw), atol=1e-12)


def test_projection_form_elevation_and_tilt_terms():
    # A camera on the path's normal plane, 3 m above the path's height, at a horizontal distance of 6 m:
    # d = sqrt(45), cos beta = 6 / d (eq. 10); looking level, alpha = beta (eq. 9).
    x, y, yaw = _camera_at(0.0, 6.0)
    d = math.hypot(6.0, 3.0)
    cos_beta = 6.0 / d
    beta = math.acos(cos_beta)
    expected_level = (D0_M / d) ** 2 * cos_beta * math.cos(beta)
    level = observability_3d(x, y, 4.0, yaw, 0.0, FOCAL_PX, PATH, width_px=WIDTH_PX, path_height_m=1.0,
                             form=Form3D.PROJECTION)
    aimed = observability_3d(x, y, 4.0, yaw, -beta, FOCAL_PX, PATH, width_px=WIDTH_PX, path_height_m=1.0,
                             form=Form3D.PROJECTION)
    assert math.isclose(float(level[0]), expected_level, rel_tol=1e-12)
    assert math.isclose(float(aimed[0]), (D0_M / d) ** 2 * cos_beta, rel_tol=1e-12)


def test_spatial_form_delta_selects_the_elevation_of_the_best_view():
    delta = math.radians(50.0)
    horizontal, up = D0_M * math.cos(delta), D0_M * math.sin(delta)
    x, y, yaw = _camera_at(0.0, horizontal)
    kwargs = dict(width_px=WIDTH_PX, path_height_m=1.0, form=Form3D.SPATIAL)
    on_normal = observability_3d(x, y, 1.0 + up, yaw, -delta, FOCAL_PX, PATH, delta_rad=delta, **kwargs)
    assert math.isclose(float(on_normal[0]), 1.0, rel_tol=1e-12)  # eqs. 12-13: both angles 0 at d = d0
    level_view = observability_3d(x, y, 1.0 + up, yaw, -delta, FOCAL_PX, PATH, delta_rad=0.0, **kwargs)
    assert math.isclose(float(level_view[0]), math.cos(delta), rel_tol=1e-12)
    overhead = observability_3d(*CENTRE, 1.0 + D0_M, 0.0, -math.pi / 2, FOCAL_PX, PATH, delta_rad=math.pi / 2,
                                **kwargs)
    assert math.isclose(float(overhead[0]), 1.0, rel_tol=1e-12)


def test_focal_length_scales_d0():
    x, y, yaw = _camera_at(0.0, 2.0 * D0_M)
    g = observability_3d(x, y, 1.0, yaw, 0.0, np.array([FOCAL_PX, 2 * FOCAL_PX, 3 * FOCAL_PX]), PATH,
                         width_px=WIDTH_PX, path_height_m=1.0)
    assert np.allclose(g[:, 0], [0.25, 1.0, 0.0])  # d0 = 5, 10, 15 m against d = 10 m


def test_values_and_total_of_eqs_4_to_6():
    g = np.array([[0.5, 0.2, 0.0], [0.4, 0.9, 0.1], [1.0, 0.5, 0.5]])
    assert np.allclose(coverage_weights(g[:0], 3), 1.0)
    assert np.allclose(coverage_weights(g[:2], 3), [0.3, 0.08, 0.9])
    values = [float(camera_value(g[i], coverage_weights(g[:i], 3))) for i in range(3)]
    assert np.allclose(values, [0.7, 0.2 + 0.72 + 0.1, 0.3 + 0.04 + 0.45])
    assert math.isclose(total_objective(g), sum(values))
    assert math.isclose(total_objective(g), float((1 - np.prod(1 - g, axis=0)).sum()))
    assert math.isclose(total_objective(g[::-1]), total_objective(g))  # V does not depend on the order


@pytest.mark.parametrize("call, field", [
    (lambda: _g2(float("nan"), 0.0, 0.0), "x_m"),
    (lambda: _g2(0.0, 0.0, 0.0, np.array([[0.0, 0.0, np.nan, 2.0]])), "paths_s"),
    (lambda: _g2(0.0, 0.0, 0.0, np.array([[0.0, 0.0, 0.0, -2.0]])), "paths_s"),
    (lambda: _g2(0.0, 0.0, 0.0, np.zeros((0, 4))), "paths_s"),
    (lambda: observability_2d(0.0, 0.0, 0.0, PATH, focal_px=0.0, width_px=WIDTH_PX), "focal_px"),
    (lambda: observability_3d(0, 0, 1, 0, 0, FOCAL_PX, PATH, width_px=WIDTH_PX, path_height_m=1.0, delta_rad=2.0),
     "delta_rad"),
    (lambda: observability_3d(0, 0, np.nan, 0, 0, FOCAL_PX, PATH, width_px=WIDTH_PX, path_height_m=1.0), "z_m"),
])
def test_bad_input_is_refused_naming_the_field(call, field):
    with pytest.raises(PlacementError, match=field):
        call()

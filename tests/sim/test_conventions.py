"""Camera conventions pinned analytically (the renderer tests check them against rendered pixels)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rigbench.sim.cameras import look_xyaxes
from rigbench.sim.conventions import (T_world_cvcamera, focal_from_fovy, fovy_deg_from_focal, intrinsics_from_fovy,
                             project_point, quat_wxyz_to_yaw, vfov_from_hfov_deg, wrap_angle, yaw_to_quat_wxyz)


def test_guidance_focal_length_gives_the_specified_fields_of_view() -> None:
    fovy = fovy_deg_from_focal(247.0, 240)
    assert fovy == pytest.approx(51.8, abs=0.1)
    assert focal_from_fovy(fovy, 240) == pytest.approx(247.0)
    hfov = math.degrees(2 * math.atan(160 / 247.0))
    assert hfov == pytest.approx(65.8, abs=0.1)
    assert vfov_from_hfov_deg(hfov, 320, 240) == pytest.approx(fovy)


def test_a_point_on_the_optical_axis_projects_to_the_principal_point() -> None:
    intr = intrinsics_from_fovy(51.8, width_px=320, height_px=240)
    # A MuJoCo camera at (1, 2, 0.5) looking along world +x with image up = world +z.
    xmat = np.array(look_xyaxes(0.0, 0.0)).reshape(2, 3)
    R = np.column_stack([xmat[0], xmat[1], np.cross(xmat[0], xmat[1])])
    T = T_world_cvcamera([1, 2, 0.5], R)
    uv, z = project_point(intr, T, [4, 2, 0.5])
    assert z == pytest.approx(3.0)
    assert uv == pytest.approx([160.0, 120.0])
    # Left of the camera (world +y) is image left (smaller u); up (world +z) is image up (smaller v).
    uv_left, _ = project_point(intr, T, [4, 2.5, 0.5])
    uv_up, _ = project_point(intr, T, [4, 2, 1.0])
    assert uv_left[0] == pytest.approx(160 - intr.fx_px * 0.5 / 3)
    assert uv_up[1] == pytest.approx(120 - intr.fy_px * 0.5 / 3)


@pytest.mark.parametrize("yaw", [0.0, 45.0, 90.0, 180.0, -90.0])
def test_look_axes_are_orthonormal_and_look_where_asked(yaw: float) -> None:
    x, y = np.array(look_xyaxes(yaw, -20.0)).reshape(2, 3)
    z = np.cross(x, y)
    assert np.dot(x, y) == pytest.approx(0.0, abs=1e-12)
    look = -z
    assert math.degrees(math.atan2(look[1], look[0])) == pytest.approx(yaw if yaw != 180 else 180.0, abs=1e-9) or \
        abs(abs(math.degrees(math.atan2(look[1], look[0]))) - 180) < 1e-9
    assert math.degrees(math.asin(look[2])) == pytest.approx(-20.0)
    assert x[2] == pytest.approx(0.0, abs=1e-12)  # no roll


def test_straight_down_keeps_image_up_forward() -> None:
    x, y = np.array(look_xyaxes(0.0, -90.0)).reshape(2, 3)
    assert y == pytest.approx([1, 0, 0])
    assert -np.cross(x, y) == pytest.approx([0, 0, -1])


def test_yaw_quaternion_round_trip_and_wrap() -> None:
    for yaw in (-3.0, -1.0, 0.0, 0.5, 3.1):
        assert quat_wxyz_to_yaw(yaw_to_quat_wxyz(yaw)) == pytest.approx(yaw)
    assert wrap_angle(3 * math.pi) == pytest.approx(-math.pi)
    assert wrap_angle(-0.1) == pytest.approx(-0.1)

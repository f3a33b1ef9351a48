"""The eye-chart reader (paper 002 Table 2): a chart seen large is read (nearly) whole, seen small or blurred hardly at all,
seen from its far side (mirrored) still read, and a blank board gives nothing."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from rigbench.algorithms.types import CameraIntrinsics
from rigbench.scenarios.families.surveillance.eye_chart_reader import read_chart
from rigbench.sim.people.eye_chart import BOARD_HALF_THICKNESS_M, CHART_HALF_M, chart_image, layout

LENS = CameraIntrinsics(720, 480, 620.0, 620.0, 360.0, 240.0)
# The board's frame in the OpenCV camera frame: x along the face's width (image right), y through the board
# (away from the camera), z up (image up).
R_BOARD = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _view(distance_m: float, *, mirrored: bool = False, blur_px: float = 0.0,
          texture: np.ndarray | None = None) -> np.ndarray:
    """The camera's image of the chart's face `distance_m` ahead, filling nothing else."""
    tex = chart_image() if texture is None else texture
    if mirrored:
        tex = tex[:, ::-1]
    h, w = tex.shape[:2]
    hu, hv = CHART_HALF_M
    z = distance_m - BOARD_HALF_THICKNESS_M
    corners = np.array([[-hu, -hv, z], [hu, -hv, z], [hu, hv, z], [-hu, hv, z]])
    px = corners[:, :2] / corners[:, 2:3] * LENS.fx_px + (LENS.cx_px, LENS.cy_px)
    H = cv2.getPerspectiveTransform(np.float32([[0, 0], [w, 0], [w, h], [0, h]]), (px - 0.5).astype(np.float32))
    image = cv2.warpPerspective(tex, H, (LENS.width_px, LENS.height_px), flags=cv2.INTER_AREA,
                                borderValue=(90, 90, 90))
    if blur_px > 0:
        image = cv2.GaussianBlur(image, (0, 0), blur_px)
    return image


def _read(image: np.ndarray, distance_m: float) -> int:
    return read_chart(image, LENS, np.eye(4), (0.0, 0.0, distance_m), R_BOARD)


def test_a_chart_seen_large_is_read_nearly_whole() -> None:
    # the smallest letters 9 px tall; the reader's margin over the runner-up costs a D or an O now and then (their
    # templates correlate within 0.03), so 33 - 35 of 35 between 0.6 and 1 m
    assert len(layout()) == 35
    assert all(_read(_view(d), d) >= 33 for d in (0.6, 0.8, 1.0))


def test_fewer_characters_are_read_the_farther_the_chart() -> None:
    counts = [_read(_view(d), d) for d in (1.5, 3.0, 6.0, 12.0)]
    assert counts == sorted(counts, reverse=True) and counts[0] > 25 and counts[-1] <= 6, counts


def test_blur_hides_the_small_rows() -> None:
    assert _read(_view(1.5, blur_px=3.0), 1.5) < _read(_view(1.5), 1.5) - 10


@pytest.mark.parametrize("mirrored", [False, True])
def test_either_face_is_read(mirrored: bool) -> None:
    assert _read(_view(1.5, mirrored=mirrored), 1.5) > 25


def test_a_blank_board_reads_nothing() -> None:
    blank = np.full_like(chart_image(), 255)
    assert _read(_view(1.5, texture=blank), 1.5) == 0

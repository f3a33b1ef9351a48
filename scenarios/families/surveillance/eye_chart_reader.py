"""How many of the eye chart's characters a camera's frame lets a reader recognise (paper 002, Fig. 29, Table 2).

The paper counted by eye. Here a reader that knows the chart's layout (where each character is, and that each is
one of the ten Sloan letters) but not which letter it is: from the frame, each character's cell is cut out by the
homography of its four corners (projected through the camera's true pose and lens: the scorer's view of where the
chart is, not the method's), resampled to a square of CELL_PX pixels, and compared with the ten letters drawn the
same way (zero-mean normalised cross-correlation). A character is recognised when its own letter correlates best,
by a margin over the runner-up, and at least MIN_NCC: a blur of a few pixels correlates with every round letter
about equally and is not a reading. The far face of a board shows the chart mirrored (a box shows its texture on
each face), so the cells are read both ways round and the better count kept, as a person would turn the image.

A frame's count is a property of its pixels (resolution, noise, blur, occlusion by the arms), so it can fail for the
camera's pose: the measure Table 2 makes of the placement.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import CameraIntrinsics
from rigbench.sim.people.eye_chart import (BOARD_HALF_THICKNESS_M, CELL_SCALE, CHART_HALF_M, SLOAN_LETTERS, layout,
                                           letter_template)

CELL_PX = 24  # the letters' templates: 5 strokes of about 4.8 px, well resolved
# Ours, measured on renders of the chart 2 m from a 640 x 480 camera of 60 deg: a letter's cell against its own
# template correlates 0.65 - 0.93, and the runner-up (D against O, H against N) often within 0.03 of it; a letter of
# 3 px or less correlates about equally (within 0.01) with half the alphabet.
MIN_NCC = 0.5
MIN_MARGIN = 0.02


@cache
def _templates() -> npt.NDArray[np.float32]:
    """(10, CELL_PX, CELL_PX) the letters' templates, zero-mean and of unit norm (made once)."""
    t = np.stack([letter_template(letter, CELL_PX) for letter in SLOAN_LETTERS]).astype(np.float32)
    t = t - t.mean(axis=(1, 2), keepdims=True)
    t = t / np.linalg.norm(t.reshape(len(t), -1), axis=1)[:, None, None]
    t.setflags(write=False)
    return t


def _project(K: np.ndarray, T_camera_world: np.ndarray, points_w: np.ndarray) -> np.ndarray | None:
    p = points_w @ T_camera_world[:3, :3].T + T_camera_world[:3, 3]
    if np.any(p[:, 2] <= 0.05):
        return None
    uv = (p[:, :2] / p[:, 2:3]) * (K[0, 0], K[1, 1]) + (K[0, 2], K[1, 2])
    return uv


def read_chart(image_rgb: npt.NDArray[np.uint8], intrinsics: CameraIntrinsics,
               T_world_camera: npt.NDArray[np.float64], board_xpos: Sequence[float],
               board_xmat: npt.ArrayLike) -> int:
    """Characters recognised on one board in one frame. `board_xpos` / `board_xmat` are the board geom's world
    position and (3, 3) orientation: its local x along the face's width, y through the faces, z up the face."""
    R = np.asarray(board_xmat, np.float64).reshape(3, 3)
    centre = np.asarray(board_xpos, np.float64)
    camera = T_world_camera[:3, 3]
    normal = R[:, 1] if np.dot(R[:, 1], camera - centre) > 0 else -R[:, 1]
    face = centre + BOARD_HALF_THICKNESS_M * normal
    T_camera_world = np.linalg.inv(T_world_camera)
    K = intrinsics.K
    grey = cv2.cvtColor(np.ascontiguousarray(image_rgb), cv2.COLOR_RGB2GRAY).astype(np.float32)
    templates = _templates()
    truth = np.array([SLOAN_LETTERS.index(c.letter) for c in layout()])
    half_u, half_v = CHART_HALF_M
    square = np.array([[0, 0], [CELL_PX, 0], [CELL_PX, CELL_PX], [0, CELL_PX]], np.float32)
    best = 0
    for sign in (1.0, -1.0):  # the chart's u along the board's +x or -x
        cells = []
        for c in layout():
            u, v = c.centre_uv_m
            h = 0.5 * CELL_SCALE * c.height_m
            corners = np.array([[u - h, v - h], [u + h, v - h], [u + h, v + h], [u - h, v + h]])
            world = face + np.outer(sign * (corners[:, 0] - half_u), R[:, 0]) + np.outer(half_v - corners[:, 1],
                                                                                          R[:, 2])
            uv = _project(K, T_camera_world, world)
            if uv is None or uv.min() < 0 or uv[:, 0].max() > intrinsics.width_px or \
                    uv[:, 1].max() > intrinsics.height_px:
                cells.append(None)
                continue
            # uv are continuous image coordinates (pixel centres at +0.5); cv2 samples pixel centres at integers.
            H = cv2.getPerspectiveTransform((uv - 0.5).astype(np.float32), square)
            cells.append(cv2.warpPerspective(grey, H, (CELL_PX, CELL_PX), flags=cv2.INTER_LINEAR,
                                             borderMode=cv2.BORDER_REPLICATE))
        count = 0
        for cell, letter in zip(cells, truth):
            if cell is None:
                continue
            z = cell - cell.mean()
            norm = float(np.linalg.norm(z))
            if norm < 1e-6:
                continue
            scores = np.tensordot(templates, z / norm, axes=([1, 2], [0, 1]))
            order = np.argsort(scores)[::-1]
            if order[0] == letter and scores[order[0]] >= MIN_NCC and scores[order[0]] - scores[order[1]] >= MIN_MARGIN:
                count += 1
        best = max(best, count)
    return best

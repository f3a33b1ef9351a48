"""The eye chart a walker carries in paper 002's placement experiment (section 5.4, Fig. 29, Table 2: 35 characters).

A board at the walker's side, one on each side, faces a camera that sees the walker side on (the placement's
view). Its face is a Snellen-like chart: eight rows of 1, 2, 3, 4, 5, 6, 7 and 7 characters (35 in all, Table 2's
total), from 90 mm tall at the top down to 12 mm, drawn from the ten Sloan letters (the optotypes of clinical
charts, chosen to be equally legible). The letters are fixed (one seeded draw), as a printed chart is.

`layout()` gives each character's letter, centre and height in the chart's own frame (metres, u right and v down
from the face's top-left corner); `chart_image` draws the texture; `letter_template` draws one letter in a square
cell the same way, for a reader to compare against. The images are made here, in memory: nothing is committed.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import cv2
import numpy as np
import numpy.typing as npt

SLOAN_LETTERS = "CDHKNORSVZ"
ROW_COUNTS = (1, 2, 3, 4, 5, 6, 7, 7)
# Letter heights per row (ours): 90 mm to 12 mm, each row about 0.75 of the one above (a clinical chart's rows step
# by 0.1 log units, 0.79); at the bottom a 12 mm letter is 3 px tall 4 m from a 720 px camera of 60 deg.
ROW_HEIGHTS_M = (0.090, 0.068, 0.051, 0.038, 0.029, 0.022, 0.016, 0.012)
CHART_HALF_M = (0.20, 0.22)  # half width, half height of the board's face: 0.40 x 0.44 m
BOARD_HALF_THICKNESS_M = 0.004  # an 8 mm board
TEXELS_PER_M = 2048  # 819 x 901 px: the smallest letter's stroke (1/5 of its height, 2.4 mm) spans 5 texels
LAYOUT_SEED = 20_080_52  # the chart's fixed letters (one draw)
FONT = cv2.FONT_HERSHEY_SIMPLEX


@dataclass(frozen=True, slots=True)
class ChartCharacter:
    letter: str
    centre_uv_m: tuple[float, float]  # from the face's top-left corner, u right, v down
    height_m: float


@cache
def layout() -> tuple[ChartCharacter, ...]:
    """The 35 characters of the chart, top row first."""
    rng = np.random.default_rng(LAYOUT_SEED)
    width_m, height_m = 2 * CHART_HALF_M[0], 2 * CHART_HALF_M[1]
    gaps = height_m - sum(ROW_HEIGHTS_M)
    gap = gaps / (len(ROW_COUNTS) + 1)
    out, v = [], gap
    for count, h in zip(ROW_COUNTS, ROW_HEIGHTS_M):
        pitch = width_m / count
        letters = rng.choice(list(SLOAN_LETTERS), size=count, replace=count > len(SLOAN_LETTERS))
        for k, letter in enumerate(letters):
            out.append(ChartCharacter(str(letter), ((k + 0.5) * pitch, v + h / 2), h))
        v += h + gap
    return tuple(out)


def _draw_letter(image: np.ndarray, letter: str, centre_px: tuple[float, float], height_px: float) -> None:
    """Black letter `letter`, `height_px` tall, centred at `centre_px` (strokes a fifth of the height, as optotypes)."""
    scale = 1.0
    (w, h), _ = cv2.getTextSize(letter, FONT, scale, 1)
    scale = height_px / h
    thickness = max(1, int(round(height_px / 5)))
    (w, h), _ = cv2.getTextSize(letter, FONT, scale, thickness)
    origin = (int(round(centre_px[0] - w / 2)), int(round(centre_px[1] + h / 2)))
    cv2.putText(image, letter, origin, FONT, scale, (0, 0, 0), thickness, cv2.LINE_AA)


@cache
def chart_image() -> npt.NDArray[np.uint8]:
    """(H, W, 3) RGB texture of the chart's face: black letters on white, a thin black frame."""
    w = int(round(2 * CHART_HALF_M[0] * TEXELS_PER_M))
    h = int(round(2 * CHART_HALF_M[1] * TEXELS_PER_M))
    image = np.full((h, w, 3), 255, np.uint8)
    for c in layout():
        _draw_letter(image, c.letter, (c.centre_uv_m[0] * TEXELS_PER_M, c.centre_uv_m[1] * TEXELS_PER_M),
                     c.height_m * TEXELS_PER_M)
    cv2.rectangle(image, (0, 0), (w - 1, h - 1), (0, 0, 0), 6)
    image.setflags(write=False)
    return image


@cache
def letter_template(letter: str, cell_px: int) -> npt.NDArray[np.float32]:
    """(cell_px, cell_px) grey template of one letter, filling the cell as chart characters fill theirs (the cell
    is CELL_SCALE times the letter's height)."""
    image = np.full((cell_px * 4, cell_px * 4, 3), 255, np.uint8)
    _draw_letter(image, letter, (cell_px * 2, cell_px * 2), cell_px * 4 / CELL_SCALE)
    grey = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY).astype(np.float32)
    out = cv2.resize(grey, (cell_px, cell_px), interpolation=cv2.INTER_AREA)
    out.setflags(write=False)
    return out


# A character's cell is 1.25 times its height: the letter and a margin, which stays inside the gap to the next row
# (the top row's margin, 11 mm, against a 12.7 mm gap).
CELL_SCALE = 1.25

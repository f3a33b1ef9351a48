"""Generate the textures of the rigbench scenes (scenes/textures/*.png), deterministically.

Every algorithm of the papers feeds on visual texture (ORB/SIFT corners, grey histograms, floor colour), and a
plain MuJoCo surface gives a camera almost nothing to see. So each surface a camera can fill its view with gets a
texture with structure at several scales: large shapes that survive mip-mapping at 5 m, and corners and glyphs
that give features at 0.5 m.

How MuJoCo maps these (measured on mujoco 4.0.1, see scenes/README.md):
- `type="cube"` with `texuniform="false"` (the default): every face of a box shows the whole image once, stretched
  to the face; only the local -y face shows it upright. Scenes therefore split long walls into segments and rotate
  boxes so that their display face is local -y.
- `type="2d"` on a plane with `texuniform="true"`: `texrepeat` repeats per metre (floors).
- Greyscale images load as RGB; the material's rgba tints them, so one grey pattern serves several colours
  and costs a third of the bytes.

Only numpy and OpenCV; one fixed seed, one generator per texture (derived from its name), so running the script
twice writes identical bytes. Usage: `python scenes/make_textures.py [--out DIR]`.
"""

from __future__ import annotations

import argparse
import string
import zlib
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np
import numpy.typing as npt

SEED = 20_240_611
TEXTURES_DIR = Path(__file__).resolve().parent / "textures"
PNG_PARAMS = (cv2.IMWRITE_PNG_COMPRESSION, 6)  # 9 is 15x slower for 6 % fewer bytes
TARGET_BRICK_FACE_PX = (256, 128)  # (width, height) in the template of target_brick's top face (0.60 x 0.30 m)

Image = npt.NDArray[np.uint8]  # (H, W) grey or (H, W, 3) BGR, as cv2 writes it
FONTS = (cv2.FONT_HERSHEY_SIMPLEX, cv2.FONT_HERSHEY_DUPLEX, cv2.FONT_HERSHEY_PLAIN, cv2.FONT_HERSHEY_COMPLEX)
GLYPHS = string.ascii_uppercase + string.digits + "#%&+=?"


def rng_for(name: str) -> np.random.Generator:
    """One generator per texture, so adding a texture never changes the others."""
    return np.random.default_rng([SEED, zlib.crc32(name.encode())])


# ---------------------------------------------------------------------------------------------- primitives


def fbm(rng: np.random.Generator, size: int, *, octaves: int = 5, base_cells: int = 4, gain: float = 0.55,
        aspect: tuple[int, int] = (1, 1)) -> npt.NDArray[np.float32]:
    """Fractal value noise in [0, 1], (size, size) float32: bicubic-upsampled random grids summed over octaves.

    aspect=(ay, ax) stretches cells (e.g. (1, 8) for wood grain running along x).
    """
    out = np.zeros((size, size), np.float32)
    amp, total = 1.0, 0.0
    for o in range(octaves):
        cells = base_cells * 2**o
        grid = rng.random((max(2, cells // aspect[0]) + 1, max(2, cells // aspect[1]) + 1)).astype(np.float32)
        out += amp * cv2.resize(grid, (size, size), interpolation=cv2.INTER_CUBIC)
        total += amp
        amp *= gain
    out /= total
    return np.clip((out - out.min()) / max(1e-6, float(np.ptp(out))), 0.0, 1.0)


def to_u8(x: npt.NDArray[np.floating]) -> Image:
    return np.clip(np.rint(x), 0, 255).astype(np.uint8)


def rand_colour(rng: np.random.Generator, lo: int = 30, hi: int = 230) -> tuple[int, int, int]:
    return tuple(int(v) for v in rng.integers(lo, hi, 3))


def glyph_text(img: Image, rng: np.random.Generator, org: tuple[int, int], *, n_chars: int, scale: float,
               colour, thickness: int = 1) -> None:
    """Random text-like glyphs (letters, digits): dense corners, like print on labels and posters."""
    text = "".join(rng.choice(list(GLYPHS), n_chars))
    font = FONTS[int(rng.integers(len(FONTS)))]
    cv2.putText(img, text, org, font, scale, colour, thickness, cv2.LINE_AA)


def glyph_block(img: Image, rng: np.random.Generator, x0: int, y0: int, x1: int, y1: int, colour,
                line_px: int = 10) -> None:
    """Lines of small glyphs filling a box: a page of print."""
    y = y0 + line_px
    while y < y1:
        n = max(1, (x1 - x0) // max(4, int(line_px * 0.55)))
        glyph_text(img, rng, (x0, y), n_chars=int(rng.integers(max(1, n // 2), n + 1)), scale=line_px / 30.0,
                   colour=colour)
        y += int(line_px * 1.5)


def random_shapes(img: Image, rng: np.random.Generator, n: int, *, min_px: int, max_px: int,
                  palette: list[tuple[int, int, int]] | None = None) -> None:
    """Filled and outlined circles, rectangles, triangles and bars in random colours."""
    h, w = img.shape[:2]
    for _ in range(n):
        c = palette[int(rng.integers(len(palette)))] if palette else rand_colour(rng, 0, 255)
        kind = int(rng.integers(5))
        cx, cy = int(rng.integers(0, w)), int(rng.integers(0, h))
        s = int(rng.integers(min_px, max_px + 1))
        thick = -1 if rng.random() < 0.6 else int(rng.integers(2, 6))
        if kind == 0:
            cv2.circle(img, (cx, cy), s // 2, c, thick, cv2.LINE_AA)
        elif kind == 1:
            cv2.rectangle(img, (cx - s // 2, cy - s // 3), (cx + s // 2, cy + s // 3), c, thick)
        elif kind == 2:
            pts = np.array([[cx, cy - s // 2], [cx - s // 2, cy + s // 2], [cx + s // 2, cy + s // 2]], np.int32)
            if thick < 0:
                cv2.fillPoly(img, [pts], c, cv2.LINE_AA)
            else:
                cv2.polylines(img, [pts], True, c, thick, cv2.LINE_AA)
        elif kind == 3:
            ang = float(rng.uniform(0, np.pi))
            dx, dy = int(np.cos(ang) * s), int(np.sin(ang) * s)
            cv2.line(img, (cx - dx, cy - dy), (cx + dx, cy + dy), c, int(rng.integers(2, 8)), cv2.LINE_AA)
        else:
            cv2.ellipse(img, (cx, cy), (s // 2, s // 4), float(rng.uniform(0, 180)), 0, 360, c, thick, cv2.LINE_AA)


def speckle(img: Image, rng: np.random.Generator, n: int, *, radius_px: tuple[int, int], dark: int, light: int) -> None:
    """Small dark and light flecks (terrazzo, scuffs): corners at close range on otherwise even surfaces."""
    h, w = img.shape[:2]
    for _ in range(n):
        v = dark if rng.random() < 0.6 else light
        c = (v, v, v) if img.ndim == 3 else v
        cv2.circle(img, (int(rng.integers(w)), int(rng.integers(h))), int(rng.integers(*radius_px)), c, -1)


def aruco(marker_id: int, side_px: int) -> Image:
    """A 4x4 ArUco marker with a white quiet zone: the high-contrast fiducial marks of paper 001's bricks."""
    dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50)
    border = side_px // 8
    inner = cv2.aruco.generateImageMarker(dictionary, marker_id, side_px - 2 * border)
    return cv2.copyMakeBorder(inner, border, border, border, border, cv2.BORDER_CONSTANT, value=255)


def paste(dst: Image, src: Image, x: int, y: int) -> None:
    if dst.ndim == 3 and src.ndim == 2:
        src = cv2.cvtColor(src, cv2.COLOR_GRAY2BGR)
    h, w = src.shape[:2]
    dst[y:y + h, x:x + w] = src


# ---------------------------------------------------------------------------------------------- floors


def floor_tiles(rng: np.random.Generator) -> Image:
    """512 px = 4 x 4 tiles (texrepeat 0.5 per metre: 0.5 m tiles): even beige with grout, flecks and scuffs.

    The colour stays one homogeneous region overall (paper 004's floor-colour model needs that); the detail is
    in small dark marks.
    """
    n, tile = 512, 128
    base = np.array([170, 188, 200], np.float32)  # BGR beige-grey
    img = np.zeros((n, n, 3), np.float32)
    for i in range(4):
        for j in range(4):
            img[i * tile:(i + 1) * tile, j * tile:(j + 1) * tile] = base * rng.uniform(0.92, 1.06)
    img *= (0.85 + 0.3 * fbm(rng, n, octaves=6, base_cells=8))[..., None]
    out = to_u8(img)
    speckle(out, rng, 1600, radius_px=(1, 3), dark=70, light=235)
    for _ in range(40):  # scuffs: short dark strokes
        x, y = int(rng.integers(n)), int(rng.integers(n))
        a = rng.uniform(0, np.pi)
        L = int(rng.integers(8, 40))
        cv2.line(out, (x, y), (int(x + L * np.cos(a)), int(y + L * np.sin(a))), (60, 70, 80), int(rng.integers(1, 4)),
                 cv2.LINE_AA)
    for k in range(5):
        cv2.line(out, (0, k * tile), (n, k * tile), (70, 75, 80), 3)
        cv2.line(out, (k * tile, 0), (k * tile, n), (70, 75, 80), 3)
    return out


def carpet(rng: np.random.Generator) -> Image:
    """512 px = 2 x 2 carpet tiles with a loop pattern and woven noise, grey (tinted by the material)."""
    n = 512
    img = 110 + 70 * fbm(rng, n, octaves=6, base_cells=16, gain=0.7)
    img += rng.normal(0, 10, (n, n))
    out = to_u8(img)
    for i in range(2):
        for j in range(2):
            x0, y0 = j * 256, i * 256
            horiz = (i + j) % 2 == 0
            for k in range(0, 256, 16):  # ribs, alternating direction per tile
                if horiz:
                    cv2.line(out, (x0, y0 + k), (x0 + 255, y0 + k), 70, 2)
                else:
                    cv2.line(out, (x0 + k, y0), (x0 + k, y0 + 255), 70, 2)
            cv2.rectangle(out, (x0, y0), (x0 + 255, y0 + 255), 40, 3)
    speckle(out, rng, 200, radius_px=(1, 3), dark=60, light=190)
    return out


def linoleum(rng: np.random.Generator) -> Image:
    """512 px = 2 x 2 squares of two colours with flecks and a border stripe (corridor floor)."""
    n = 512
    a, b = np.array([120, 150, 150], np.float32), np.array([170, 200, 205], np.float32)
    img = np.zeros((n, n, 3), np.float32)
    for i in range(2):
        for j in range(2):
            img[i * 256:(i + 1) * 256, j * 256:(j + 1) * 256] = a if (i + j) % 2 else b
    img *= (0.85 + 0.3 * fbm(rng, n, octaves=6, base_cells=8))[..., None]
    out = to_u8(img)
    speckle(out, rng, 1800, radius_px=(1, 3), dark=50, light=245)
    for k in range(3):
        cv2.line(out, (0, k * 256), (n, k * 256), (60, 60, 60), 3)
        cv2.line(out, (k * 256, 0), (k * 256, n), (60, 60, 60), 3)
    return out


# ---------------------------------------------------------------------------------------------- walls


def wall_panels(rng: np.random.Generator, motif: str) -> Image:
    """512 px over one wall segment (about 2.5 m wide, 2.7 m tall), grey (tinted per scene).

    Lower third: wainscot panels with bevels and a chair rail (what 0.45 m high cameras see most). Upper part:
    wallpaper with a repeated motif ("diamond", "stripe" or "dots") over plaster noise, plus a few scattered
    pins and marks so repeats are not exact.
    """
    n = 512
    img = to_u8(150 + 70 * fbm(rng, n, octaves=6, base_cells=6))
    rail = int(n * (1 - 0.9 / 2.7))  # 0.9 m above the floor (row 0 is the top)
    if motif == "diamond":
        for y in range(0, rail, 40):
            for x in range(0, n, 40):
                off = 20 if (y // 40) % 2 else 0
                pts = np.array([[x + off, y], [x + off + 12, y + 16], [x + off, y + 32], [x + off - 12, y + 16]],
                               np.int32)
                cv2.fillPoly(img, [pts], int(rng.integers(60, 100)), cv2.LINE_AA)
    elif motif == "stripe":
        for x in range(0, n, 32):
            w = int(rng.integers(6, 14))
            cv2.rectangle(img, (x, 0), (x + w, rail), int(rng.integers(70, 110)), -1)
            for y in range(int(rng.integers(0, 30)), rail, 46):
                cv2.circle(img, (x + 22, y), 5, 230, -1, cv2.LINE_AA)
    else:  # dots
        for y in range(12, rail, 28):
            for x in range(12 + (14 if (y // 28) % 2 else 0), n, 28):
                cv2.circle(img, (x, y), int(rng.integers(4, 8)), int(rng.integers(50, 110)), -1, cv2.LINE_AA)
    # wainscot: darker boards with raised panels
    img[rail:] = to_u8(img[rail:].astype(np.float32) * 0.7)
    cv2.rectangle(img, (0, rail - 6), (n, rail + 4), 235, -1)
    cv2.line(img, (0, rail + 4), (n, rail + 4), 40, 2)
    # panel faces get a wood-like grain so a wall seen from 1 m (all wainscot) still has corners
    grain = fbm(rng, n, octaves=6, base_cells=8, aspect=(1, 6))
    lower = img[rail:].astype(np.float32) * (0.55 + 0.5 * grain[rail:])
    img[rail:] = to_u8(lower)
    pw = n // 4
    for k in range(4):
        x0, y0, x1, y1 = k * pw + 10, rail + 18, (k + 1) * pw - 10, n - 30
        cv2.rectangle(img, (x0, y0), (x1, y1), 215, 3)
        cv2.rectangle(img, (x0 + 8, y0 + 8), (x1 - 8, y1 - 8), 45, 2)
        for _ in range(3):  # knots and scuffs
            cv2.circle(img, (int(rng.integers(x0 + 14, x1 - 14)), int(rng.integers(y0 + 14, y1 - 14))),
                       int(rng.integers(2, 6)), int(rng.choice([20, 235])), -1)
        if k % 2 == 0:  # a power outlet or a label plate on every other panel
            ox, oy = int(rng.integers(x0 + 16, x1 - 46)), int(rng.integers(y0 + 16, y1 - 40))
            cv2.rectangle(img, (ox, oy), (ox + 30, oy + 22), 245, -1)
            cv2.rectangle(img, (ox, oy), (ox + 30, oy + 22), 30, 1)
            cv2.circle(img, (ox + 10, oy + 11), 3, 20, -1)
            cv2.circle(img, (ox + 20, oy + 11), 3, 20, -1)
        else:
            lx, ly = int(rng.integers(x0 + 14, x1 - 60)), int(rng.integers(y0 + 16, y1 - 30))
            cv2.rectangle(img, (lx, ly), (lx + 48, ly + 16), 240, -1)
            glyph_text(img, rng, (lx + 3, ly + 12), n_chars=5, scale=0.32, colour=20)
    cv2.rectangle(img, (0, n - 16), (n, n), 35, -1)  # skirting board
    speckle(img[rail:n - 16], rng, 80, radius_px=(1, 3), dark=25, light=245)
    speckle(img[:rail], rng, 120, radius_px=(1, 4), dark=30, light=250)
    return img


def brick(rng: np.random.Generator) -> Image:
    """512 px over one wall segment: running-bond bricks with per-brick colour, chips and mortar."""
    n = 512
    bw, bh = 44, 14
    mortar = np.array([175, 185, 190], np.float32)
    img = np.zeros((n, n, 3), np.float32)
    img[:] = mortar
    for r, y in enumerate(range(0, n, bh + 3)):
        off = (bw // 2) * (r % 2)
        for x in range(-off, n, bw + 3):
            c = np.array([60, 75, 150], np.float32) * rng.uniform(0.7, 1.25) + rng.normal(0, 8, 3)
            img[y:y + bh, max(0, x):max(0, x + bw)] = c
    img *= (0.8 + 0.4 * fbm(rng, n, octaves=6, base_cells=8))[..., None]
    out = to_u8(img)
    speckle(out, rng, 700, radius_px=(1, 3), dark=35, light=200)
    return out


def concrete(rng: np.random.Generator) -> Image:
    """256 px grey concrete with pores, cracks, a paper notice and a sticker (pillars, pots, end walls)."""
    n = 256
    img = to_u8(120 + 100 * fbm(rng, n, octaves=6, base_cells=4, gain=0.65))
    speckle(img, rng, 500, radius_px=(1, 3), dark=40, light=220)
    for _ in range(4):
        pts = [(int(rng.integers(n)), int(rng.integers(n)))]
        for _ in range(6):
            x, y = pts[-1]
            pts.append((int(x + rng.integers(-25, 26)), int(y + rng.integers(5, 30))))
        cv2.polylines(img, [np.array(pts, np.int32)], False, 35, 1, cv2.LINE_AA)
    x0, y0 = int(rng.integers(20, 120)), int(rng.integers(20, 120))
    cv2.rectangle(img, (x0, y0), (x0 + 70, y0 + 90), 240, -1)
    glyph_block(img, rng, x0 + 5, y0 + 4, x0 + 66, y0 + 86, 30, line_px=9)
    cv2.circle(img, (int(rng.integers(30, 220)), int(rng.integers(150, 230))), 14, 20, -1)
    return img


def paint(rng: np.random.Generator) -> Image:
    """512 px plainly painted wall: faint roller marks, a skirting board and a thin rail. Deliberately poor in
    corners (the lab's weakest view); grey, tinted by the material."""
    n = 512
    img = to_u8(205 + 18 * fbm(rng, n, octaves=4, base_cells=3))
    cv2.rectangle(img, (0, n - 16), (n, n), 120, -1)
    cv2.line(img, (0, int(n * (1 - 0.9 / 2.7))), (n, int(n * (1 - 0.9 / 2.7))), 170, 3)
    return img


def ceiling(rng: np.random.Generator) -> Image:
    """256 px acoustic ceiling tiles with holes (only seen from far away or by debug views)."""
    n = 256
    img = to_u8(200 + 40 * fbm(rng, n, octaves=5, base_cells=8))
    speckle(img, rng, 900, radius_px=(1, 3), dark=110, light=250)
    for k in range(0, n + 1, 64):
        cv2.line(img, (0, k), (n, k), 90, 3)
        cv2.line(img, (k, 0), (k, n), 90, 3)
    return img


# ---------------------------------------------------------------------------------------------- furniture


def wood(rng: np.random.Generator) -> Image:
    """256 px wood: grain along x, knots, planks with joints and a few dents (desks, shelves, doors)."""
    n = 256
    warp = fbm(rng, n, octaves=4, base_cells=3)
    yy = np.arange(n, dtype=np.float32)[:, None] + 18 * warp
    rings = 0.5 + 0.5 * np.sin(yy * 0.55 + 6 * fbm(rng, n, octaves=3, base_cells=2))
    grain = fbm(rng, n, octaves=6, base_cells=8, aspect=(1, 8))
    v = 0.6 + 0.25 * rings + 0.25 * grain
    base = np.array([70, 120, 175], np.float32)  # BGR light oak
    img = to_u8(base * v[..., None])
    for _ in range(5):
        cx, cy = int(rng.integers(n)), int(rng.integers(n))
        cv2.ellipse(img, (cx, cy), (int(rng.integers(6, 14)), int(rng.integers(3, 6))), 0, 0, 360, (30, 55, 90), -1,
                    cv2.LINE_AA)
        cv2.ellipse(img, (cx, cy), (int(rng.integers(14, 22)), int(rng.integers(6, 10))), 0, 0, 360, (45, 80, 120), 1,
                    cv2.LINE_AA)
    for k in range(0, n, 64):  # plank joints
        cv2.line(img, (0, k), (n, k), (25, 45, 70), 2)
        xj = int(rng.integers(20, n - 20))
        cv2.line(img, (xj, k), (xj, k + 64), (25, 45, 70), 2)
    speckle(img, rng, 150, radius_px=(1, 3), dark=35, light=200)
    return img


def books(rng: np.random.Generator) -> Image:
    """512 px front of a bookcase: 4 shelves of spines (colours, heights, leaning books, labels, glyph titles)."""
    n = 512
    img = np.zeros((n, n, 3), np.uint8)
    img[:] = (40, 60, 85)  # the case's dark back
    shelf_h = n // 4
    for s in range(4):
        y_base = (s + 1) * shelf_h - 12
        x = 6
        while x < n - 8:
            w = int(rng.integers(9, 26))
            h = int(rng.integers(int(shelf_h * 0.55), shelf_h - 18))
            if rng.random() < 0.07:  # a gap, then a leaning book
                x += int(rng.integers(8, 30))
                continue
            col = rand_colour(rng, 20, 235)
            cv2.rectangle(img, (x, y_base - h), (x + w - 2, y_base), col, -1)
            dark = tuple(int(c * 0.45) for c in col)
            light = tuple(int(min(255, c * 1.5 + 40)) for c in col)
            for _ in range(int(rng.integers(1, 3))):  # bands
                yb = int(rng.integers(y_base - h + 4, y_base - 6))
                cv2.rectangle(img, (x, yb), (x + w - 2, yb + int(rng.integers(2, 6))), light, -1)
            if w >= 14 and rng.random() < 0.7:  # a white label with a glyph
                yl = int(rng.integers(y_base - h + 6, y_base - 24))
                cv2.rectangle(img, (x + 2, yl), (x + w - 4, yl + 14), (235, 235, 235), -1)
                glyph_text(img, rng, (x + 3, yl + 11), n_chars=1, scale=0.35, colour=dark)
            cv2.line(img, (x + w - 2, y_base - h), (x + w - 2, y_base), dark, 1)
            x += w
        cv2.rectangle(img, (0, y_base), (n, y_base + 12), (60, 100, 150), -1)  # shelf board
        cv2.line(img, (0, y_base), (n, y_base), (220, 230, 240), 1)
    cv2.rectangle(img, (0, 0), (n - 1, n - 1), (60, 100, 150), 8)
    return img


def cabinet(rng: np.random.Generator) -> Image:
    """256 px filing cabinet front, grey steel: 3 drawers with label cards, handles, locks and scratches."""
    n = 256
    img = to_u8(150 + 50 * fbm(rng, n, octaves=5, base_cells=8, aspect=(8, 1)))
    img = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
    img = to_u8(img * np.array([1.05, 1.0, 0.95], np.float32))
    dh = n // 3
    for k in range(3):
        y0 = k * dh + 6
        cv2.rectangle(img, (8, y0), (n - 8, y0 + dh - 10), (60, 60, 60), 2)
        cv2.rectangle(img, (90, y0 + 18), (166, y0 + 30), (40, 40, 40), -1)  # handle
        cv2.rectangle(img, (100, y0 + 40), (156, y0 + 66), (240, 240, 235), -1)  # label card
        glyph_text(img, rng, (103, y0 + 52), n_chars=5, scale=0.3, colour=(20, 20, 120))
        glyph_text(img, rng, (103, y0 + 63), n_chars=6, scale=0.3, colour=(30, 30, 30))
        cv2.circle(img, (220, y0 + 24), 5, (30, 30, 30), -1)
    speckle(img, rng, 150, radius_px=(1, 2), dark=70, light=230)
    for _ in range(8):
        x, y = int(rng.integers(n)), int(rng.integers(n))
        cv2.line(img, (x, y), (x + int(rng.integers(-30, 30)), y + int(rng.integers(-6, 6))), (200, 200, 200), 1)
    return img


def fabric(rng: np.random.Generator) -> Image:
    """256 px woven upholstery, grey (tinted per chair), with a seam grid and pilling."""
    n = 256
    img = 140 + 60 * fbm(rng, n, octaves=6, base_cells=16, gain=0.75)
    yy, xx = np.mgrid[0:n, 0:n]
    img += 25 * np.sign(np.sin(xx * 0.8) * np.sin(yy * 0.8))
    out = to_u8(img)
    for k in range(0, n, 64):
        cv2.line(out, (0, k), (n, k), 45, 2)
        cv2.line(out, (k, 0), (k, n), 45, 2)
    speckle(out, rng, 250, radius_px=(1, 3), dark=40, light=240)
    return out


def monitor(rng: np.random.Generator) -> Image:
    """256 px screen: bezel, windows with title bars, text and a chart (all desks share it: aliasing)."""
    n = 256
    img = np.zeros((n, n, 3), np.uint8)
    img[:] = (25, 25, 25)
    cv2.rectangle(img, (14, 14), (n - 14, n - 30), (120, 70, 30), -1)  # desktop background
    for _ in range(4):
        x0, y0 = int(rng.integers(16, 130)), int(rng.integers(16, 120))
        x1, y1 = x0 + int(rng.integers(60, 110)), y0 + int(rng.integers(50, 100))
        x1, y1 = min(x1, n - 16), min(y1, n - 32)
        cv2.rectangle(img, (x0, y0), (x1, y1), (235, 235, 235), -1)
        cv2.rectangle(img, (x0, y0), (x1, y0 + 10), rand_colour(rng, 40, 200), -1)
        glyph_block(img, rng, x0 + 3, y0 + 12, x1 - 3, y1 - 3, (40, 40, 40), line_px=9)
    pts = np.array([[20 + 10 * k, 200 - int(rng.integers(0, 40))] for k in range(20)], np.int32)
    cv2.polylines(img, [pts], False, (0, 220, 255), 2, cv2.LINE_AA)
    cv2.circle(img, (n // 2, n - 16), 4, (0, 200, 0), -1)
    return img


def plant(rng: np.random.Generator) -> Image:
    """256 px foliage: overlapping leaf ellipses in greens with dark veins."""
    n = 256
    img = np.zeros((n, n, 3), np.uint8)
    img[:] = (20, 60, 25)
    for _ in range(260):
        cx, cy = int(rng.integers(n)), int(rng.integers(n))
        a, b = int(rng.integers(10, 26)), int(rng.integers(4, 9))
        ang = float(rng.uniform(0, 180))
        g = int(rng.integers(90, 210))
        cv2.ellipse(img, (cx, cy), (a, b), ang, 0, 360, (int(g * 0.3), g, int(g * 0.45)), -1, cv2.LINE_AA)
        dx, dy = int(a * np.cos(np.radians(ang))), int(a * np.sin(np.radians(ang)))
        cv2.line(img, (cx - dx, cy - dy), (cx + dx, cy + dy), (10, 50, 15), 1, cv2.LINE_AA)
    return img


def metal(rng: np.random.Generator) -> Image:
    """256 px brushed metal with panel seams, rivets and warning stickers (arms, racks, machine bodies)."""
    n = 256
    img = to_u8(130 + 80 * fbm(rng, n, octaves=6, base_cells=8, aspect=(16, 1)))
    for k in range(0, n, 85):
        cv2.line(img, (0, k), (n, k), 40, 2)
        for x in range(10, n, 40):
            cv2.circle(img, (x, k + 8), 3, 235, -1)
            cv2.circle(img, (x, k + 8), 3, 30, 1)
    for _ in range(3):
        x, y = int(rng.integers(10, 200)), int(rng.integers(10, 200))
        cv2.rectangle(img, (x, y), (x + 40, y + 20), 20, -1)
        cv2.rectangle(img, (x + 3, y + 3), (x + 37, y + 17), 235, -1)
        glyph_text(img, rng, (x + 5, y + 14), n_chars=4, scale=0.3, colour=20)
    return img


def rack(rng: np.random.Generator) -> Image:
    """256 px equipment rack front: units with vents, LEDs, knobs, displays and labels (lab)."""
    n = 256
    img = np.zeros((n, n, 3), np.uint8)
    img[:] = (35, 35, 38)
    y = 6
    while y < n - 20:
        h = int(rng.integers(18, 44))
        col = rand_colour(rng, 90, 200)
        cv2.rectangle(img, (6, y), (n - 6, y + h - 3), col, -1)
        cv2.rectangle(img, (6, y), (n - 6, y + h - 3), (20, 20, 20), 1)
        kind = int(rng.integers(3))
        if kind == 0:  # vents
            for x in range(14, n - 60, 6):
                cv2.line(img, (x, y + 4), (x, y + h - 7), (30, 30, 30), 2)
        elif kind == 1:  # display + knobs
            cv2.rectangle(img, (14, y + 4), (90, y + h - 7), (20, 60, 20), -1)
            glyph_text(img, rng, (17, y + h - 10), n_chars=6, scale=0.35, colour=(80, 255, 80))
            for x in range(110, n - 40, 24):
                cv2.circle(img, (x, y + h // 2), min(8, h // 3), (25, 25, 25), -1)
                cv2.line(img, (x, y + h // 2), (x + 5, y + h // 2 - 5), (230, 230, 230), 1)
        else:  # sockets + label
            for x in range(14, n - 80, 16):
                cv2.rectangle(img, (x, y + 5), (x + 10, y + h - 8), (15, 15, 15), -1)
            cv2.rectangle(img, (n - 70, y + 4), (n - 14, y + 16), (235, 235, 235), -1)
            glyph_text(img, rng, (n - 68, y + 14), n_chars=5, scale=0.3, colour=(20, 20, 20))
        for x in range(n - 50, n - 12, 9):
            led = (0, 0, 255) if rng.random() < 0.3 else (0, 255, 0) if rng.random() < 0.5 else (0, 200, 255)
            cv2.circle(img, (x, y + 6), 2, led, -1)
        y += h
    return img


def door(rng: np.random.Generator) -> Image:
    """256 px wooden door leaf: wood with 4 raised panels, a kick plate and a sign."""
    img = wood(rng)
    n = img.shape[0]
    for (x0, y0, x1, y1) in ((30, 20, 118, 120), (138, 20, 226, 120), (30, 140, 118, 220), (138, 140, 226, 220)):
        cv2.rectangle(img, (x0, y0), (x1, y1), (30, 55, 85), 3)
        cv2.rectangle(img, (x0 + 7, y0 + 7), (x1 - 7, y1 - 7), (120, 170, 215), 1)
    cv2.rectangle(img, (10, n - 26), (n - 10, n - 6), (170, 170, 170), -1)
    cv2.rectangle(img, (90, 4), (166, 16), (240, 240, 240), -1)
    glyph_text(img, rng, (94, 14), n_chars=6, scale=0.3, colour=(20, 20, 20))
    return img


# ---------------------------------------------------------------------------------------------- decoration


def poster(rng: np.random.Generator) -> Image:
    """256 px poster: coloured background, large shapes, a headline and columns of glyph text."""
    n = 256
    img = np.zeros((n, n, 3), np.uint8)
    img[:] = rand_colour(rng, 120, 250)
    palette = [rand_colour(rng, 0, 255) for _ in range(5)]
    random_shapes(img, rng, 14, min_px=20, max_px=110, palette=palette)
    cv2.rectangle(img, (10, 10), (n - 10, 50), (250, 250, 250), -1)
    glyph_text(img, rng, (16, 42), n_chars=9, scale=1.0, colour=palette[0], thickness=2)
    x0 = int(rng.integers(10, 120))
    cv2.rectangle(img, (x0, 150), (x0 + 120, 246), (245, 245, 245), -1)
    glyph_block(img, rng, x0 + 4, 152, x0 + 116, 244, (20, 20, 20), line_px=10)
    cv2.rectangle(img, (0, 0), (n - 1, n - 1), (20, 20, 20), 4)
    return img


def painting(rng: np.random.Generator) -> Image:
    """256 px framed painting: sky gradient, hills, blobs of colour, a gilt frame."""
    n = 256
    img = np.zeros((n, n, 3), np.float32)
    sky = rand_colour(rng, 120, 255)
    for y in range(n):
        img[y] = np.array(sky, np.float32) * (0.6 + 0.4 * y / n)
    out = to_u8(img)
    for k in range(4):
        col = rand_colour(rng, 20, 200)
        xs = np.linspace(0, n, 9)
        ys = 120 + 30 * k + rng.integers(-30, 30, 9)
        pts = np.concatenate([np.stack([xs, ys], 1), [[n, n], [0, n]]]).astype(np.int32)
        cv2.fillPoly(out, [pts], col, cv2.LINE_AA)
    random_shapes(out, rng, 20, min_px=6, max_px=30)
    cv2.rectangle(out, (0, 0), (n - 1, n - 1), (40, 150, 190), 14)
    cv2.rectangle(out, (14, 14), (n - 15, n - 15), (20, 60, 90), 2)
    return out


def whiteboard(rng: np.random.Generator) -> Image:
    """256 px whiteboard: marker diagrams, boxes with arrows, handwriting-like glyph lines, an aluminium rim."""
    n = 256
    img = np.full((n, n, 3), 240, np.uint8)
    pens = [(200, 40, 20), (30, 30, 200), (30, 30, 30), (40, 140, 30)]
    for _ in range(6):
        x, y = int(rng.integers(10, 190)), int(rng.integers(10, 200))
        c = pens[int(rng.integers(4))]
        cv2.rectangle(img, (x, y), (x + 50, y + 28), c, 2)
        glyph_text(img, rng, (x + 4, y + 19), n_chars=4, scale=0.45, colour=c)
        cv2.arrowedLine(img, (x + 50, y + 14), (x + 50 + int(rng.integers(10, 50)), y + int(rng.integers(-30, 40))),
                        c, 2, cv2.LINE_AA, tipLength=0.3)
    for k in range(5):
        glyph_text(img, rng, (12, 200 + 10 * k), n_chars=int(rng.integers(10, 22)), scale=0.35,
                   colour=pens[k % 4])
    cv2.rectangle(img, (0, 0), (n - 1, n - 1), (160, 160, 160), 6)
    return img


def window(rng: np.random.Generator) -> Image:
    """256 px window: frame and mullions over a view of buildings (a bright, distinctive wall feature)."""
    n = 256
    img = np.zeros((n, n, 3), np.uint8)
    for y in range(n):
        img[y] = (255 - y // 3, 220 - y // 4, 170 - y // 4)
    for _ in range(12):
        x, w = int(rng.integers(0, n)), int(rng.integers(20, 50))
        h = int(rng.integers(60, 200))
        c = int(rng.integers(60, 160))
        cv2.rectangle(img, (x, n - h), (x + w, n), (c, c, c + 10), -1)
        for yy in range(n - h + 8, n - 6, 14):
            for xx in range(x + 4, x + w - 6, 10):
                v = 230 if rng.random() < 0.4 else 40
                cv2.rectangle(img, (xx, yy), (xx + 5, yy + 7), (v // 2, v, v), -1)
    cv2.rectangle(img, (0, 0), (n - 1, n - 1), (235, 235, 235), 12)
    cv2.line(img, (n // 2, 0), (n // 2, n), (235, 235, 235), 8)
    cv2.line(img, (0, n // 2), (n, n // 2), (235, 235, 235), 8)
    return img


# ---------------------------------------------------------------------------------------------- HRC cell


def worktable(rng: np.random.Generator) -> Image:
    """256 px table top: grey laminate with a 5 cm grid, tape marks, a ruler and parts labels."""
    n = 256
    img = cv2.cvtColor(to_u8(150 + 50 * fbm(rng, n, octaves=5, base_cells=8)), cv2.COLOR_GRAY2BGR)
    for k in range(0, n, 16):
        cv2.line(img, (k, 0), (k, n), (110, 110, 110), 1)
        cv2.line(img, (0, k), (n, k), (110, 110, 110), 1)
    for _ in range(5):  # yellow/black tape rectangles (placement zones)
        x, y = int(rng.integers(10, 180)), int(rng.integers(10, 180))
        w, h = int(rng.integers(30, 70)), int(rng.integers(30, 70))
        cv2.rectangle(img, (x, y), (x + w, y + h), (0, 210, 240), 4)
        for t in range(x, x + w, 10):
            cv2.line(img, (t, y - 2), (t + 5, y + 2), (0, 0, 0), 2)
    for k in range(0, n, 8):
        cv2.line(img, (k, n - 12), (k, n - 12 + (8 if k % 32 == 0 else 4)), (20, 20, 20), 1)
    for _ in range(6):
        x, y = int(rng.integers(5, 200)), int(rng.integers(5, 230))
        cv2.rectangle(img, (x, y), (x + 44, y + 14), (240, 240, 240), -1)
        glyph_text(img, rng, (x + 3, y + 11), n_chars=5, scale=0.32, colour=(20, 20, 20))
    return img


def fiducial_brick(rng: np.random.Generator, colour_bgr: tuple[int, int, int], marker_ids: tuple[int, int]) -> Image:
    """256 px coloured brick face: two ArUco marks on white, corner triangles and stripes (high contrast).

    Drawn at 2:1 (256 x 128) and stretched to 256 x 256, because MuJoCo stretches the image onto each face: it
    looks right on the 0.20 x 0.10 m top face, the one the cell's overhead cameras see.
    """
    w, h = 256, 128
    img = np.zeros((h, w, 3), np.float32)
    img[:] = colour_bgr
    img *= (0.85 + 0.3 * fbm(rng, w, octaves=4, base_cells=4)[:h])[..., None]
    out = to_u8(img)
    for k, mid in enumerate(marker_ids):
        paste(out, aruco(mid, 96), 16 + k * 128, 16)
    for x in (0, w - 1):
        for y in (0, h - 1):
            pts = np.array([[x, y], [x + (18 if x == 0 else -18), y], [x, y + (18 if y == 0 else -18)]], np.int32)
            cv2.fillPoly(out, [pts], (0, 0, 0))
    cv2.rectangle(out, (120, 20), (136, 108), (250, 250, 250), -1)
    cv2.rectangle(out, (124, 24), (132, 104), (0, 0, 0), -1)
    return cv2.resize(out, (256, 256), interpolation=cv2.INTER_NEAREST)


def target_brick(rng: np.random.Generator) -> Image:
    """256 px texture of the template target: unique marks (ids 40-42), a checker strip and a glyph label."""
    w, h = TARGET_BRICK_FACE_PX
    out = np.zeros((h, w, 3), np.uint8)
    out[:] = (40, 120, 230)  # orange
    paste(out, aruco(40, 80), 8, 8)
    paste(out, aruco(41, 80), 168, 8)
    for k in range(8):
        for j in range(2):
            c = 0 if (k + j) % 2 else 255
            cv2.rectangle(out, (92 + k * 9, 12 + j * 9), (100 + k * 9, 20 + j * 9), (c, c, c), -1)
    cv2.rectangle(out, (92, 36), (164, 84), (250, 250, 250), -1)
    glyph_text(out, rng, (96, 56), n_chars=4, scale=0.55, colour=(20, 20, 20), thickness=2)
    glyph_text(out, rng, (96, 78), n_chars=5, scale=0.45, colour=(160, 20, 20), thickness=1)
    cv2.circle(out, (128, 108), 14, (0, 0, 0), -1)
    cv2.circle(out, (128, 108), 7, (255, 255, 255), -1)
    cv2.rectangle(out, (0, 0), (w - 1, h - 1), (0, 0, 0), 3)
    return cv2.resize(out, (256, 256), interpolation=cv2.INTER_NEAREST)


def green_box(rng: np.random.Generator) -> Image:
    """256 px green box (paper 001's object of interest): printed logo, marks and a barcode on green card."""
    n = 256
    img = np.zeros((n, n, 3), np.float32)
    img[:] = (40, 170, 40)
    img *= (0.85 + 0.3 * fbm(rng, n, octaves=4, base_cells=4))[..., None]
    out = to_u8(img)
    paste(out, aruco(30, 72), 16, 16)
    paste(out, aruco(31, 72), 168, 168)
    cv2.circle(out, (180, 60), 36, (250, 250, 250), -1)
    cv2.circle(out, (180, 60), 20, (20, 20, 20), 6)
    for k in range(30):  # barcode
        w = int(rng.integers(1, 4))
        x = 20 + k * 5
        cv2.rectangle(out, (x, 170), (x + w, 230), (10, 10, 10), -1)
    glyph_text(out, rng, (20, 130), n_chars=7, scale=0.8, colour=(250, 250, 250), thickness=2)
    return out


def foam(rng: np.random.Generator) -> Image:
    """256 px foam ball: soft orange pores and a few printed dots (paper 001: hard to track, few corners)."""
    n = 256
    img = np.zeros((n, n, 3), np.float32)
    img[:] = (40, 140, 240)
    img *= (0.75 + 0.35 * fbm(rng, n, octaves=6, base_cells=8))[..., None]
    out = to_u8(img)
    for _ in range(6):
        cv2.circle(out, (int(rng.integers(20, 236)), int(rng.integers(20, 236))), 12, (240, 240, 240), -1,
                   cv2.LINE_AA)
    return out


def cell_wall(rng: np.random.Generator) -> Image:
    """512 px cell fence / wall: safety panels with hazard stripes, signs, tool boards and cable ducts."""
    n = 512
    img = cv2.cvtColor(to_u8(170 + 50 * fbm(rng, n, octaves=5, base_cells=6)), cv2.COLOR_GRAY2BGR)
    for x in range(0, n, 128):
        cv2.rectangle(img, (x, 0), (x + 8, n), (40, 40, 40), -1)  # posts
    for y in (120, 300):
        cv2.rectangle(img, (0, y), (n, y + 14), (90, 90, 95), -1)  # cable duct
    for x in range(-n, n, 24):  # hazard stripes at the bottom
        pts = np.array([[x, n], [x + 12, n], [x + 12 + 40, n - 40], [x + 40, n - 40]], np.int32)
        cv2.fillPoly(img, [pts], (0, 200, 240))
    cv2.rectangle(img, (0, n - 40), (n, n - 40), (0, 0, 0), 2)
    for _ in range(6):  # signs
        x, y = int(rng.integers(20, 420)), int(rng.integers(20, 380))
        cv2.rectangle(img, (x, y), (x + 60, y + 60), (250, 250, 250), -1)
        pts = np.array([[x + 30, y + 6], [x + 6, y + 50], [x + 54, y + 50]], np.int32)
        cv2.fillPoly(img, [pts], (0, 210, 250))
        cv2.polylines(img, [pts], True, (0, 0, 0), 3)
        glyph_text(img, rng, (x + 22, y + 46), n_chars=1, scale=0.9, colour=(0, 0, 0), thickness=2)
    for _ in range(3):  # tool board with outlines
        x, y = int(rng.integers(20, 380)), int(rng.integers(140, 280))
        cv2.rectangle(img, (x, y), (x + 110, y + 70), (60, 110, 160), -1)
        random_shapes(img[y:y + 70, x:x + 110], rng, 8, min_px=8, max_px=30, palette=[(20, 20, 20), (230, 230, 230)])
    return img


# ---------------------------------------------------------------------------------------------- courtyards
# Outdoor surfaces of paper 002's courtyards, seen from rooftop cameras 6 - 12 m up at 2 - 4 cm per pixel (720 x 480)
# or 5 - 8 cm (320 x 240): 256 px per tile or bay is finer than any of those views, and keeps the PNGs small.


def paving(rng: np.random.Generator) -> Image:
    """256 px = 4 x 4 concrete slabs (texrepeat 1/2.4 per metre: 0.6 m slabs), grey (tinted by the material):
    per-slab shade, joints, weathering and a few stains. The courtyards' main ground: even at a distance, so a
    background model sees a calm surface, with corners at the joints for close views."""
    n, slab = 256, 64
    img = np.zeros((n, n), np.float32)
    for i in range(4):
        for j in range(4):
            img[i * slab:(i + 1) * slab, j * slab:(j + 1) * slab] = 178 * rng.uniform(0.9, 1.06)
    img *= 0.88 + 0.24 * fbm(rng, n, octaves=6, base_cells=8)
    out = to_u8(img)
    speckle(out, rng, 500, radius_px=(1, 2), dark=110, light=215)
    for _ in range(6):  # stains: soft dark blots
        cx, cy = int(rng.integers(n)), int(rng.integers(n))
        cv2.ellipse(out, (cx, cy), (int(rng.integers(5, 16)), int(rng.integers(3, 10))), float(rng.uniform(0, 180)),
                    0, 360, int(rng.integers(120, 150)), -1, cv2.LINE_AA)
    for k in range(5):
        cv2.line(out, (0, k * slab), (n, k * slab), 95, 2)
        cv2.line(out, (k * slab, 0), (k * slab, n), 95, 2)
    return out


def grass(rng: np.random.Generator) -> Image:
    """256 px lawn (texrepeat 1 per metre): mottled greens with blade strokes and a few bare, yellowed patches."""
    n = 256
    base = np.array([45, 125, 70], np.float32)  # BGR mid green
    img = base * (0.7 + 0.55 * fbm(rng, n, octaves=6, base_cells=6))[..., None]
    dry = fbm(rng, n, octaves=3, base_cells=3)[..., None] > 0.72  # patches going yellow
    img = np.where(dry, img * np.array([0.8, 1.0, 1.6], np.float32), img)
    out = to_u8(img)
    for _ in range(900):  # blades: short near-vertical strokes, dark and light
        x, y = int(rng.integers(n)), int(rng.integers(n))
        g = int(rng.integers(60, 190))
        cv2.line(out, (x, y), (x + int(rng.integers(-2, 3)), y - int(rng.integers(3, 8))),
                 (int(g * 0.35), g, int(g * 0.55)), 1, cv2.LINE_AA)
    return out


def brick_paving(rng: np.random.Generator) -> Image:
    """256 px = 0.8 m of paths paved in basket-weave clay pavers (0.2 x 0.1 m: pairs along x and pairs along y in
    alternate squares; texrepeat 1.25 per metre), per-paver colour, sand in the joints."""
    n, u = 256, 32  # px per 0.1 m
    img = np.zeros((n, n, 3), np.uint8)
    img[:] = (150, 170, 180)  # sand
    for i in range(n // (2 * u)):
        for j in range(n // (2 * u)):
            x0, y0 = j * 2 * u, i * 2 * u
            along_x = (i + j) % 2 == 0
            for k in range(2):
                if along_x:
                    p0, p1 = (x0 + 1, y0 + k * u + 1), (x0 + 2 * u - 2, y0 + (k + 1) * u - 2)
                else:
                    p0, p1 = (x0 + k * u + 1, y0 + 1), (x0 + (k + 1) * u - 2, y0 + 2 * u - 2)
                c = np.array([55, 75, 150], np.float32) * rng.uniform(0.75, 1.2) + rng.normal(0, 6, 3)
                cv2.rectangle(img, p0, p1, tuple(int(v) for v in np.clip(c, 0, 255)), -1)
    img = to_u8(img * (0.85 + 0.3 * fbm(rng, n, octaves=5, base_cells=8))[..., None])
    speckle(img, rng, 300, radius_px=(1, 2), dark=40, light=190)
    return img


def setts(rng: np.random.Generator) -> Image:
    """256 px = 1 m of granite setts (0.1 m cubes in rows), grey (tinted dark by the material): the area of interest,
    a paving a person tells from the slabs at a glance (smaller units, darker, rougher)."""
    n, s = 256, 32  # 8 x 8 setts of 0.125 m
    img = np.full((n, n), 60, np.float32)
    for r in range(n // s):
        off = (s // 2) * (r % 2)
        for x in range(-off, n, s):
            v = rng.uniform(110, 190)
            img[r * s + 2:(r + 1) * s - 2, max(0, x + 2):max(0, x + s - 2)] = v
    img *= 0.8 + 0.4 * fbm(rng, n, octaves=6, base_cells=16, gain=0.7)
    out = to_u8(img)
    speckle(out, rng, 900, radius_px=(1, 2), dark=40, light=230)
    return out


def gravel(rng: np.random.Generator) -> Image:
    """256 px = 1 m of fine gravel: dense pebbles in light and dark greys (tinted beige by the material)."""
    n = 256
    out = to_u8(150 + 50 * fbm(rng, n, octaves=5, base_cells=16, gain=0.7))
    for _ in range(1500):
        v = int(rng.integers(90, 235))
        centre = (int(rng.integers(n)), int(rng.integers(n)))
        axes = (int(rng.integers(1, 4)), int(rng.integers(1, 3)))
        cv2.ellipse(out, centre, axes, float(rng.uniform(0, 180)), 0, 360, v, -1, cv2.LINE_AA)
    return out


def bark(rng: np.random.Generator) -> Image:
    """128 px tree bark: vertical furrows over noise, grey (tinted brown)."""
    n = 128
    img = 90 + 90 * fbm(rng, n, octaves=5, base_cells=4, aspect=(8, 1))
    out = to_u8(img)
    for _ in range(40):
        x = int(rng.integers(n))
        cv2.line(out, (x, 0), (x + int(rng.integers(-6, 7)), n), int(rng.integers(30, 70)), int(rng.integers(1, 3)),
                 cv2.LINE_AA)
    return out


def facade(rng: np.random.Generator, wall_bgr: tuple[int, int, int], brick_courses: bool) -> Image:
    """256 px over one bay of one storey (5 m wide, 3 m tall: the box face it is stretched onto): two windows with
    frames, sills and mullions, a storey band, wall plaster or brick courses. Bays repeat along a wing, so the
    windows' glass differs from bay to bay (reflections of a random sky and curtains)."""
    n = 256
    img = np.zeros((n, n, 3), np.float32)
    img[:] = wall_bgr
    img *= (0.85 + 0.3 * fbm(rng, n, octaves=5, base_cells=6))[..., None]
    out = to_u8(img)
    if brick_courses:  # 3 m over 256 px: a 75 mm course is about 6 px (the face is squeezed 5:3 across)
        for y in range(0, n, 6):
            cv2.line(out, (0, y), (n, y), tuple(int(c * 0.7) for c in wall_bgr), 1)
            off = 12 if (y // 6) % 2 else 0
            for x in range(off, n, 24):
                cv2.line(out, (x, y), (x, y + 6), tuple(int(c * 0.7) for c in wall_bgr), 1)
    cv2.rectangle(out, (0, n - 14), (n, n), tuple(int(c * 0.6) for c in wall_bgr), -1)  # storey band / plinth
    for k in range(2):
        x0, x1 = 30 + 128 * k, 98 + 128 * k  # 1.3 m wide windows
        y0, y1 = 50, 200  # 1.75 m tall, sill 0.9 m above the floor
        glass = np.array(rand_colour(rng, 70, 160), np.float32)
        for y in range(y0, y1):
            out[y, x0:x1] = to_u8(glass * (0.7 + 0.5 * (y - y0) / (y1 - y0)))
        if rng.random() < 0.6:  # a curtain on one side
            cx = x0 + int(rng.integers(8, 30))
            cv2.rectangle(out, (x0, y0), (cx, y1), rand_colour(rng, 120, 240), -1)
        cv2.rectangle(out, (x0, y0), (x1, y1), (235, 235, 235), 5)
        cv2.line(out, ((x0 + x1) // 2, y0), ((x0 + x1) // 2, y1), (235, 235, 235), 3)
        cv2.line(out, (x0, y0 + 45), (x1, y0 + 45), (235, 235, 235), 3)
        cv2.rectangle(out, (x0 - 6, y1), (x1 + 6, y1 + 7), (200, 205, 210), -1)  # sill
    speckle(out, rng, 150, radius_px=(1, 2), dark=50, light=220)
    return out


def ground_marker(rng: np.random.Generator) -> Image:
    """64 px calibration marker for the courtyard ground (paper 002, 3.2.1: features of the ground plane): a 2 x 2
    black and white checker inside a white quiet zone of 1/8 of the side, so that its centre is an X-corner that
    cv2.cornerSubPix finds to a fraction of a pixel. The generator is unused: every marker is the same."""
    del rng
    n, q = 64, 8
    out = np.full((n, n), 255, np.uint8)
    half = n // 2
    out[q:half, q:half] = 0
    out[half:n - q, half:n - q] = 0
    return out


# ---------------------------------------------------------------------------------------------- registry


def _posters() -> dict[str, Callable[[np.random.Generator], Image]]:
    return {f"poster_{k}": poster for k in range(8)}


TEXTURES: dict[str, Callable[[np.random.Generator], Image]] = {
    "floor_tiles": floor_tiles,
    "carpet": carpet,
    "linoleum": linoleum,
    "wall_diamond": lambda rng: wall_panels(rng, "diamond"),
    "wall_stripe": lambda rng: wall_panels(rng, "stripe"),
    "wall_dots": lambda rng: wall_panels(rng, "dots"),
    "brick": brick,
    "concrete": concrete,
    "paint": paint,
    "ceiling": ceiling,
    "wood": wood,
    "books": books,
    "cabinet": cabinet,
    "fabric": fabric,
    "monitor": monitor,
    "plant": plant,
    "metal": metal,
    "rack": rack,
    "door": door,
    **_posters(),
    "painting_0": painting,
    "painting_1": painting,
    "whiteboard": whiteboard,
    "window": window,
    "worktable": worktable,
    "brick_red": lambda rng: fiducial_brick(rng, (40, 40, 200), (1, 2)),
    "brick_blue": lambda rng: fiducial_brick(rng, (200, 90, 30), (3, 4)),
    "brick_yellow": lambda rng: fiducial_brick(rng, (30, 210, 230), (5, 6)),
    "target_brick": target_brick,
    "green_box": green_box,
    "foam": foam,
    "cell_wall": cell_wall,
    "paving": paving,
    "grass": grass,
    "brick_paving": brick_paving,
    "setts": setts,
    "gravel": gravel,
    "bark": bark,
    "facade_plaster": lambda rng: facade(rng, (170, 200, 220), brick_courses=False),
    "facade_brick": lambda rng: facade(rng, (70, 90, 160), brick_courses=True),
    "ground_marker": ground_marker,
}


def target_brick_template(texture: Image) -> Image:
    """The template image of target_brick: its top face seen frontally (the texture back at 2:1).

    MuJoCo shows the top (+z) face of a box upright for a view from above with +x right and +y up.
    """
    return cv2.resize(texture, TARGET_BRICK_FACE_PX, interpolation=cv2.INTER_AREA)


def write_all(out_dir: Path) -> list[Path]:
    """Generate every texture into out_dir (created if missing); returns the paths written, sorted."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, make in TEXTURES.items():
        img = make(rng_for(name))
        path = out_dir / f"{name}.png"
        if not cv2.imwrite(str(path), img, PNG_PARAMS):
            raise OSError(f"could not write {path}")
        written.append(path)
        if name == "target_brick":
            tpath = out_dir / "target_brick_template.png"
            cv2.imwrite(str(tpath), target_brick_template(img), PNG_PARAMS)
            written.append(tpath)
    return sorted(written)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=TEXTURES_DIR, help="output folder (default scenes/textures)")
    args = parser.parse_args(argv)
    paths = write_all(args.out)
    total = sum(p.stat().st_size for p in paths)
    print(f"wrote {len(paths)} textures, {total / 1e6:.2f} MB, to {args.out}")


if __name__ == "__main__":
    main()

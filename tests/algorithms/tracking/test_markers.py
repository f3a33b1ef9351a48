"""Ground markers (algorithms/tracking/markers.py): checker saddles found near their predictions, to a fraction of a
pixel, and refused where there is no checker."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from rigbench.algorithms.tracking.markers import MarkerError, locate_markers

# ground (m) -> image (px) of a camera looking down at the ground obliquely
H_IMAGE_GROUND = np.array([[40.0, 6.0, 320.0], [0.0, 36.0, 60.0], [0.0, 0.02, 1.0]])


def _render(markers_m: dict[str, tuple[float, float]], half_m: float = 0.3) -> np.ndarray:
    """A 640 x 480 view of grey paving with 2 x 2 checkers, supersampled 4x (the renderer's anti-aliasing)."""
    s = 4
    ground = np.full((400 * s, 400 * s), 120, np.uint8)  # 10 x 10 m at 2.5 cm / s, origin at (-5, -2)
    rng = np.random.default_rng(0)
    ground = np.clip(ground + rng.normal(0, 6, ground.shape), 0, 255).astype(np.uint8)
    px_per_m = 40 * s
    for (x, y) in markers_m.values():
        cx, cy = (x + 5) * px_per_m, (y + 2) * px_per_m
        r = half_m * px_per_m
        for i, (dx, dy) in enumerate(((-1, -1), (0, -1), (0, 0), (-1, 0))):
            colour = 235 if i % 2 == 0 else 25
            cv2.rectangle(ground, (int(cx + dx * r), int(cy + dy * r)), (int(cx + (dx + 1) * r), int(cy + (dy + 1) * r)),
                          colour, -1)
    # ground pixel (col, row) -> metres -> image
    G = np.array([[1 / px_per_m, 0, -5 + 0.5 / px_per_m], [0, 1 / px_per_m, -2 + 0.5 / px_per_m], [0, 0, 1]])
    S = np.diag([s, s, 1.0])
    centre = np.array([[1.0, 0, -0.5], [0, 1.0, -0.5], [0, 0, 1.0]])  # cv2 samples a pixel at its index, not index + 0.5
    warped = cv2.warpPerspective(ground, centre @ S @ H_IMAGE_GROUND @ G, (640 * s, 480 * s), flags=cv2.INTER_LINEAR)
    return cv2.resize(warped, (640, 480), interpolation=cv2.INTER_AREA)


def _project(x: float, y: float) -> tuple[float, float]:
    p = H_IMAGE_GROUND @ np.array([x, y, 1.0])
    return (float(p[0] / p[2]), float(p[1] / p[2]))


MARKERS = {"m0": (-2.0, 1.0), "m1": (1.5, 2.0), "m2": (0.0, 4.0), "m3": (2.5, 5.0)}


def test_saddles_are_found_to_a_fraction_of_a_pixel_from_predictions_a_few_pixels_off() -> None:
    image = _render(MARKERS)
    truth = {n: _project(*xy) for n, xy in MARKERS.items()}
    predicted = {n: (u + 3.0, v - 2.0) for n, (u, v) in truth.items()}
    half = {n: 0.3 * 36.0 / (0.02 * xy[1] + 1.0) for n, xy in MARKERS.items()}  # the vertical scale, the smaller
    fixes = locate_markers(image, predicted, half)
    for fix in fixes:
        assert fix.uv_px is not None, fix
        assert np.hypot(fix.uv_px[0] - truth[fix.name][0], fix.uv_px[1] - truth[fix.name][1]) < 0.3, fix


def test_a_marker_that_is_not_there_is_refused_not_invented() -> None:
    image = _render({"m0": MARKERS["m0"]})
    fixes = {f.name: f for f in locate_markers(image, {n: _project(*xy) for n, xy in MARKERS.items()},
                                               {n: 4.0 for n in MARKERS})}
    assert fixes["m0"].uv_px is not None
    assert all(fixes[n].uv_px is None and fixes[n].reason for n in ("m1", "m2", "m3"))


def test_a_prediction_outside_the_image_is_reported() -> None:
    (fix,) = locate_markers(_render(MARKERS), {"far": (700.0, 100.0)}, {"far": 5.0})
    assert fix.uv_px is None and "outside" in fix.reason


def test_bad_images_are_refused() -> None:
    with pytest.raises(MarkerError):
        locate_markers(np.zeros((4, 4), np.float32), {}, {})


def test_a_marker_found_on_the_wrong_corner_is_dropped_by_the_others() -> None:
    from rigbench.algorithms.tracking.markers import MarkerFix, MarkerSearchParams, _drop_inconsistent

    ground = {"a": (-2.0, 1.0), "b": (1.5, 2.0), "c": (0.0, 4.0), "d": (2.5, 5.0), "e": (-1.0, 3.0), "f": (2.0, 0.5)}
    fixes = {n: MarkerFix(n, _project(*xy)) for n, xy in ground.items()}
    u, v = fixes["c"].uv_px
    fixes["c"] = MarkerFix("c", (u + 8.0, v))  # slid onto another corner of its checker
    _drop_inconsistent(fixes, ground, {n: 10.0 for n in ground}, MarkerSearchParams())
    assert fixes["c"].uv_px is None and "other markers" in fixes["c"].reason
    assert all(fixes[n].uv_px is not None for n in ground if n != "c")

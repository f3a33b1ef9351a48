"""Map files (algorithms/slam/map_file.py): the ROS map_server format, read back as written; overlays."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from rigbench.algorithms.slam.map_file import LabelMap, MapFileError, load_map, overlay, save_map
from rigbench.algorithms.slam.types import FREE, OBSTACLE, UNKNOWN, GridGeometry


def _map() -> LabelMap:
    rng = np.random.default_rng(3)
    labels = rng.choice(np.array([FREE, OBSTACLE, UNKNOWN], np.int8), size=(30, 50))
    return LabelMap(labels, GridGeometry(0.05, (-1.25, -0.5), (30, 50)), {"scene": "office"})


def test_a_saved_map_loads_back_cell_for_cell(tmp_path: Path) -> None:
    m = _map()
    save_map(tmp_path / "m.yaml", m)
    back = load_map(tmp_path / "m.yaml")
    assert np.array_equal(back.labels, m.labels)
    assert back.geometry == m.geometry and back.metadata == {"scene": "office"}


def test_the_image_reads_as_map_server_reads_it(tmp_path: Path) -> None:
    # map_server: row 0 of the image is the top of the map (largest y), occupied is dark, free is light
    m = _map()
    save_map(tmp_path / "m.yaml", m)
    doc = yaml.safe_load((tmp_path / "m.yaml").read_text())
    assert doc["image"] == "m.pgm" and doc["mode"] == "trinary" and doc["origin"] == [-1.25, -0.5, 0.0]
    image = cv2.imread(str(tmp_path / "m.pgm"), cv2.IMREAD_GRAYSCALE)
    assert image[0, 0] == {FREE: 254, OBSTACLE: 0, UNKNOWN: 205}[int(m.labels[-1, 0])]
    assert image[-1, 7] == {FREE: 254, OBSTACLE: 0, UNKNOWN: 205}[int(m.labels[0, 7])]


def test_a_negated_thresholded_map_from_elsewhere_is_read(tmp_path: Path) -> None:
    image = np.array([[0, 128, 255]], np.uint8)  # negated: 0 is free, 255 occupied
    cv2.imwrite(str(tmp_path / "e.pgm"), image)
    (tmp_path / "e.yaml").write_text("image: e.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    back = load_map(tmp_path / "e.yaml")
    assert back.labels.tolist() == [[FREE, UNKNOWN, OBSTACLE]]


@pytest.mark.parametrize(("text", "field"), [
    ("image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "resolution"),
    ("image: m.pgm\nresolution: 0.05\norigin: [0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "origin"),
    ("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "origin"),
    ("image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "image"),
    ("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.1\nfree_thresh: 0.2\n", "free_thresh"),
    ("[1, 2]\n", "file"),
])
def test_bad_map_files_name_the_field(tmp_path: Path, text: str, field: str) -> None:
    save_map(tmp_path / "m.yaml", _map())
    (tmp_path / "m.yaml").write_text(text)
    with pytest.raises(MapFileError) as info:
        load_map(tmp_path / "m.yaml")
    assert info.value.field_name == field and str(tmp_path / "m.yaml") in str(info.value)


def test_the_overlay_keeps_what_the_live_map_knows_and_fills_the_rest_from_the_prior() -> None:
    prior = LabelMap(np.full((20, 20), OBSTACLE, np.int8), GridGeometry(0.1, (0.0, 0.0), (20, 20)))
    live = np.full((10, 10), UNKNOWN, np.int8)
    live[:5] = FREE
    labels, g = overlay(live, GridGeometry(0.05, (0.5, 0.5), (10, 10)), prior)
    assert g.resolution_m == 0.05 and g.shape == (40, 40) and g.origin_xy_m == pytest.approx((0.0, 0.0))
    r, c = g.cell_of(0.52, 0.52)  # a cell the live map saw free
    assert labels[r, c] == FREE
    r, c = g.cell_of(0.52, 0.9)  # live unknown: the prior's obstacle
    assert labels[r, c] == OBSTACLE
    assert np.count_nonzero(labels == FREE) == 50


def test_the_overlay_grows_to_hold_a_prior_beyond_the_live_grid() -> None:
    prior = LabelMap(np.full((4, 4), FREE, np.int8), GridGeometry(0.5, (-3.0, -3.0), (4, 4)))
    live = np.full((10, 10), OBSTACLE, np.int8)
    labels, g = overlay(live, GridGeometry(0.1, (0.0, 0.0), (10, 10)), prior)
    assert g.origin_xy_m == pytest.approx((-3.0, -3.0)) and g.shape == (40, 40)
    assert labels[g.cell_of(-2.9, -2.9)] == FREE and labels[g.cell_of(0.05, 0.05)] == OBSTACLE
    assert labels[g.cell_of(-0.5, 0.5)] == UNKNOWN  # in neither

"""The scorer's truth: the simulator's occupancy grid of the office over its floor and a ring around it, in which
everything off the floor (the walls stand there, scenes/office.xml) is occupied."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from rigbench.scenarios.build import build_world
from rigbench.scenarios.families.slam.scorer import FLOOR_MARGIN_M, true_grid
from rigbench.scenarios.families.slam.task import scene_floor_bounds
from rigbench.scenarios.loader import load


@pytest.fixture(scope="module")
def office_grid():
    spec = load("slam/floor_angles")
    return true_grid(SimpleNamespace(spec=spec, world=build_world(spec, 0).world)), scene_floor_bounds("office")


def test_the_grid_reaches_past_the_floor_and_off_the_floor_is_occupied(office_grid) -> None:
    grid, (x0, y0, x1, y1) = office_grid
    rows, cols = grid.occupied.shape
    assert grid.origin_xy_m == pytest.approx((x0 - FLOOR_MARGIN_M, y0 - FLOOR_MARGIN_M))
    assert (cols * grid.resolution_m, rows * grid.resolution_m) == pytest.approx(
        (x1 - x0 + 2 * FLOOR_MARGIN_M, y1 - y0 + 2 * FLOOR_MARGIN_M))
    ring = int(round(FLOOR_MARGIN_M / grid.resolution_m))
    for edge in (grid.occupied[:ring], grid.occupied[-ring:], grid.occupied[:, :ring], grid.occupied[:, -ring:]):
        assert edge.all()
    assert not grid.occupied[ring:-ring, ring:-ring].all()


def test_the_wall_face_is_the_floor_edge_and_furniture_is_rasterised(office_grid) -> None:
    grid, (x0, _, _, _) = office_grid
    # West wall, 3.5 m north of the centre line: nothing stands against it there (scenes/office.xml).
    assert grid.is_occupied(x0 - 0.01, 3.5) and not grid.is_occupied(x0 + 0.01, 3.5)
    assert grid.is_occupied(-1.4, -1.1)  # chair c00's base, 6 cm tall: in the band the robot collides with
    assert not grid.is_occupied(0.0, -2.2)  # the manual loop's lane

"""`rigbench snapshot`: one tick of every camera of a scenario, tiled into a labelled PNG (what the robot sees)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from rigbench.scenarios.build import build_world, sensor_config
from rigbench.scenarios.spec import ScenarioSpec
from rigbench.sim.seeding import rng_for
from rigbench.sim.sensors import SensorSuite

TILE_W, TILE_H = 320, 240


def _tile(name: str, image: np.ndarray) -> np.ndarray:
    rgb = cv2.cvtColor(image, cv2.COLOR_GRAY2RGB) if image.ndim == 2 else image
    rgb = cv2.resize(rgb, (TILE_W, TILE_H), interpolation=cv2.INTER_AREA)
    cv2.rectangle(rgb, (0, 0), (8 + 9 * len(name), 20), (0, 0, 0), -1)
    cv2.putText(rgb, name, (4, 15), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1, cv2.LINE_AA)
    return rgb


def _depth_tile(name: str, depth_m: np.ndarray, max_m: float = 5.0) -> np.ndarray:
    scaled = np.clip(depth_m / max_m * 255.0, 0, 255).astype(np.uint8)
    coloured = cv2.applyColorMap(255 - scaled, cv2.COLORMAP_TURBO)[:, :, ::-1].copy()
    coloured[depth_m <= 0] = 0
    return _tile(f"{name} depth", coloured)


def snapshot(spec: ScenarioSpec, out: Path, *, seed: int = 0, settle_s: float = 0.2, columns: int = 4) -> Path:
    """Every camera of the scenario after `settle_s` of sim time, in the world `rigbench run` builds (its people
    placed and scripted for this seed, the robot standing)."""
    built = build_world(spec, seed)
    world = built.world
    suite = SensorSuite(world, sensor_config(spec), scenario=spec.name, seed=seed)
    try:
        people = None
        if built.persons:
            from rigbench.sim.people import People

            people = People(world.model, world.data, built.persons, rng_for(spec.name, seed, "people"))
        for _ in range(int(round(settle_s / world.model.opt.timestep))):
            if people is not None:
                people.update(world.time_s)
            world.step()
        obs, _ = suite.capture(0)
    finally:
        suite.close()
    tiles = []
    for name, frame in obs.frames.items():
        tiles.append(_tile(name, frame.image))
        if frame.depth_m is not None:
            tiles.append(_depth_tile(name, frame.depth_m))
    rows = -(-len(tiles) // columns)
    sheet = np.zeros((rows * TILE_H, columns * TILE_W, 3), np.uint8)
    for i, tile in enumerate(tiles):
        r, c = divmod(i, columns)
        sheet[r * TILE_H:(r + 1) * TILE_H, c * TILE_W:(c + 1) * TILE_W] = tile
    out.parent.mkdir(parents=True, exist_ok=True)
    # JPEG keeps a sheet with noisy depth small enough to commit; PNG is lossless for anyone who asks for it.
    params = [cv2.IMWRITE_JPEG_QUALITY, 85] if out.suffix.lower() in (".jpg", ".jpeg") else []
    cv2.imwrite(str(out), cv2.cvtColor(sheet, cv2.COLOR_RGB2BGR), params)
    return out

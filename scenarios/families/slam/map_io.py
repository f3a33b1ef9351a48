"""Map files of SLAM runs: written with the scene they were built in, refused in any other.

A run of the `slam` family writes each floor camera's global map as `map_<camera>.yaml` / `.pgm` (the ROS map_server
format, algorithms/slam/map_file.py). A scenario may start navigation from one (`slam.nav.prior_map`). The map
frame is the odometry frame, which starts at the spawn pose, so a map is only meaningful in the scene it was built
in and from the same spawn: both are recorded in the file and checked before any simulation.

`prior_map` is a map name of scenarios/maps/ (`<name>.yaml` there) or an absolute path to a `.yaml` file, as
`world.scene` is a scene name or an absolute path.
"""

from __future__ import annotations

import re
from pathlib import Path

from rigbench.algorithms.slam.map_file import LabelMap, MapFileError, load_map, save_map
from rigbench.algorithms.slam.occupancy import GlobalMap
from rigbench.scenarios.context import RunContext
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families.common.cache import scene_sha256
from rigbench.scenarios.spec import ScenarioSpec

MAPS_DIR = Path(__file__).resolve().parents[2] / "maps"  # scenarios/maps/
MAP_NAME = re.compile(r"^[A-Za-z0-9_-]+$")


def identity(spec: ScenarioSpec) -> dict[str, object]:
    """What a map must have been built with to be used in this scenario's world."""
    spawn = None if spec.world.spawn is None else [float(v) for v in spec.world.spawn]
    return {"scene": spec.world.scene, "scene_sha256": scene_sha256(spec.world.scene), "spawn": spawn}


def write_run_map(yaml_path: Path, global_map: GlobalMap, ctx: RunContext, camera: str) -> None:
    metadata = {**identity(ctx.spec), "frame": "odometry frame at the spawn pose (x forward, y left, metres)",
                "scenario": ctx.spec.name, "seed": ctx.seed, "robot": ctx.spec.world.robot, "floor_camera": camera}
    save_map(yaml_path, LabelMap(global_map.labels(), global_map.geometry, metadata))


def map_path(value: str) -> Path:
    if MAP_NAME.match(value):
        return MAPS_DIR / f"{value}.yaml"
    return Path(value)


def load_prior_map(spec: ScenarioSpec, file: str, field: str = "slam.nav.prior_map") -> LabelMap:
    """The scenario's prior map, checked against its world; a ScenarioError (exit 2) names the field otherwise."""
    value: str = spec.slam.nav.prior_map
    if not (MAP_NAME.match(value) or (value.startswith("/") and value.endswith(".yaml") and "/../" not in value)):
        raise ScenarioError(file, field, f"expected a map name of scenarios/maps/ (letters, digits, _ and -) or an "
                            f"absolute path to a .yaml map file, got {value!r}")
    path = map_path(value)
    if not path.is_file():
        known = sorted(p.stem for p in MAPS_DIR.glob("*.yaml")) if MAPS_DIR.is_dir() else []
        raise ScenarioError(file, field, f"no map file {path} (known maps: {known or 'none'})")
    try:
        prior = load_map(path)
    except MapFileError as e:
        raise ScenarioError(file, field, f"map file {e.path}: field {e.field_name!r}: {e.message}") from None
    expected = identity(spec)
    for key in ("scene", "scene_sha256", "spawn"):
        if key not in prior.metadata:
            raise ScenarioError(file, field, f"map file {path} does not say which {key} it was built in "
                                f"(`rigbench: {{{key}: ...}}`); expected {expected[key]!r}")
        if prior.metadata[key] != expected[key]:
            what = {"scene": "a map from another scene", "scene_sha256": "a map of another version of the scene file",
                    "spawn": "a map from another spawn pose (its map frame is not this run's)"}[key]
            raise ScenarioError(file, field, f"map file {path} is {what}: {key} {prior.metadata[key]!r}, this "
                                f"scenario's is {expected[key]!r}")
    return prior

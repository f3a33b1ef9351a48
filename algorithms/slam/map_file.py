"""Label maps on disk in the ROS map_server format: a `.pgm` image beside a `.yaml` that says how to read it.

The format every ROS navigation stack reads (resolution, origin, the occupied and free thresholds), so a map built
here opens in RViz or in nav2's map_server, and a map drawn elsewhere can be handed to the navigator. Written as
`trinary` (free 254, occupied 0, unknown 205: map_server's own values), row 0 of the image the grid's top row (the
largest y), as map_server expects.

The YAML also carries `rigbench:` metadata that map_server ignores: what the map was built in (`scene`, and the
scene file's `scene_sha256`), so that a map of one place is not used in another (the scenario side checks it).

Decisions:
- PGM and YAML by hand: OpenCV writes and reads binary PGM (cv2.imwrite / cv2.imread), PyYAML the sidecar; no map
  library is needed for three fields.
- Origins with a yaw are refused on load: this package's grids are axis-aligned in the map frame.
- Files are written through a temporary file in the same folder and renamed, so a reader never sees half a map.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt
import yaml

from rigbench.algorithms.slam.types import FREE, OBSTACLE, UNKNOWN, GridGeometry

# map_server's trinary values and thresholds (its documented defaults).
PGM_FREE, PGM_OCCUPIED, PGM_UNKNOWN = 254, 0, 205
OCCUPIED_THRESH, FREE_THRESH = 0.65, 0.196


class MapFileError(ValueError):
    """A map file that cannot be read as a label map: says which file and which field."""

    def __init__(self, path: Path, field_name: str, message: str) -> None:
        super().__init__(f"{path}: {field_name}: {message}")
        self.path, self.field_name, self.message = path, field_name, message


@dataclass(frozen=True, slots=True, eq=False)
class LabelMap:
    """A FREE / OBSTACLE / UNKNOWN grid (algorithms/slam/types.py) and where it came from."""

    labels: npt.NDArray[np.int8]
    geometry: GridGeometry
    metadata: dict[str, Any] = field(default_factory=dict)  # the `rigbench:` block: scene, scene_sha256, ...

    def __post_init__(self) -> None:
        if self.labels.shape != self.geometry.shape:
            raise ValueError(f"labels of shape {self.labels.shape} for a grid of shape {self.geometry.shape}")


def _atomic_write(path: Path, data: bytes) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def save_map(yaml_path: Path, label_map: LabelMap) -> None:
    """Write `<name>.yaml` and `<name>.pgm` beside it."""
    yaml_path = Path(yaml_path)
    pgm_path = yaml_path.with_suffix(".pgm")
    image = np.full(label_map.labels.shape, PGM_UNKNOWN, np.uint8)
    image[label_map.labels == FREE] = PGM_FREE
    image[label_map.labels == OBSTACLE] = PGM_OCCUPIED
    ok, encoded = cv2.imencode(".pgm", np.flipud(image))
    if not ok:
        raise OSError(f"{pgm_path}: OpenCV could not encode the map")
    g = label_map.geometry
    doc = {"image": pgm_path.name, "mode": "trinary", "resolution": float(g.resolution_m),
           "origin": [float(g.origin_xy_m[0]), float(g.origin_xy_m[1]), 0.0], "negate": 0,
           "occupied_thresh": OCCUPIED_THRESH, "free_thresh": FREE_THRESH, "rigbench": dict(label_map.metadata)}
    _atomic_write(pgm_path, encoded.tobytes())
    _atomic_write(yaml_path, yaml.safe_dump(doc, sort_keys=False).encode())


def _number(path: Path, doc: dict[str, Any], name: str) -> float:
    value = doc.get(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise MapFileError(path, name, f"expected a finite number, got {value!r}")
    return float(value)


def load_map(yaml_path: Path) -> LabelMap:
    """Read a map_server map (trinary or thresholded, `negate` honoured) as a label grid."""
    path = Path(yaml_path)
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as e:
        raise MapFileError(path, "file", f"cannot be read ({e.strerror or e})") from None
    except yaml.YAMLError as e:
        raise MapFileError(path, "file", f"is not YAML ({e})") from None
    if not isinstance(doc, dict):
        raise MapFileError(path, "file", "expected a mapping with image, resolution and origin")
    resolution = _number(path, doc, "resolution")
    if resolution <= 0:
        raise MapFileError(path, "resolution", f"expected metres per cell > 0, got {resolution!r}")
    origin = doc.get("origin")
    if not (isinstance(origin, list) and len(origin) == 3
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in origin)):
        raise MapFileError(path, "origin", f"expected [x, y, yaw] in metres and radians, got {origin!r}")
    if abs(origin[2]) > 1e-9:
        raise MapFileError(path, "origin", f"a rotated map (yaw {origin[2]!r}) is not supported; expected yaw 0")
    image_name = doc.get("image")
    if not isinstance(image_name, str) or not image_name:
        raise MapFileError(path, "image", f"expected the image file's name, got {image_name!r}")
    image_path = (path.parent / image_name)
    image = cv2.imread(str(image_path), cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise MapFileError(path, "image", f"{image_path} is missing or not an image")
    occupied_thresh = _number(path, doc, "occupied_thresh")
    free_thresh = _number(path, doc, "free_thresh")
    if not 0.0 <= free_thresh < occupied_thresh <= 1.0:
        raise MapFileError(path, "free_thresh", f"expected 0 <= free_thresh < occupied_thresh <= 1, got "
                           f"{free_thresh} and {occupied_thresh}")
    negate = doc.get("negate", 0)
    if negate not in (0, 1):
        raise MapFileError(path, "negate", f"expected 0 or 1, got {negate!r}")
    metadata = doc.get("rigbench", {})
    if not isinstance(metadata, dict):
        raise MapFileError(path, "rigbench", f"expected a mapping, got {metadata!r}")
    # map_server: p = (255 - value) / 255 is the occupancy probability (value / 255 when negated).
    value = np.flipud(image).astype(np.float64)
    p = value / 255.0 if negate else (255.0 - value) / 255.0
    labels = np.full(image.shape, UNKNOWN, np.int8)
    labels[p > occupied_thresh] = OBSTACLE
    labels[p < free_thresh] = FREE
    geometry = GridGeometry(resolution, (float(origin[0]), float(origin[1])), labels.shape)
    return LabelMap(labels, geometry, metadata)


def overlay(live: npt.NDArray[np.int8], live_geometry: GridGeometry, prior: LabelMap
            ) -> tuple[npt.NDArray[np.int8], GridGeometry]:
    """The live labels where they are known, the prior map's elsewhere: one grid at the live resolution covering
    both. The prior is sampled at each cell centre (nearest cell), so maps of other resolutions combine too."""
    r = live_geometry.resolution_m
    pg = prior.geometry
    x0 = min(live_geometry.origin_xy_m[0], pg.origin_xy_m[0])
    y0 = min(live_geometry.origin_xy_m[1], pg.origin_xy_m[1])
    x1 = max(live_geometry.origin_xy_m[0] + live_geometry.shape[1] * r, pg.origin_xy_m[0] + pg.shape[1] * pg.resolution_m)
    y1 = max(live_geometry.origin_xy_m[1] + live_geometry.shape[0] * r, pg.origin_xy_m[1] + pg.shape[0] * pg.resolution_m)
    # Whole live cells, so the live grid lands on the union grid without resampling.
    left = int(math.ceil((live_geometry.origin_xy_m[0] - x0) / r - 1e-9))
    bottom = int(math.ceil((live_geometry.origin_xy_m[1] - y0) / r - 1e-9))
    cols = left + live_geometry.shape[1] + max(0, int(math.ceil((x1 - (live_geometry.origin_xy_m[0]
                                                                       + live_geometry.shape[1] * r)) / r - 1e-9)))
    rows = bottom + live_geometry.shape[0] + max(0, int(math.ceil((y1 - (live_geometry.origin_xy_m[1]
                                                                        + live_geometry.shape[0] * r)) / r - 1e-9)))
    geometry = GridGeometry(r, (live_geometry.origin_xy_m[0] - left * r, live_geometry.origin_xy_m[1] - bottom * r),
                            (rows, cols))
    centres = geometry.cell_centres_m()
    pr = np.floor((centres[..., 1] - pg.origin_xy_m[1]) / pg.resolution_m).astype(np.int64)
    pc = np.floor((centres[..., 0] - pg.origin_xy_m[0]) / pg.resolution_m).astype(np.int64)
    inside = (pr >= 0) & (pr < pg.shape[0]) & (pc >= 0) & (pc < pg.shape[1])
    out = np.full((rows, cols), UNKNOWN, np.int8)
    out[inside] = prior.labels[pr[inside], pc[inside]]
    window = out[bottom:bottom + live_geometry.shape[0], left:left + live_geometry.shape[1]]
    known = live != UNKNOWN
    window[known] = live[known]
    return out, geometry

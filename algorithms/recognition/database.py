"""The view database: the polar aspect graph of every known object (paper 003, section II-C.2 and III-A).

Each object has the same `n_view` views at equally spaced bearings around it (8 at 1.5 m in the paper); a view
stores the VFH of the object's segmented cloud seen from that bearing. The bearings are the graph's transitions: two
views `theta_ij` apart need a robot displacement of about `theta_ij` around the object (eq. 5).

A database is only valid for the sensor, the objects and the pipeline it was built with. The file says which
(`DatabaseKey`: format version, sensor hash, object-set hash, pipeline hash) and `load` refuses one that does not
match what the caller expects, naming what differs: a stale or foreign database is never used silently.

File format (`.npz`, no pickles): `histograms` (n_obj, n_view, 308) float32, `valid` (n_obj, n_view) bool (a view
whose segmentation found no cluster is invalid and never matched), `bearings_rad` (n_view,), and `meta`, a JSON
text: version, objects (names, database order), key hashes, distance_m, and free-form `sensor` / `pipeline`
descriptions for people reading the file.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.recognition.types import VFH_BINS

DATABASE_VERSION = 1


class DatabaseError(ValueError):
    """A database file that cannot be used: missing, unreadable, or made for another sensor, objects or version."""


def content_hash(doc: Any) -> str:
    """SHA-256 (hex) of a JSON-able description, keys sorted: the hash of a sensor or pipeline description."""
    return hashlib.sha256(json.dumps(doc, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


@dataclass(frozen=True, slots=True)
class DatabaseKey:
    """What a database was made from; two databases with equal keys are interchangeable."""

    sensor_hash: str
    object_set_hash: str
    pipeline_hash: str
    version: int = DATABASE_VERSION

    def digest(self) -> str:
        """A short name for cache files."""
        return content_hash([self.version, self.sensor_hash, self.object_set_hash, self.pipeline_hash])[:20]

    def differences(self, other: DatabaseKey) -> list[str]:
        """What differs between the key a file has (self) and the one expected (other), in words."""
        out = []
        if self.version != other.version:
            out.append(f"format version {self.version} (this rigbench reads version {other.version})")
        if self.sensor_hash != other.sensor_hash:
            out.append("the sensor (camera model, resolution, mounting or depth noise) differs")
        if self.object_set_hash != other.object_set_hash:
            out.append("the object set (names or geometry) differs")
        if self.pipeline_hash != other.pipeline_hash:
            out.append("the segmentation or VFH parameters differ")
        return out


@dataclass(frozen=True, slots=True, eq=False)
class ViewDatabase:
    """Views of every object; states of the HMM are (object, view) pairs, index object * n_view + view."""

    key: DatabaseKey
    objects: tuple[str, ...]
    bearings_rad: npt.NDArray[np.float64]  # (n_view,) bearing of the sensor around the object, object frame
    histograms: npt.NDArray[np.float32]  # (n_obj, n_view, VFH_BINS)
    valid: npt.NDArray[np.bool_]  # (n_obj, n_view)
    distance_m: float = 1.5
    sensor: dict[str, Any] = field(default_factory=dict)
    pipeline: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n_obj, n_view = len(self.objects), len(self.bearings_rad)
        if self.histograms.shape != (n_obj, n_view, VFH_BINS):
            raise DatabaseError(f"histograms have shape {self.histograms.shape}, expected {(n_obj, n_view, VFH_BINS)}")
        if self.valid.shape != (n_obj, n_view):
            raise DatabaseError(f"valid has shape {self.valid.shape}, expected {(n_obj, n_view)}")
        if len(set(self.objects)) != n_obj:
            raise DatabaseError("an object is named twice in the database")
        if not np.all(np.isfinite(self.histograms)):
            raise DatabaseError("the database holds non-finite histograms")

    @property
    def n_obj(self) -> int:
        return len(self.objects)

    @property
    def n_view(self) -> int:
        return len(self.bearings_rad)

    @property
    def n_states(self) -> int:
        return self.n_obj * self.n_view

    def flat(self) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.int64]]:
        """(histograms of the valid states (M, 308), their state indices (M,)): what the K-NN searches."""
        states = np.flatnonzero(self.valid.reshape(-1))
        return self.histograms.reshape(-1, VFH_BINS)[states], states

    def state(self, obj: int, view: int) -> int:
        return obj * self.n_view + view

    def object_of(self, state: int) -> int:
        return state // self.n_view

    def view_of(self, state: int) -> int:
        return state % self.n_view

    def nearest_view(self, bearing_rad: float) -> int:
        """The view whose bearing is nearest to `bearing_rad` (wrapped)."""
        diff = np.angle(np.exp(1j * (self.bearings_rad - bearing_rad)))
        return int(np.argmin(np.abs(diff)))

    # -- files ------------------------------------------------------------------------------------------------------
    def to_bytes(self) -> bytes:
        """The database as an .npz file's bytes (written atomically by the caller: scenarios/atomic.py)."""
        meta = {"version": self.key.version, "objects": list(self.objects), "sensor_hash": self.key.sensor_hash,
                "object_set_hash": self.key.object_set_hash, "pipeline_hash": self.key.pipeline_hash,
                "distance_m": self.distance_m, "sensor": self.sensor, "pipeline": self.pipeline}
        buffer = io.BytesIO()
        np.savez_compressed(buffer, histograms=self.histograms, valid=self.valid, bearings_rad=self.bearings_rad,
                            meta=np.array(json.dumps(meta, sort_keys=True)))
        return buffer.getvalue()

    @classmethod
    def load(cls, path: Path, expected: DatabaseKey | None = None) -> ViewDatabase:
        """Read a database; with `expected`, refuse one made from anything else (DatabaseError says what)."""
        path = Path(path)
        if not path.is_file():
            raise DatabaseError(f"no view database at {path}")
        try:
            with np.load(path, allow_pickle=False) as data:
                meta = json.loads(str(data["meta"]))
                histograms = np.asarray(data["histograms"], np.float32)
                valid = np.asarray(data["valid"], bool)
                bearings = np.asarray(data["bearings_rad"], np.float64)
            key = DatabaseKey(str(meta["sensor_hash"]), str(meta["object_set_hash"]), str(meta["pipeline_hash"]),
                              int(meta["version"]))
            objects = tuple(str(o) for o in meta["objects"])
        except DatabaseError:
            raise
        except Exception as exc:  # noqa: BLE001 - any unreadable file is the same error for the user
            raise DatabaseError(f"{path} is not a rigbench view database ({type(exc).__name__}: {exc})") from None
        if expected is not None and (diff := key.differences(expected)):
            raise DatabaseError(f"the view database {path} was made for something else: {'; '.join(diff)}; "
                                f"rebuild it (rigbench prepare SCENARIO)")
        return cls(key, objects, bearings, histograms, valid, float(meta.get("distance_m", math.nan)),
                   dict(meta.get("sensor", {})), dict(meta.get("pipeline", {})))


def equally_spaced_bearings(n_view: int) -> npt.NDArray[np.float64]:
    """The paper's polar aspect graph: `n_view` bearings 2 pi / n_view apart, starting at 0 (the object's front)."""
    if n_view < 1:
        raise ValueError(f"n_view must be at least 1, got {n_view}")
    return np.arange(n_view) * (2.0 * math.pi / n_view)

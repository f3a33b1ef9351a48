"""Record once, score many: a run's observation stream and the truth its scorer needs, on disk, read back in order.

`rigbench run SCENARIO --cache DIR` writes what a live run captured; `rigbench run SCENARIO --from-cache DIR` feeds it
to the host and the scorer instead of rendering, so another method or other parameters cost only the method and the
scorer. The observations do not depend on the method as long as the method commands nothing (an open loop): a cache
records every command the host issued and a replay whose host commands differently stops with an error, because the
world it would have seen is not in the cache.

The format (version 1; truth records from before 2026-12-25 lack "contact_pos_m", read as none), a folder:

  manifest.json      {"format": "rigbench-stream", "version": 1, "observation": {...}, "truth": {...}, "steps": N,
                      "timestep_s": dt, "chunks": ["chunk_00000", ...], "delivered": {...}, "expected": {...},
                      "motion_metrics": {...}, "commands": [[step, {...}], ...], "provenance": {...}}
  chunk_NNNNN.json   {"records": [{"step": k, "obs": {...}, "truth": {...} | null}, ...]}
  chunk_NNNNN.bin    the records' arrays, one after another; each is its bytes in C order, compressed as one
                     Zstandard frame

In the records an array is {"@": [offset, nbytes], "dtype": "<f4", "shape": [240, 320]}: where its frame lies in the
chunk's .bin file, and numpy's name of its element type; everything else is JSON (floats written with Python's
repr, so they read back bit for bit). `observation` is the part of the resolved scenario that
decides what the sensors deliver (scene, robot, rig, cameras, motion, odometry, sensors, people, objects, seed,
duration, name: every noise stream is keyed by the name and seed); `truth` is what ground truth the records carry.
The obs records map one to one onto `rigbench.algorithms.types` (Observation, Frame, OdometryReading, RangeScan):
a converter from a real robot's logs writes the same records with "truth": null, and the methods run on them
unchanged (scoring needs the truth).

Everything is lossless: images and depth are the arrays the live run handed the host. Nothing here unpickles.
"""

from __future__ import annotations

import io
import json
import os
import shutil
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rigbench.algorithms.types import (
    CameraIntrinsics,
    Commands,
    EncoderReading,
    Frame,
    Observation,
    OdometryReading,
    Pose2D,
    RangeScan,
)
from rigbench.scenarios.atomic import write_json
from rigbench.scenarios.errors import ScenarioError

try:  # the standard library's from Python 3.14; the backport (the same API) before
    from compression import zstd  # type: ignore[import-not-found]
except ImportError:  # pragma: no cover - depends on the Python version
    from backports import zstd

FORMAT, VERSION = "rigbench-stream", 1
RECORDS_PER_CHUNK = 64
# Zstandard level 1, speed over size: on 320 x 240 frames it wrote noisy grey images 10x and noisy depth 2.4x faster
# than zlib's level 1 and read them 3-7x faster, at 0.80 and 0.76 of their raw size against zlib's 0.68 and 0.41
# (the clean renders and the segmentation shrink about 100x either way). A cache is written once and read many times.
ZSTD_LEVEL = 1
# The scenario's fields that decide what the sensors deliver; family sections (the method, the oracle) and criteria do
# not. `name` is here because every noise stream is seeded from (name, seed, sensor).
OBSERVATION_FIELDS = ("name", "seed", "duration_s", "world", "rig", "cameras", "motion", "odometry", "sensors",
                      "people", "objects")


class CacheError(ScenarioError):
    """A cache that cannot serve this run (another scenario, truth missing, a damaged file): bad input, exit 2."""


def observation_key(spec: Any, seed: int) -> dict[str, Any]:
    """What the cache must have been made from for `spec` at `seed` (the spec as the family prepared it)."""
    doc = spec.model_dump(mode="json")
    key = {name: doc[name] for name in OBSERVATION_FIELDS}
    key["seed"] = seed
    return key


def differences(made: Any, wanted: Any, path: str = "") -> list[str]:
    """Dotted paths where two JSON documents differ, with both values ("rig.units: [...] in the cache, [...] here")."""
    if isinstance(made, dict) and isinstance(wanted, dict):
        out = []
        for k in sorted(set(made) | set(wanted)):
            sub = f"{path}.{k}" if path else str(k)
            if k not in made or k not in wanted:
                out.append(f"{sub}: {'absent' if k not in made else json.dumps(made[k])} in the cache, "
                           f"{'absent' if k not in wanted else json.dumps(wanted[k])} here")
            else:
                out += differences(made[k], wanted[k], sub)
        return out
    if isinstance(made, list) and isinstance(wanted, list) and len(made) == len(wanted):
        return [d for i, (a, b) in enumerate(zip(made, wanted)) for d in differences(a, b, f"{path}[{i}]")]
    return [] if made == wanted else [f"{path}: {json.dumps(made)} in the cache, {json.dumps(wanted)} here"]


# -- encoding ---------------------------------------------------------------------------------------------------------
class _Blob:
    """One chunk's arrays: appended as compressed .npy files, referenced by offset and size."""

    def __init__(self) -> None:
        self.buffer = io.BytesIO()

    def put(self, array: np.ndarray) -> dict[str, Any]:
        array = np.asarray(array)
        if array.dtype.kind not in "biuf":
            raise TypeError(f"a stream cache holds numeric arrays only, not {array.dtype}")
        packed = zstd.compress(np.ascontiguousarray(array).tobytes(), ZSTD_LEVEL)
        offset = self.buffer.tell()
        self.buffer.write(packed)
        return {"@": [offset, len(packed)], "dtype": array.dtype.str, "shape": list(array.shape)}


def _intrinsics_doc(k: CameraIntrinsics) -> dict[str, Any]:
    return {"width_px": k.width_px, "height_px": k.height_px, "fx_px": float(k.fx_px), "fy_px": float(k.fy_px),
            "cx_px": float(k.cx_px), "cy_px": float(k.cy_px)}


def _pose_doc(p: Pose2D) -> list[float]:
    return [float(p.x_m), float(p.y_m), float(p.theta_rad)]


def _arrays(blob: _Blob, arrays: Mapping[str, np.ndarray]) -> dict[str, Any]:
    return {name: blob.put(a) for name, a in arrays.items()}


def encode_observation(obs: Observation, blob: _Blob) -> dict[str, Any]:
    frames = {name: {"index": f.index, "stamp_s": float(f.stamp_s), "intrinsics": _intrinsics_doc(f.intrinsics),
                     "image": blob.put(f.image), "depth_m": None if f.depth_m is None else blob.put(f.depth_m)}
              for name, f in obs.frames.items()}
    odometry = None
    if obs.odometry is not None:
        o = obs.odometry
        odometry = {"stamp_s": float(o.stamp_s), "pose": _pose_doc(o.pose),
                    "encoders": [float(o.encoders.stamp_s), int(o.encoders.left_ticks), int(o.encoders.right_ticks)]}
    ranges = {name: {"stamp_s": float(r.stamp_s), "device": r.device, "angles_rad": blob.put(r.angles_rad),
                     "ranges_m": blob.put(r.ranges_m), "max_range_m": float(r.max_range_m)}
              for name, r in obs.ranges.items()}
    return {"stamp_s": float(obs.stamp_s), "tick": int(obs.tick), "frames": frames, "odometry": odometry,
            "ranges": ranges}


def encode_truth(truth: Any, blob: _Blob) -> dict[str, Any]:
    """The truth the scorer reads. Visibility and static masks are not stored: they follow from the segmentation
    and the world's geom classes exactly (SensorSuite.truth), and are derived again on reading."""
    return {"stamp_s": float(truth.stamp_s), "tick": int(truth.tick),
            "T_world_base": None if truth.T_world_base is None else blob.put(truth.T_world_base),
            "base_pose": None if truth.base_pose is None else _pose_doc(truth.base_pose),
            "T_world_camera": _arrays(blob, truth.T_world_camera),
            "segmentation": _arrays(blob, truth.segmentation),
            "T_world_object": _arrays(blob, truth.T_world_object),
            "depth_m": _arrays(blob, truth.depth_m), "image_clean": _arrays(blob, truth.image_clean),
            "contacts": blob.put(truth.contacts), "contact_pos_m": blob.put(truth.contact_pos_m)}


def encode_commands(commands: Commands) -> dict[str, Any] | None:
    """A host's commands as JSON, None for "nothing commanded" (the scripted motion drives, the heads hold)."""
    if commands.wheels is None and not (commands.ptz or commands.carts or commands.tripods):
        return None
    wheels = None if commands.wheels is None else [float(commands.wheels.v_m_s), float(commands.wheels.omega_rad_s)]
    ptz = {name: [float(c.pan_rad), float(c.tilt_rad), None if c.hfov_deg is None else float(c.hfov_deg)]
           for name, c in sorted(commands.ptz.items())}
    encoded: dict[str, Any] = {"wheels": wheels, "ptz": ptz}
    if commands.carts:
        encoded["carts"] = {name: [float(c.v_m_s), float(c.omega_rad_s)] for name, c in sorted(commands.carts.items())}
    if commands.tripods:
        encoded["tripods"] = {name: [float(c.x_m), float(c.y_m), float(c.z_m), float(c.yaw_rad), float(c.tilt_rad),
                                     None if c.hfov_deg is None else float(c.hfov_deg)]
                              for name, c in sorted(commands.tripods.items())}
    return encoded


# -- writing ----------------------------------------------------------------------------------------------------------
class StreamWriter:
    """Writes a live run's stream into a hidden staging folder next to `folder`; `close` moves it into place, so a
    folder that exists is complete. `folder` must be new or empty (checked before the run: `check_cache_dir`)."""

    def __init__(self, folder: Path, header: Mapping[str, Any]) -> None:
        self.folder = Path(folder)
        self.stage = self.folder.parent / f".{self.folder.name}.staging-{os.getpid()}"
        shutil.rmtree(self.stage, ignore_errors=True)
        self.stage.mkdir(parents=True)
        self.header = dict(header)
        self.chunks: list[str] = []
        self.commands: list[list[Any]] = []
        self._records: list[dict[str, Any]] = []
        self._blob = _Blob()

    def record(self, step: int, obs: Observation, truth: Any | None) -> None:
        self._records.append({"step": step, "obs": encode_observation(obs, self._blob),
                              "truth": None if truth is None else encode_truth(truth, self._blob)})
        if len(self._records) >= RECORDS_PER_CHUNK:
            self._flush()

    def command(self, step: int, commands: Commands) -> None:
        doc = encode_commands(commands)
        if doc is not None:
            self.commands.append([step, doc])

    def _flush(self) -> None:
        if not self._records:
            return
        name = f"chunk_{len(self.chunks):05d}"
        (self.stage / f"{name}.bin").write_bytes(self._blob.buffer.getvalue())
        (self.stage / f"{name}.json").write_text(json.dumps({"records": self._records}, separators=(",", ":")))
        self.chunks.append(name)
        self._records, self._blob = [], _Blob()

    def close(self, **summary: Any) -> None:
        """Write the last chunk and the manifest (with `summary`: steps, delivered, expected, motion metrics) and
        move the folder into place."""
        self._flush()
        write_json(self.stage / "manifest.json", {"format": FORMAT, "version": VERSION, **self.header, **summary,
                                                  "chunks": self.chunks, "commands": self.commands})
        if self.folder.exists():
            shutil.rmtree(self.folder)  # new or empty, or --force (checked before the run)
        os.replace(self.stage, self.folder)

    def abort(self) -> None:
        shutil.rmtree(self.stage, ignore_errors=True)


# -- reading ----------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class Record:
    step: int
    obs: Observation
    truth: dict[str, Any] | None  # arrays decoded; Truth is built by the runner (it needs the world's geom classes)


class StreamReader:
    """A cache folder: its manifest, checked against a run, and its records in step order."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        manifest = self.folder / "manifest.json"
        if not manifest.is_file():
            raise CacheError(str(self.folder), "--from-cache", "no manifest.json: not a stream cache (make one "
                             "with `rigbench run SCENARIO --cache DIR`)")
        try:
            self.manifest = json.loads(manifest.read_text())
        except (OSError, ValueError) as exc:
            raise CacheError(str(manifest), "manifest.json", f"unreadable: {exc}") from None
        if self.manifest.get("format") != FORMAT or self.manifest.get("version") != VERSION:
            raise CacheError(str(manifest), "format", f"expected {FORMAT} version {VERSION}, found "
                             f"{self.manifest.get('format')!r} version {self.manifest.get('version')!r}")
        for name in ("observation", "truth", "steps", "chunks", "delivered", "expected", "motion_metrics",
                     "commands"):
            if name not in self.manifest:
                raise CacheError(str(manifest), name, "missing from the manifest")
        self.commands = {int(step): doc for step, doc in self.manifest["commands"]}

    def check(self, key: Mapping[str, Any], truth: Mapping[str, bool]) -> None:
        """Raise CacheError naming every field in which the cache was made from another run, and any truth the
        scorer needs that the cache lacks."""
        where = str(self.folder / "manifest.json")
        diffs = differences(self.manifest["observation"], dict(key))
        if diffs:
            raise CacheError(where, "observation", "the cache was made from another run, so its frames are not "
                             "this scenario's: " + "; ".join(diffs))
        missing = [k for k, needed in truth.items() if needed and not self.manifest["truth"].get(k)]
        if missing:
            raise CacheError(where, "truth", f"this run's scorer needs {', '.join(missing)}, which the cache does "
                             "not hold (record it again with this scorer or recording)")

    def records(self) -> Iterator[Record]:
        for name in self.manifest["chunks"]:
            blob = (self.folder / f"{name}.bin").read_bytes()
            doc = json.loads((self.folder / f"{name}.json").read_text())
            for r in doc["records"]:
                yield Record(int(r["step"]), decode_observation(r["obs"], blob),
                             None if r["truth"] is None else _decode_tree(r["truth"], blob))


def _array(ref: Mapping[str, Any], blob: bytes) -> np.ndarray:
    offset, size = ref["@"]
    dtype = np.dtype(ref["dtype"])
    if dtype.kind not in "biuf":  # a numeric type named by numpy's string: never an object array
        raise ValueError(f"a stream cache holds numeric arrays only, not {dtype}")
    # bytearray: a writable array, as the live run's are
    raw = bytearray(zstd.decompress(blob[offset:offset + size]))
    return np.frombuffer(raw, dtype).reshape(ref["shape"])


def _decode_tree(doc: Any, blob: bytes) -> Any:
    if isinstance(doc, dict):
        if "@" in doc:
            return _array(doc, blob)
        return {k: _decode_tree(v, blob) for k, v in doc.items()}
    return doc


def decode_observation(doc: Mapping[str, Any], blob: bytes) -> Observation:
    frames = {}
    for name, f in doc["frames"].items():
        depth = None if f["depth_m"] is None else _array(f["depth_m"], blob)
        frames[name] = Frame(int(f["index"]), float(f["stamp_s"]), name, CameraIntrinsics(**f["intrinsics"]),
                             _array(f["image"], blob), depth)
    odometry = None
    if doc["odometry"] is not None:
        o = doc["odometry"]
        stamp, left, right = o["encoders"]
        odometry = OdometryReading(float(o["stamp_s"]), Pose2D(*o["pose"]), EncoderReading(stamp, int(left),
                                                                                           int(right)))
    ranges = {name: RangeScan(float(r["stamp_s"]), r["device"], _array(r["angles_rad"], blob),
                              _array(r["ranges_m"], blob), float(r["max_range_m"]))
              for name, r in doc["ranges"].items()}
    return Observation(float(doc["stamp_s"]), int(doc["tick"]), frames, odometry, ranges)

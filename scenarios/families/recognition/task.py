"""The recognition part of a scenario file: the `recognition` section and what it resolves to (paper 003).

Light on purpose (pydantic; the object catalogue only when a file is checked): the loader validates with it before
anything is built. What the section says:
- `camera`: the RGB-D sensor the method reads (an `xtion` preset camera, or any camera with depth).
- `objects`: the object set of the view database (kinds of sim/objects.py); default all twenty.
- `layout`: `orbits` places one object of each kind in `orbit.kinds` on a grid and scripts a route that circles each
  from a seeded start bearing (paper 003, III-B); `given` takes the file's top-level `objects:` as placed, moved by
  the seeded jitter (III-C: a room of objects).
- `drive`: `script` (the scenario's motion), or the closed loop: `active` (the host picks the orbit direction that
  best separates its two leading hypotheses) or `forward` (the same host, always forward: the baseline at the same
  path budget).
- `database`: views per object and their distance (8 at 1.5 m in the paper), or a prebuilt file.
- `method`: the method's parameters (K, epsilon_1, epsilon_2, the tracker's gate).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families.base import LoadOptions, Section
from rigbench.scenarios.spec import Bool, Float, Int, ScenarioSpec
from rigbench.sim.assets import scene_path


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class OrbitSpec(_Strict):
    """Paper 003, III-B: each object partially circled from a random start at 0.35 +- 0.1 m/s, 5 to 30 frames."""

    kinds: tuple[str, ...] | None = Field(None, description="the objects circled, in route order; default: `objects`")
    radius_m: Float = Field(1.5, gt=0.8, le=3.0, description="circle radius (the database distance by default)")
    radius_jitter_m: Float = Field(0.1, ge=0, le=0.5, description="per pass: radius += U(-j, j)")
    speed_m_s: Float = Field(0.35, gt=0, le=1.0)
    speed_jitter_m_s: Float = Field(0.1, ge=0, le=0.3, description="per run: speed += U(-j, j)")
    min_observations: Int = Field(5, ge=1, le=200, description="frames per pass, drawn uniformly in [min, max]")
    max_observations: Int = Field(30, ge=1, le=200)
    spacing_m: Float = Field(5.0, ge=4.0, le=20.0, description="grid spacing between the objects")
    columns: Int = Field(5, ge=1, le=20)


class PlacementJitterSpec(_Strict):
    """layout `given`: each object moved by up to `xy_m` and turned by up to `yaw_deg`, from the seed."""

    xy_m: Float = Field(0.0, ge=0, le=1.0)
    yaw_deg: Float = Field(0.0, ge=0, le=180)


class DatabaseSpec(_Strict):
    views: Int = Field(8, ge=2, le=72, description="views per object, equally spaced bearings (paper: 8)")
    distance_m: Float = Field(1.5, gt=0.8, le=3.0, description="sensor distance of the views (paper: 1.5 m)")
    file: str | None = Field(None, description="a prebuilt database (.npz); default: built and cached on demand")


class MethodSpec(_Strict):
    """The method's parameters (algorithms/recognition/pipeline.py documents each)."""

    k_neighbours: Int = Field(10, ge=1, le=10_000, description="K of the K-NN (eq. 6); at most the database's views")
    epsilon_1: Float = Field(1e-3, gt=0, lt=1, description="unlikely transition within an object (eq. 5)")
    epsilon_2: Float = Field(1e-4, gt=0, lt=1, description="observation probability outside the K neighbours (eq. 6)")
    likelihood_floor: Float = Field(1e-3, gt=0, lt=1, description="eq. 2 as a probability: clip(1 - d/d_max, floor, 1)")
    normaliser: Literal["neighbours", "database"] = Field("neighbours", description="eq. 2's d_max: twice the K-th "
                                                          "neighbour's distance, or the paper's database maximum")
    gate_m: Float = Field(0.5, gt=0, le=5, description="tracker: a centroid this close to a track updates it")


class ActiveSpec(_Strict):
    decide_after: Int = Field(3, ge=1, le=100, description="observations of a pass before the host first decides")


class RecognitionSpec(_Strict):
    camera: str = "rgbd"
    objects: tuple[str, ...] | None = Field(None, description="the database's object kinds; default: all twenty")
    layout: Literal["orbits", "given"] = "given"
    drive: Literal["script", "active", "forward"] = "script"
    orbit: OrbitSpec = OrbitSpec()
    jitter: PlacementJitterSpec = PlacementJitterSpec()
    database: DatabaseSpec = DatabaseSpec()
    method: MethodSpec = MethodSpec()
    active: ActiveSpec = ActiveSpec()
    min_track_observations: Int = Field(5, ge=1, le=1000, description="tracks shorter than this are not scored "
                                        "(the paper's passes have 5 to 30 frames)")
    curve_max_observations: Int = Field(30, ge=1, le=1000, description="Fig. 5's x axis")
    write_tracks: Bool = True


SECTIONS: dict[str, Section] = {"recognition": Section(RecognitionSpec, required=True)}


def object_set(spec: ScenarioSpec) -> tuple[str, ...]:
    """The kinds of the view database, in database order."""
    from rigbench.sim.objects import OBJECT_KINDS

    rec = spec.recognition
    return tuple(rec.objects) if rec.objects is not None else tuple(OBJECT_KINDS)


def orbit_kinds(spec: ScenarioSpec) -> tuple[str, ...]:
    rec = spec.recognition
    return tuple(rec.orbit.kinds) if rec.orbit.kinds is not None else object_set(spec)


def scene_has_floor(scene: str) -> bool:
    """A plane geom in the scene's worldbody at height 0: what segmentation calibrates on (paper 003, II-B step 0)."""
    root = ET.parse(scene_path(scene)).getroot()
    for worldbody in root.iter("worldbody"):
        for geom in worldbody.findall("geom"):
            pos = [float(v) for v in (geom.get("pos") or "0 0 0").split()]
            if geom.get("type") == "plane" and abs(pos[2] if len(pos) > 2 else 0.0) < 1e-6:
                return True
    return False


def validate(spec: ScenarioSpec, file: str, options: LoadOptions) -> None:
    rec = spec.recognition
    if rec is None:
        raise ScenarioError(file, "recognition", "the recognition scorer needs a `recognition:` section "
                            "(at least `camera:` naming the RGB-D sensor)")
    from rigbench.sim.objects import OBJECT_KINDS

    cameras = {c.name: c for c in spec.cameras}
    camera = cameras.get(rec.camera)
    if camera is None:
        raise ScenarioError(file, "recognition.camera", f"no camera {rec.camera!r} among `cameras:` "
                            f"({', '.join(cameras) or 'none'})")
    if camera.preset != "xtion" and not camera.depth:
        raise ScenarioError(file, "recognition.camera", f"camera {rec.camera!r} has no depth: use the xtion preset")
    if spec.world.robot is None:
        raise ScenarioError(file, "world.robot", "recognition needs a robot carrying the RGB-D sensor")
    if not scene_has_floor(spec.world.scene):
        raise ScenarioError(file, "world.scene", f"scene {spec.world.scene!r} has no floor (a plane geom at z = 0): "
                            "the segmentation calibrates on it")
    for field, kinds in (("recognition.objects", rec.objects), ("recognition.orbit.kinds", rec.orbit.kinds)):
        for i, kind in enumerate(kinds or ()):
            if kind not in OBJECT_KINDS:
                raise ScenarioError(file, f"{field}[{i}]", f"no object kind {kind!r}; kinds: {', '.join(OBJECT_KINDS)}")
        if kinds is not None and len(set(kinds)) != len(kinds):
            raise ScenarioError(file, field, "an object kind is listed twice")
    known = set(object_set(spec))
    for i, kind in enumerate(rec.orbit.kinds or ()):
        if kind not in known:
            raise ScenarioError(file, f"recognition.orbit.kinds[{i}]", f"{kind!r} is not in the database's objects")
    n_states = len(known) * rec.database.views
    if rec.method.k_neighbours > n_states:
        raise ScenarioError(file, "recognition.method.k_neighbours", f"K = {rec.method.k_neighbours} is larger than "
                            f"the database ({len(known)} objects x {rec.database.views} views = {n_states})")
    if rec.orbit.min_observations > rec.orbit.max_observations:
        raise ScenarioError(file, "recognition.orbit.min_observations", "must not exceed max_observations")
    if rec.drive != "script" and rec.layout != "orbits":
        raise ScenarioError(file, "recognition.drive", f"drive {rec.drive!r} circles objects: it needs layout `orbits`")
    if rec.layout == "given":
        if not spec.objects:
            raise ScenarioError(file, "objects", "layout `given` needs objects placed in the file (`objects:`)")
        for i, obj in enumerate(spec.objects):
            if obj.kind in OBJECT_KINDS and obj.kind not in known:
                raise ScenarioError(file, f"objects[{i}].kind", f"{obj.kind!r} is not in the database's objects "
                                    "(recognition.objects): it could never be recognised")
    else:
        if spec.objects:
            raise ScenarioError(file, "objects", "layout `orbits` places the objects itself; remove `objects:`")
        if rec.drive == "script" and spec.motion.kind != "stand":
            raise ScenarioError(file, "motion", "layout `orbits` scripts its own route; leave `motion:` out")
    if rec.database.file is not None:
        path = Path(rec.database.file)
        if not path.is_file():
            raise ScenarioError(file, "recognition.database.file", f"no view database at {path}")
        from rigbench.algorithms.recognition.database import DatabaseError, ViewDatabase
        from rigbench.scenarios.families.recognition.keys import database_key

        try:
            ViewDatabase.load(path, expected=database_key(spec))
        except DatabaseError as exc:
            raise ScenarioError(file, "recognition.database.file", str(exc)) from None

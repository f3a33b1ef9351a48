"""The offline stage of a recognition run: the seeded layout, and the view database (built once, then cached)."""

from __future__ import annotations

import fcntl
from pathlib import Path

from rigbench.algorithms.recognition.database import DatabaseError, ViewDatabase
from rigbench.scenarios.cameras import camera_spec
from rigbench.scenarios.families.recognition.keys import camera_entry, database_key, database_path
from rigbench.scenarios.families.recognition.layout import jittered, orbit_plan
from rigbench.scenarios.families.recognition.task import object_set, orbit_kinds
from rigbench.scenarios.spec import MotionSpec, ScenarioSpec


def layout(spec: ScenarioSpec, seed: int) -> ScenarioSpec:
    """The spec with this seed's objects (and, for scripted orbits, the route and the start pose) filled in."""
    rec = spec.recognition
    if rec.layout == "given":
        return spec.model_copy(update={"objects": jittered(spec, seed)})
    plan = orbit_plan(spec, seed, orbit_kinds(spec), camera_spec(camera_entry(spec)).rate_hz)
    world = spec.world.model_copy(update={"spawn": plan.start_pose})
    update = {"objects": plan.objects, "world": world}
    if rec.drive == "script":
        update["motion"] = MotionSpec(kind="waypoints", waypoints=[list(p) for p in plan.waypoints_xy],
                                      speed_m_s=plan.speed_m_s)
    return spec.model_copy(update=update)


def ensure_database(spec: ScenarioSpec) -> Path:
    """The scenario's view database: the file it names (checked at load), else the cached one for its key, built
    when absent or unreadable. A lock file serialises builders of the same key (two batch workers)."""
    path = database_path(spec)
    if spec.recognition.database.file is not None:
        return path
    key = database_key(spec)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            ViewDatabase.load(path, expected=key)
            return path
        except DatabaseError:
            pass
        from rigbench.scenarios.families.recognition.database_build import build_database

        build_database(spec, object_set(spec), key, path)
    return path


def prepare(spec: ScenarioSpec, seed: int) -> ScenarioSpec:
    ensure_database(spec)
    return layout(spec, seed)

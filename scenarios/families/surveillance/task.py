"""The surveillance part of a scenario file: the `surveillance` section (paper 002) and its checks.

Light on purpose (pydantic only): the loader validates with it before anything is built. What the section says:
- `cameras`: the fixed cameras the tracker watches (world-mounted or on a scene's mount site); the first is the one
  scored in the image and the one that steers a PTZ camera.
- `area_of_interest_xy_m`: the operator's area of interest on the ground (a polygon, metres, world frame): the
  tracker is configured with it, and the truth labels a person inside it `in_area_of_interest`.
- `loiter_after_s`, `loiter_radius_m`: the operator's definition of loitering (paper 002 gives none): a person who
  has stayed within the radius that long. One definition for the classifier and the truth.
- `alert_from`: the least urgent activity (Table 1) an operator is alerted to.
- `markers`: the name prefix of the scene's ground markers (section 3.2.1's calibration): their measured positions
  and their pixels in the camera's view of the empty scene give each camera's homography; or `homography` gives
  one camera's image-to-ground matrix directly (a user's own calibration).
- `ptz`: the dual camera (section 6): the PTZ camera the first fixed camera steers.
- `tracker`: overrides of the tracker's parameters (algorithms/tracking/pipeline.py).
- `placement`: camera placement (sections 4-5): the first camera's tracks give the paths, and the cameras on the
  world's carts or tripods are placed to observe them, in rounds (a round observes, places, and is verified).
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from rigbench.algorithms.types import Activity
from rigbench.scenarios.errors import ScenarioError
from rigbench.scenarios.families.base import LoadOptions, Section
from rigbench.scenarios.spec import Bool, Coord, Float, ScenarioSpec


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class PtzSpec(_Strict):
    camera: str = Field(description="a `ptz_vcc50i` camera entry")
    fill_fraction: Float = Field(0.8, gt=0.05, le=1.0, description="of the PTZ image the person should fill")
    lead_by_slew_time: Bool = Field(False, description="aim where the track will be when the head arrives (ours; "
                                    "the paper aims at the current position)")


class RoundSpec(_Strict):
    observe_s: tuple[Float, Float] = Field(description="the window whose tracks give this round's paths")
    verify_s: tuple[Float, Float] = Field(description="the window the placed cameras are scored in")


class PlacementSpec(_Strict):
    mounts: tuple[str, ...] = Field(min_length=1, max_length=8, description="world.mounts to place, in order")
    cameras: tuple[str, ...] = Field(min_length=1, max_length=8, description="the camera on each mount")
    form: Literal["2d", "3d"] = Field("2d", description="section 4's (x, y, yaw) or section 5's (+ z, tilt)")
    region_xy_m: tuple[tuple[tuple[Coord, Coord], ...], ...] = Field(
        min_length=1, max_length=16, description="where a mount may stand: polygons on the ground, metres")
    exclude_xy_m: tuple[tuple[tuple[Coord, Coord], ...], ...] = Field(
        (), max_length=64, description="polygons inside the region where no mount may stand (furniture, trees)")
    rounds: tuple[RoundSpec, ...] = Field(min_length=1, max_length=4)
    min_path_length_m: Float = Field(2.0, gt=0, le=100, description="shorter straight runs are dropped (5.4)")
    heights_m: tuple[Float, ...] = Field((1.4, 1.5, 1.6), min_length=1, max_length=16,
                                         description="3-D form: the tripods' heights (5.4: 1.4 to 1.6 m)")
    delta_deg: Float = Field(0.0, ge=0, le=90, description="3-D form: section 5.3's delta (0: side view)")
    path_height_m: Float = Field(1.0, ge=0, le=3, description="3-D form: the paths' height (5.4: 1 m)")


class SurveillanceSpec(_Strict):
    cameras: tuple[str, ...] = Field(min_length=1, max_length=8)
    area_of_interest_xy_m: tuple[tuple[Coord, Coord], ...] = Field((), max_length=64)
    loiter_after_s: Float = Field(10.0, gt=0, le=600)
    loiter_radius_m: Float = Field(2.0, gt=0, le=20)
    alert_from: str = "running"
    markers: str = Field("marker_", pattern=r"^[A-Za-z0-9_]+$")
    homography: tuple[tuple[Float, Float, Float], tuple[Float, Float, Float], tuple[Float, Float, Float]] | None = \
        Field(None, description="image (px) to ground (m) of the first camera, instead of the markers")
    ptz: PtzSpec | None = None
    placement: PlacementSpec | None = None
    tracker: dict[str, Any] = Field(default_factory=dict)


SECTIONS: dict[str, Section] = {"surveillance": Section(SurveillanceSpec, required=True)}

# A homography whose normalised condition number exceeds this maps the image onto a line or a point: refused.
MAX_CONDITION = 1e8


def check_homography(file: str, field: str, H: Any) -> np.ndarray:
    M = np.asarray(H, np.float64)
    if M.shape != (3, 3) or not np.all(np.isfinite(M)):
        raise ScenarioError(file, field, "expected 3 x 3 finite numbers")
    s = np.linalg.svd(M / np.abs(M).max(), compute_uv=False) if np.abs(M).max() > 0 else np.zeros(3)
    if s[-1] <= 0 or s[0] / s[-1] > MAX_CONDITION:
        raise ScenarioError(file, field, "a singular homography (it maps the image onto a line or a point); "
                            "expected an invertible image-to-ground matrix")
    return M


def _polygon_area_m2(points: tuple[tuple[float, float], ...]) -> float:
    xy = np.asarray(points, np.float64)
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def validate(spec: ScenarioSpec, file: str, options: LoadOptions) -> None:
    section: SurveillanceSpec = spec.surveillance
    cameras = {c.name: c for c in spec.cameras}
    for i, name in enumerate(section.cameras):
        cam = cameras.get(name)
        if cam is None:
            raise ScenarioError(file, f"surveillance.cameras[{i}]", f"no camera {name!r} among `cameras:` "
                                f"({', '.join(cameras) or 'none'})")
        if cam.preset is not None or cam.kind != "rgb":
            raise ScenarioError(file, f"surveillance.cameras[{i}]", f"camera {name!r} must be an rgb camera given "
                                "in full (the tracker's colour frames), not a preset")
    if len(set(section.cameras)) != len(section.cameras):
        raise ScenarioError(file, "surveillance.cameras", "a camera is listed twice")
    aoi = section.area_of_interest_xy_m
    if aoi and (len(aoi) < 3 or _polygon_area_m2(aoi) < 1e-3):
        raise ScenarioError(file, "surveillance.area_of_interest_xy_m", "expected a polygon of at least three "
                            "corners enclosing an area (or none)")
    try:
        Activity.parse(section.alert_from)
    except ValueError as e:
        raise ScenarioError(file, "surveillance.alert_from", str(e)) from None
    if section.homography is not None:
        check_homography(file, "surveillance.homography", section.homography)
    _check_tracker(file, section.tracker)
    if (section.ptz is not None) != (spec.scorer == "dual_camera"):
        raise ScenarioError(file, "surveillance.ptz", "the dual camera (a `ptz:` section) is scored by "
                            "`scorer: dual_camera`, and that scorer needs one")
    if (section.placement is not None) != (spec.scorer == "placement"):
        raise ScenarioError(file, "surveillance.placement", "camera placement (a `placement:` section) is scored by "
                            "`scorer: placement`, and that scorer needs one")
    if section.placement is not None:
        _check_placement(spec, file, section.placement, cameras)
    if section.ptz is not None:
        cam = cameras.get(section.ptz.camera)
        if cam is None or cam.preset != "ptz_vcc50i":
            raise ScenarioError(file, "surveillance.ptz.camera", f"expected a `ptz_vcc50i` camera among `cameras:`, "
                                f"got {section.ptz.camera!r}")



def _check_tracker(file: str, given: dict[str, Any]) -> None:
    """`tracker:` names stages and their parameters (the dataclasses of algorithms/tracking/), numbers or flags."""
    import dataclasses

    from rigbench.scenarios.families.surveillance.host import STAGES

    for stage, values in given.items():
        if stage not in STAGES:
            raise ScenarioError(file, f"surveillance.tracker.{stage}", f"unknown stage; expected one of "
                                f"{', '.join(STAGES)}")
        if not isinstance(values, dict):
            raise ScenarioError(file, f"surveillance.tracker.{stage}", "expected a mapping of parameters")
        names = {f.name for f in dataclasses.fields(STAGES[stage])} - {"loiter_time_s", "loiter_radius_m",
                                                                        "alert_level"}
        for key, value in values.items():
            if key not in names:
                raise ScenarioError(file, f"surveillance.tracker.{stage}.{key}", f"unknown parameter; expected one "
                                    f"of {', '.join(sorted(names))}")
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ScenarioError(file, f"surveillance.tracker.{stage}.{key}", f"expected a number, got {value!r}")


def _check_placement(spec: ScenarioSpec, file: str, placement: PlacementSpec, cameras: dict[str, Any]) -> None:
    from rigbench.algorithms.placement import RegionError, Search2D, Search3D

    where = "surveillance.placement"
    mounts = {m.name: m for m in spec.world.mounts}
    if len(placement.cameras) != len(placement.mounts):
        raise ScenarioError(file, f"{where}.cameras", f"expected one camera per mount ({len(placement.mounts)}), "
                            f"got {len(placement.cameras)}")
    kinds = set()
    for i, (mount, camera) in enumerate(zip(placement.mounts, placement.cameras)):
        m = mounts.get(mount)
        if m is None:
            raise ScenarioError(file, f"{where}.mounts[{i}]", f"no mount {mount!r} among world.mounts "
                                f"({', '.join(mounts) or 'none'})")
        kinds.add(m.kind)
        site = f"{mount}_mast" if m.kind == "cart" else f"{mount}_head"
        cam = cameras.get(camera)
        if cam is None or cam.mount != site or cam.preset is not None:
            raise ScenarioError(file, f"{where}.cameras[{i}]", f"expected a camera given in full with mount: {site} "
                                f"among `cameras:`, got {camera!r}")
    if len(set(placement.mounts)) != len(placement.mounts):
        raise ScenarioError(file, f"{where}.mounts", "a mount is listed twice")
    if len(kinds) > 1:
        raise ScenarioError(file, f"{where}.mounts", "expected carts only or tripods only")
    if placement.form == "3d" and kinds != {"tripod"}:
        raise ScenarioError(file, f"{where}.form", "the 3-D form places tripods (height and tilt); carts keep "
                            "their mast's height: use form 2d")
    try:
        # The search's candidates: a region whose every grid point is excluded has nowhere to put a camera.
        spacing_m = Search2D().spacing_m if placement.form == "2d" else Search3D(focal_px=(1.0,)).spacing_m
        feasible_region(placement).grid(spacing_m)
    except RegionError as e:
        field = "exclude_xy_m" if "excluded_xy_m" in str(e) else "region_xy_m"
        raise ScenarioError(file, f"{where}.{field}", str(e).split(": ", 1)[-1]) from None
    end = 0.0
    for i, r in enumerate(placement.rounds):
        (o0, o1), (v0, v1) = r.observe_s, r.verify_s
        if not (end <= o0 < o1 < v0 < v1 <= spec.duration_s):
            raise ScenarioError(file, f"{where}.rounds[{i}]", f"expected the previous round's end ({end:g} s) <= "
                                f"observe start < observe end < verify start < verify end <= duration_s "
                                f"({spec.duration_s:g} s), got observe {list(r.observe_s)}, verify {list(r.verify_s)}")
        end = v1


def feasible_region(placement: PlacementSpec):
    """The section's region as algorithms/placement's FeasibleRegion."""
    from rigbench.algorithms.placement import FeasibleRegion

    return FeasibleRegion(tuple(np.asarray(p, np.float64) for p in placement.region_xy_m),
                          tuple(np.asarray(p, np.float64) for p in placement.exclude_xy_m))

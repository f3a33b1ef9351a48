"""Range sensors by ray casting: the SICK LMS200 laser, the robot's sonar ring and the Guidance units' ultrasonic
sensors (SICK LMS200: Player and ARIA drivers; sonar rings: ARIA parameter files, in sim/robot_spec.py;
ultrasonic: Guidance SDK docs).

Rays come from the sensor sites of the robot MJCF and are cast with mujoco.mj_multiRay against the visible geom
groups (0-2: what the cameras see), skipping every geom of the robot itself. Noise is seeded Gaussian, applied to
the true range, then quantised to the device's resolution. Readings with no return, or outside the device's range,
are NaN (the devices report a maximum value or -1; RangeScan's contract is NaN).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.types import RangeScan

if TYPE_CHECKING:
    from rigbench.sim.world import World

# Geom groups a ray can hit: the rendered ones (MuJoCo's default visible groups 0, 1, 2). Groups 3-5 hold
# invisible helpers (mass-only geoms, sites' helpers) that a real beam would not meet either.
VISIBLE_GEOM_GROUPS = (1, 1, 1, 0, 0, 0)
# A re-cast starts this far past the robot geom it hit, so it does not hit the same surface again.
_RECAST_EPS_M = 1e-6
_MAX_RECASTS = 8


class RangeSensorError(ValueError):
    """A range sensor the world cannot provide: no robot, or a missing sensor site."""


@dataclass(frozen=True, slots=True)
class LaserParams:
    """SICK LMS200 in mm mode: 181 beams over 180 deg (1 deg), 0.2 - 8.19 m, sigma about 5 mm (est.)."""

    beams: int = 181
    fov_deg: float = 180.0
    min_range_m: float = 0.2
    max_range_m: float = 8.19
    sigma_m: float = 0.005  # est.
    resolution_m: float = 0.001  # mm mode
    rate_hz: float = 10.0  # 5 - 10 Hz over a Pioneer's 38.4 kbaud link (75 Hz at 500 kbaud)

    @classmethod
    def noise_off(cls) -> "LaserParams":
        """True ranges: no noise and no quantisation (the range limits still apply)."""
        return cls(sigma_m=0.0, resolution_m=0.0)


@dataclass(frozen=True, slots=True)
class SonarParams:
    """Pioneer sonar ring (Polaroid-type transducers): max 4.335 m (ARIA), mm units.

    The beam is modelled as a horizontal fan of `cone_rays` rays over +-`cone_half_angle_deg` about the site's +x,
    and the reading is the nearest return, as an echo sonar reports the first echo in its cone. The fan is kept
    horizontal: a smooth floor reflects specularly away from the transducer and gives no echo, whereas a vertical
    spread would hit it a metre or two ahead.
    """

    min_range_m: float = 0.1  # est.
    max_range_m: float = 4.335
    sigma_m: float = 0.01  # est.
    resolution_m: float = 0.001
    cone_half_angle_deg: float = 7.5  # ~15 deg full beam (est.)
    cone_rays: int = 5
    rate_hz: float = 10.0

    @classmethod
    def noise_off(cls) -> "SonarParams":
        return cls(sigma_m=0.0, resolution_m=0.0)


@dataclass(frozen=True, slots=True)
class UltrasonicParams:
    """Guidance unit ultrasonic: 0.1 - 8 m (est.), mm resolution, 20 Hz; the SDK's -1 (invalid) becomes NaN.

    One ray along the sensor axis by default (the beam width is not published); set a half angle and more rays for
    a fan as in SonarParams, in the plane of the unit's baseline.
    """

    min_range_m: float = 0.1
    max_range_m: float = 8.0
    sigma_m: float = 0.01  # est.
    resolution_m: float = 0.001
    cone_half_angle_deg: float = 0.0
    cone_rays: int = 1
    rate_hz: float = 20.0

    @classmethod
    def noise_off(cls) -> "UltrasonicParams":
        return cls(sigma_m=0.0, resolution_m=0.0)


class _RobotRayCaster:
    """Casts rays from points on the robot, ignoring the robot's own geoms."""

    def __init__(self, model: mujoco.MjModel, robot_body: str) -> None:
        self.model = model
        body_id = model.body(robot_body).id
        self._exclude_body = body_id
        # Every geom under the robot's root body (wheels, rig, PTZ head...) belongs to the robot.
        root = model.body_rootid[body_id]
        self._robot_geom = model.body_rootid[model.geom_bodyid] == root
        self._groups = np.array(VISIBLE_GEOM_GROUPS, dtype=np.uint8)

    def cast(self, data: mujoco.MjData, origin_m: npt.NDArray[np.float64], dirs: npt.NDArray[np.float64],
             cutoff_m: float) -> npt.NDArray[np.float64]:
        """Distances along unit directions `dirs` (N, 3) from one world point; NaN where nothing is hit."""
        n = len(dirs)
        geom_id = np.full(n, -1, dtype=np.int32)
        dist = np.full(n, -1.0)
        vec = np.ascontiguousarray(dirs, dtype=np.float64).reshape(-1)
        mujoco.mj_multiRay(self.model, data, np.ascontiguousarray(origin_m, dtype=np.float64), vec, self._groups, 1,
                           self._exclude_body, geom_id, dist, None, n, cutoff_m)
        out = np.where(geom_id >= 0, dist, np.nan)
        for i in np.flatnonzero((geom_id >= 0) & self._robot_geom[np.maximum(geom_id, 0)]):
            out[i] = self._recast(data, origin_m, dirs[i], float(dist[i]), int(geom_id[i]), cutoff_m)
        return out

    def _recast(self, data: mujoco.MjData, origin_m: npt.NDArray[np.float64], direction: npt.NDArray[np.float64],
                travelled_m: float, hit_geom: int, cutoff_m: float) -> float:
        # The ray met another robot body (a wheel, the rig): continue past it, excluding that body.
        geom = np.full(1, -1, dtype=np.int32)
        for _ in range(_MAX_RECASTS):
            start = origin_m + (travelled_m + _RECAST_EPS_M) * direction
            d = mujoco.mj_ray(self.model, data, start, direction, self._groups, 1,
                              int(self.model.geom_bodyid[hit_geom]), geom)
            if geom[0] < 0 or d < 0:
                return math.nan
            travelled_m += _RECAST_EPS_M + d
            if not self._robot_geom[geom[0]]:
                return travelled_m if travelled_m <= cutoff_m else math.nan
            hit_geom = int(geom[0])
        return math.nan


def _measure(true_m: npt.NDArray[np.float64], *, sigma_m: float, resolution_m: float, min_m: float, max_m: float,
             rng: np.random.Generator) -> npt.NDArray[np.float64]:
    """Device reading from true ranges: Gaussian noise, quantisation, NaN outside [min, max] or without a return."""
    # Draw for every beam, returns or not, so one beam's visibility never shifts another's noise.
    noise = rng.standard_normal(true_m.shape) * sigma_m if sigma_m > 0 else np.zeros_like(true_m)
    reading = true_m + noise
    if resolution_m > 0:
        reading = np.round(reading / resolution_m) * resolution_m
    valid = np.isfinite(true_m) & (true_m >= min_m) & (true_m <= max_m)
    return np.where(valid, reading, np.nan)


def _fan(half_angle_deg: float, rays: int) -> npt.NDArray[np.float64]:
    if rays <= 1 or half_angle_deg <= 0:
        return np.zeros(1)
    return np.radians(np.linspace(-half_angle_deg, half_angle_deg, rays))


def _require_robot(world: World, what: str) -> tuple[str, str]:
    if world.names.robot is None or world.names.base_body is None:
        raise RangeSensorError(f"the {what} is carried by a robot, but this world has none (WorldConfig.robot)")
    return world.names.robot, world.names.base_body


def _site_id(model: mujoco.MjModel, name: str, what: str) -> int:
    site_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
    if site_id < 0:
        raise RangeSensorError(f"the {what} needs a site named {name!r} in the robot MJCF; there is none")
    return site_id


class Laser:
    """A 2D scanning laser at the robot's "laser" site; scans counter-clockwise starting from the right.

    Beam i has heading angles_rad[i] about the robot's up axis, measured from the site's +x. For a laser mounted
    upside down (the site's z pointing down, as on the PatrolBot) the physical sweep is clockwise; the scan is
    reported in the same counter-clockwise order all the same, as ARIA does for a flipped laser.
    """

    def __init__(self, world: World, params: LaserParams, rng: np.random.Generator, *, site: str = "laser",
                 device: str = "laser") -> None:
        prefix, base = _require_robot(world, "laser")
        self.world = world
        self.params = params
        self.device = device
        self._rng = rng
        self._site = _site_id(world.model, f"{prefix}{site}", "laser")
        self._base = world.model.body(base).id
        self._caster = _RobotRayCaster(world.model, base)
        half = 0.5 * math.radians(params.fov_deg)
        self.angles_rad = np.linspace(-half, half, params.beams)
        self.angles_rad.setflags(write=False)

    def true_ranges(self) -> npt.NDArray[np.float64]:
        """Noise-free ranges (N,), metres, NaN where nothing is within the maximum range."""
        data = self.world.data
        R_world_site = data.site_xmat[self._site].reshape(3, 3)
        up_world = data.xmat[self._base].reshape(3, 3)[:, 2]
        flip = -1.0 if float(R_world_site[:, 2] @ up_world) < 0 else 1.0
        dirs_site = np.stack([np.cos(self.angles_rad), flip * np.sin(self.angles_rad),
                              np.zeros_like(self.angles_rad)], axis=1)
        return self._caster.cast(data, data.site_xpos[self._site].copy(), dirs_site @ R_world_site.T,
                                 self.params.max_range_m)

    def scan(self, stamp_s: float) -> RangeScan:
        p = self.params
        ranges = _measure(self.true_ranges(), sigma_m=p.sigma_m, resolution_m=p.resolution_m, min_m=p.min_range_m,
                          max_m=p.max_range_m, rng=self._rng)
        return RangeScan(stamp_s, self.device, self.angles_rad.copy(), ranges, p.max_range_m)


class SonarRing:
    """The robot's sonar ring: one reading per "sonar_NN" site, the beam along each site's +x.

    angles_rad of the scan are the sonar headings in the base frame, in site order (ARIA's sonar numbering).
    """

    def __init__(self, world: World, params: SonarParams, rng: np.random.Generator, *, device: str = "sonar") -> None:
        prefix, base = _require_robot(world, "sonar ring")
        model = world.model
        self.world = world
        self.params = params
        self.device = device
        self._rng = rng
        self._sites = []
        while (i := mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{prefix}sonar_{len(self._sites):02d}")) >= 0:
            self._sites.append(i)
        if not self._sites:
            raise RangeSensorError(f"the sonar ring needs sites {prefix}sonar_00, sonar_01, ... in the robot MJCF")
        self._base = model.body(base).id
        self._caster = _RobotRayCaster(model, base)
        fan = _fan(params.cone_half_angle_deg, params.cone_rays)
        self._fan_dirs_site = np.stack([np.cos(fan), np.sin(fan), np.zeros_like(fan)], axis=1)

    @property
    def angles_rad(self) -> npt.NDArray[np.float64]:
        """Sonar headings in the base frame, (N,) radians."""
        data = self.world.data
        R_world_base = data.xmat[self._base].reshape(3, 3)
        x_base = np.array([R_world_base.T @ data.site_xmat[s].reshape(3, 3)[:, 0] for s in self._sites])
        return np.arctan2(x_base[:, 1], x_base[:, 0])

    def true_ranges(self) -> npt.NDArray[np.float64]:
        data = self.world.data
        out = np.empty(len(self._sites))
        for k, s in enumerate(self._sites):
            R_world_site = data.site_xmat[s].reshape(3, 3)
            d = self._caster.cast(data, data.site_xpos[s].copy(), self._fan_dirs_site @ R_world_site.T,
                                  self.params.max_range_m)
            out[k] = np.nanmin(d) if np.isfinite(d).any() else np.nan
        return out

    def scan(self, stamp_s: float) -> RangeScan:
        p = self.params
        ranges = _measure(self.true_ranges(), sigma_m=p.sigma_m, resolution_m=p.resolution_m, min_m=p.min_range_m,
                          max_m=p.max_range_m, rng=self._rng)
        return RangeScan(stamp_s, self.device, self.angles_rad, ranges, p.max_range_m)


class UltrasonicRanges:
    """The ultrasonic sensor of each Guidance unit (sites World.names.sonar_sites), beam along the site's +z.

    robots/guidance_unit.xml points its "sonar" site's +z where the unit's cameras look. Each unit gives its own
    one-beam RangeScan, device "<unit>/ultrasonic", angle 0 (the sensor axis).
    """

    def __init__(self, world: World, params: UltrasonicParams, rng: np.random.Generator) -> None:
        _, base = _require_robot(world, "Guidance rig")
        if not world.names.sonar_sites:
            raise RangeSensorError("the world's rig has no ultrasonic sites (WorldConfig.rig is None or has no units)")
        self.world = world
        self.params = params
        self._rng = rng
        self._sites = {unit: _site_id(world.model, name, f"{unit} ultrasonic")
                       for unit, name in world.names.sonar_sites.items()}
        self._caster = _RobotRayCaster(world.model, base)
        fan = _fan(params.cone_half_angle_deg, params.cone_rays)
        # Fan in the site's x-z plane (x is along the unit's baseline), about +z.
        self._fan_dirs_site = np.stack([np.sin(fan), np.zeros_like(fan), np.cos(fan)], axis=1)

    def true_ranges(self) -> dict[str, float]:
        data = self.world.data
        out = {}
        for unit, s in self._sites.items():
            R_world_site = data.site_xmat[s].reshape(3, 3)
            d = self._caster.cast(data, data.site_xpos[s].copy(), self._fan_dirs_site @ R_world_site.T,
                                  self.params.max_range_m)
            out[unit] = float(np.nanmin(d)) if np.isfinite(d).any() else math.nan
        return out

    def scan(self, stamp_s: float) -> dict[str, RangeScan]:
        """unit name -> one-beam RangeScan of device "<unit>/ultrasonic"."""
        p = self.params
        true = self.true_ranges()
        ranges = _measure(np.array(list(true.values())), sigma_m=p.sigma_m, resolution_m=p.resolution_m,
                          min_m=p.min_range_m, max_m=p.max_range_m, rng=self._rng)
        return {unit: RangeScan(stamp_s, f"{unit}/ultrasonic", np.zeros(1), np.array([r]), p.max_range_m)
                for unit, r in zip(true, ranges)}

"""The sensor suite: which sensors exist, when each is due, and turning rendered views into what a robot receives.

Every camera due at a physics step is rendered together through one TiledRenderer call. Noise is applied after
rendering from generators keyed by (scenario, seed, sensor). The suite returns an Observation (what a real robot gets)
and the Truth of the same instant (what only the simulator knows), separately.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from rigbench.algorithms.types import CameraCalibration, Frame, Observation, Pose2D, RangeScan
from rigbench.sim import depth as depth_models
from rigbench.sim.cameras import CameraSpec
from rigbench.sim.conventions import intrinsics_from_fovy
from rigbench.sim.ground_truth import GeomClasses, Truth, camera_poses, free_body_poses, people_truth
from rigbench.sim.odometry import EncoderParams, OdometryIntegrator, WheelEncoders
from rigbench.sim.ranges import Laser, LaserParams, SonarParams, SonarRing, UltrasonicParams, UltrasonicRanges
from rigbench.sim.render import TiledRenderer, ViewRequest
from rigbench.sim.rig import RigConfig
from rigbench.sim.robot_spec import ROBOT_SPECS
from rigbench.sim.schedule import Rate
from rigbench.sim.seeding import rng_for
from rigbench.sim.world import World

if TYPE_CHECKING:
    from rigbench.sim.people import People


# Sensor models run in this many threads at most (this machine's two cores; more would only contend).
SENSOR_MODEL_THREADS = 2


class _Derived(Mapping):
    """camera -> derive(segmentation[camera]), each computed when first read and kept."""

    def __init__(self, segmentation: Mapping[str, np.ndarray], derive: Callable[[np.ndarray], Any]) -> None:
        self._segmentation, self._derive, self._values = segmentation, derive, {}

    def __getitem__(self, name: str) -> Any:
        if name not in self._values:
            self._values[name] = self._derive(self._segmentation[name])
        return self._values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._segmentation)

    def __len__(self) -> int:
        return len(self._segmentation)


@dataclass(frozen=True, slots=True)
class SensorConfig:
    """Sensors beyond the cameras of the world config, and their noise."""

    encoders: EncoderParams = field(default_factory=EncoderParams)
    odometry_rate_hz: float = 50.0
    laser: bool = False
    laser_rate_hz: float = 10.0
    sonar: bool = False
    sonar_rate_hz: float = 10.0
    grey_noise_sigma: float = 1.0  # grey levels; camera read noise
    depth_params: depth_models.StereoParams | None = None  # None: derived from the rig
    xtion: depth_models.XtionParams = field(default_factory=depth_models.XtionParams)
    truth_segmentation: bool = False  # render segmentation for the scorer / recording
    # Segment each camera's every n-th frame only (its 1st, n+1-th, ...): what a recording that logs a fraction of
    # the frames needs. The segmentation pass costs about as much as the colour one.
    segmentation_every: int = 1
    # Render noise-free depth of every camera and keep the clean images, for oracles that need the true image motion.
    truth_depth: bool = False
    # Each person's truth (position, velocity, activity, box and visible fraction in every segmented camera) with the
    # frames that are segmented: about 2 ms per person and camera (sim/ground_truth.py people_truth).
    truth_people: bool = False


@dataclass(frozen=True, slots=True)
class _Camera:
    sensor: str
    rate: Rate
    request: ViewRequest
    kind: str  # "grey" | "rgb"
    depth_model: str | None  # "ideal" | "noisy" | "stereo" | "xtion" | None
    stereo_partner: str | None = None  # the right camera's sensor name, for stereo depth


def rendered_views(rig: RigConfig | None, cameras: Sequence[CameraSpec]) -> list[ViewRequest]:
    """Every image a sensor suite renders for this rig and these cameras, by sensor name: each rig unit's left
    camera, its right one when the rig renders it, and every other camera. The offscreen buffer is sized from it."""
    views = []
    if rig is not None:
        for unit in rig.units:
            views.append(ViewRequest(f"{unit}/left", rig.width_px, rig.height_px))
            if rig.renders_right(unit):
                views.append(ViewRequest(f"{unit}/right", rig.width_px, rig.height_px))
    views += [ViewRequest(c.name, c.width_px, c.height_px) for c in cameras]
    return views


def offscreen_size_for(rig: RigConfig | None, cameras: Sequence[CameraSpec]) -> tuple[int, int]:
    """(width, height) of the offscreen buffer the suite's renderer needs (a token buffer when nothing renders)."""
    views = rendered_views(rig, cameras)
    return TiledRenderer.offscreen_size(views) if views else (64, 64)


class SensorSuite:
    def __init__(self, world: World, sensors: SensorConfig, *, scenario: str, seed: int, render: bool = True) -> None:
        """render=False builds no renderer (and no GL context): a replay from a stream cache needs the suite's
        calibration, names and geom classes, never a frame."""
        self.world = world
        self.config = sensors
        dt = world.model.opt.timestep
        self._cameras: dict[str, _Camera] = {}
        rig = world.config.rig
        if rig is not None:
            self._add_rig(rig, dt, sensors)
        for spec in world.config.cameras:
            self._add_camera(spec, dt, sensors)
        self._rngs = {name: rng_for(scenario, seed, name) for name in self._cameras}
        self._classes = GeomClasses(world.model, world.names.robot)
        requests = [c.request for c in self._cameras.values()]
        self.renderer = TiledRenderer(world.model, requests) if requests and render else None
        self._odom_rate = Rate(sensors.odometry_rate_hz, dt)
        self._encoders = self._integrator = None
        self.robot_spec = ROBOT_SPECS[world.config.robot] if world.config.robot else None
        if self.robot_spec is not None:
            self._encoders = WheelEncoders(self.robot_spec, sensors.encoders, rng_for(scenario, seed, "encoders"),
                                           initial_angles_rad=world.wheel_angles_rad())
            # The firmware's odometry frame starts at the true spawn pose, so raw odometry and truth compare directly.
            self._integrator = OdometryIntegrator(self.robot_spec, world.base_pose2d(),
                                                  ticks_per_rev=self._encoders.ticks_per_rev)
        # Range devices: (name, rate, read(stamp) -> {scan name: RangeScan}).
        self._range_devices: list[tuple[str, Rate, Callable[[float], dict[str, RangeScan]]]] = []
        if sensors.laser and self.robot_spec is not None:
            laser = Laser(world, LaserParams(), rng_for(scenario, seed, "laser"))
            self._range_devices.append(("laser", Rate(sensors.laser_rate_hz, dt), lambda t: {"laser": laser.scan(t)}))
        if sensors.sonar and self.robot_spec is not None:
            sonar = SonarRing(world, SonarParams(), rng_for(scenario, seed, "sonar"))
            self._range_devices.append(("sonar", Rate(sensors.sonar_rate_hz, dt), lambda t: {"sonar": sonar.scan(t)}))
        if rig is not None and rig.ultrasonic:
            params = UltrasonicParams(max_range_m=rig.ultrasonic_max_range_m, rate_hz=rig.rate_hz)
            # One range per Guidance unit, named "<unit>/ultrasonic".
            ultrasonic = UltrasonicRanges(world, params, rng_for(scenario, seed, "ultrasonic"))
            self._range_devices.append(("ultrasonic", Rate(params.rate_hz, dt), ultrasonic.scan))
        self.delivered: dict[str, int] = {name: 0 for name in self.sensor_names()}
        # Wall seconds spent in capture(), by stage: drawing and reading back, the noise and depth models, the rest
        # (encoders, ranges, truth). The runner reports them per run (metrics.json `stages_s`).
        self.seconds: dict[str, float] = {"render": 0.0, "sensor_models": 0.0, "sensors_other": 0.0}
        # Threads for the per-camera noise models (numpy and OpenCV release the GIL in them); none on one core.
        self._pool_size = min(SENSOR_MODEL_THREADS, os.cpu_count() or 1)
        self._pool: ThreadPoolExecutor | None = None

    # -- construction -------------------------------------------------------------------------------------------
    def _add_rig(self, rig: RigConfig, dt: float, sensors: SensorConfig) -> None:
        for unit in rig.units:
            has_depth = unit in rig.depth_units
            stereo = has_depth and rig.depth_model == "stereo"
            left = f"{unit}/left"
            self._cameras[left] = _Camera(
                left, Rate(rig.rate_hz, dt),
                ViewRequest(self.world.names.cameras[left], rig.width_px, rig.height_px, grey=True,
                            depth=(has_depth and not stereo) or sensors.truth_depth,
                            segmentation=sensors.truth_segmentation),
                "grey", rig.depth_model if has_depth else None, f"{unit}/right" if stereo else None)
            if rig.renders_right(unit):
                right = f"{unit}/right"
                self._cameras[right] = _Camera(
                    right, Rate(rig.rate_hz, dt),
                    ViewRequest(self.world.names.cameras[right], rig.width_px, rig.height_px, grey=True),
                    "grey", None)

    def _add_camera(self, spec: CameraSpec, dt: float, sensors: SensorConfig) -> None:
        self._cameras[spec.name] = _Camera(
            spec.name, Rate(spec.rate_hz, dt),
            ViewRequest(self.world.names.cameras[spec.name], spec.width_px, spec.height_px,
                        grey=spec.kind == "grey", depth=spec.depth or sensors.truth_depth,
                        segmentation=sensors.truth_segmentation),
            spec.kind, "xtion" if spec.depth else None)

    # -- queries ------------------------------------------------------------------------------------------------
    def sensor_names(self) -> list[str]:
        names = list(self._cameras)
        if self._encoders is not None:
            names.append("odometry")
        names += [name for name, _, _ in self._range_devices]
        return names

    def expected(self, steps: int) -> dict[str, int]:
        """How many captures each sensor owes over `steps` physics steps."""
        out = {name: cam.rate.expected(steps) for name, cam in self._cameras.items()}
        if self._encoders is not None:
            out["odometry"] = self._odom_rate.expected(steps)
        out.update({name: rate.expected(steps) for name, rate, _ in self._range_devices})
        return out

    def calibration(self) -> dict[str, CameraCalibration]:
        """Nominal calibration as a calibration file would give it (from the model at rest)."""
        poses = camera_poses(self.world.model, self.world.data,
                             {c: self.world.names.cameras[c] for c in self._cameras})
        T_base_world = np.linalg.inv(self.world.T_world_base()) if self.world.names.base_body else np.eye(4)
        rig = self.world.config.rig
        out = {}
        for name, cam in self._cameras.items():
            fovy = float(self.world.model.cam_fovy[self.world.camera_id(name)])
            intr = intrinsics_from_fovy(fovy, width_px=cam.request.width_px, height_px=cam.request.height_px)
            baseline = rig.baseline_m if (rig is not None and name.endswith("/left")) else None
            out[name] = CameraCalibration(name, intr, T_base_world @ poses[name], cam.rate.rate_hz, baseline)
        return out

    def due_cameras(self, step: int) -> list[str]:
        return [name for name, cam in self._cameras.items() if cam.rate.due(step)]

    # -- capture ------------------------------------------------------------------------------------------------
    def capture(self, step: int, people: People | None = None) -> tuple[Observation, Truth | None]:
        """Read every sensor due at this physics step. Truth comes with any camera frame or odometry sample; with
        `people` (the scripts being played, updated to this instant) and `truth_people`, each person's truth too."""
        t0 = time.perf_counter()
        world = self.world
        stamp = world.time_s
        due = self.due_cameras(step)
        frames: dict[str, Frame] = {}
        segmentation: dict[str, np.ndarray] = {}
        clean: dict[str, np.ndarray] = {}
        true_depth: dict[str, np.ndarray] = {}
        if due and self.renderer is not None:
            # A stereo unit's right camera runs at the left's rate, so a stereo pair is always due together.
            segment = None
            if self.config.segmentation_every > 1:
                segment = [self._cameras[n].request.camera for n in due
                           if self.delivered[n] % self.config.segmentation_every == 0]
            by_camera = self.renderer.render(world.data, [self._cameras[n].request.camera for n in due],
                                             segmentation=segment)
            t_rendered = time.perf_counter()
            self.seconds["render"] += t_rendered - t0
            t0 = t_rendered
            views = {n: by_camera[self._cameras[n].request.camera] for n in due}
            self._models(due, views, frames, step, stamp)
            for name in due:
                if views[name].segmentation is not None:
                    segmentation[name] = views[name].segmentation
                if self.config.truth_depth:
                    clean[name] = views[name].image
                    if views[name].depth_m is not None:
                        true_depth[name] = views[name].depth_m
                self.delivered[name] += 1
            t_models = time.perf_counter()
            self.seconds["sensor_models"] += t_models - t0
            t0 = t_models
        odometry = None
        if self._encoders is not None and self._odom_rate.due(step):
            ticks = self._encoders.read(stamp, *world.wheel_angles_rad())
            odometry = self._integrator.update(ticks)
            self.delivered["odometry"] += 1
        ranges: dict[str, RangeScan] = {}
        for name, rate, read in self._range_devices:
            if rate.due(step):
                ranges.update(read(stamp))
                self.delivered[name] += 1
        obs = Observation(stamp, step, frames, odometry, ranges)
        truth = self.truth(step, segmentation, true_depth, clean, people) if (frames or odometry) else None
        self.seconds["sensors_other"] += time.perf_counter() - t0
        return obs, truth

    def _models(self, due: list[str], views: dict, frames: dict[str, Frame], step: int, stamp: float) -> None:
        """The sensor models of every due camera into `frames`, cameras in parallel: each draws from its own
        generator (and depth.py's per-thread scratch), so the numbers do not depend on the thread that runs them.
        Cameras that block-match against their stereo partner's noisy image wait for the partners first."""
        partnered = {name for name in due if self._cameras[name].depth_model == "stereo"}
        made: dict[str, Frame] = {}
        for wave in ([n for n in due if n not in partnered], [n for n in due if n in partnered]):
            if len(wave) < 2 or self._pool_size < 2:
                for name in wave:
                    made[name] = self._frame(name, views, made, step, stamp)
                continue
            if self._pool is None:
                self._pool = ThreadPoolExecutor(self._pool_size, thread_name_prefix="sensor-models")
            made.update(zip(wave, self._pool.map(lambda n: self._frame(n, views, made, step, stamp), wave)))
        # The observation lists right cameras first, then the others in rig order (as the models once ran).
        for name in sorted(due, key=lambda n: not n.endswith("/right")):
            frames[name] = made[name]

    def _frame(self, name: str, views: dict, delivered: dict[str, Frame], step: int, stamp: float) -> Frame:
        cam = self._cameras[name]
        view = views[name]
        rng = self._rngs[name]
        image = view.image
        if cam.kind == "grey" and self.config.grey_noise_sigma > 0:
            image = depth_models.grey_image_noise(image, self.config.grey_noise_sigma, rng)
        depth = None
        if cam.depth_model == "ideal":
            depth = depth_models.ideal_depth(view.depth_m)
        elif cam.depth_model == "noisy":
            depth = depth_models.noisy_depth(view.depth_m, self._stereo_params(), rng)
        elif cam.depth_model == "stereo":
            depth = depth_models.stereo_depth(image, delivered[cam.stereo_partner].image, self._stereo_params())
        fovy = float(self.world.model.cam_fovy[self.world.camera_id(name)])  # PTZ zoom changes it at run time
        intr = intrinsics_from_fovy(fovy, width_px=cam.request.width_px, height_px=cam.request.height_px)
        if cam.depth_model == "xtion":
            depth = depth_models.xtion_depth(view.depth_m, intr, rng, self.config.xtion)
        return Frame(step, stamp, name, intr, image, depth)

    def _stereo_params(self) -> depth_models.StereoParams:
        if self.config.depth_params is not None:
            return self.config.depth_params
        rig = self.world.config.rig
        return depth_models.StereoParams(focal_px=rig.focal_px, baseline_m=rig.baseline_m)

    def truth(self, step: int, segmentation: dict[str, np.ndarray], depth_m: dict[str, np.ndarray] | None = None,
              image_clean: dict[str, np.ndarray] | None = None, people: People | None = None) -> Truth:
        world = self.world
        has_robot = world.names.base_body is not None
        persons = {}
        if people is not None and self.config.truth_people:
            persons = people_truth(world.model, world.data, people, segmentation,
                                   {c: world.names.cameras[c] for c in segmentation})
        return self._truth(
            stamp_s=world.time_s, tick=step,
            T_world_base=world.T_world_base() if has_robot else None,
            base_pose=world.base_pose2d() if has_robot else None,
            T_world_camera=camera_poses(world.model, world.data,
                                        {c: world.names.cameras[c] for c in self._cameras}),
            segmentation=segmentation,
            T_world_object=free_body_poses(world.model, world.data, world.names.robot),
            depth_m=depth_m or {}, image_clean=image_clean or {},
            contacts=np.array(world.data.contact.geom[:world.data.ncon], np.int32).reshape(-1, 2),
            contact_pos_m=np.array(world.data.contact.pos[:world.data.ncon], np.float64).reshape(-1, 3), people=persons)

    def replayed_truth(self, doc: dict) -> Truth:
        """Truth as a stream cache holds it (scenarios/stream_cache.py: arrays decoded), with the visibility and
        static masks derived from its segmentation exactly as a live capture derives them."""
        pose = doc["base_pose"]
        return self._truth(stamp_s=doc["stamp_s"], tick=doc["tick"], T_world_base=doc["T_world_base"],
                           base_pose=None if pose is None else Pose2D(*pose), T_world_camera=doc["T_world_camera"],
                           segmentation=doc["segmentation"], T_world_object=doc["T_world_object"],
                           depth_m=doc["depth_m"], image_clean=doc["image_clean"], contacts=doc["contacts"],
                           # a cache written before the contacts' positions were recorded has none: (0, 3)
                           contact_pos_m=doc.get("contact_pos_m", np.zeros((0, 3))))

    def _truth(self, *, segmentation: dict[str, np.ndarray], **fields) -> Truth:
        # Derived on first reading: a scorer that reads neither (or a recording that logs every 16th frame) does not
        # pay about 1.5 ms per camera frame for them.
        return Truth(segmentation=segmentation, visibility=_Derived(segmentation, self._classes.visibility),
                     static_mask=_Derived(segmentation, self._classes.static_mask), **fields)

    @property
    def classes(self) -> GeomClasses:
        return self._classes

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None

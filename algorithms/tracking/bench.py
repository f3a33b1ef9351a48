"""Benchmark of the pedestrian tracker (issue 11, item 11: ms per frame at 720 x 480, goal <= 15 ms), and the
synthetic scene it runs on (a pinhole camera over a textured ground, people as boxes moving along known paths).

The naive way is the per-pixel background model written in numpy: a running Gaussian per pixel and channel
(the single-mode model that mixtures of Gaussians generalise), with a foreground test at
2.5 standard deviations and updates on background pixels only, at the same learning rate as MOG2. Everything
after the foreground mask (morphology, blobs, homography, filters, assignment, activities) is the same code, so
the comparison isolates the background model, the stage that dominates the cost. Both trackers, and the
segmentation stage alone, step through the same pre-rendered frames in one process, interleaved frame by frame
(the order rotating), so machine load affects them alike.

The scene: `SyntheticCamera` (OpenCV pinhole at a mounting height, tilted down, no roll) gives the exact
image <-> ground homography and the people's box sizes; `SyntheticPerson` moves along straight segments between
timed waypoints; `render` paints each visible person as a two-colour box whose bottom centre is the projection
of their ground point (pixels whose centres lie inside the box, in the convention of ground.py).

numpy and cv2 only; the tests of this package build their scenes with the same camera and renderer.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.tracking.activity import ActivityParams
from rigbench.algorithms.tracking.background import FOREGROUND, BackgroundSegmenter, mog2_learning_rate
from rigbench.algorithms.tracking.ground import GroundHomography
from rigbench.algorithms.tracking.pipeline import PedestrianTracker, TrackerParams

GOAL_MS_PER_FRAME = 15.0  # issue 11, item 11, at 720 x 480


@dataclass(frozen=True, slots=True)
class SyntheticCamera:
    """A pinhole camera at (0, 0, mount_height_m) looking along ground +y, tilted down by tilt_deg, no roll.

    Ground frame: x right, y forward, z up, metres. Principal point at the image centre (width / 2, height / 2).
    """

    width_px: int
    height_px: int
    hfov_deg: float = 60.0
    mount_height_m: float = 8.0  # a rooftop (paper 002, section 3.3: courtyards seen from above)
    tilt_deg: float = 30.0

    @property
    def f_px(self) -> float:
        return 0.5 * self.width_px / math.tan(math.radians(self.hfov_deg) / 2)

    @property
    def K(self) -> npt.NDArray[np.float64]:
        return np.array([[self.f_px, 0.0, self.width_px / 2], [0.0, self.f_px, self.height_px / 2], [0, 0, 1.0]])

    @property
    def R_camera_ground(self) -> npt.NDArray[np.float64]:
        s, c = math.sin(math.radians(self.tilt_deg)), math.cos(math.radians(self.tilt_deg))
        # rows: the camera's x (right), y (down in the image) and z (optical axis) in the ground frame
        return np.array([[1.0, 0.0, 0.0], [0.0, -s, -c], [0.0, c, -s]])

    @property
    def t_camera_ground(self) -> npt.NDArray[np.float64]:
        return -self.R_camera_ground @ np.array([0.0, 0.0, self.mount_height_m])

    def project(self, points_ground_m: npt.ArrayLike) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(N, 3) ground-frame points to (N, 2) pixels and (N,) depths along the optical axis, metres."""
        p_camera = np.asarray(points_ground_m, dtype=np.float64).reshape(-1, 3) @ self.R_camera_ground.T
        p_camera += self.t_camera_ground
        uvw = p_camera @ self.K.T
        return uvw[:, :2] / uvw[:, 2:], p_camera[:, 2]

    @property
    def H_image_ground(self) -> npt.NDArray[np.float64]:
        """[u, v, 1] ~ K [r1 r2 t] [x, y, 1]: the plane z = 0."""
        R = self.R_camera_ground
        return self.K @ np.column_stack([R[:, 0], R[:, 1], self.t_camera_ground])

    def homography(self) -> GroundHomography:
        return GroundHomography.from_matrix(np.linalg.inv(self.H_image_ground), width_px=self.width_px,
                                            height_px=self.height_px)


@dataclass(frozen=True, slots=True, eq=False)
class SyntheticPerson:
    """A person moving in straight lines between timed waypoints, visible from the first to the last.

    times_s: (K,) increasing. xy_m: (K, 2) ground positions at those times. From `lying_from_s` on, the person
    lies across the view: a box 1.75 m wide and 0.4 m high instead of width_m x height_m.
    """

    times_s: npt.NDArray[np.float64]
    xy_m: npt.NDArray[np.float64]
    rgb: tuple[int, int, int]
    width_m: float = 0.5
    height_m: float = 1.75
    lying_from_s: float = math.inf

    def visible(self, t_s: float) -> bool:
        return bool(self.times_s[0] <= t_s <= self.times_s[-1])

    def xy_at(self, t_s: float) -> npt.NDArray[np.float64]:
        return np.array([np.interp(t_s, self.times_s, self.xy_m[:, 0]), np.interp(t_s, self.times_s, self.xy_m[:, 1])])

    def velocity_at(self, t_s: float) -> npt.NDArray[np.float64]:
        k = int(np.clip(np.searchsorted(self.times_s, t_s, side="right") - 1, 0, len(self.times_s) - 2))
        return (self.xy_m[k + 1] - self.xy_m[k]) / (self.times_s[k + 1] - self.times_s[k])


def walker(start_xy_m: Sequence[float], velocity_m_s: Sequence[float], t0_s: float, t1_s: float,
           rgb: tuple[int, int, int], **kwargs: float) -> SyntheticPerson:
    """A person at constant velocity from t0_s to t1_s."""
    start = np.asarray(start_xy_m, dtype=np.float64)
    end = start + (t1_s - t0_s) * np.asarray(velocity_m_s, dtype=np.float64)
    return SyntheticPerson(times_s=np.array([t0_s, t1_s]), xy_m=np.stack([start, end]), rgb=rgb, **kwargs)


def textured_background(width_px: int, height_px: int, rng: np.random.Generator) -> npt.NDArray[np.uint8]:
    """(H, W, 3) uint8 texture: coarse blotches plus fine grain, mid-range values (room for a lighting step)."""
    coarse = cv2.resize(rng.uniform(60, 180, (max(2, height_px // 16), max(2, width_px // 16), 3)).astype(np.float32),
                        (width_px, height_px), interpolation=cv2.INTER_CUBIC)
    fine = cv2.GaussianBlur(rng.normal(0, 12, (height_px, width_px, 3)).astype(np.float32), (0, 0), 1.0)
    return np.clip(coarse + fine, 0, 255).astype(np.uint8)


def person_box_px(camera: SyntheticCamera, person: SyntheticPerson, t_s: float) -> tuple[float, float, float, float]:
    """(u_left, v_top, width, height) of the person's box at t_s, continuous pixels; the bottom centre is the
    projection of their ground point."""
    x, y = person.xy_at(t_s)
    lying = t_s >= person.lying_from_s
    width_m, height_m = (1.75, 0.4) if lying else (person.width_m, person.height_m)
    (foot, top), depth = camera.project([[x, y, 0.0], [x, y, height_m]])
    width_px = camera.f_px * width_m / depth[0]
    return (foot[0] - 0.5 * width_px, top[1], width_px, foot[1] - top[1])


def render(camera: SyntheticCamera, background: npt.NDArray[np.uint8], people: Sequence[SyntheticPerson],
           t_s: float, rng: np.random.Generator | None = None, noise_levels: int = 0,
           gain: float = 1.0) -> npt.NDArray[np.uint8]:
    """One (H, W, 3) uint8 frame at t_s: the background times `gain`, the visible people far to near (nearer ones
    hide farther ones), then, if an rng is given, sensor noise uniform in [-noise_levels, noise_levels] grey
    levels (3 levels: a standard deviation of 2; integers, which cost a fifth of Gaussian floats to draw)."""
    # cv2's saturating scale rounds to the nearest level, as a camera's gain would
    image = (background if gain == 1.0 else cv2.convertScaleAbs(background, alpha=gain)).astype(np.int16)
    visible = [p for p in people if p.visible(t_s)]
    depths = [camera.project([[*p.xy_at(t_s), 0.0]])[1][0] for p in visible]
    for _, person in sorted(zip(depths, range(len(visible))), reverse=True):
        u0, v0, w, h = person_box_px(camera, visible[person], t_s)
        # pixels whose centres (c + 0.5) lie in [u0, u0 + w) x [v0, v0 + h)
        c0, c1 = max(0, math.ceil(u0 - 0.5)), min(camera.width_px, math.ceil(u0 + w - 0.5))
        r0, r1 = max(0, math.ceil(v0 - 0.5)), min(camera.height_px, math.ceil(v0 + h - 0.5))
        if c1 <= c0 or r1 <= r0:
            continue
        split = r0 + (r1 - r0) * 9 // 20  # shirt over trousers, so a person is not one flat colour
        rgb = gain * np.array(visible[person].rgb, dtype=np.float64)
        image[r0:split, c0:c1] = np.rint(rgb)
        image[split:r1, c0:c1] = np.rint(0.5 * rgb)
    if rng is not None and noise_levels > 0:
        image += rng.integers(-noise_levels, noise_levels + 1, image.shape, dtype=np.int16)
    return np.clip(image, 0, 255).astype(np.uint8)


class RunningGaussianForeground:
    """The naive background model: one running Gaussian per pixel and channel, in numpy."""

    # The foreground test at 2.5 standard deviations and MOG2's initial and minimum variances (15 and 4 grey
    # levels squared, OpenCV's defaults), so the two models start from the same noise assumption.
    _K_SIGMA = 2.5
    _VAR_INIT = 15.0
    _VAR_MIN = 4.0

    def __init__(self, learning_rate: float, bootstrap_frames: int) -> None:
        self.learning_rate = learning_rate
        self.bootstrap_frames = bootstrap_frames
        self.reset()

    def reset(self) -> None:
        self._mean: npt.NDArray[np.float32] | None = None
        self._var: npt.NDArray[np.float32] | None = None
        self._frames = 0

    def apply(self, image: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
        pixels = image.astype(np.float32).reshape(image.shape[0], image.shape[1], -1)
        if self._mean is None or self._var is None:
            self._mean = pixels.copy()
            self._var = np.full_like(pixels, self._VAR_INIT)
        self._frames += 1
        rate = max(self.learning_rate, 1.0 / self._frames) if self._frames <= self.bootstrap_frames \
            else self.learning_rate
        d = pixels - self._mean
        d2 = d * d
        foreground = (d2 > self._K_SIGMA**2 * self._var).any(axis=2)
        step = np.float32(rate) * (~foreground)[..., None]
        self._mean += step * d
        self._var = np.maximum(self._var + step * (d2 - self._var), self._VAR_MIN)
        return foreground.astype(np.uint8) * np.uint8(FOREGROUND)


def bench_people(t_end_s: float, t_start_s: float = 1.0) -> tuple[SyntheticPerson, ...]:
    """Three walkers in the view of the default SyntheticCamera from t_start_s (after MOG2's bootstrap, as a
    surveillance camera runs before people arrive), two of them crossing each other."""
    return (walker((-6.0, 14.0), (1.4, 0.0), t_start_s, t_end_s, (200, 40, 40)),
            walker((6.0, 16.0), (-1.2, 0.1), t_start_s, t_end_s, (40, 60, 200)),
            walker((-2.0, 11.0), (0.3, 1.3), t_start_s, t_end_s, (230, 200, 40)))


def bench_tracker(width: int, height: int, n_frames: int, rng: np.random.Generator) -> dict[str, float]:
    """ms per frame of the full pipeline (MOG2) and of the naive one (numpy background model), interleaved.

    Returns figures: `pipeline_ms` / `naive_ms` (medians), their 90th percentiles, `naive_over_pipeline` (the
    ratio of the medians), `segmentation_ms` (the MOG2 stage alone: model, morphology, blobs), `goal_ms`, the
    confirmed tracks each tracker ends with (3 people are in view), and OpenCV's thread count.
    """
    if width < 64 or height < 48 or n_frames < 2:
        raise ValueError(f"bench_tracker needs at least 64 x 48 pixels and 2 frames, got {width} x {height}, "
                         f"{n_frames}")
    params = TrackerParams(activity=ActivityParams(loiter_time_s=10.0))
    camera = SyntheticCamera(width, height)
    dt = 1.0 / params.rate_hz
    people = bench_people(n_frames * dt)
    background = textured_background(width, height, rng)
    frames = [render(camera, background, people, k * dt, rng, noise_levels=3) for k in range(n_frames)]
    seg = params.segmentation
    naive_model = RunningGaussianForeground(
        mog2_learning_rate(seg.stationary_hold_s * params.rate_hz, background_ratio=seg.background_ratio,
                           complexity_reduction=seg.complexity_reduction),
        bootstrap_frames=round(seg.bootstrap_s * params.rate_hz))
    pipeline = PedestrianTracker(params, camera.homography())
    naive = PedestrianTracker(params, camera.homography(), foreground=naive_model)
    segmenter = BackgroundSegmenter(seg, rate_hz=params.rate_hz)
    runs = {"pipeline": lambda t, im: pipeline.step(t, im), "naive": lambda t, im: naive.step(t, im),
            "segmentation": lambda t, im: segmenter.step(im)}
    times_ms: dict[str, list[float]] = {name: [] for name in runs}
    outputs = {}
    names = list(runs)
    for k, image in enumerate(frames):
        for name in names[k % 3:] + names[:k % 3]:
            start = time.perf_counter()
            outputs[name] = runs[name](k * dt, image)
            times_ms[name].append(1e3 * (time.perf_counter() - start))
    pipeline_ms, naive_ms = float(np.median(times_ms["pipeline"])), float(np.median(times_ms["naive"]))
    return {
        "width_px": float(width), "height_px": float(height), "frames": float(n_frames),
        "pipeline_ms": pipeline_ms, "pipeline_p90_ms": float(np.percentile(times_ms["pipeline"], 90)),
        "naive_ms": naive_ms, "naive_p90_ms": float(np.percentile(times_ms["naive"], 90)),
        "naive_over_pipeline": naive_ms / pipeline_ms,
        "segmentation_ms": float(np.median(times_ms["segmentation"])),
        "goal_ms": GOAL_MS_PER_FRAME,
        "pipeline_tracks": float(len(outputs["pipeline"].tracks)), "naive_tracks": float(len(outputs["naive"].tracks)),
        "cv2_threads": float(cv2.getNumThreads()),
    }

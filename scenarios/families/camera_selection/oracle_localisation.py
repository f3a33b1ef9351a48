"""The localisation oracle of camera switching (paper 000): which camera a method *should* have chosen.

Scoring-side only (it reads truth: true depth, segmentation, noise-free images, true poses); the selection
methods in `rigbench.algorithms.camera_selection` never see any of it. Pure functions on arrays plus two small
accumulators; the scorer and runner wire them to `sim.ground_truth.Truth`.

Localisation oracle (paper 000: the best view keeps the most static features)
-----------------------------------------------------------------------------
For one camera and one frame interval (frame j at T_world_camera_now, frame j+1 at T_world_camera_next), a
pixel of the grid (rows and columns stride_px // 2, stride_px // 2 + stride_px, ...; pixel centres at +0.5,
sim.conventions) COUNTS when all of:

  (a) static: it shows the static scene (static_mask, built by the caller from the segmentation: scene geoms,
      not the robot, not people or other moving things, not the background beyond the far plane);
  (b) textured: the Shi-Tomasi minimum eigenvalue of the noise-free grey image's structure tensor
      (cv2.cornerMinEigenVal, 7 x 7 block, 3 x 3 Sobel) is at least (2 g_min / 255)^2 with g_min =
      `min_gradient_grey_per_px` (default 3). With OpenCV's normalisation of uint8 input that eigenvalue is
      exactly (2 g / 255)^2 for an intensity ramp of g grey levels per pixel (pinned by a test), so the
      criterion reads: "over the 7 x 7 neighbourhood, the RMS intensity derivative along the WEAKEST direction
      is at least g_min grey levels per pixel". Why this measure: it is the trackability criterion of the
      Lucas-Kanade flow the method measures (Shi & Tomasi 1994), and, like the FAST corners inside ORB, it
      rejects straight edges and smooth shading, where neither a keypoint nor a reliable flow exists. Why 7 x 7:
      the diameter of FAST's Bresenham circle of radius 3. Why 3 grey levels per pixel: sensor read noise of
      sigma = 2 grey levels alone gives about 0.7 (median, measured), Lambertian shading of flat walls well
      under 1, while ORB's FAST threshold of 20 grey levels across the 3 px circle radius is about 7 at a
      corner; 3 sits above what noise and shading produce and below real texture;
  (c) finite true depth > 0 (z along the optical axis, metres);
  (d) slow: its TRUE image motion over the frame interval is below v_min_px. The pixel is back-projected with
      its depth and K, moved by the camera's true relative motion T_next_now = inv(T_world_camera_next) @
      T_world_camera_now (the static world does not move, so this is the whole motion), and re-projected;
      motion = |(u', v') - (u, v)| in pixels. A point that ends up behind the next camera (z' <= 0) is not slow.
      With `discount_rotation` (the camera-switch scorer's default, `oracle.discount_rotation`), the part of that
      motion the camera's rotation alone explains is taken off first: motion = |(u', v') - (u_R, v_R)|, where
      (u_R, v_R) is where the rotation alone (no translation: the infinite homography K R K^-1) moves the pixel.
      What remains is the parallax of the translation. Why: a rotation moves every pixel alike, whatever the
      depth, and a localiser predicts it from its gyro or wheels; it does not make one view worse than another
      for staying localised. Without the discount a robot turning at 0.07 rad/s (1 px/frame at f = 247 px,
      18 fps) keeps only a band of about a third of each view's columns under V_min, and every view's score falls
      with it (measured in camera_switch/turn_in_place: 0.04 - 0.07 where 0.2 - 0.27 is the view's textured
      static world), so the oracle could no longer say that an occluded view is worse than a free one while
      turning. The translation's parallax (the lateral views of a driving robot) is
      kept: it is what paper 000's V_min rejects.

    fraction                 = counted pixels / grid pixels            (the oracle's per-frame score)
    textured_static_fraction = pixels meeting (a)-(c) / grid pixels    (what a still camera would score)
    mean_motion_px           = mean motion over the pixels meeting (a)-(c) that stay in front of the camera
                               (NaN when there are none)

It is the truth-side counterpart of card(F^j) (eq. 1): the method counts ORB keypoints with measured flow
below V_min; the oracle counts textured static pixels with true motion below V_min, with no detector, no
noise and no flow errors. A still camera scores its textured static fraction; the lateral views of a robot
driving forward lose nearly everything; front and back views keep the pixels near the focus of expansion.

The oracle's best camera at a frame is the camera with the highest mean `fraction` over the scenario's oracle window
(`oracle.window_s`, default 2 s: NF = round(rate_hz * window_s) frames, `WindowedOracle`; never the method's own
window); ties go to the earlier camera in rig order. metrics.py turns the per-frame scores into "should switch"
(a deficient main view), regret and the hand-overs.
"""


from __future__ import annotations

from collections import deque
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.scenarios.families.camera_selection.ranking import check_names, check_scores, rank_cameras

# cornerMinEigenVal's block: the diameter of FAST's radius-3 circle (ORB's detector).
TEXTURE_BLOCK_PX = 7
SOBEL_APERTURE_PX = 3


@dataclass(frozen=True, slots=True)
class LocalisationParams:
    stride_px: int = 4  # grid step in pixels, both axes
    min_gradient_grey_per_px: float = 3.0  # g_min of criterion (b), see the module docstring
    discount_rotation: bool = False  # criterion (d) on the translation's parallax only, see the module docstring

    def __post_init__(self) -> None:
        if self.stride_px < 1:
            raise ValueError(f"stride_px must be >= 1, got {self.stride_px}")
        if not self.min_gradient_grey_per_px > 0:
            raise ValueError(f"min_gradient_grey_per_px must be positive, got {self.min_gradient_grey_per_px}")

    @property
    def min_eigenvalue(self) -> float:
        """Threshold on cv2.cornerMinEigenVal of a uint8 image: a ramp of g grey/px has eigenvalue (2 g / 255)^2."""
        return (2.0 * self.min_gradient_grey_per_px / 255.0) ** 2


@dataclass(frozen=True, slots=True)
class LocalisationScore:
    fraction: float  # grid pixels that are static, textured, with depth, and slow / grid pixels
    textured_static_fraction: float  # grid pixels that are static, textured and with depth / grid pixels
    # mean true motion (px/frame) over the textured static pixels: NaN if there are none, inf if all of them
    # end up behind the next camera
    mean_motion_px: float


def grid_slices(stride_px: int) -> tuple[slice, slice]:
    """The sampling grid as (rows, columns) slices: image[grid_slices(s)] is the grid as a view, (rows, columns)."""
    first = stride_px // 2
    return slice(first, None, stride_px), slice(first, None, stride_px)


def grid_pixels(height_px: int, width_px: int, stride_px: int) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Row and column indices of the sampling grid, (N,) each, row-major."""
    row_slice, col_slice = grid_slices(stride_px)
    rr, cc = np.meshgrid(np.arange(height_px)[row_slice], np.arange(width_px)[col_slice], indexing="ij")
    return rr.ravel(), cc.ravel()


def texture_mask(image_clean: npt.NDArray[np.uint8], params: LocalisationParams) -> npt.NDArray[np.bool_]:
    """(H, W) bool criterion (b) on a noise-free (H, W) grey or (H, W, 3) RGB uint8 image."""
    grey = image_clean if image_clean.ndim == 2 else cv2.cvtColor(image_clean, cv2.COLOR_RGB2GRAY)
    min_eig = cv2.cornerMinEigenVal(np.ascontiguousarray(grey, np.uint8), TEXTURE_BLOCK_PX, ksize=SOBEL_APERTURE_PX)
    return min_eig >= params.min_eigenvalue


def relative_motion(T_world_camera_now: npt.NDArray[np.float64],
                    T_world_camera_next: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """(4, 4) T_next_now: maps points in the camera frame at frame j to the camera frame at frame j+1."""
    return np.linalg.inv(np.asarray(T_world_camera_next, np.float64)) @ np.asarray(T_world_camera_now, np.float64)


def true_image_motion_px(
    u_px: npt.ArrayLike,
    v_px: npt.ArrayLike,
    depth_m: npt.ArrayLike,
    K: npt.NDArray[np.float64],
    T_next_now: npt.NDArray[np.float64],
    discount_rotation: bool = False,
) -> npt.NDArray[np.float64]:
    """Image motion of static points seen at (u, v) with z-depth `depth_m`, for the camera motion T_next_now.

    Args:
      u_px, v_px: (N,) continuous pixel coordinates (pixel centres at +0.5), OpenCV camera frame.
      depth_m: (N,) z-depth along the optical axis, metres, > 0.
      K: (3, 3) intrinsics.
      T_next_now: (4, 4) from `relative_motion`.
      discount_rotation: measure from where the rotation alone moves each pixel (criterion (d) of the module
        docstring), not from the pixel itself.
    Returns:
      (N,) float64 |(u', v') - (u, v)| in px (or from (u_R, v_R)); +inf where the point is behind the next camera.
    """
    u = np.asarray(u_px, np.float64)
    v = np.asarray(v_px, np.float64)
    z = np.asarray(depth_m, np.float64)
    fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
    p_now = np.stack([(u - cx) / fx * z, (v - cy) / fy * z, z])  # (3, N), camera frame at j
    p_next = T_next_now[:3, :3] @ p_now + T_next_now[:3, 3:4]
    with np.errstate(divide="ignore", invalid="ignore"):
        u_next = fx * p_next[0] / p_next[2] + cx
        v_next = fy * p_next[1] / p_next[2] + cy
        if discount_rotation:
            p_rot = T_next_now[:3, :3] @ p_now  # the same point moved by the rotation alone
            u_from, v_from = fx * p_rot[0] / p_rot[2] + cx, fy * p_rot[1] / p_rot[2] + cy
            ahead = (p_next[2] > 0) & (p_rot[2] > 0)
        else:
            u_from, v_from, ahead = u, v, p_next[2] > 0
        motion = np.hypot(u_next - u_from, v_next - v_from)
    return np.where(ahead, motion, np.inf)


def localisation_score(
    depth_m: npt.NDArray[np.floating],
    static_mask: npt.NDArray[np.bool_],
    image_clean: npt.NDArray[np.uint8],
    K: npt.NDArray[np.float64],
    T_world_camera_now: npt.NDArray[np.float64],
    T_world_camera_next: npt.NDArray[np.float64],
    v_min_px: float,
    params: LocalisationParams = LocalisationParams(),
) -> LocalisationScore:
    """The oracle's per-frame localisation score of one camera (definition in the module docstring).

    Args:
      depth_m: (H, W) true z-depth, metres; 0, NaN or inf = no return.
      static_mask: (H, W) bool, True where the segmentation shows a static scene geom.
      image_clean: (H, W) or (H, W, 3) uint8 noise-free image of frame j.
      K: (3, 3) intrinsics, OpenCV convention.
      T_world_camera_now, T_world_camera_next: (4, 4) true camera poses at frames j and j+1 (OpenCV frame).
      v_min_px: px/frame, the method's V_min.
    """
    h, w = depth_m.shape
    if static_mask.shape != (h, w) or image_clean.shape[:2] != (h, w):
        raise ValueError(f"depth {depth_m.shape}, static_mask {static_mask.shape} and image {image_clean.shape} "
                         "must share (H, W)")
    # Only the grid's pixels are read and converted (views, row-major as grid_pixels).
    grid = grid_slices(params.stride_px)
    z = np.asarray(depth_m[grid], np.float64)
    candidate = static_mask[grid] & texture_mask(image_clean, params)[grid] & np.isfinite(z) & (z > 0)
    n_grid = z.size
    n_candidate = int(np.count_nonzero(candidate))
    if n_candidate == 0:
        return LocalisationScore(0.0, 0.0, float("nan"))
    row_index, col_index = np.nonzero(candidate)
    rows, cols = np.arange(h)[grid[0]][row_index], np.arange(w)[grid[1]][col_index]
    motion = true_image_motion_px(cols + 0.5, rows + 0.5, z[candidate], K,
                                  relative_motion(T_world_camera_now, T_world_camera_next), params.discount_rotation)
    slow = int(np.count_nonzero(motion < v_min_px))
    finite = motion[np.isfinite(motion)]
    return LocalisationScore(
        fraction=slow / n_grid,
        textured_static_fraction=n_candidate / n_grid,
        mean_motion_px=float(finite.mean()) if finite.size else float("inf"),
    )


class WindowedOracle:
    """Per-camera mean score over the last `window_frames` pushes, and the ranking it implies.

    Push the localisation score of the interval (j, j+1) when frame j+1 arrives (it needs the pose at j+1):
    that is when the method queues its own count for frame j, so both windows cover the same frame pairs.
    """

    def __init__(self, cameras: Sequence[str], window_frames: int) -> None:
        if window_frames < 1:
            raise ValueError(f"window_frames must be >= 1, got {window_frames}")
        self.cameras = check_names(cameras)
        self.window_frames = window_frames
        self._pushes: deque[tuple[float, dict[str, float]]] = deque(maxlen=window_frames)

    def push(self, stamp_s: float, scores: Mapping[str, float]) -> None:
        """One frame's scores; a camera absent from `scores` scores 0 at this frame."""
        check_scores(scores, self.cameras)
        self._pushes.append((float(stamp_s), {name: float(scores.get(name, 0.0)) for name in self.cameras}))

    def __len__(self) -> int:
        return len(self._pushes)

    def mean(self) -> dict[str, float]:
        """Per camera mean over the pushes in the window (0 for every camera before the first push)."""
        n = len(self._pushes)
        if n == 0:
            return {name: 0.0 for name in self.cameras}
        return {name: sum(scores[name] for _, scores in self._pushes) / n for name in self.cameras}

    def ranking(self, exclude: Collection[str] = ()) -> tuple[str, ...]:
        return rank_cameras(self.mean(), self.cameras, exclude)

    def best(self, exclude: Collection[str] = ()) -> str | None:
        """The best camera not in `exclude`; None when every camera is excluded."""
        ranked = self.ranking(exclude)
        return ranked[0] if ranked else None

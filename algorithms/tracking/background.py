"""Foreground segmentation and blobs (paper 002, section 3.2.1 and steps 3a-3b of section 3.2).

Per frame: the Mixture of Gaussians background model (the paper's choice, its [2]; here OpenCV's MOG2,
cv2.createBackgroundSubtractorMOG2) gives a foreground mask; MOG2's shadow pixels are dropped; an opening removes
specks and a closing fills small holes (cv2.morphologyEx); connected components (cv2.connectedComponentsWithStats)
are the fragments; fragments closer than a gap are clustered into one blob (a person split by clothing the colour
of the background); blobs outside the size bounds are discarded (the paper's blob size threshold, section 4.4).
Each blob carries the paper's attributes: width, height, aspect ratio, area, bounding box, centroid, plus the
foot point that goes through the homography.

MOG2's learning rate alpha decides two things at once (cv2's MOG2 update: each frame a mode's weight
becomes (1 - alpha) w - alpha c_T, plus alpha if the pixel matches it, then the weights are renormalised; a
pixel is background when it matches a mode whose predecessors, by weight, sum to less than T_B):
  - how long a person who stands still stays foreground before MOG2 absorbs them, and
  - how long MOG2 takes to accept a sudden global lighting change (the paper's failure case, section 3.3.1.1).
Both take the same number of frames: the old mode's renormalised weight after n frames against one new mode is
w_n = a^n (1 + c) - c, with a = (1 - alpha) / (1 - 2 alpha c_T) and c = c_T / (1 - 2 c_T), and the new value is
background from the first frame n at which (1 - alpha) w_{n-1} - alpha c_T < T_B, which is n > k(alpha) =
1 + ln((T_B' + c) / (1 + c)) / ln(a), T_B' = (T_B + alpha c_T) / (1 - alpha): foreground for frames 1 to
floor(k). `mog2_hold_frames` is k and `mog2_learning_rate` its inverse; tests/algorithms/tracking/
test_background.py checks k against cv2 itself. The learning rate is derived from `stationary_hold_s`, the
longest stillness the tracker must see through (a person lying 9.4 s or loitering 22.3 s in the paper's
sequences); the same number of frames is then the blindness after a lighting step.

Decisions:
- Colour frames go to MOG2 as they come (3 channels): its shadow test compares chromaticity, which grey lacks.
  Grey frames are accepted too (shadow test on brightness alone).
- For the first `bootstrap_s` MOG2 runs with its own schedule (alpha = 1 / min(2 n, history)): the model builds
  up from the first frames without keeping the ghost of a walker who was in frame 0. After that, the fixed alpha.
  A person who covers the same pixels through all of the bootstrap (standing, or walking straight away from the
  camera) is learnt as background, and leaves a ghost for stationary_hold_s when they move: start a run with the
  people out of view, or walking across it.
- Shadows (MOG2 value 127) are background: a shadow on the ground is not a person and would drag the foot point.
  A global darkening by a factor within MOG2's shadow range (tau = 0.5 to 1) is then absorbed as shadow.
- Fragments are clustered by the gap between their boxes (both axes), with scipy's connected components on the
  "within the gap" graph; the size bounds apply to the clustered blob's pixel count, as fractions of the image so
  that they mean the same at 320 x 240 and 720 x 480.

numpy, scipy and cv2 only; nothing here reads ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import cv2
import numpy as np
import numpy.typing as npt
from scipy.optimize import brentq
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

FOREGROUND = 255  # mask value of a foreground pixel (MOG2's convention; 127 marks its shadows)
_MOG2_SHADOW = 127


class SegmentationError(ValueError):
    """Parameters or images the segmentation cannot work with."""


@dataclass(frozen=True, slots=True)
class SegmentationParams:
    """MOG2, morphology and blob parameters. The paper gives none (it sets the blob size threshold by experiment
    per trial, section 4.4); each default is our choice, justified inline."""

    # A person who stands still stays foreground this long (module docstring): longer than the paper's longest
    # still episode, pedestrian #4's 22.3 s of loitering (section 3.3.1.1). The cost: a sudden global lighting
    # change leaves the frame foreground for as long.
    stationary_hold_s: float = 30.0
    # MOG2's own fast schedule at the start. 1 s: a walker uncovers the pixels it covered in frame 0 within its
    # width over its speed (0.5 m / 1.4 m/s = 0.36 s), so its ghost clears; longer would absorb slow walkers.
    bootstrap_s: float = 1.0
    # Squared Mahalanobis distance to a mode for a match: OpenCV's default, 16 (4 standard deviations).
    var_threshold: float = 16.0
    # T_B and c_T: OpenCV's defaults (Zivkovic's values), named here because the hold time depends on them.
    background_ratio: float = 0.9
    complexity_reduction: float = 0.05
    detect_shadows: bool = True
    # A pixel darker than the background by a factor in [shadow_threshold, 1] with the same chromaticity is a
    # shadow: OpenCV's default tau = 0.5 (a cast shadow may halve the light, not more).
    shadow_threshold: float = 0.5
    # Opening: removes specks and one-pixel lines narrower than 3 px (noise, a flickering edge of texture).
    open_px: int = 3
    # Closing: fills holes and gaps up to about 5 px inside a person (clothing that matches the background).
    close_px: int = 5
    # Fragments whose boxes are at most this far apart (both axes) are one blob: wider than the closing (the
    # gaps it leaves), and well under a person's width at the courtyard cameras (10-40 px at 720 x 480), so two
    # people side by side stay two blobs.
    merge_gap_px: int = 6
    # Smallest blob, as a fraction of the image: a standing person 30 m from a 60 deg camera at 720 px is about
    # 10 x 36 px (0.1 % of the frame); a fifth of that keeps a partly occluded one and drops noise (69 px).
    min_area_fraction: float = 2e-4
    # Largest blob: a quarter of the frame is never one pedestrian at a surveillance camera; such a blob is a
    # lighting change or camera shake, and a track started on it would be spurious.
    max_area_fraction: float = 0.25

    def __post_init__(self) -> None:
        if not self.stationary_hold_s > 0 or not self.bootstrap_s >= 0:
            raise SegmentationError(f"stationary_hold_s must be > 0 and bootstrap_s >= 0, got "
                                    f"{self.stationary_hold_s}, {self.bootstrap_s}")
        if not 0 < self.background_ratio < 1 or not 0 <= self.complexity_reduction < 0.5:
            raise SegmentationError(f"background_ratio must be in (0, 1) and complexity_reduction in [0, 0.5), got "
                                    f"{self.background_ratio}, {self.complexity_reduction}")
        if not self.var_threshold > 0 or not 0 < self.shadow_threshold < 1:
            raise SegmentationError(f"var_threshold must be > 0 and shadow_threshold in (0, 1), got "
                                    f"{self.var_threshold}, {self.shadow_threshold}")
        if self.open_px < 1 or self.close_px < 1 or self.merge_gap_px < 0:
            raise SegmentationError(f"open_px and close_px must be >= 1 and merge_gap_px >= 0, got "
                                    f"{self.open_px}, {self.close_px}, {self.merge_gap_px}")
        if not 0 <= self.min_area_fraction < self.max_area_fraction <= 1:
            raise SegmentationError(f"need 0 <= min_area_fraction < max_area_fraction <= 1, got "
                                    f"{self.min_area_fraction}, {self.max_area_fraction}")


@dataclass(frozen=True, slots=True)
class Blob:
    """One foreground blob with the paper's attributes (section 3.2.1), pixels in the convention of
    rigbench/algorithms/tracking/ground.py (the box [x, x + w) x [y, y + h) of whole pixels)."""

    box_xywh_px: tuple[int, int, int, int]
    area_px: int  # foreground pixels in the blob (all its fragments)
    centroid_px: tuple[float, float]  # (u, v) mean of its pixels' centres

    @property
    def width_px(self) -> int:
        return self.box_xywh_px[2]

    @property
    def height_px(self) -> int:
        return self.box_xywh_px[3]

    @property
    def aspect_ratio(self) -> float:
        """Height over width: about 3.5 for a person standing (1.75 m x 0.5 m), below 1 for one lying across."""
        return self.box_xywh_px[3] / self.box_xywh_px[2]

    @property
    def foot_px(self) -> tuple[float, float]:
        """The bottom centre of the box, where a standing person touches the ground."""
        x, y, w, h = self.box_xywh_px
        return (x + 0.5 * w, float(y + h))


class ForegroundModel(Protocol):
    """A background model: `apply` gives the frame's foreground mask (uint8, FOREGROUND where foreground)."""

    def reset(self) -> None: ...

    def apply(self, image: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]: ...


def mog2_hold_frames(learning_rate: float, *, background_ratio: float, complexity_reduction: float) -> float:
    """k: for how many frames MOG2 (at a fixed learning rate) keeps a new constant value at a pixel foreground;
    it is background from frame floor(k) + 1 on (module docstring): a person standing still is absorbed, a
    lighting step is accepted."""
    if not 0 < learning_rate < 1:
        raise SegmentationError(f"learning_rate must be in (0, 1), got {learning_rate}")
    ct = complexity_reduction
    a = (1.0 - learning_rate) / (1.0 - 2.0 * learning_rate * ct)
    c = ct / (1.0 - 2.0 * ct)
    # the test at frame n reads the old mode's weight after its update, (1 - alpha) w_{n-1} - alpha c_T
    threshold = (background_ratio + learning_rate * ct) / (1.0 - learning_rate)
    return 1.0 + math.log((threshold + c) / (1.0 + c)) / math.log(a)


def mog2_learning_rate(hold_frames: float, *, background_ratio: float, complexity_reduction: float) -> float:
    """The learning rate at which `mog2_hold_frames` is `hold_frames` (> 2): the inverse, by Brent's method."""
    if not hold_frames > 2:
        raise SegmentationError(f"hold_frames must be > 2, got {hold_frames}")

    def excess(rate: float) -> float:
        return mog2_hold_frames(rate, background_ratio=background_ratio,
                                complexity_reduction=complexity_reduction) - hold_frames

    return float(brentq(excess, 1e-9, 0.5, xtol=1e-15, rtol=1e-12))


class Mog2Foreground:
    """MOG2 with its learning rate derived from the stationary hold time; shadows removed from the mask."""

    def __init__(self, params: SegmentationParams, *, rate_hz: float) -> None:
        if not rate_hz > 0:
            raise SegmentationError(f"rate_hz must be > 0, got {rate_hz}")
        self.params = params
        self.learning_rate = mog2_learning_rate(params.stationary_hold_s * rate_hz,
                                                background_ratio=params.background_ratio,
                                                complexity_reduction=params.complexity_reduction)
        self.bootstrap_frames = round(params.bootstrap_s * rate_hz)
        self.reset()

    def reset(self) -> None:
        p = self.params
        # history only sets the bootstrap schedule, 1 / min(2 n, history): 1 / alpha joins it to the fixed rate
        self._mog2 = cv2.createBackgroundSubtractorMOG2(history=max(1, round(1.0 / self.learning_rate)),
                                                        varThreshold=p.var_threshold, detectShadows=p.detect_shadows)
        self._mog2.setBackgroundRatio(p.background_ratio)
        self._mog2.setComplexityReductionThreshold(p.complexity_reduction)
        self._mog2.setShadowThreshold(p.shadow_threshold)
        self._shape: tuple[int, ...] | None = None
        self._frames = 0

    def apply(self, image: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
        """Foreground mask (H, W) uint8 of an (H, W, 3) RGB or (H, W) grey uint8 frame; shadows are background.

        Raises:
          SegmentationError: not uint8 grey or 3-channel, or a shape other than the first frame's.
        """
        check_image(image)
        if self._shape is None:
            self._shape = image.shape
        elif image.shape != self._shape:
            raise SegmentationError(f"image shape {image.shape} differs from the first frame's {self._shape}; "
                                    f"reset() before changing the camera")
        rate = -1.0 if self._frames < self.bootstrap_frames else self.learning_rate
        self._frames += 1
        mask = self._mog2.apply(image, learningRate=rate)
        if self.params.detect_shadows:
            _, mask = cv2.threshold(mask, _MOG2_SHADOW, FOREGROUND, cv2.THRESH_BINARY)
        return mask


def check_image(image: npt.NDArray[np.uint8]) -> None:
    """Raises SegmentationError unless `image` is an (H, W) or (H, W, 3) uint8 array."""
    if not isinstance(image, np.ndarray) or image.dtype != np.uint8 or not (
            image.ndim == 2 or (image.ndim == 3 and image.shape[2] == 3)):
        shape = getattr(image, "shape", None)
        dtype = getattr(image, "dtype", type(image).__name__)
        raise SegmentationError(f"image must be (H, W, 3) RGB or (H, W) grey uint8, got shape {shape} {dtype}")


def clean_mask(mask: npt.NDArray[np.uint8], params: SegmentationParams) -> npt.NDArray[np.uint8]:
    """Opening then closing of a foreground mask (elliptical kernels of open_px and close_px)."""
    opened = cv2.morphologyEx(mask, cv2.MORPH_OPEN, _ellipse(params.open_px))
    return cv2.morphologyEx(opened, cv2.MORPH_CLOSE, _ellipse(params.close_px))


def extract_blobs(mask: npt.NDArray[np.uint8], params: SegmentationParams) -> tuple[Blob, ...]:
    """Blobs of a (cleaned) foreground mask, (H, W) uint8, non-zero where foreground: connected fragments,
    clustered by gap, within the size bounds.

    Blobs are ordered by the top-left of their boxes (row, then column), so the same mask gives the same order.
    """
    # 16-bit labels make the stats pass about 3 times faster at 720 x 480 (2.5 against 0.8 ms, measured). They
    # cannot overflow after an opening by 3 px or more: each component then spans 3 x 3 pixels and, with the gap
    # that keeps it apart from the next, 4 x 4, so there are at most size / 16 components.
    ltype = cv2.CV_16U if params.open_px >= 3 and mask.size // 16 < 2**16 else cv2.CV_32S
    n, _, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8, ltype=ltype)
    if n <= 1:
        return ()
    stats, centroids = stats[1:].astype(np.int64), centroids[1:]
    x0, y0 = stats[:, cv2.CC_STAT_LEFT], stats[:, cv2.CC_STAT_TOP]
    x1, y1 = x0 + stats[:, cv2.CC_STAT_WIDTH], y0 + stats[:, cv2.CC_STAT_HEIGHT]
    area = stats[:, cv2.CC_STAT_AREA]
    # gap between boxes along each axis (negative where they overlap); fragments within the gap on both axes join
    gap_x = np.maximum(x0[:, None], x0[None, :]) - np.minimum(x1[:, None], x1[None, :])
    gap_y = np.maximum(y0[:, None], y0[None, :]) - np.minimum(y1[:, None], y1[None, :])
    near = (gap_x <= params.merge_gap_px) & (gap_y <= params.merge_gap_px)
    n_clusters, label = connected_components(csr_matrix(near), directed=False)
    image_area = mask.shape[0] * mask.shape[1]
    min_area, max_area = params.min_area_fraction * image_area, params.max_area_fraction * image_area
    blobs = []
    for c in range(n_clusters):
        members = label == c
        total = int(area[members].sum())
        if total < min_area or total > max_area:
            continue
        bx0, by0 = int(x0[members].min()), int(y0[members].min())
        bx1, by1 = int(x1[members].max()), int(y1[members].max())
        # cv2's centroids put the centre of pixel 0 at 0; the module convention at 0.5
        cu, cv = (area[members] @ centroids[members]) / total + 0.5
        blobs.append(Blob(box_xywh_px=(bx0, by0, bx1 - bx0, by1 - by0), area_px=total,
                          centroid_px=(float(cu), float(cv))))
    return tuple(sorted(blobs, key=lambda b: (b.box_xywh_px[1], b.box_xywh_px[0])))


class BackgroundSegmenter:
    """The stage as the pipeline runs it: foreground model, mask cleaning, blobs."""

    def __init__(self, params: SegmentationParams, *, rate_hz: float,
                 foreground: ForegroundModel | None = None) -> None:
        self.params = params
        self.foreground = foreground if foreground is not None else Mog2Foreground(params, rate_hz=rate_hz)

    def reset(self) -> None:
        self.foreground.reset()

    def step(self, image: npt.NDArray[np.uint8]) -> tuple[tuple[Blob, ...], float]:
        """(blobs, foreground fraction of the raw mask) of one frame."""
        check_image(image)
        mask = self.foreground.apply(image)
        fraction = cv2.countNonZero(mask) / mask.size
        return extract_blobs(clean_mask(mask, self.params), self.params), fraction


def _ellipse(size_px: int) -> npt.NDArray[np.uint8]:
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size_px, size_px))

"""How well floor colour alone can tell floor from obstacle in a run's floor frames: oracles trained on the truth, to
read beside the free-space maps (ours; scored when the scenario renders segmentation, `sensors.segmentation`).

The free-space method (paper 004 eq. 2-3, algorithms/slam/free_space.py) calls a pixel floor when its colour is
likelier under the floor model than under a uniform obstacle density. Two oracles do the same with the floor model
fitted to the true floor colours, on the pixels the classifier samples, with the segmentation as the truth:
- `colour_gmm_*`: the paper's model, a mixture of the classifier's L Gaussians (scikit-learn), so what eq. 3 could
  reach with a perfect training set;
- `colour_hist_*`: a 3-D colour histogram (8 levels a bin per channel; ours), a floor model with no shape imposed.
Each is fitted on the samples of even frames and scored on those of odd frames (no pixel is scored by a model that
saw it). `*_obstacle_as_floor` is the fraction of obstacle pixels called floor (what costs recall and collisions),
`*_floor_as_obstacle` the fraction of floor pixels called obstacle (false obstacles). `colour_method_*` is the
run's own classifier on the odd-frame pixels to which its local map gives evidence (llr > 0 floor, < 0 obstacle;
the pixels it occluded or dropped as specks are left out, so these are mostly the obstacles' feet and lower edges,
not quite the oracles' pixels): a method far from the oracles is held back by its training or its model; one near
them, by the scene's colours.

Decisions:
- Floor pixels show a plane geom, obstacle pixels a static geom that is not a plane (the scorer's obstacles);
  pixels of the robot, of people or of nothing are left out.
- Every EVERY-th floor frame is sampled, every PIXEL_STRIDE-th sampled pixel of it: a few hundred thousand pixels
  over a run, enough for 32^3 bins and L Gaussians, and a fit of a few seconds at the end of the run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

EVERY = 5
PIXEL_STRIDE = 4
BIN_LEVELS = 8
FIT_SAMPLES = 100_000  # floor colours the mixture is fitted on (evenly strided among the training half)


@dataclass(frozen=True, slots=True)
class ColourBound:
    """Fractions of the test pixels, per model (module docstring); the method's are NaN where it had no llr."""

    gmm_obstacle_as_floor: float
    gmm_floor_as_obstacle: float
    hist_obstacle_as_floor: float
    hist_floor_as_obstacle: float
    method_obstacle_as_floor: float = math.nan
    method_floor_as_obstacle: float = math.nan

    def metric_values(self, preset: str) -> dict[str, float]:
        return {f"colour_{model}_{rate}_{preset}": getattr(self, f"{model}_{rate}")
                for model in ("gmm", "hist", "method") for rate in ("obstacle_as_floor", "floor_as_obstacle")}


class ColourSamples:
    """The sampled pixels' colours, truth and the method's llr, of one floor camera over a run. `pixels`: the flat
    pixel indices the classifier samples, `pixel_cells` a grid cell of each (FreeSpaceClassifier); `floor_geom`,
    `obstacle_geom`: per geom id, whether it is floor or an obstacle."""

    def __init__(self, pixels: npt.NDArray[np.intp], pixel_cells: npt.NDArray[np.intp],
                 floor_geom: npt.NDArray[np.bool_], obstacle_geom: npt.NDArray[np.bool_]) -> None:
        self._pixels = np.asarray(pixels)[::PIXEL_STRIDE]
        self._cells = np.asarray(pixel_cells)[::PIXEL_STRIDE]
        # index by geom id + 1, so that -1 (nothing) is neither
        self._floor = np.concatenate([[False], floor_geom])
        self._obstacle = np.concatenate([[False], obstacle_geom])
        self._frames = 0
        self._rgb: list[npt.NDArray[np.uint8]] = []
        self._is_obstacle: list[npt.NDArray[np.bool_]] = []
        self._half: list[npt.NDArray[np.bool_]] = []
        self._llr: list[npt.NDArray[np.float32]] = []

    def add(self, image: npt.NDArray[np.uint8], segmentation: npt.NDArray[np.int32],
            llr_cells: npt.NDArray[np.float32]) -> None:
        """One floor frame, its segmentation, and the run's local map of it (llr per cell, flat)."""
        self._frames += 1
        if (self._frames - 1) % EVERY:
            return
        ids = segmentation.reshape(-1)[self._pixels] + 1
        known = self._floor[ids] | self._obstacle[ids]
        self._rgb.append(image.reshape(-1, 3)[self._pixels[known]])
        self._is_obstacle.append(self._obstacle[ids[known]])
        self._half.append(np.full(int(known.sum()), (self._frames - 1) // EVERY % 2 == 1))
        self._llr.append(llr_cells[self._cells[known]])

    def bound(self, n_gaussians: int, min_variance: float, random_state: int) -> ColourBound | None:
        """The two oracles' rates (module docstring), or None where either half lacks floor or obstacle pixels."""
        if not self._rgb:
            return None
        is_obstacle, test = np.concatenate(self._is_obstacle), np.concatenate(self._half)
        bound = colour_bound(np.concatenate(self._rgb), is_obstacle, test, n_gaussians, min_variance, random_state)
        if bound is None:
            return None
        llr = np.concatenate(self._llr)
        evidence = test & np.isfinite(llr) & (llr != 0)
        with np.errstate(invalid="ignore"):  # a class with no evidence on its test pixels: NaN, left out
            return replace(bound, method_obstacle_as_floor=float(np.mean(llr[evidence & is_obstacle] > 0)),
                           method_floor_as_obstacle=float(np.mean(llr[evidence & ~is_obstacle] < 0)))


def colour_bound(rgb: npt.NDArray[np.uint8], is_obstacle: npt.NDArray[np.bool_], test: npt.NDArray[np.bool_],
                 n_gaussians: int, min_variance: float, random_state: int) -> ColourBound | None:
    """Fits both floor models on the floor colours of the training samples (~test) and scores the test samples.

    rgb: (N, 3) uint8; is_obstacle, test: (N,) bool. None where a half has no floor or no obstacle sample."""
    from sklearn.mixture import GaussianMixture

    from rigbench.algorithms.slam.free_space import OBSTACLE_LOG_LIKELIHOOD  # the uniform obstacle density, ln

    train_floor = rgb[~test & ~is_obstacle]
    test_floor, test_obstacle = rgb[test & ~is_obstacle], rgb[test & is_obstacle]
    if min(len(train_floor), len(test_floor), len(test_obstacle)) < 10 * n_gaussians:
        return None
    fit = train_floor[np.linspace(0, len(train_floor) - 1, min(FIT_SAMPLES, len(train_floor))).astype(np.intp)]
    gmm = GaussianMixture(n_components=n_gaussians, covariance_type="full", reg_covar=min_variance,
                          random_state=random_state).fit(fit.astype(np.float64))

    def gmm_floor(x: npt.NDArray[np.uint8]) -> npt.NDArray[np.bool_]:
        return gmm.score_samples(x.astype(np.float64)) > OBSTACLE_LOG_LIKELIHOOD

    n = 256 // BIN_LEVELS

    def bins(x: npt.NDArray[np.uint8]) -> npt.NDArray[np.intp]:
        q = (x // BIN_LEVELS).astype(np.intp)
        return (q[:, 0] * n + q[:, 1]) * n + q[:, 2]

    counts = np.bincount(bins(train_floor), minlength=n**3)
    # density in 0..255 units: a bin's share over its volume; floor where it beats the uniform obstacle density
    with np.errstate(divide="ignore"):
        log_density = np.log(counts / len(train_floor)) - 3.0 * math.log(BIN_LEVELS)
    hist_floor_bin = log_density > OBSTACLE_LOG_LIKELIHOOD
    return ColourBound(
        gmm_obstacle_as_floor=float(gmm_floor(test_obstacle).mean()),
        gmm_floor_as_obstacle=float(1.0 - gmm_floor(test_floor).mean()),
        hist_obstacle_as_floor=float(hist_floor_bin[bins(test_obstacle)].mean()),
        hist_floor_as_obstacle=float(1.0 - hist_floor_bin[bins(test_floor)].mean()))

"""A floor colour model with no shape imposed: a 3-D colour histogram (ours; FreeSpaceParams.floor_model =
"histogram"), in place of eq. 3's mixture of L Gaussians.

Why: fitted to the true floor colours of slam/floor_angles' frames, three Gaussians call 60 % (near camera) and 42 %
(far) of the obstacle pixels floor, and a histogram of 32^3 bins 2 % and 8 %, each calling under 0.1 % of the floor
pixels obstacle (the colour oracles, scenarios/families/slam/colour_bound.py, measured 2026-12-24 in the README's
findings): the floor here is tile, grout and scuffs, and a broad Gaussian over them covers the grey furniture as
well. Appearance-based obstacle detection has long used colour histograms of the floor for that reason.

The model is mass per bin. ln p(X | F) is a bin's share of the mass over the bin's volume (0..255 units, as the
Gaussians' densities), floored at MIN_LLR below the uniform obstacle density so that an empty bin is strong obstacle
evidence but finite. It starts from the first frame's Gaussians (learn_floor_model), their mean density over each
bin, with the steady-state mass: the start-up is the paper's model, binned (coarser: histogram_from). An update adds one update's worth of mass (its
training colours' histogram, normalised) after decaying every bin by histogram_decay.

Measured on 2026-12-24 with the driven-over training (the README's findings): the far camera called 21 % of the
obstacle pixels floor where the histogram of the true floor colours calls 8 %, the maps were about the mixture's,
and on both nav/goal_pairs seeds false obstacles walled the robot in. Off by default.

numpy only; nothing here reads ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.slam.types import SlamInputError

BIN_LEVELS = 8  # 32 bins per channel: the colour oracle's
_BINS = 256 // BIN_LEVELS
_LOG_BIN_VOLUME = 3.0 * math.log(BIN_LEVELS)
SUB_SAMPLES = 4  # per channel, across a bin, for the start-up model (histogram_from)
UNIFORM_LOG_DENSITY = -3.0 * math.log(256.0)
# An empty bin's ln p(X | F): this far below the uniform obstacle density, so an llr of -MIN_LLR at worst (finite,
# as the fused maps need; clipped per keyframe there anyway): chosen.
MIN_LLR = 20.0


def colour_bins(rgb: npt.NDArray) -> npt.NDArray[np.intp]:
    """The bin of each of (N, 3) colours in 0..255 units."""
    q = np.clip(np.asarray(rgb), 0, 255).astype(np.intp) // BIN_LEVELS
    return (q[:, 0] * _BINS + q[:, 1]) * _BINS + q[:, 2]


def bin_centres() -> npt.NDArray[np.float64]:
    """(32^3, 3) the centre colour of every bin, in colour_bins' order."""
    c = (np.arange(_BINS) + 0.5) * BIN_LEVELS
    r, g, b = np.meshgrid(c, c, c, indexing="ij")
    return np.stack([r.ravel(), g.ravel(), b.ravel()], axis=1)


@dataclass(frozen=True, slots=True, eq=False)
class HistogramFloorModel:
    """counts: (32^3,) float64 >= 0, the mass per bin, with a positive total."""

    counts: npt.NDArray[np.float64]
    _log_density: npt.NDArray[np.float32] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.counts.shape != (_BINS**3,) or not (np.all(self.counts >= 0) and self.counts.sum() > 0):
            raise SlamInputError(f"a histogram floor model needs ({_BINS ** 3},) non-negative counts with a positive "
                                 f"total, got shape {self.counts.shape}")
        with np.errstate(divide="ignore"):
            log_density = np.log(self.counts / self.counts.sum()) - _LOG_BIN_VOLUME
        object.__setattr__(self, "_log_density",
                           np.maximum(log_density, UNIFORM_LOG_DENSITY - MIN_LLR).astype(np.float32))
        self.counts.setflags(write=False)
        self._log_density.setflags(write=False)

    @property
    def masses(self) -> npt.NDArray[np.float64]:
        """The total mass, as a one-element array (the Gaussian model's masses, summed)."""
        return np.array([self.counts.sum()])

    def log_likelihood(self, rgb: npt.NDArray) -> npt.NDArray[np.float32]:
        """ln p(X | F) for (N, 3) colours in 0..255 units: (N,) float32."""
        return self._log_density[colour_bins(rgb)]


def histogram_from(log_likelihood, total_mass: float) -> HistogramFloorModel:
    """The histogram of a density (a function of (N, 3) colours giving ln p): each bin's mass is the density's mean
    over SUB_SAMPLES^3 points spread evenly across the bin (its value at the centres alone gave the same within
    0.2 %). Binned, the first Gaussians of nav/goal_pairs (3 - 4 levels wide, narrower than a bin) made
    17 % of the first far frame's pixels obstacle where they made 9 %: a coarser start-up than the paper's."""
    offsets = (np.arange(SUB_SAMPLES) + 0.5) * (BIN_LEVELS / SUB_SAMPLES) - 0.5 * BIN_LEVELS
    sub = np.stack(np.meshgrid(offsets, offsets, offsets, indexing="ij"), axis=-1).reshape(-1, 3)
    centres = bin_centres()
    share = np.zeros(len(centres))
    for d in sub:  # one sub-point of every bin at a time: 32^3 evaluations each
        share += np.exp(np.asarray(log_likelihood(centres + d), np.float64) - UNIFORM_LOG_DENSITY)
    return HistogramFloorModel(total_mass * share / share.sum())


def update_histogram(model: HistogramFloorModel, rgb_train: npt.NDArray, decay: float,
                     min_training_cells: int) -> HistogramFloorModel:
    """One update from (N, 3) training colours: every bin decays, and the colours add a mass of 1 in all. Returns
    the model unchanged when N < min_training_cells."""
    x = np.asarray(rgb_train).reshape(-1, 3)
    if len(x) < min_training_cells:
        return model
    new = np.bincount(colour_bins(x), minlength=_BINS**3) / len(x)
    return HistogramFloorModel(decay * model.counts + new)

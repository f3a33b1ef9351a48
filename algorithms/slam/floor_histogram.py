"""A floor colour model with no shape imposed: a 3-D colour histogram (ours; FreeSpaceParams.floor_model =
"histogram"), in place of eq. 3's mixture of L Gaussians.

Why: fitted to the true floor colours of slam/floor_angles' frames, three Gaussians call 60 % (near camera) and 42 %
(far) of the obstacle pixels floor, and a histogram of 32^3 bins 2 % and 8 %, each calling under 0.1 % of the floor
pixels obstacle (the colour oracles, scenarios/families/slam/colour_bound.py, measured 2026-12-24 in the README's
findings): the floor here is tile, grout and scuffs, and a broad Gaussian over them covers the grey furniture as
well. Appearance-based obstacle detection has long used colour histograms of the floor for that reason.

The model is a mixture of two densities, by mass: the first frame's Gaussians (learn_floor_model, the paper's
start-up, kept as they were fitted) and the histogram of what the updates trained it on (a bin's share of the mass
over the bin's volume, in 0..255 units as the Gaussians' densities). ln p(X | F) is floored at MIN_LLR below the
uniform obstacle density, so that a colour neither holds is strong obstacle evidence but finite. An update adds one
update's worth of mass (its training colours' histogram, normalised) after decaying both parts by histogram_decay;
the Gaussians are dropped once their share can no longer lift any colour to the obstacle density. A first version
binned the start-up Gaussians into the histogram: they are 3 - 4 levels wide, a bin 8, and on the first far frame of
nav/goal_pairs the binned model called 17 % of the pixels obstacle where the Gaussians called 9 % (2026-12-24).

numpy only; nothing here reads ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import numpy.typing as npt

from rigbench.algorithms.slam.types import SlamInputError

BIN_LEVELS = 8  # 32 bins per channel: the colour oracle's
_BINS = 256 // BIN_LEVELS
_LOG_BIN_VOLUME = 3.0 * math.log(BIN_LEVELS)
UNIFORM_LOG_DENSITY = -3.0 * math.log(256.0)
# An empty bin's ln p(X | F): this far below the uniform obstacle density, so an llr of -MIN_LLR at worst (finite,
# as the fused maps need; clipped per keyframe there anyway): chosen.
MIN_LLR = 20.0


def colour_bins(rgb: npt.NDArray) -> npt.NDArray[np.intp]:
    """The bin of each of (N, 3) colours in 0..255 units."""
    q = np.clip(np.asarray(rgb), 0, 255).astype(np.intp) // BIN_LEVELS
    return (q[:, 0] * _BINS + q[:, 1]) * _BINS + q[:, 2]


class StartModel(Protocol):
    """The start-up density (free_space.FloorModel): ln p of (N, 3) colours, and the largest density it reaches."""

    def log_likelihood(self, rgb: npt.NDArray) -> npt.NDArray[np.float32]: ...

    @property
    def peak_log_density(self) -> float: ...


@dataclass(frozen=True, slots=True, eq=False)
class HistogramFloorModel:
    """counts: (32^3,) float64 >= 0, the trained mass per bin; start: the start-up Gaussians with start_mass >= 0
    (None and 0 once dropped). The total mass is positive."""

    counts: npt.NDArray[np.float64]
    start: StartModel | None = None
    start_mass: float = 0.0
    _log_density: npt.NDArray[np.float32] = field(init=False, repr=False)  # the histogram's part, ln(mass / volume)
    _log_total: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.counts.shape != (_BINS**3,) or not np.all(self.counts >= 0):
            raise SlamInputError(f"a histogram floor model needs ({_BINS ** 3},) non-negative counts, got shape "
                                 f"{self.counts.shape}")
        if (self.start is None) != (self.start_mass == 0.0) or self.start_mass < 0.0:
            raise SlamInputError(f"the start-up model needs a positive mass and a mass needs it; got "
                                 f"{self.start_mass} with {'no ' if self.start is None else ''}model")
        total = float(self.counts.sum()) + self.start_mass
        if not total > 0.0:
            raise SlamInputError("a histogram floor model needs a positive total mass")
        with np.errstate(divide="ignore"):
            log_density = np.log(self.counts) - _LOG_BIN_VOLUME
        object.__setattr__(self, "_log_density", log_density.astype(np.float32))
        object.__setattr__(self, "_log_total", math.log(total))
        self.counts.setflags(write=False)
        self._log_density.setflags(write=False)

    @property
    def masses(self) -> npt.NDArray[np.float64]:
        """The total mass, as a one-element array (the Gaussian model's masses, summed)."""
        return np.array([self.counts.sum() + self.start_mass])

    def log_likelihood(self, rgb: npt.NDArray) -> npt.NDArray[np.float32]:
        """ln p(X | F) for (N, 3) colours in 0..255 units: (N,) float32."""
        log_mass = self._log_density[colour_bins(rgb)]
        if self.start is not None:
            log_mass = np.logaddexp(log_mass, np.float32(math.log(self.start_mass)) + self.start.log_likelihood(rgb))
        return np.maximum(log_mass - np.float32(self._log_total), np.float32(UNIFORM_LOG_DENSITY - MIN_LLR))


def histogram_starting_at(start: StartModel, total_mass: float) -> HistogramFloorModel:
    """The model before any update: the start-up Gaussians alone, with the steady-state mass."""
    return HistogramFloorModel(np.zeros(_BINS**3), start, float(total_mass))


def update_histogram(model: HistogramFloorModel, rgb_train: npt.NDArray, decay: float,
                     min_training_cells: int) -> HistogramFloorModel:
    """One update from (N, 3) training colours: everything decays, and the colours add a mass of 1 in all. Returns
    the model unchanged when N < min_training_cells. The start-up Gaussians go once their share of the mass times
    their peak density is under the uniform obstacle density: from then on they cannot make a colour floor."""
    x = np.asarray(rgb_train).reshape(-1, 3)
    if len(x) < min_training_cells:
        return model
    new = np.bincount(colour_bins(x), minlength=_BINS**3) / len(x)
    counts = decay * model.counts + new
    start, start_mass = model.start, decay * model.start_mass
    if start is not None:
        share = start_mass / (start_mass + counts.sum())
        if math.log(share) + start.peak_log_density < UNIFORM_LOG_DENSITY:
            start, start_mass = None, 0.0
    return HistogramFloorModel(counts, start, start_mass)

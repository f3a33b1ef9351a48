"""Free-space detection of paper 004 section III-D: floor colour against a uniform obstacle model, per map cell.

Each cell i of a 1 cm grid on the floor in front of the robot (base frame: x forward, y left) gets the colour X_i
of the floor-camera pixel that the calibrated homography H_f maps it to, and the log-likelihood ratio of eq. 2:

    llr_i = ln p(X_i | F) - ln p(X_i | O) + ln P(F) / P(O),

with p(X | F) the mixture of L Gaussians in RGB of eq. 3 and p(X | O) uniform over the RGB cube (1 / 256^3 in
0..255 units). The mixture is learned on the first frame from a small region at the image's bottom centre (assumed
free floor, as the paper says), then updated after every frame from the cells whose llr is above a threshold.

The update is our reading of the procedure the paper cites ([5]: Thrun et al., Stanley's adaptive road-colour
model, which is not in this repository): the training cells are summarised by k-means (k = L, seeded with the
current means) into a few Gaussians; each is merged into the existing Gaussian nearest to it in Mahalanobis
distance (d^2 = (mu_a - mu_b)' (S_a + S_b)^-1 (mu_a - mu_b)) when that is below a threshold, by moment matching
(masses added, mean and covariance of the union), or else replaces the existing Gaussian of least mass; then every
mass decays by a constant factor, so that the model follows slow lighting changes and forgets stale colours.

Decisions:
- L = 3 (the paper gives no value): a tiled floor shows a tile colour, a grout colour and the blend of the two at
  the grout's edges; more components over-fit the few thousand pixels of the learning region.
- A cell takes the colour of the pixel its centre falls in (nearest neighbour), not a bilinear blend. The far grid's
  cells are smaller than a pixel's footprint, and a blend across an obstacle's edge (a dark leg on a light floor)
  is a colour neither class produced, which can look like grout. Because the colour is a pixel's colour, the llr is
  evaluated once per distinct pixel the grid refers to and scattered to the cells: the same per-cell value (the
  same function of the same colour), with at most one evaluation per pixel, which is what keeps the far grid
  (137,000 cells in view, 15,000 distinct pixels behind them) within the time budget.
- The mixture is evaluated with per-Gaussian precomputed inverse Cholesky factors and log-normalisers (float32),
  combined by log-sum-exp; scikit-learn fits the first model only.
- Masses are per frame: each frame's training set counts as one frame's worth (mass 1), split among its clusters
  by their shares; so the decay factor alone sets the model's memory (about 1 / (1 - decay) frames), whatever the
  number of cells a frame contributes. The first model starts at the steady-state total, decay / (1 - decay), as
  if the learning region had been seen for the model's whole memory: the second frame moves it by a tenth, not by
  half.
- No update from a frame with too few confident cells (the view filled by an obstacle): the model is kept as is
  (no decay either), rather than learning from a handful of cells.
- train_on "driven" (ours, off): the training colours come instead from the floor the body has since driven over
  (algorithms/slam/driven_floor.py), pooled over frames until there are min_training_cells of them, so that the
  decay then counts updates, not frames.

numpy, scikit-learn and cv2 only; nothing here reads ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np
import numpy.typing as npt
from sklearn.mixture import GaussianMixture

from rigbench.algorithms.slam.driven_floor import BodyRect, DrivenFloorSamples
from rigbench.algorithms.slam.flat_marks import FlatMarkParams, FlatMarkTest
from rigbench.algorithms.slam.floor_calibration import FloorHomography
from rigbench.algorithms.slam.floor_histogram import HistogramFloorModel, histogram_starting_at, update_histogram
from rigbench.algorithms.slam.morphology import binary_opening
from rigbench.algorithms.slam.types import GridGeometry, LocalMap, SlamInputError
from rigbench.algorithms.types import CameraIntrinsics, Pose2D

# ln p(X | O): uniform density over the 8-bit RGB cube, in the same 0..255 units as the floor Gaussians.
OBSTACLE_LOG_LIKELIHOOD = -3.0 * math.log(256.0)
_LOG_2PI_3_2 = 1.5 * math.log(2.0 * math.pi)


@dataclass(frozen=True, slots=True)
class FreeSpaceParams:
    """Parameters of the free-space classifier. Lengths in metres; colours in 0..255 units."""

    # Local grid in the base frame (defaults: the near preset's, issue 10): rows along y, columns along x.
    x_min_m: float = 0.2
    x_max_m: float = 1.1
    half_width_m: float = 0.6
    resolution_m: float = 0.01  # paper III-C: "a resolution of 1cm^2 per cell"
    n_gaussians: int = 3  # L; see the module docstring
    # P(F): the paper fixes the priors empirically without giving them. 0.5 (prior log-odds 0) keeps the llr pure
    # evidence, so fusing many keyframes' llr (occupancy.py) does not add the prior once per keyframe.
    prior_free: float = 0.5
    # Learning region: the bottom-centre of the first image, as fractions of its width and height. 30 % x 15 %
    # (96 x 36 px at QVGA) is about 9 x 3 cm of floor 0.2 m ahead of the base for the near preset, 12 x 5 cm
    # 0.35 m ahead for the far one: surely free at start-up, and 3,456 samples for three Gaussians.
    learn_width_fraction: float = 0.30
    learn_height_fraction: float = 0.15
    # Cells with llr above this (odds e^3 ~ 20 : 1 for floor) train the update. A floor pixel near a component's
    # mean scores about 16.6 - 2.8 - 3 ln(sigma) + ln(weight) (5 to 11 for sigma of 2 to 10 levels), an obstacle
    # colour below 0.
    update_llr_threshold: float = 3.0
    # Merge gate: Mahalanobis distance between two Gaussians (with both covariances), the usual 3-sigma gate.
    merge_mahalanobis: float = 3.0
    # Mass decay per frame: memory of 1 / (1 - 0.9) = 10 frames, half a second at the floor camera's 20 Hz; room
    # lighting changes as the robot passes a window or lamp over seconds.
    mass_decay: float = 0.9
    # Smallest variance per channel (levels^2), added to every covariance: 8-bit quantisation and sensor noise are
    # at least a level or two, and a flat synthetic floor must not give a singular covariance.
    min_variance: float = 4.0
    # The update subsamples its training cells to at most this many (evenly strided, deterministic): three
    # Gaussians in RGB are well estimated from 2,000 samples, and k-means on them takes well under a millisecond.
    max_training_cells: int = 2000
    # Fewer confident cells than this: no update (see the module docstring).
    min_training_cells: int = 100
    # Obstacle evidence narrower than this is dropped (llr set to 0, no evidence): a floor's own small marks (grout
    # lines, flecks, scuffs of up to a few cm) break the paper's "large regions with homogeneous colour" at a 1 cm
    # grid, while the thinnest obstacles that matter to a robot of this size, desk and chair legs, are 5 cm or more
    # across. A morphological opening of the obstacle cells with a square of this side: chosen.
    min_obstacle_m: float = 0.04
    # The same in the image, where a grid cell is smaller than a pixel (far cells): obstacle pixels that an opening
    # with a square of this many pixels removes carry no evidence. Far away a floor mark of a pixel or two spans many
    # centimetres of floor and the metric opening above cannot remove it; a real obstacle there is wider than this
    # or is seen again, wider, as the robot comes nearer: chosen.
    min_obstacle_px: int = 3
    # Drop the runs of obstacle pixels that a flat mark min_obstacle_m deep could fill (ours; off: it maps better and
    # navigation on it collided more, measured 2026-12-24 in the README's findings): in every image column, a run
    # (bottom to top, between two floor pixels) spanning fewer than ceil(min_obstacle_m / d) + 2 rows, d the floor
    # depth of a pixel row at the run's foot; an interval of floor d_m deep meets at most ceil(d_m / d) + 1 rows.
    # Where a row spans more floor than a cell (the far camera from 1 m on: 1 cm of floor a row there, 4 cm at 2 m),
    # the grid repeats each row over several cells, so a 2 cm tile grout line 1.5 m ahead, touching two or three
    # rows, is 5 - 7 cm deep on the grid: the metric opening above keeps it, and the pixel opening does not reach it
    # where a pixel column is narrower than a cell (within about 2 m). Two thirds of the far camera's false obstacle
    # cells 0.5 - 2 m ahead lay on grout lines (nav/goal_pairs). A standing obstacle fills more rows than its floor
    # depth: a 6 cm chair base 1.5 m ahead about 20 (its front and top), a 4 cm mark there at most 3. A run with no
    # floor pixel above or below it in its column (cut by the grid's edge) is kept: its extent is unknown.
    drop_mark_runs: bool = False
    # Standing runs (ours; 0, the default: off): in every image column, the pixels from the top of the image down to
    # the first pixel whose llr is at least standing_llr are taken to stand up, and those among them the model calls
    # floor (llr in [0, standing_llr)) get obstacle evidence, llr - standing_llr, instead. Why: a floor has rarer
    # colours of its own (flecks, scuffs, grout), and a model faithful to it calls an obstacle of those colours floor
    # (the office's grey pillar: 95 % of its pixels, under a histogram of the true floor colours, or one trained on
    # the floor driven over; traced 2026-12-25 in the README's findings). Colour alone cannot tell them apart; where
    # they lie can: a mark on the floor has the floor's common colours above it in its column (the floor beyond it),
    # and an obstacle that stands taller than the camera has none, up to the top of the image. Offline, on 320 far
    # and 320 near frames of nav/explore (seed 4, the histogram driven over), 6 (odds 400 : 1) made the pillar's foot
    # (its lowest pixel in a column) an obstacle in 84 % of the far camera's columns (17 % without) and 39 % of the
    # near's (2 %), and 0.5 and 0.7 % more of their floor pixels obstacle; 4, 5 and 7 did worse on one or the
    # other: chosen so. Low obstacles, with floor visible above them, are not helped. It needs the llr of the whole
    # image: cheap with the histogram (a lookup), some 15 ms a frame with three Gaussians. In the closed loop (with
    # the histogram driven over and the back end's closure checks; the README's findings) nav/goal_pairs met every
    # criterion on seeds 0 - 3, and the explorations, driving twice as far, collided more: off.
    standing_llr: float = 0.0
    # Occlusion: the floor camera sees nothing of the floor behind an obstacle. A pixel above an obstacle's lowest
    # pixel in the same image column shows the obstacle (or what stands behind it), and the homography would put it
    # on the floor further away: such cells get no evidence (NaN) instead of obstacle evidence, so an obstacle is
    # mapped where it meets the floor, the "boundaries between free-space, obstacles and unexplored areas" of
    # III-E, and not as the long shadow its image casts on the floor plane. The lowest rows of an obstacle within
    # this many pixels of its foot still count as obstacle (its lower edge): chosen. None: no occlusion pass (the
    # plain projection of every pixel, for comparison).
    occlusion_tolerance_px: int | None = 2
    # A column occludes only when it holds at least this many obstacle pixels: a standing obstacle fills many rows
    # of its column (a leg or a wall up to 6 m away spans 12 rows or more below the horizon at this camera's height),
    # a flat floor mark a few (a 4 cm fleck 0.6 m ahead spans about 8), and one that slipped through the filters
    # above must not blank the floor behind it: chosen.
    occlusion_min_pixels: int = 12
    # Per run as well (ours; off: it maps obstacles better and navigation on it collides, measured 2026-12-24 and
    # written up in the README's findings): in every image column, each run of obstacle pixels (bottom to top, cells
    # without evidence skipped) keeps only its foot (occlusion_band_m below), whatever the column holds, and a run
    # with no floor pixel under it (cut by the bottom of the view) keeps nothing. A low obstacle fills too few rows
    # for the column rule above (a chair's 6 cm base 3 m ahead: about 6), and its front face and top, projected onto
    # the floor, land up to h / (h - z) as far away as they stand (camera height h, point height z): a radial streak
    # behind it on the map, most of the far camera's false obstacles. An obstacle cut by the bottom of the view
    # stands nearer than its lowest pixel (the far camera is blind within 0.6 m), so that pixel's floor point is not
    # where it stands. The floor seen beyond a run keeps its evidence (the column rule still blanks what lies behind
    # a tall obstacle). The streaks lie largely over the low obstacles' real footprints, which the foot alone leaves
    # unknown, and DWA, which steers by obstacle cells, then found its way between the feet.
    occlusion_per_run: bool = False
    # How far beyond its foot a run keeps obstacle evidence, on the floor: the global map drops obstacle blobs
    # narrower than 6 cm (OccupancyParams.min_obstacle_m), so a thinner band would be erased there; an obstacle at
    # least this deep (a 5 cm leg: within a centimetre) holds the band inside its footprint. Beyond it, where a pixel
    # spans more than the band, the run's lowest pixel is kept alone: chosen.
    occlusion_band_m: float = 0.06
    # The shadow (LocalMap.shadow; ours; 0: none, the default): the cells the occlusion passes leave without
    # evidence that lie within this distance of an obstacle cell the map keeps. The floor hidden just behind an
    # obstacle's foot may be the obstacle itself: a chair's base is 0.56 m across, and from in front the camera sees
    # its front edge only. The maps leave the shadow unknown (it is no evidence); navigation takes it as an obstacle
    # (algorithms/navigation/node.py). Measured with 0.5 m, a little under the base's diameter (chosen), in the
    # closed loop on 2026-12-24 (the README's navigation findings): off.
    shadow_m: float = 0.0
    # Only an obstacle at least this wide and deep casts a shadow (an opening of the obstacle cells with a square of
    # this side; 0, the default: every kept obstacle cell casts one). A floor mark that passed min_obstacle_m (4 cm)
    # still stands below tall obstacles in its image column, where the column rule makes it the foot, and its shadow
    # puts a 0.5 m blob on open floor (traced in nav/goal_pairs, seed 1: a field of them walled the robot in). A desk
    # leg is 5 cm across, so 0.05 removes the marks' shadows and may remove a leg's: measured, in the same finding.
    shadow_min_foot_m: float = 0.0
    # Which cells train the model's update: "confident", the paper's (the cells whose llr is above
    # update_llr_threshold), or "driven" (ours; algorithms/slam/driven_floor.py; measured 2026-12-24 in the README's
    # findings: it maps with fewer false obstacles and navigation on it collided far more): the colours of the cells
    # straight ahead that the robot's body has since driven over, by wheel odometry. "driven" needs the odometry
    # pose at every frame (classify's odom) and the body (driven_body_m).
    train_on: str = "confident"
    # The body for "driven": (front, rear, half width) in metres about the base (the host fills it from the robot).
    driven_body_m: tuple[float, float, float] | None = None
    # The floor likelihood p(X | F): "gaussians", eq. 3's mixture of n_gaussians, or "histogram" (ours;
    # algorithms/slam/floor_histogram.py), a 32^3-bin colour histogram of the training colours, mixed with the first
    # frame's Gaussians as fitted until it outweighs them. Off (measured 2026-12-24, in the README's findings): with
    # the paper's confident cells it shrinks onto the colours it already holds and walls the robot in; trained on the
    # floor driven over, nav/goal_pairs gives up far fewer goals, but the explorations collide more.
    floor_model: str = "gaussians"
    # The histogram's mass decay per update: a memory of 1 / (1 - 0.99) = 100 updates, some 10^4 - 10^5 colours,
    # enough to fill the few hundred bins a floor's colours take (the mixture's 10 updates would leave most of them
    # empty, and an empty bin is obstacle): chosen.
    histogram_decay: float = 0.99
    # Flat marks by planar parallax (ours; 0, the default: off; algorithms/slam/flat_marks.py): obstacle blobs that
    # stay put on the floor plane between this frame and one at least this far back by odometry are floor marks, and
    # their pixels carry no evidence. Needs the odometry pose at every frame (classify's odom). 0.1 m gives a point
    # 5 cm high 2.6 - 2.9 px of parallax at the near grid's far corners, under the test's 3 px; 0.2 m gives 3.5 - 4.5.
    # Measured 2026-12-25 (the README's findings): on slam/floor_angles the near map's boundary error went from 48.2
    # to 30.0 cm (still failing), and nav/goal_pairs gave a goal up on seed 1: off. About 26 ms more per floor frame.
    flat_mark_baseline_m: float = 0.0
    kmeans_iterations: int = 5  # seeded with the current means, k-means settles in a few (or moves < 0.1 level)
    random_state: int = 0  # scikit-learn's fit of the first model

    def __post_init__(self) -> None:
        if not (self.x_max_m > self.x_min_m and self.half_width_m > 0 and self.resolution_m > 0):
            raise SlamInputError(f"free-space grid needs x_max_m > x_min_m, half_width_m > 0, resolution_m > 0; got "
                                 f"{self.x_min_m}, {self.x_max_m}, {self.half_width_m}, {self.resolution_m}")
        if not 0.0 < self.prior_free < 1.0:
            raise SlamInputError(f"prior_free must be in (0, 1), got {self.prior_free}")
        if not 0.0 < self.mass_decay < 1.0:
            raise SlamInputError(f"mass_decay must be in (0, 1), got {self.mass_decay}")
        if not self.flat_mark_baseline_m >= 0.0:
            raise SlamInputError(f"flat_mark_baseline_m must be at least 0 (0: off), got {self.flat_mark_baseline_m}")
        if not self.standing_llr >= 0.0:
            raise SlamInputError(f"standing_llr must be at least 0 (0: off), got {self.standing_llr}")
        if not self.occlusion_band_m >= 0.0:
            raise SlamInputError(f"occlusion_band_m must be at least 0, got {self.occlusion_band_m}")
        if not (self.shadow_m >= 0.0 and self.shadow_min_foot_m >= 0.0):
            raise SlamInputError(f"shadow_m and shadow_min_foot_m must be at least 0, got {self.shadow_m}, "
                                 f"{self.shadow_min_foot_m}")
        if self.floor_model not in ("gaussians", "histogram"):
            raise SlamInputError(f"floor_model must be 'gaussians' or 'histogram', got {self.floor_model!r}")
        if not 0.0 < self.histogram_decay < 1.0:
            raise SlamInputError(f"histogram_decay must be in (0, 1), got {self.histogram_decay}")
        if self.train_on not in ("confident", "driven"):
            raise SlamInputError(f"train_on must be 'confident' or 'driven', got {self.train_on!r}")
        if self.driven_body_m is not None:
            BodyRect(*self.driven_body_m)  # raises on a degenerate body
        if self.n_gaussians < 1:
            raise SlamInputError(f"n_gaussians must be at least 1, got {self.n_gaussians}")
        if not (0 < self.learn_width_fraction <= 1 and 0 < self.learn_height_fraction <= 1):
            raise SlamInputError("the learning region's fractions must be in (0, 1]")

    @classmethod
    def for_preset(cls, preset: str) -> FreeSpaceParams:
        """The grids of issue 10: "near" x 0.2..1.1 m, |y| <= 0.6 m; "far" x 0.6..4.5 m, |y| <= 2.5 m."""
        extents = {"near": (0.2, 1.1, 0.6), "far": (0.6, 4.5, 2.5)}
        if preset not in extents:
            raise SlamInputError(f"unknown floor camera preset {preset!r}; known: {sorted(extents)}")
        x_min_m, x_max_m, half_width_m = extents[preset]
        return cls(x_min_m=x_min_m, x_max_m=x_max_m, half_width_m=half_width_m)

    def geometry(self) -> GridGeometry:
        cols = int(round((self.x_max_m - self.x_min_m) / self.resolution_m))
        rows = int(round(2.0 * self.half_width_m / self.resolution_m))
        return GridGeometry(self.resolution_m, (self.x_min_m, -self.half_width_m), (rows, cols))

    @property
    def log_prior_ratio(self) -> float:
        return math.log(self.prior_free / (1.0 - self.prior_free))


@dataclass(frozen=True, slots=True, eq=False)
class FloorModel:
    """The floor colour model of eq. 3: L Gaussians in RGB (0..255 units) with masses (unnormalised weights).

    means: (L, 3) float64; covariances: (L, 3, 3) float64, symmetric positive definite; masses: (L,) float64 > 0.
    """

    means: npt.NDArray[np.float64]
    covariances: npt.NDArray[np.float64]
    masses: npt.NDArray[np.float64]
    _cholesky_inv: npt.NDArray[np.float32] = field(init=False, repr=False)  # (L, 3, 3), L^-1 with S = L L'
    _log_norm: npt.NDArray[np.float32] = field(init=False, repr=False)  # (L,) ln(w_j / sum w) - ln((2pi)^1.5 |S|^.5)

    def __post_init__(self) -> None:
        n = len(self.masses)
        if self.means.shape != (n, 3) or self.covariances.shape != (n, 3, 3) or n == 0:
            raise SlamInputError(f"a floor model needs (L, 3) means, (L, 3, 3) covariances and (L,) masses; got "
                                 f"{self.means.shape}, {self.covariances.shape}, {self.masses.shape}")
        if not np.all(self.masses > 0):
            raise SlamInputError(f"floor model masses must be positive, got {self.masses}")
        try:
            chol = np.linalg.cholesky(self.covariances)
        except np.linalg.LinAlgError as err:
            raise SlamInputError("floor model covariances must be positive definite") from err
        log_det_half = np.log(np.diagonal(chol, axis1=1, axis2=2)).sum(axis=1)
        log_w = np.log(self.masses / self.masses.sum())
        object.__setattr__(self, "_cholesky_inv", np.linalg.inv(chol).astype(np.float32))
        object.__setattr__(self, "_log_norm", (log_w - _LOG_2PI_3_2 - log_det_half).astype(np.float32))
        for a in (self.means, self.covariances, self.masses, self._cholesky_inv, self._log_norm):
            a.setflags(write=False)

    def log_likelihood(self, rgb: npt.NDArray) -> npt.NDArray[np.float32]:
        """ln p(X | F) of eq. 3 for (N, 3) colours in 0..255 units: (N,) float32."""
        x = np.asarray(rgb, dtype=np.float32)
        per_gaussian = np.empty((len(self.masses), len(x)), np.float32)
        for j in range(len(self.masses)):
            z = (x - self.means[j].astype(np.float32)) @ self._cholesky_inv[j].T
            per_gaussian[j] = self._log_norm[j] - 0.5 * np.einsum("ij,ij->i", z, z)
        top = per_gaussian.max(axis=0)
        return top + np.log(np.exp(per_gaussian - top).sum(axis=0))

    @property
    def peak_log_density(self) -> float:
        """An upper bound on max ln p(X | F): the log of the sum of every Gaussian's peak."""
        return float(np.logaddexp.reduce(self._log_norm.astype(np.float64)))


def learn_floor_model(rgb: npt.NDArray, params: FreeSpaceParams) -> FloorModel:
    """The first model: scikit-learn's mixture of L full-covariance Gaussians on (N, 3) floor colours.

    The first model's masses add up to the steady-state total (module docstring), split by the mixture weights.
    """
    x = np.asarray(rgb, dtype=np.float64).reshape(-1, 3)
    if len(x) < 10 * params.n_gaussians:
        raise SlamInputError(f"{len(x)} floor samples cannot fit {params.n_gaussians} Gaussians; enlarge the "
                             f"learning region")
    gmm = GaussianMixture(n_components=params.n_gaussians, covariance_type="full",
                          reg_covar=params.min_variance, random_state=params.random_state).fit(x)
    steady_mass = params.mass_decay / (1.0 - params.mass_decay)
    return FloorModel(gmm.means_.copy(), gmm.covariances_.copy(), steady_mass * gmm.weights_)


def floor_llr(model: FloorModel | HistogramFloorModel, rgb: npt.NDArray,
              params: FreeSpaceParams) -> npt.NDArray[np.float32]:
    """Eq. 2 for (N, 3) colours: ln p(X | F) - ln p(X | O) + ln P(F) / P(O), (N,) float32."""
    return model.log_likelihood(rgb) + np.float32(params.log_prior_ratio - OBSTACLE_LOG_LIKELIHOOD)


def _merge(m_a: float, mu_a: np.ndarray, s_a: np.ndarray, m_b: float, mu_b: np.ndarray,
           s_b: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Moment matching: the mass, mean and covariance of the union of two weighted Gaussians."""
    m = m_a + m_b
    mu = (m_a * mu_a + m_b * mu_b) / m
    d = mu_a - mu_b
    return m, mu, (m_a * s_a + m_b * s_b) / m + (m_a * m_b / m**2) * np.outer(d, d)


def update_floor_model(model: FloorModel, rgb_train: npt.NDArray, params: FreeSpaceParams) -> FloorModel:
    """One update after a frame, from (N, 3) colours of its confident floor cells (our reading of [5], see above).

    Returns the model unchanged when N < params.min_training_cells.
    """
    x = np.asarray(rgb_train, dtype=np.float32).reshape(-1, 3)
    if len(x) < params.min_training_cells:
        return model
    if len(x) > params.max_training_cells:
        x = x[np.linspace(0, len(x) - 1, params.max_training_cells).astype(np.intp)]
    # Seeded with the current means (each colour starts in its nearest Gaussian's cluster), so no random start:
    # cv2.kmeans with initial labels and one attempt draws no random numbers (an empty cluster takes the point
    # farthest from the centre of the largest one).
    means32 = model.means.astype(np.float32)
    initial = np.argmin(((x[:, None, :] - means32[None]) ** 2).sum(axis=2), axis=1).astype(np.int32)[:, None]
    criteria = (cv2.TERM_CRITERIA_MAX_ITER | cv2.TERM_CRITERIA_EPS, params.kmeans_iterations, 0.1)
    _, labels, _ = cv2.kmeans(x, len(means32), initial, criteria, 1, cv2.KMEANS_USE_INITIAL_LABELS)
    labels = labels.ravel()
    means = model.means.copy()
    covariances = model.covariances.copy()
    masses = model.masses.copy()
    regulariser = params.min_variance * np.eye(3)
    counts = np.bincount(labels, minlength=len(means32))
    for k in np.flatnonzero(counts >= 4):  # a covariance in 3-D needs a few samples
        members = x[labels == k].astype(np.float64)
        mu_new = members.mean(axis=0)
        s_new = np.cov(members, rowvar=False) + regulariser
        m_new = counts[k] / len(x)  # a frame's worth of mass, split by the clusters' shares
        d = means - mu_new
        sums = covariances + s_new
        d2 = np.einsum("li,li->l", d, np.linalg.solve(sums, d[..., None])[..., 0])
        j = int(np.argmin(d2))
        if d2[j] < params.merge_mahalanobis**2:
            masses[j], means[j], covariances[j] = _merge(masses[j], means[j], covariances[j], m_new, mu_new, s_new)
        else:
            j = int(np.argmin(masses))
            masses[j], means[j], covariances[j] = m_new, mu_new, s_new
    masses *= params.mass_decay
    return FloorModel(means, covariances, masses)


class FreeSpaceClassifier:
    """Paper 004 III-D per floor frame: image -> LocalMap of llr in the base frame, learning and updating the model.

    State: the floor model (None before the first frame); `reset()` forgets it. The cell-to-pixel lookup is
    computed once here, since H_f is fixed for a run.
    """

    def __init__(self, homography: FloorHomography, intrinsics: CameraIntrinsics,
                 params: FreeSpaceParams = FreeSpaceParams()) -> None:
        self._params = params
        self._intrinsics = intrinsics
        self._geometry = params.geometry()
        centres = self._geometry.cell_centres_m().reshape(-1, 2)
        uv, in_front = homography.project(centres)
        # Pixel (u, v) covers [u, u + 1) x [v, v + 1) (floor_calibration.py), so the cell's pixel is floor(uv).
        uv_px = np.floor(np.where(in_front[:, None], uv, -1.0))
        inside = (in_front & (uv_px[:, 0] >= 0) & (uv_px[:, 0] < intrinsics.width_px)
                  & (uv_px[:, 1] >= 0) & (uv_px[:, 1] < intrinsics.height_px))
        flat_px = uv_px[inside, 1].astype(np.intp) * intrinsics.width_px + uv_px[inside, 0].astype(np.intp)
        # The distinct pixels behind the cells in view, and for every cell of the grid the index of its pixel among
        # them, or len(pixels) (a NaN sentinel) for a cell out of view: one gather builds the whole map.
        self._pixels, first_cell, pixel_of_cell = np.unique(flat_px, return_index=True, return_inverse=True)
        self._pixel_cells = np.flatnonzero(inside)[first_cell]  # per distinct pixel, a cell (flat) that samples it
        self._lookup = np.full(len(centres), len(self._pixels), np.intp)
        self._lookup[inside] = pixel_of_cell
        self._cells_in_view = int(inside.sum())
        self._model: FloorModel | HistogramFloorModel | None = None
        # Every pixel centre's floor point (base frame, NaN at and above the horizon): how far beyond its foot an
        # obstacle pixel's floor point lies (_run_tops).
        self._pixel_floor_m: npt.NDArray[np.float64] | None = None
        if params.occlusion_per_run:
            u, v = np.meshgrid(np.arange(intrinsics.width_px) + 0.5, np.arange(intrinsics.height_px) + 0.5)
            xy, ahead = homography.back_project(np.stack([u.ravel(), v.ravel()], axis=1))
            self._pixel_floor_m = np.where(ahead[:, None], xy, np.nan)
        # For drop_mark_runs: the pixels in view in column-major order (top to bottom within a column), and per
        # pixel in view the fewest rows a run whose foot it is must span (see FreeSpaceParams.drop_mark_runs).
        self._column_order: npt.NDArray[np.intp] | None = None
        self._mark_rows = np.zeros(0)
        if params.drop_mark_runs:
            w = intrinsics.width_px
            row_px, col_px = self._pixels // w, self._pixels % w
            self._column_order = np.lexsort((row_px, col_px))
            up, ahead_up = homography.back_project(np.stack([col_px + 0.5, row_px.astype(np.float64)], axis=1))
            down, ahead_down = homography.back_project(np.stack([col_px + 0.5, row_px + 1.0], axis=1))
            with np.errstate(invalid="ignore", divide="ignore"):  # a row at the horizon spans unbounded floor
                depth_m = np.where(ahead_up & ahead_down, np.linalg.norm(up - down, axis=1), np.inf)
                self._mark_rows = np.ceil(params.min_obstacle_m / depth_m) + 2
        self._flat: FlatMarkTest | None = None
        if params.flat_mark_baseline_m > 0:
            self._flat = FlatMarkTest(homography, intrinsics, FlatMarkParams(params.flat_mark_baseline_m))
            # The pixels the grid does not sample: the view goes on beyond it.
            self._beyond = np.ones(intrinsics.height_px * intrinsics.width_px, bool)
            self._beyond[self._pixels] = False
        # For train_on "driven": the store of driven-over colours, and the grid cells (flat) a frame adds to it.
        self._driven: DrivenFloorSamples | None = None
        self._strip_cells = np.zeros(0, np.intp)
        self._strip_xy_m = np.zeros((0, 2))
        self._pending: list[npt.NDArray[np.uint8]] = []
        if params.train_on == "driven":
            if params.driven_body_m is None:
                raise SlamInputError("train_on 'driven' needs the robot's body (FreeSpaceParams.driven_body_m)")
            self._driven = DrivenFloorSamples(BodyRect(*params.driven_body_m))
            strip = self._driven.strip_cells(self._geometry.cell_centres_m()).reshape(-1)
            self._strip_cells = np.flatnonzero(strip & (self._lookup < len(self._pixels)))
            self._strip_xy_m = centres[self._strip_cells]
        # The pixels whose whole min_obstacle_px neighbourhood is sampled by some cell (far cells: several cells a
        # pixel); elsewhere (near cells: several pixels a cell, one sampled) a pixel opening would see gaps.
        k = params.min_obstacle_px
        self._dense: npt.NDArray[np.bool_] | None = None
        if k >= 2:
            sampled = np.zeros(intrinsics.height_px * intrinsics.width_px, np.uint8)
            sampled[self._pixels] = 1
            self._dense = cv2.erode(sampled.reshape(intrinsics.height_px, intrinsics.width_px),
                                    np.ones((2 * k - 1, 2 * k - 1), np.uint8)).reshape(-1).astype(bool)

    @property
    def geometry(self) -> GridGeometry:
        return self._geometry

    @property
    def model(self) -> FloorModel | HistogramFloorModel | None:
        return self._model

    @property
    def cells_in_view(self) -> int:
        return self._cells_in_view

    @property
    def pixels_in_view(self) -> int:
        return len(self._pixels)

    @property
    def pixels(self) -> npt.NDArray[np.intp]:
        """The flat indices (row * width + column) of the distinct pixels the grid samples, ascending."""
        return self._pixels

    @property
    def pixel_cells(self) -> npt.NDArray[np.intp]:
        """Per pixel of `pixels`, the flat index of a grid cell that samples it (its llr is the pixel's)."""
        return self._pixel_cells

    def reset(self) -> None:
        self._model = None
        if self._flat is not None:
            self._flat.reset()
        if self._driven is not None:
            self._driven = DrivenFloorSamples(self._driven.body)
            self._pending = []

    def learning_pixels(self, image: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
        """(N, 3) colours of the bottom-centre learning region of an image."""
        h, w = image.shape[:2]
        rows = max(1, round(self._params.learn_height_fraction * h))
        cols = max(1, round(self._params.learn_width_fraction * w))
        c0 = (w - cols) // 2
        return image[h - rows:, c0:c0 + cols].reshape(-1, 3)

    def _standing(self, llr_image: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        """The llr of the pixels in view from the (H * W,) llr of the whole image, the standing runs' floor pixels
        given obstacle evidence (FreeSpaceParams.standing_llr)."""
        h, w = self._intrinsics.height_px, self._intrinsics.width_px
        threshold = np.float32(self._params.standing_llr)
        common = llr_image.reshape(h, w) >= threshold
        first = np.where(common.any(axis=0), common.argmax(axis=0), h)  # per column, the first common row from the top
        llr = llr_image[self._pixels]
        standing = (self._pixels // w) < first[self._pixels % w]  # by construction, these pixels' llr < threshold
        llr[standing & (llr >= 0)] -= threshold
        return llr

    def _drop_specks(self, llr: npt.NDArray[np.float32]) -> None:
        """Sets to 0 the obstacle cells (llr < 0) that an opening with a min_obstacle_m square removes."""
        k = int(round(self._params.min_obstacle_m / self._params.resolution_m))
        if k < 2:
            return
        obstacle = (llr < 0).astype(np.uint8)  # NaN compares false: unseen cells are not obstacles
        kept = binary_opening(obstacle, k)
        llr[(obstacle > kept)] = 0.0

    def _drop_pixel_specks(self, llr_pixel: npt.NDArray[np.float32]) -> None:
        """Sets to 0 the obstacle pixels (llr < 0) that an opening with a min_obstacle_px square removes, where the
        grid samples every pixel (where cells are smaller than pixels, the metric opening of _drop_specks does it)."""
        k = self._params.min_obstacle_px
        if k < 2 or self._dense is None:
            return
        h, w = self._intrinsics.height_px, self._intrinsics.width_px
        mask = np.zeros(h * w, np.uint8)
        mask[self._pixels] = llr_pixel[:-1] < 0
        kept = binary_opening(mask.reshape(h, w), k).reshape(-1)
        llr_pixel[:-1][((mask > kept) & self._dense)[self._pixels]] = 0.0

    def _drop_flat_marks(self, llr: npt.NDArray[np.float32], image: npt.NDArray[np.uint8], odom: Pose2D | None) -> None:
        """Sets to 0 the obstacle cells whose pixels lie in blobs the planar-parallax test finds flat
        (FreeSpaceParams.flat_mark_baseline_m). It runs on the cells the openings kept, so that tile grout, which
        they remove, does not join every mark of the view into one blob that reaches the view's edge."""
        if odom is None:
            raise SlamInputError("flat_mark_baseline_m needs the odometry pose of every floor frame")
        flat_llr = llr.reshape(-1)
        cells = np.flatnonzero((flat_llr < 0) & (self._lookup < len(self._pixels)))
        h, w = image.shape[:2]
        obstacle = np.zeros(h * w, bool)
        obstacle[self._pixels[self._lookup[cells]]] = True
        # Beyond the grid the view goes on (to the image's top, or the horizon): what stands there joins the blob it
        # touches, so a wall or a pillar whose foot is in the grid reaches the image's top row and is not tested.
        # The floor's own thin marks there (grout), which no opening has removed, are removed first (a 5 px
        # opening), lest they carry every mark to the top row. (Counting only the pixels further ahead than the grid
        # and above the horizon, not those beside it, gave 30.9 cm on slam/floor_angles' near map against 30.0.)
        beyond = self._beyond
        outside = (floor_llr(self._model, image.reshape(-1, 3)[beyond], self._params) < 0)
        mask = np.zeros(h * w, np.uint8)
        mask[np.flatnonzero(beyond)[outside]] = 1
        obstacle |= binary_opening(mask.reshape(h, w), 5).reshape(-1).astype(bool)
        flat = self._flat.flat_pixels(image, odom, obstacle)
        flat_llr[cells[flat[self._pixels[self._lookup[cells]]]]] = 0.0

    def _drop_mark_runs(self, llr_pixel: npt.NDArray[np.float32]) -> None:
        """Sets to 0 the obstacle pixels of the runs a flat mark min_obstacle_m deep could fill (see
        FreeSpaceParams.drop_mark_runs). The grid samples some pixels only, so a run is a column's sampled obstacle
        pixels between two sampled floor pixels (samples without evidence skipped), and its extent the rows from its
        top sample to its foot sample. Where cells are larger than pixels a column is sampled every few rows, and the
        rows between a run's end and the next floor sample are as likely floor; a standing obstacle spans many times
        the rows a mark meets (FreeSpaceParams.drop_mark_runs), so the margin is in the rows needed, not in the
        extent. A run with no floor sample above or below it in its column is cut by the grid's edge and kept."""
        if self._column_order is None:
            return
        w = self._intrinsics.width_px
        order = self._column_order[llr_pixel[:-1][self._column_order] != 0]  # 0: a speck dropped, no evidence
        if len(order) == 0:
            return
        obstacle = llr_pixel[order] < 0
        row, col = self._pixels[order] // w, self._pixels[order] % w
        new_column = np.r_[True, col[1:] != col[:-1]]
        starts = np.flatnonzero(obstacle & (new_column | ~np.r_[False, obstacle[:-1]]))
        ends = np.flatnonzero(obstacle & (np.r_[new_column[1:], True] | ~np.r_[obstacle[1:], False]))
        # A floor sample bounds a run where the sample before its start (after its end) is in the same column.
        above_ok = (starts > 0) & ~new_column[starts]
        below_ok = (ends + 1 < len(order)) & ~new_column[np.minimum(ends + 1, len(order) - 1)]
        extent = row[ends] - row[starts] + 1
        mark = above_ok & below_ok & (extent < self._mark_rows[order[ends]])
        if not mark.any():
            return
        inside = np.zeros(len(order) + 1, np.int32)
        np.add.at(inside, starts[mark], 1)
        np.add.at(inside, ends[mark] + 1, -1)
        llr_pixel[order[np.cumsum(inside[:-1]) > 0]] = 0.0

    def _occlude(self, llr: npt.NDArray[np.float32]) -> npt.NDArray[np.bool_] | None:
        """Sets to NaN the cells whose pixel lies above the lowest obstacle pixel of its image column (see
        FreeSpaceParams.occlusion_tolerance_px), after the specks are dropped; returns the occluded cells (rows,
        cols), or None where nothing is occluded."""
        if self._params.occlusion_tolerance_px is None:
            return None
        h, w = self._intrinsics.height_px, self._intrinsics.width_px
        flat = llr.reshape(-1)
        cells = np.flatnonzero(flat < 0)
        if len(cells) == 0:
            return None
        mask = np.zeros(h * w, bool)
        mask[self._pixels[self._lookup[cells]]] = True  # obstacle cells are in view: their lookup is a real pixel
        rows = np.arange(h)[:, None]
        image = mask.reshape(h, w)
        foot = np.where(image, rows, -1).max(axis=0)  # the lowest obstacle pixel per column
        foot[image.sum(axis=0) < self._params.occlusion_min_pixels] = -1  # too few to be a standing obstacle
        occluded = (rows < (foot - self._params.occlusion_tolerance_px)[None, :]).reshape(-1)
        occluded_px = np.append(occluded[self._pixels], False)  # the NaN sentinel is never occluded
        if self._pixel_floor_m is not None:  # FreeSpaceParams.occlusion_per_run
            occluded_px[:-1] |= self._run_tops(flat, mask[self._pixels], self._pixel_floor_m)
        occluded_cells = occluded_px[self._lookup]
        flat[occluded_cells] = np.nan
        return occluded_cells.reshape(llr.shape)

    def _shadow(self, llr: npt.NDArray[np.float32], occluded: npt.NDArray[np.bool_] | None
                ) -> npt.NDArray[np.bool_] | None:
        """The occluded cells within shadow_m of an obstacle cell the map keeps (FreeSpaceParams.shadow_m)."""
        if self._params.shadow_m <= 0 or occluded is None:
            return None
        obstacle = llr < 0  # NaN compares false
        k = int(round(self._params.shadow_min_foot_m / self._params.resolution_m))
        if k >= 2:
            obstacle = binary_opening(obstacle.astype(np.uint8), k).astype(bool)
        if not obstacle.any():
            return None
        # cv2's exact Euclidean distance (DIST_MASK_PRECISE), in cells, to the nearest obstacle cell
        distance = cv2.distanceTransform((~obstacle).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
        return occluded & (distance * self._params.resolution_m <= self._params.shadow_m)

    def _run_tops(self, flat: npt.NDArray[np.float32], obstacle_px: npt.NDArray[np.bool_],
                  pixel_floor_m: npt.NDArray[np.float64]) -> npt.NDArray[np.bool_]:
        """Per pixel in view (self._pixels' order): an obstacle pixel whose floor point lies more than
        occlusion_band_m beyond its run's foot (the run's lowest pixel, above the nearest floor pixel under it in its
        image column), or with no floor pixel under it (FreeSpaceParams.occlusion_per_run).

        The grid samples some pixels only (near cells span several pixels, and even far cells skip a pixel column
        here and there), so the columns are first filled densely: every pixel takes the state (floor, obstacle) of
        the nearest sampled pixel that has evidence. Below the view's near edge that is the bottom row's state, so
        an obstacle cut by the bottom of the view has no floor under it.
        """
        n = len(self._pixels)
        h, w = self._intrinsics.height_px, self._intrinsics.width_px
        in_view = self._lookup < n
        floor_px = np.zeros(n, bool)
        floor_px[self._lookup[in_view & (flat > 0)]] = True
        floor_px &= ~obstacle_px  # a pixel some of whose cells are obstacles is an obstacle pixel
        known = obstacle_px | floor_px
        if not known.any():
            return np.zeros(n, bool)
        sources = np.ones(h * w, np.uint8)
        sources[self._pixels[known]] = 0
        _, label = cv2.distanceTransformWithLabels(sources.reshape(h, w), cv2.DIST_L2, 3,
                                                   labelType=cv2.DIST_LABEL_PIXEL)
        # Labels number the source pixels 1.. in raster order, which is self._pixels' (sorted) order.
        floor_dense = floor_px[known][label - 1]
        rows = np.broadcast_to(np.arange(h)[:, None], (h, w))
        floor_below = np.minimum.accumulate(np.where(floor_dense, rows, 2 * h)[::-1], axis=0)[::-1]
        below = floor_below.reshape(-1)[self._pixels]
        has_floor = below < h
        foot = np.where(has_floor, (below - 1) * w + self._pixels % w, 0)  # the run's lowest pixel, dense
        with np.errstate(invalid="ignore"):  # NaN: a foot above the horizon, not kept
            beyond_m = np.linalg.norm(pixel_floor_m[self._pixels] - pixel_floor_m[foot], axis=1)
            top = obstacle_px & ~(has_floor & (beyond_m <= self._params.occlusion_band_m))
        # A run's lowest sampled pixel is its foot all the same, where the band holds no sample (far away, a pixel
        # spans more than the band; or a pixel column the grid skips), as in the column rule: kept (a run is a
        # column and the floor pixel under it).
        runs = np.flatnonzero(obstacle_px & has_floor)
        if len(runs):
            key = (self._pixels[runs] % w) * (h + 1) + below[runs]
            order = np.lexsort((-self._pixels[runs], key))  # per run, the lowest pixel (largest row) first
            first = np.r_[True, key[order][1:] != key[order][:-1]]
            top[runs[order[first]]] = False
        return top

    def _update(self, rgb_train: npt.NDArray[np.uint8]) -> FloorModel | HistogramFloorModel:
        if isinstance(self._model, HistogramFloorModel):
            return update_histogram(self._model, rgb_train, self._params.histogram_decay,
                                    self._params.min_training_cells)
        return update_floor_model(self._model, rgb_train, self._params)

    def classify(self, image: npt.NDArray[np.uint8], *, update: bool = True, odom: Pose2D | None = None,
                 stamp_s: float | None = None) -> LocalMap:
        """The local map of one floor frame (learning the model first if there is none).

        Args:
          image: (H, W, 3) uint8 RGB floor-camera frame, row 0 at the top, of the intrinsics' size.
          update: update the model afterwards, from this frame's confident cells or (train_on "driven") from the
            stored colours of the floor the body has since passed over.
          odom: the wheel-odometry pose of the base at this frame, and stamp_s the frame's stamp; needed by train_on
            "driven".
        Returns:
          LocalMap in the base frame: llr (rows, cols) float32, NaN for cells the camera does not see.
        """
        expected = (self._intrinsics.height_px, self._intrinsics.width_px, 3)
        if image.shape != expected or image.dtype != np.uint8:
            raise SlamInputError(f"free-space classification needs a {expected} uint8 RGB image, got "
                                 f"{image.shape} {image.dtype}")
        if self._model is None:
            self._model = learn_floor_model(self.learning_pixels(image), self._params)
            if self._params.floor_model == "histogram":
                decay = self._params.histogram_decay
                self._model = histogram_starting_at(self._model, decay / (1.0 - decay))
        rgb = image.reshape(-1, 3)[self._pixels]
        llr_pixel = np.empty(len(self._pixels) + 1, np.float32)
        if self._params.standing_llr > 0:
            llr_pixel[:-1] = self._standing(floor_llr(self._model, image.reshape(-1, 3), self._params))
        else:
            llr_pixel[:-1] = floor_llr(self._model, rgb, self._params)
        llr_pixel[-1] = np.nan
        self._drop_pixel_specks(llr_pixel)
        self._drop_mark_runs(llr_pixel)
        llr = llr_pixel[self._lookup].reshape(self._geometry.shape)
        self._drop_specks(llr)
        if self._flat is not None:
            self._drop_flat_marks(llr, image, odom)
        shadow = self._shadow(llr, self._occlude(llr))
        if update and self._driven is not None:
            if odom is None or stamp_s is None:
                raise SlamInputError("train_on 'driven' needs the odometry pose and the stamp of every floor frame")
            pose = (odom.x_m, odom.y_m, odom.theta_rad)
            self._pending.append(self._driven.release(pose, stamp_s))
            seen = np.isfinite(llr.reshape(-1)[self._strip_cells])  # NaN: occluded, the pixel shows no floor there
            self._driven.add(pose, stamp_s, self._strip_xy_m[seen], rgb[self._lookup[self._strip_cells[seen]]])
            # A frame releases what the body newly covers, a few to a few hundred colours: they are pooled until
            # there are min_training_cells, and then train one update (so the decay counts updates, not frames).
            if sum(len(p) for p in self._pending) >= self._params.min_training_cells:
                self._model = self._update(np.concatenate(self._pending))
                self._pending = []
        elif update:
            confident = np.flatnonzero(llr.reshape(-1) > self._params.update_llr_threshold)  # NaN is not confident
            n_max = self._params.max_training_cells
            if len(confident) > n_max:  # the same even stride update_floor_model uses, before gathering colours
                confident = confident[np.linspace(0, len(confident) - 1, n_max).astype(np.intp)]
            self._model = self._update(rgb[self._lookup[confident]])
        return LocalMap(self._geometry, llr, shadow)

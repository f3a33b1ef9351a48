"""Paper 001, section 3: camera selection from SIFT feature lifetime (tracking) and template matches (identification).

Per camera, at every frame:
  1. SIFT keypoints and descriptors (cv2.SIFT_create; all features, as the paper does not cap them).
  2. Matching to the previous frame of the same camera by 2-nearest-neighbour search and Lowe's ratio test (0.7;
     the paper only says it filters by descriptor distance). The default index is the paper's, "the K-Means tree
     of the FLANN feature matching package" (`flann_index="kmeans"`), an approximate index; `"kdtree"` is a
     randomised KD-tree forest (trees=5), also approximate, and `"linear"` FLANN's linear index: the exact search
     that the trees approximate, 2x faster here (see "Nearest neighbours" below) but not what the paper ran. A
     previous feature matched by several current ones keeps only the closest, so tracks never fork.
  3. Label propagation: a matched feature inherits its match's label and age + 1; an unmatched feature gets a
     new label and age 0. Age counts the frames a feature has been followed, so a feature seen in frames 0..4 of
     a steady sequence has ages 0, 1, 2, 3, 4. The paper creates the label when an unmatched feature is first
     matched, which is the same track with the same ages counted from its first appearance.
  4. Speed = displacement to its match in the previous frame, in px/frame (NaN for a new feature).
  5. A feature is stable for tracking when age > min_lifetime_frames (2) and speed > min_speed_px (2 px/frame):
     long-lived and moving, so neither background clutter (static), nor noise (new and slow), nor a spurious
     match (new and fast). The frame's tracking count is the number of stable features.
     `lifetime_speed_filter=False` is the ablation without both filters: a feature counts when it is matched to
     the previous frame (age > 0), which is the paper's starting point before it adds the filter ("the number of
     features matched between frames is considered. However, many of the features belong to background clutter").
  6. Identification count = number of template features found in the frame (2-NN + ratio test, one frame
     feature per template feature at most). The paper found RANSAC unnecessary; `ransac=True` counts
     homography inliers instead.

Nearest neighbours. The ratio test needs each query's two nearest descriptors, which every index is after and the
approximate ones find most of the time: on the benchmark's SIFT frames (scenarios/families/camera_selection/bench.py,
one 320 x 240 frame of about 1,500 features against the next), checks 50 found both exact nearest neighbours for
91 % of the queries with the k-means tree and 58 % with the KD-tree forest (the first neighbour: 99 % and 95 %).
Here the exact search is also the fastest: a FLANN tree must be built for every frame (each frame is searched
twice, by the template and by the next frame, then dropped), while the exhaustive search of 1,500 x 1,500
descriptors is one float32 matrix product (cv2.gemm): about 10 ms per frame for both searches against about 85 ms
for the tree's build and searches (`rigbench bench algorithms` times both). It gives FLANN's linear index's
neighbours and cv2.BFMatcher's distances exactly, not approximately: OpenCV's SIFT rounds each descriptor element
to a whole number 0..255 before storing it as float32, so |q - t|^2 = |q|^2 + |t|^2 - 2 q.t is computed in whole
numbers below 2**24, which float32 holds exactly in any summation order (tests/algorithms/test_feature_lifetime.py
compares it with FLANN's linear index). What the exact search changes against the paper's tree: a tree that misses
the true second neighbour holds the first against a farther one, so a few more matches pass the ratio test, most
of them spurious. On 20 s of camera_select/hrc_testbed the tracking rankings of all 10 segments were the tree's and
the tracking scores moved by at most 0.22 stable features per frame (6 %); the template counts per frame fell by up
to 0.6 in views that score about 1 or less, which changed the first identification choice in 2 of the 10 segments.

FLANN parameters (kmeans, kdtree). The paper names the K-means tree but none of its parameters, so the tree is built
with FLANN's own defaults (branching 32, iterations 11: `flann_branching`, `flann_iterations`), the package as it
ships. Two of FLANN's k-means parameters cannot be chosen through OpenCV 5's Python binding: `centers_init`
(an int in the parameter dict fails FLANN's cast to its enum, so the build raises) stays FLANN's default, random
centres; `cb_index` is accepted but never read (any value, even a string, builds the same tree and gives the same
neighbours), so it is not a parameter here. Both trees are searched with the same `flann_checks` (50), so a
comparison of the two is one of the index structure at an equal search budget.

Segments: the ticks are cut into segments of round(rate_hz * segment_s) ticks (2 s in the paper); a view's
score for a segment is the mean of its per-frame counts over the segment's frames. Rankings are by score, best
first, ties by camera order. The camera changes only at segment ends.

The paper picks, offline, each segment's camera from that segment's own scores; a `SegmentSelection` carries
exactly that (compare it with an oracle for the same segment). A causal policy can only act on finished
segments, so `FeatureLifetimeSelector.step` switches, at the last tick of segment k, to the best camera of
segment k and keeps it for all of segment k+1.

FLANN's randomised trees draw from OpenCV's RNG, so results differ between two runs in one process; every tree
build here reseeds it (cv2.setRNGSeed(flann_seed)) so the same frames give the same selections. That RNG is
per thread (cv2.setRNGSeed in one thread leaves the others' alone), so seeding right before the build in the
thread that builds keeps cameras processed in threads (`workers`) deterministic too; the threaded and sequential
results are compared in tests/algorithms/test_feature_lifetime.py. The linear index draws nothing.

Each frame's work is done once: its SIFT features, and (kmeans, kdtree) one FLANN tree over its descriptors, built
when the frame arrives and searched by the template now (the frame is the train set) and by the next frame of the
same camera (this frame is then the previous one). Building the same descriptors with the same seed gives the same
trees, and a search leaves the index as it was, so the matches are those a fresh matcher per call found (also
compared in that test file).
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

import cv2
import numpy as np
import numpy.typing as npt

from rigbench.algorithms.camera_selection.base import (
    Selection,
    SegmentSelection,
    check_cameras,
    check_reset,
    grey_of,
    read_only,
    stamp_of,
)
from rigbench.algorithms.timing import frames_per_window
from rigbench.algorithms.types import Frame

Mode = Literal["tracking", "identification"]
FlannIndex = Literal["linear", "kdtree", "kmeans"]

# FLANN index ids; OpenCV 5's Python module no longer exports the FLANN_INDEX_* constants.
_FLANN_LINEAR = 0
_FLANN_KDTREE = 1
_FLANN_KMEANS = 2


@dataclass(frozen=True, slots=True, eq=False)
class Params:
    segment_s: float = 2.0  # segment length; the camera changes only at segment ends
    min_lifetime_frames: int = 2  # stable when age > this many frames
    min_speed_px: float = 2.0  # stable when speed > this, px/frame
    ratio: float = 0.7  # Lowe's ratio test: best distance < ratio * second best
    sift_features: int = 0  # SIFT features per frame; 0 = all (the paper's choice)
    # "kmeans": the paper's K-means tree; "linear": exact search (module docstring); "kdtree": randomised KD-trees
    flann_index: FlannIndex = "kmeans"
    flann_branching: int = 32  # kmeans: children per node (FLANN's default; the paper gives none)
    flann_iterations: int = 11  # kmeans: k-means iterations per node (FLANN's default); -1 = until convergence
    flann_trees: int = 5  # kdtree: trees in the forest
    flann_checks: int = 50  # candidates a query examines, both trees (the same budget: a fair comparison)
    flann_seed: int = 0  # OpenCV RNG seed set before each FLANN tree build (determinism)
    template: npt.NDArray[np.uint8] | None = None  # (H, W) grey or (H, W, 3) RGB image of the object of interest
    ransac: bool = False  # identification counts RANSAC homography inliers instead of ratio-test matches
    ransac_reproj_px: float = 3.0
    mode: Mode = "tracking"  # which score picks the main camera in `FeatureLifetimeSelector`
    # False: the ablation without the lifetime and speed filter (every feature matched to the previous frame counts)
    lifetime_speed_filter: bool = True

    def __post_init__(self) -> None:
        if not self.segment_s > 0:
            raise ValueError(f"segment_s must be positive, got {self.segment_s}")
        if not 0 < self.ratio <= 1:
            raise ValueError(f"ratio must be in (0, 1], got {self.ratio}")
        if self.flann_index not in ("linear", "kdtree", "kmeans"):
            raise ValueError(f"flann_index must be 'linear', 'kdtree' or 'kmeans', got {self.flann_index!r}")
        for name, low in (("flann_branching", 2), ("flann_trees", 1), ("flann_checks", 1)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
        iterations = self.flann_iterations
        if isinstance(iterations, bool) or not isinstance(iterations, int) or not (iterations == -1 or iterations > 0):
            raise ValueError(f"flann_iterations must be a positive integer or -1 (until convergence), "
                             f"got {iterations!r}")
        if not isinstance(self.lifetime_speed_filter, bool):
            raise ValueError(f"lifetime_speed_filter must be true or false, got {self.lifetime_speed_filter!r}")
        if self.mode not in ("tracking", "identification"):
            raise ValueError(f"mode must be 'tracking' or 'identification', got {self.mode!r}")
        if self.mode == "identification" and self.template is None:
            raise ValueError("mode='identification' needs a template image")
        if self.template is not None:
            if self.template.dtype != np.uint8 or self.template.ndim not in (2, 3):
                raise ValueError(f"template must be (H, W) or (H, W, 3) uint8, got {self.template.shape} "
                                 f"{self.template.dtype}")
            self.template.setflags(write=False)


@dataclass(frozen=True, slots=True, eq=False)
class Index:
    """A FLANN tree (kmeans, kdtree) over one frame's descriptors, with the parameters it was built with."""

    flann: Any  # cv2.flann_Index; searches do not change it
    key: tuple[Any, ...]  # index_key(params) at the build: a state stepped with other params rebuilds


@dataclass(frozen=True, slots=True, eq=False)
class Features:
    """SIFT features of one frame with their track labels; arrays read-only."""

    keypoints_px: npt.NDArray[np.float32]  # (N, 2) x, y
    descriptors: npt.NDArray[np.float32]  # (N, 128)
    labels: npt.NDArray[np.int64]  # (N,) track label
    ages_frames: npt.NDArray[np.int64]  # (N,) frames followed so far; 0 = new in this frame
    speeds_px: npt.NDArray[np.float32]  # (N,) displacement to the match in the previous frame; NaN if new
    # FLANN tree over `descriptors` (None for the linear index or with fewer than two descriptors): the next frame
    # of the camera matches against it
    index: Index | None = field(default=None, repr=False)

    def stable(self, params: Params) -> npt.NDArray[np.bool_]:
        """(N,) lifetime > min_lifetime_frames and speed > min_speed_px (NaN speeds compare False).

        Without the filter (params.lifetime_speed_filter False): every feature matched to the previous frame.
        """
        if not params.lifetime_speed_filter:
            return self.ages_frames > 0
        with np.errstate(invalid="ignore"):
            return (self.ages_frames > params.min_lifetime_frames) & (self.speeds_px > params.min_speed_px)


@dataclass(frozen=True, slots=True, eq=False)
class Template:
    keypoints_px: npt.NDArray[np.float32]  # (M, 2)
    descriptors: npt.NDArray[np.float32]  # (M, 128)


@dataclass(frozen=True, slots=True, eq=False)
class SegmentSums:
    """Running sums of the segment in progress."""

    index: int
    ticks: int  # ticks taken in this segment
    start_stamp_s: float | None
    end_stamp_s: float | None
    tracking: Mapping[str, float]  # camera -> sum of per-frame tracking counts
    identification: Mapping[str, float]  # camera -> sum of per-frame identification counts
    frames: Mapping[str, int]  # camera -> frames it delivered in this segment


@dataclass(frozen=True, slots=True, eq=False)
class State:
    cameras: tuple[str, ...]
    main_camera: str
    segment_ticks: int  # ticks per segment: round(rate_hz * segment_s)
    features: Mapping[str, Features | None]  # last frame of each camera; None until it has one
    next_label: int
    template: Template | None
    segment: SegmentSums
    last_segment: SegmentSelection | None = field(default=None)


def make_sift(params: Params) -> cv2.SIFT:
    return cv2.SIFT_create(nfeatures=params.sift_features)


def detect(grey: npt.NDArray[np.uint8], sift: cv2.SIFT) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]:
    """(N, 2) keypoint positions and (N, 128) float32 SIFT descriptors."""
    keypoints, descriptors = sift.detectAndCompute(grey, None)
    if not keypoints or descriptors is None:
        return np.empty((0, 2), np.float32), np.empty((0, 128), np.float32)
    # both come out float32 already: copy=False spares a copy of every frame's descriptors
    return (cv2.KeyPoint_convert(keypoints).reshape(-1, 2).astype(np.float32, copy=False),
            descriptors.astype(np.float32, copy=False))


def index_params(params: Params) -> dict[str, int]:
    """FLANN's index parameters (OpenCV 5 exports no FLANN_INDEX_* constants: the ids are spelled out)."""
    if params.flann_index == "linear":
        return {"algorithm": _FLANN_LINEAR}
    if params.flann_index == "kdtree":
        return {"algorithm": _FLANN_KDTREE, "trees": params.flann_trees}
    # centers_init and cb_index cannot be set through OpenCV's binding (module docstring): FLANN's defaults
    return {"algorithm": _FLANN_KMEANS, "branching": params.flann_branching, "iterations": params.flann_iterations}


def index_key(params: Params) -> tuple[Any, ...]:
    """What a FLANN index depends on besides the descriptors."""
    return tuple(sorted(index_params(params).items())), params.flann_seed


def build_index(train: npt.NDArray[np.float32], params: Params) -> Index | None:
    """A FLANN tree over `train`, built once per frame; None for the linear index (the exhaustive search builds
    nothing) and with fewer than two descriptors (no ratio test)."""
    if params.flann_index == "linear" or len(train) < 2:
        return None
    return _build_tree(train, params)


def _build_tree(train: npt.NDArray[np.float32], params: Params) -> Index:
    cv2.setRNGSeed(params.flann_seed)  # FLANN's random trees and centres draw from this (per-thread) RNG
    return Index(cv2.flann_Index(train, index_params(params)), index_key(params))


def _usable(index: Index | None, train: npt.NDArray[np.float32], params: Params) -> Index:
    """`index` when it was built with these params, else a fresh tree over `train` (kmeans or kdtree)."""
    if index is not None and index.key == index_key(params):
        return index
    return _build_tree(train, params)


def exact_two_nearest(
    query: npt.NDArray[np.float32], train: npt.NDArray[np.float32]
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.float32]]:
    """(N, 2) indices and squared L2 distances of each query's two nearest train descriptors (of at least two),
    nearest first, by exhaustive search (FLANN's linear index) through one matrix product.

    Exact for whole-valued descriptors such as SIFT's (module docstring): |q|^2 + |t|^2 - 2 q.t is then computed in
    whole numbers that float32 holds exactly. Of equal distances the lower train index comes first (argmin's rule);
    the ratio test rejects a tie for the nearest whichever comes first.
    """
    rows = np.arange(len(query))
    # -2 q.t by OpenCV's matrix product, in the calling thread. numpy's (OpenBLAS) splits it over threads of its own
    # that wait for each other, and with the cores busy (SIFT's threads, cameras in threads, other runs) one
    # product of 600 x 600 descriptors took 14 ms instead of 1 (camera_select/hrc_testbed's frames, 2 cores).
    partial = cv2.gemm(query, train, -2.0, None, 0.0, flags=cv2.GEMM_2_T)
    # |t|^2 - 2 q.t: the squared distance less |q|^2, which is the same along a row and so leaves the order alone
    partial += np.einsum("ij,ij->i", train, train)
    first = np.argmin(partial, axis=1)
    first_partial = partial[rows, first]
    partial[rows, first] = np.inf
    second = np.argmin(partial, axis=1)
    query_squared = np.einsum("ij,ij->i", query, query)
    squared = np.stack([first_partial + query_squared, partial[rows, second] + query_squared], axis=1)
    return np.stack([first, second], axis=1), squared


def ratio_matches(
    query: npt.NDArray[np.float32], train: npt.NDArray[np.float32], params: Params, index: Index | None = None
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """2-NN of each query in `train` + ratio test, at most one query per train feature (the closest).

    `index`, if given, must be build_index(train, params) (or the same built earlier: it is reused, not rebuilt);
    the linear index has none.
    Returns (query indices, train indices) of the kept matches, train features in the order of their first
    ratio-test match over the queries (the order RANSAC sees them in).
    """
    empty = (np.empty(0, np.intp), np.empty(0, np.intp))
    if len(query) == 0 or len(train) < 2:  # the ratio test needs two neighbours
        return empty
    if params.flann_index == "linear":
        neighbours, squared = exact_two_nearest(query, train)
    else:
        tree = _usable(index, train, params)
        neighbours, squared = tree.flann.knnSearch(query, 2, params={"checks": params.flann_checks})
    # cv2.FlannBasedMatcher's DMatch distance is the float32 sqrt of FLANN's squared L2: the same values here,
    # so the ratio test and the closest-query choice below decide as that matcher's matches did
    distances = np.sqrt(squared)
    first, second = distances[:, 0], distances[:, 1]
    # a neighbour a FLANN tree did not find is -1; the matcher drops it, leaving a pair too short for the ratio test
    found = (neighbours[:, 0] >= 0) & (neighbours[:, 1] >= 0)
    # in float64, as Python compared the matcher's distances: ratio * second rounded to float32 could flip a match
    query_idx = np.flatnonzero(found & (first.astype(np.float64) < params.ratio * second.astype(np.float64)))
    if len(query_idx) == 0:
        return empty
    train_idx = neighbours[query_idx, 0].astype(np.intp)
    # Per train feature keep the closest query, the lowest query index among equal distances (a strict `<`
    # over the queries in order), so tracks never fork: sort by train feature, distance, query index.
    order = np.lexsort((query_idx, first[query_idx], train_idx))
    sorted_train = train_idx[order]
    starts = np.flatnonzero(np.r_[True, sorted_train[1:] != sorted_train[:-1]])
    best_query = query_idx[order][starts]
    # order the kept pairs by each train feature's first matching query
    first_query = np.minimum.reduceat(query_idx[order], starts)
    by_first = np.argsort(first_query, kind="stable")
    return best_query[by_first], sorted_train[starts][by_first]


def match_previous(
    prev: Features | None, descriptors: npt.NDArray[np.float32], params: Params
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """(this frame's, previous frame's) indices of the matched features; searches the previous frame's index."""
    if prev is None:
        return np.empty(0, np.intp), np.empty(0, np.intp)
    return ratio_matches(descriptors, prev.descriptors, params, prev.index)


def label_features(
    prev: Features | None,
    keypoints_px: npt.NDArray[np.float32],
    descriptors: npt.NDArray[np.float32],
    matches: tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]],
    next_label: int,
    index: Index | None = None,
) -> tuple[Features, int]:
    """Labels, ages and speeds from the matches to the previous frame; returns the next free label."""
    n = len(keypoints_px)
    labels = np.full(n, -1, np.int64)
    ages = np.zeros(n, np.int64)
    speeds = np.full(n, np.nan, np.float32)
    cur_idx, prev_idx = matches
    if prev is not None:
        labels[cur_idx] = prev.labels[prev_idx]
        ages[cur_idx] = prev.ages_frames[prev_idx] + 1
        speeds[cur_idx] = np.linalg.norm(keypoints_px[cur_idx] - prev.keypoints_px[prev_idx], axis=1)
    new = labels < 0
    n_new = int(np.count_nonzero(new))
    labels[new] = np.arange(next_label, next_label + n_new)
    features = Features(
        read_only(keypoints_px), read_only(descriptors), read_only(labels), read_only(ages), read_only(speeds), index
    )
    return features, next_label + n_new


def propagate_labels(
    prev: Features | None,
    keypoints_px: npt.NDArray[np.float32],
    descriptors: npt.NDArray[np.float32],
    next_label: int,
    params: Params,
) -> tuple[Features, int]:
    """Labels, ages and speeds of this frame's features from the previous frame's; returns the next free label.

    The returned Features carry this frame's FLANN tree (if any), so the next call reuses it instead of rebuilding it.
    """
    matches = match_previous(prev, descriptors, params)
    return label_features(prev, keypoints_px, descriptors, matches, next_label, build_index(descriptors, params))


def make_template(image: npt.NDArray[np.uint8], sift: cv2.SIFT) -> Template:
    grey = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    keypoints_px, descriptors = detect(grey, sift)
    return Template(read_only(keypoints_px), read_only(descriptors))


def identification_count(
    keypoints_px: npt.NDArray[np.float32],
    descriptors: npt.NDArray[np.float32],
    template: Template,
    params: Params,
    index: Index | None = None,
) -> int:
    """Template features found in this frame (ratio test), or RANSAC homography inliers when params.ransac.

    The template is the query and the frame the train set, as in OpenCV's object-in-scene recipe: the search
    runs once per template feature (a few hundred) rather than once per frame feature (often thousands).
    `index` is the frame's build_index(descriptors, params), when it has one already.
    """
    template_idx, frame_idx = ratio_matches(template.descriptors, descriptors, params, index)
    if not params.ransac:
        return len(frame_idx)
    if len(frame_idx) < 4:  # a homography needs four correspondences: nothing consistent to count
        return 0
    _H, inliers = cv2.findHomography(
        template.keypoints_px[template_idx], keypoints_px[frame_idx], cv2.RANSAC, params.ransac_reproj_px
    )
    return 0 if inliers is None else int(inliers.sum())


def ranking(scores: Mapping[str, float], cameras: Sequence[str]) -> tuple[str, ...]:
    """Cameras by score, best first; equal scores keep camera order (sorted() is stable)."""
    return tuple(sorted(cameras, key=lambda name: -scores[name]))


def _empty_segment(index: int, cameras: Sequence[str]) -> SegmentSums:
    zeros = MappingProxyType({name: 0.0 for name in cameras})
    return SegmentSums(index, 0, None, None, zeros, zeros, MappingProxyType({name: 0 for name in cameras}))


def _finish(segment: SegmentSums, cameras: Sequence[str], with_template: bool) -> SegmentSelection:
    def mean(sums: Mapping[str, float]) -> dict[str, float]:
        return {name: sums[name] / segment.frames[name] if segment.frames[name] else 0.0 for name in cameras}

    tracking = mean(segment.tracking)
    identification = mean(segment.identification) if with_template else {}
    assert segment.start_stamp_s is not None and segment.end_stamp_s is not None
    return SegmentSelection(
        index=segment.index,
        start_stamp_s=segment.start_stamp_s,
        end_stamp_s=segment.end_stamp_s,
        tracking_ranking=ranking(tracking, cameras),
        identification_ranking=ranking(identification, cameras) if with_template else (),
        tracking_scores=MappingProxyType(tracking),
        identification_scores=MappingProxyType(identification),
    )


def init(params: Params, cameras: Sequence[str], main_camera: str, rate_hz: float) -> State:
    names = check_reset(cameras, main_camera, rate_hz)
    template = None if params.template is None else make_template(params.template, make_sift(params))
    return State(
        cameras=names,
        main_camera=main_camera,
        segment_ticks=frames_per_window(rate_hz, params.segment_s),
        features=MappingProxyType({name: None for name in names}),
        next_label=0,
        template=template,
        segment=_empty_segment(0, names),
    )


@dataclass(frozen=True, slots=True, eq=False)
class _Measured:
    """One camera's frame measured, before labelling: what can run in a camera's own thread."""

    keypoints_px: npt.NDArray[np.float32]
    descriptors: npt.NDArray[np.float32]
    index: Index | None
    matches: tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]  # (this frame, previous frame) indices
    n_ident: int  # identification count


def measure_camera(
    prev: Features | None, grey: npt.NDArray[np.uint8], template: Template | None, params: Params, sift: cv2.SIFT
) -> _Measured:
    """SIFT, this frame's FLANN tree (if any), its matches to the previous frame and its template count."""
    keypoints_px, descriptors = detect(grey, sift)
    # built in this thread, right after seeding this thread's RNG: the same trees whichever thread runs it
    index = build_index(descriptors, params)
    matches = match_previous(prev, descriptors, params)
    n_ident = 0 if template is None else identification_count(keypoints_px, descriptors, template, params, index)
    return _Measured(keypoints_px, descriptors, index, matches, n_ident)


def step(
    state: State,
    frames: Mapping[str, Frame],
    params: Params,
    sift: cv2.SIFT | Mapping[str, cv2.SIFT] | None = None,
    executor: Executor | None = None,
) -> tuple[State, Selection]:
    """One tick: track features per camera, add to the segment's sums, and close the segment at its last tick.

    `sift` (one for all cameras, or one per camera) and `executor` (runs the cameras concurrently; OpenCV and
    numpy release the GIL in SIFT, FLANN and the matrix product) only change the speed, never the result: labels
    are handed out afterwards, in camera order.
    """
    check_cameras(frames, state.cameras)
    if sift is None or (executor is not None and not isinstance(sift, Mapping)):
        # one SIFT per camera when they run concurrently: Feature2D objects are not documented as thread-safe
        sifts: Mapping[str, cv2.SIFT] = {name: make_sift(params) for name in state.cameras}
    elif isinstance(sift, Mapping):
        sifts = sift
    else:
        sifts = {name: sift for name in state.cameras}
    present = [name for name in state.cameras if frames.get(name) is not None]

    def measure(name: str) -> _Measured:
        return measure_camera(state.features[name], grey_of(frames[name]), state.template, params, sifts[name])

    measured = dict(zip(present, executor.map(measure, present) if executor else map(measure, present),
                        strict=True))
    seg = state.segment
    features: dict[str, Features | None] = {}
    tracking = dict(seg.tracking)
    identification = dict(seg.identification)
    seen = dict(seg.frames)
    next_label = state.next_label
    debug_cams: dict[str, dict[str, Any]] = {}
    for name in state.cameras:
        m = measured.get(name)
        if m is None:  # no frame this tick: the track chain breaks, features restart at age 0
            features[name] = None
            continue
        feats, next_label = label_features(state.features[name], m.keypoints_px, m.descriptors, m.matches,
                                           next_label, m.index)
        features[name] = feats
        stable = read_only(feats.stable(params))
        n_track = int(np.count_nonzero(stable))
        n_ident = m.n_ident
        tracking[name] += n_track
        identification[name] += n_ident
        seen[name] += 1
        debug_cams[name] = {"features": feats, "stable": stable, "tracking_count": n_track,
                            "identification_count": n_ident}

    stamp_s = stamp_of(frames, state.main_camera)
    seg = SegmentSums(
        index=seg.index,
        ticks=seg.ticks + 1,
        start_stamp_s=stamp_s if seg.start_stamp_s is None else seg.start_stamp_s,
        end_stamp_s=stamp_s,
        tracking=MappingProxyType(tracking),
        identification=MappingProxyType(identification),
        frames=MappingProxyType(seen),
    )
    with_template = state.template is not None
    finished: SegmentSelection | None = None
    main_camera = state.main_camera
    last_segment = state.last_segment
    if seg.ticks >= state.segment_ticks:
        finished = _finish(seg, state.cameras, with_template)
        main_camera = (finished.identification_ranking if params.mode == "identification"
                       else finished.tracking_ranking)[0]
        last_segment = finished
        running = finished.identification_scores if params.mode == "identification" else finished.tracking_scores
        seg = _empty_segment(seg.index + 1, state.cameras)
    else:
        sums = seg.identification if params.mode == "identification" else seg.tracking
        running = {name: sums[name] / seg.frames[name] if seg.frames[name] else 0.0 for name in state.cameras}

    new_state = State(state.cameras, main_camera, state.segment_ticks, MappingProxyType(features), next_label,
                      state.template, seg, last_segment)
    selection = Selection(
        stamp_s=stamp_s,
        main_camera=main_camera,
        blocked=False,  # this method ranks views; it has no notion of a blocked view
        # the running mean of the current segment; at a segment's last tick, that segment's score
        scores=MappingProxyType(dict(running)),
        debug=MappingProxyType({"cameras": debug_cams, "segment_index": state.segment.index,
                                "segment_tick": state.segment.ticks}),
        segment=finished,
    )
    return new_state, selection


class FeatureLifetimeSelector:
    """Paper 001's method as a SelectionPolicy: `FeatureLifetimeSelector(**params)` with `Params` field names.

    `template_path` (a grey-readable image file) may stand in for `template`, for scenario files.
    `workers` > 1 processes the cameras in that many threads (the same selections, less latency on a multi-core
    machine; leave it at 1 when runs already fill the cores through a process pool).
    `segments` lists the SegmentSelection of every segment finished since reset().
    """

    def __init__(self, template_path: str | None = None, workers: int = 1, **params: Any) -> None:
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        if template_path is not None:
            if params.get("template") is not None:
                raise ValueError("give either template or template_path, not both")
            image = cv2.imread(template_path, cv2.IMREAD_GRAYSCALE)
            if image is None:
                raise ValueError(f"cannot read template image {template_path!r}")
            params["template"] = image
        self.params = Params(**params)
        self._sifts: dict[str, cv2.SIFT] = {}
        self._executor = ThreadPoolExecutor(workers, thread_name_prefix="feature_lifetime") if workers > 1 else None
        if self._executor is not None:
            weakref.finalize(self, self._executor.shutdown, wait=False)
        self._state: State | None = None
        self._segments: list[SegmentSelection] = []

    @property
    def state(self) -> State:
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        return self._state

    @property
    def segments(self) -> tuple[SegmentSelection, ...]:
        return tuple(self._segments)

    def reset(self, cameras: Sequence[str], main_camera: str, rate_hz: float) -> None:
        self._state = init(self.params, cameras, main_camera, rate_hz)
        # one SIFT per camera, so cameras in threads never share one
        self._sifts = {name: make_sift(self.params) for name in self._state.cameras}
        self._segments = []

    def step(self, frames: Mapping[str, Frame]) -> Selection:
        self._state, selection = step(self.state, frames, self.params, self._sifts, self._executor)
        if selection.segment is not None:
            self._segments.append(selection.segment)
        return selection

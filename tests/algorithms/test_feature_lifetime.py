"""Paper 001's feature lifetime and identification scores on synthetic frames with known motion."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from rigbench.algorithms.camera_selection import feature_lifetime as fl
from rigbench.algorithms.types import CameraIntrinsics, Frame

H, W = 240, 320
INTRINSICS = CameraIntrinsics(W, H, 247.0, 247.0, W / 2, H / 2)
SHIFT_XY_PX = (3, 2)  # per frame; |shift| = 3.61 px/frame, above the 2 px/frame speed threshold


def texture(rng: np.random.Generator, height: int, width: int, sigma_px: float = 2.5) -> np.ndarray:
    """Blurred uniform noise stretched to 0..255 (sigma 2.5 keeps SIFT at a few hundred features)."""
    blurred = cv2.GaussianBlur(rng.random((height, width), dtype=np.float32), (0, 0), sigma_px)
    return cv2.normalize(blurred, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


def view(canvas: np.ndarray, x0_px: int, y0_px: int = 0) -> np.ndarray:
    return np.ascontiguousarray(canvas[y0_px : y0_px + H, x0_px : x0_px + W])


def frame(camera: str, index: int, image: np.ndarray, rate_hz: float) -> Frame:
    return Frame(index=index, stamp_s=index / rate_hz, camera=camera, intrinsics=INTRINSICS, image=image)


def _track(images: list[np.ndarray], params: fl.Params) -> list[fl.Features]:
    sift = fl.make_sift(params)
    prev, next_label, out = None, 0, []
    for image in images:
        keypoints_px, descriptors = fl.detect(image, sift)
        prev, next_label = fl.propagate_labels(prev, keypoints_px, descriptors, next_label, params)
        out.append(prev)
    return out


@pytest.fixture(scope="module")
def translating() -> list[fl.Features]:
    """A texture translating by SHIFT_XY_PX per frame over 5 frames."""
    dx, dy = SHIFT_XY_PX
    canvas = texture(np.random.default_rng(0), H + 5 * dy, W + 5 * dx)
    # the window moves by (-dx, -dy) so the content moves by (+dx, +dy) in the image
    images = [view(canvas, (4 - k) * dx, (4 - k) * dy) for k in range(5)]
    return _track(images, fl.Params())


def test_lifetime_grows_by_one_per_matched_frame(translating):
    for k, features in enumerate(translating):
        assert len(features.ages_frames) > 100
        assert features.ages_frames.max() == k
        # most features are seen from the first frame on: their age is the frame index
        assert np.mean(features.ages_frames == k) > 0.6
    # a feature followed through all 5 frames kept its label and aged 0, 1, 2, 3, 4
    last = translating[-1]
    label = int(last.labels[np.argmax(last.ages_frames)])
    ages = [int(f.ages_frames[f.labels == label][0]) for f in translating]
    assert ages == [0, 1, 2, 3, 4]


def test_speed_equals_the_known_shift(translating):
    expected = float(np.hypot(*SHIFT_XY_PX))
    for features in translating[1:]:
        matched = features.ages_frames > 0
        speeds = features.speeds_px[matched]
        assert abs(np.median(speeds) - expected) < 0.5
        assert np.mean(np.abs(speeds - expected) < 0.5) > 0.9
        assert np.all(np.isnan(features.speeds_px[~matched]))  # new features have no speed


def test_stable_needs_lifetime_above_two_and_speed_above_two(translating):
    params = fl.Params()
    counts = [int(f.stable(params).sum()) for f in translating]
    assert counts[:3] == [0, 0, 0]  # ages 0, 1, 2 are not > 2
    assert counts[3] > 100 and counts[4] > 100
    # the same texture standing still: long-lived but slow, so never stable
    still = texture(np.random.default_rng(0), H, W)
    assert [int(f.stable(params).sum()) for f in _track([still] * 5, params)] == [0] * 5


def test_identification_is_high_with_the_template_in_view_and_near_zero_without():
    rng = np.random.default_rng(1)
    scene = texture(rng, H, W)
    template = scene[60:180, 80:240].copy()  # the object of interest, as a separate template image
    other = texture(rng, H, W)
    for ransac in (False, True):
        params = fl.Params(template=template, ransac=ransac)
        sift = fl.make_sift(params)
        tmpl = fl.make_template(template, sift)
        in_view = fl.identification_count(*fl.detect(scene, sift), tmpl, params)
        out_of_view = fl.identification_count(*fl.detect(other, sift), tmpl, params)
        assert in_view > 0.5 * len(tmpl.descriptors)
        assert out_of_view <= 3


def _segment_run(mode: str, n_ticks: int) -> tuple[list, fl.FeatureLifetimeSelector]:
    """cam_2 moves in segment 0 and stands still after; cam_3 stands still in segment 0 and moves after."""
    rate_hz, segment_s = 5.0, 1.0  # 5 ticks per segment
    rng = np.random.default_rng(2)
    dx = 4
    # sigma 4 px: a few hundred SIFT features per frame, to keep the test fast
    canvas_2, canvas_3 = texture(rng, H, W + dx * n_ticks, 4.0), texture(rng, H, W + dx * n_ticks, 4.0)
    still_1 = texture(rng, H, W, 4.0)
    template = canvas_3[40:200, 20:180].copy()  # only cam_3 ever sees the object
    images = {
        "cam_1": [still_1] * n_ticks,
        "cam_2": [view(canvas_2, dx * min(k, 4)) for k in range(n_ticks)],
        "cam_3": [view(canvas_3, dx * max(k - 4, 0)) for k in range(n_ticks)],
    }
    policy = fl.FeatureLifetimeSelector(segment_s=segment_s, template=template, mode=mode)
    policy.reset(tuple(images), "cam_1", rate_hz)
    selections = [policy.step({c: frame(c, k, images[c][k], rate_hz) for c in images}) for k in range(n_ticks)]
    return selections, policy


@pytest.fixture(scope="module")
def tracking_run() -> tuple[list, fl.FeatureLifetimeSelector]:
    return _segment_run("tracking", n_ticks=15)  # 3 segments


def test_camera_changes_only_at_segment_ends(tracking_run):
    selections, policy = tracking_run
    ends = [k for k, s in enumerate(selections) if s.segment is not None]
    assert ends == [4, 9, 14]
    changes = [k for k in range(1, len(selections)) if selections[k].main_camera != selections[k - 1].main_camera]
    assert set(changes) <= set(ends)
    assert [s.main_camera for s in selections] == ["cam_1"] * 4 + ["cam_2"] * 5 + ["cam_3"] * 6
    segments = policy.segments
    assert [seg.index for seg in segments] == [0, 1, 2]
    assert [seg.tracking_ranking[0] for seg in segments] == ["cam_2", "cam_3", "cam_3"]
    assert segments[0].tracking_scores["cam_1"] == 0.0  # a still view is clutter, never tracked
    assert (segments[0].start_stamp_s, segments[0].end_stamp_s) == (0.0, 0.8)
    assert selections[4].scores == segments[0].tracking_scores


def test_identification_ranking_puts_the_view_with_the_template_first(tracking_run):
    _, policy = tracking_run
    for seg in policy.segments:
        assert seg.identification_ranking[0] == "cam_3"
        assert seg.identification_scores["cam_3"] > 50
        assert seg.identification_scores["cam_1"] <= 3 and seg.identification_scores["cam_2"] <= 3


def test_identification_mode_switches_to_the_view_with_the_template():
    selections, policy = _segment_run("identification", n_ticks=5)
    assert [s.main_camera for s in selections] == ["cam_1"] * 4 + ["cam_3"]
    assert selections[-1].scores == policy.segments[0].identification_scores


def test_flann_matching_is_repeatable():
    params = fl.Params()
    sift = fl.make_sift(params)
    canvas = texture(np.random.default_rng(3), H + 4, W + 4)
    _, query = fl.detect(view(canvas, 0, 0), sift)
    _, train = fl.detect(view(canvas, 3, 4), sift)
    runs = [fl.ratio_matches(query, train, params) for _ in range(3)]
    assert len(runs[0][0]) > 100
    for q, t in runs[1:]:
        np.testing.assert_array_equal(q, runs[0][0])
        np.testing.assert_array_equal(t, runs[0][1])


def test_identification_mode_needs_a_template():
    with pytest.raises(ValueError, match="template"):
        fl.Params(mode="identification")


def test_kmeans_tree_as_in_the_paper_gives_the_same_tracks():
    dx, dy = SHIFT_XY_PX
    canvas = texture(np.random.default_rng(0), H + 3 * dy, W + 3 * dx)
    images = [view(canvas, (2 - k) * dx, (2 - k) * dy) for k in range(3)]
    features = _track(images, fl.Params(flann_index="kmeans"))
    assert features[-1].ages_frames.max() == 2 and np.mean(features[-1].ages_frames == 2) > 0.6
    speeds = features[-1].speeds_px[features[-1].ages_frames > 0]
    assert abs(np.median(speeds) - np.hypot(dx, dy)) < 0.5


# --- Speed work must not change a result: each frame's FLANN index built once, the ratio test in numpy, cameras
# in threads. The references are the matcher the method used before (a fresh cv2.FlannBasedMatcher per call and a
# loop over its pairs) and the selections that code made on the benchmark's streams.


def _fresh_matcher_matches(query: np.ndarray, train: np.ndarray, params: fl.Params) -> tuple[np.ndarray, np.ndarray]:
    """The ratio test as it was first written: one new matcher per call, its DMatch pairs in a Python loop."""
    empty = (np.empty(0, np.intp), np.empty(0, np.intp))
    if len(query) == 0 or len(train) < 2:
        return empty
    if params.flann_index == "linear":
        index = {"algorithm": 0}  # FLANN's own exhaustive search
    elif params.flann_index == "kdtree":
        index = {"algorithm": 1, "trees": params.flann_trees}
    else:
        index = {"algorithm": 2, "branching": params.flann_branching, "iterations": params.flann_iterations}
    cv2.setRNGSeed(params.flann_seed)
    matcher = cv2.FlannBasedMatcher(index, {"checks": params.flann_checks})
    best: dict[int, tuple[float, int]] = {}
    for pair in matcher.knnMatch(query, train, k=2):
        if len(pair) < 2:
            continue
        first, second = pair
        if first.distance < params.ratio * second.distance:
            kept = best.get(first.trainIdx)
            if kept is None or first.distance < kept[0]:
                best[first.trainIdx] = (first.distance, first.queryIdx)
    if not best:
        return empty
    return (np.fromiter((q for _, q in best.values()), np.intp, len(best)),
            np.fromiter(best.keys(), np.intp, len(best)))


def test_ratio_matches_equal_a_fresh_matcher_per_call_in_the_same_order():
    dx, dy = SHIFT_XY_PX
    canvas = texture(np.random.default_rng(8), H + 2 * dy, W + 2 * dx)
    sift = fl.make_sift(fl.Params())
    train, *queries = (fl.detect(view(canvas, k * dx, k * dy), sift)[1] for k in range(3))
    queries.append(fl.detect(np.ascontiguousarray(view(canvas, 0)[40:200, 60:260]), sift)[1])  # a template
    queries.append(np.concatenate([queries[0][:300], queries[0][:300]]))  # equal distances: the first query wins
    for flann_index in ("linear", "kdtree", "kmeans"):
        params = fl.Params(flann_index=flann_index)
        index = fl.build_index(train, params)  # built once, searched by every query below (None for linear)
        for query in queries:
            expected = _fresh_matcher_matches(query, train, params)
            assert len(expected[0]) > 100
            # the order matters too: RANSAC sees the correspondences in it
            for got in (fl.ratio_matches(query, train, params, index), fl.ratio_matches(query, train, params)):
                np.testing.assert_array_equal(got[0], expected[0])
                np.testing.assert_array_equal(got[1], expected[1])
    # an index built with other parameters is not taken for this one (another index, or another branching)
    for other, wanted in ((fl.Params(flann_index="kdtree"), fl.Params(flann_index="kmeans")),
                          (fl.Params(), fl.Params(flann_branching=16))):
        got = fl.ratio_matches(queries[0], train, wanted, fl.build_index(train, other))
        np.testing.assert_array_equal(got[1], _fresh_matcher_matches(queries[0], train, wanted)[1])


# The first 6 ticks of bench.synthetic_streams(8, seed=0) (front still, back 0.5, left 3, right 6 px/frame) with
# the benchmark's template, 3-tick segments, KD-tree forest (the default when these were recorded): per tick the
# main camera, the (front, back, left, right) tracking counts and identification counts, as the code with a fresh
# matcher per call computed them (OpenCV 5.1.0).
# SIFT's floating point may differ in another OpenCV build, so other versions skip this comparison.
RECORDED_BENCH_TICKS = [
    ("front", (0, 0, 0, 0), (344, 0, 0, 0)),
    ("front", (0, 0, 0, 0), (308, 0, 0, 1)),
    ("front", (0, 0, 0, 0), (311, 0, 0, 1)),
    ("front", (0, 0, 1093, 1106), (307, 0, 0, 1)),
    ("front", (0, 0, 1123, 1113), (303, 0, 0, 0)),
    ("left", (0, 0, 1116, 1097), (307, 0, 0, 0)),
]
RECORDED_SEGMENT_RANKINGS = {  # tick -> (tracking, identification) ranking of the segment closed there
    2: (("front", "back", "left", "right"), ("front", "right", "back", "left")),
    5: (("left", "right", "front", "back"), ("front", "right", "back", "left")),
}
# The same streams, cameras front and right only, kmeans tree, RANSAC inliers, 4 ticks: per camera the tracking
# and identification counts (a camera's counts do not depend on the other cameras).
RECORDED_KMEANS_RANSAC = {"front": ((0, 0, 0, 0), (347, 311, 311, 307)), "right": ((0, 0, 0, 1105), (0, 0, 0, 0))}


@pytest.fixture(scope="module")
def bench_ticks() -> list:
    from rigbench.scenarios.families.camera_selection.bench import synthetic_streams

    return synthetic_streams(8, seed=0)


def _counts(selections: list, cameras: tuple[str, ...], key: str) -> dict[str, tuple[int, ...]]:
    return {c: tuple(s.debug["cameras"][c][key] for s in selections) for c in cameras}


@pytest.mark.skipif(cv2.__version__ != "5.1.0", reason="counts recorded with OpenCV 5.1.0")
def test_the_benchmark_streams_give_the_recorded_selections(bench_ticks):
    from rigbench.scenarios.families.camera_selection.bench import RATE_HZ

    cameras = ("front", "back", "left", "right")
    template = np.ascontiguousarray(bench_ticks[0]["front"].image[60:180, 80:240])
    policy = fl.FeatureLifetimeSelector(template=template, segment_s=1 / 6, workers=4,  # cameras in threads
                                        flann_index="kdtree")
    policy.reset(cameras, "front", RATE_HZ)
    selections = [policy.step(frames) for frames in bench_ticks[: len(RECORDED_BENCH_TICKS)]]
    got = [(s.main_camera, tuple(s.debug["cameras"][c]["tracking_count"] for c in cameras),
            tuple(s.debug["cameras"][c]["identification_count"] for c in cameras)) for s in selections]
    assert got == RECORDED_BENCH_TICKS
    assert {k: (s.segment.tracking_ranking, s.segment.identification_ranking)
            for k, s in enumerate(selections) if s.segment is not None} == RECORDED_SEGMENT_RANKINGS

    two = ("front", "right")
    policy = fl.FeatureLifetimeSelector(template=template, segment_s=1 / 6, flann_index="kmeans", ransac=True,
                                        mode="identification")
    policy.reset(two, "front", RATE_HZ)
    selections = [policy.step({c: frames[c] for c in two}) for frames in bench_ticks[:4]]
    tracking, identification = _counts(selections, two, "tracking_count"), _counts(selections, two,
                                                                                    "identification_count")
    assert {c: (tracking[c], identification[c]) for c in two} == RECORDED_KMEANS_RANSAC


@pytest.mark.parametrize("flann_index", ["linear", "kmeans"])
def test_cameras_in_threads_give_exactly_the_sequential_result(flann_index):
    rate_hz, dx, n_ticks = 5.0, 4, 7
    rng = np.random.default_rng(9)
    canvases = [texture(rng, H, W + 2 * dx * n_ticks, 4.0) for _ in range(3)]  # cam_i moves i * dx px per tick
    template = canvases[2][40:200, 20:180].copy()
    cameras = ("cam_1", "cam_2", "cam_3")
    ticks = []
    for k in range(n_ticks):
        frames = {c: frame(c, k, view(canvas, dx * k * i), rate_hz) for i, (c, canvas) in
                  enumerate(zip(cameras, canvases, strict=True))}
        if k == 3:
            del frames["cam_2"]  # a camera missing from a tick restarts its tracks
        ticks.append(frames)
    runs = []
    for workers in (1, 3):
        policy = fl.FeatureLifetimeSelector(segment_s=0.6, template=template, ransac=True, workers=workers,
                                            flann_index=flann_index)
        policy.reset(cameras, "cam_1", rate_hz)
        runs.append([policy.step(frames) for frames in ticks])
    for sequential, threaded in zip(*runs, strict=True):
        assert threaded.main_camera == sequential.main_camera
        assert threaded.scores == sequential.scores
        assert (threaded.segment is None) == (sequential.segment is None)
        if sequential.segment is not None:
            assert threaded.segment.tracking_ranking == sequential.segment.tracking_ranking
            assert threaded.segment.identification_scores == sequential.segment.identification_scores
        assert threaded.debug.keys() == sequential.debug.keys()
        assert threaded.debug["cameras"].keys() == sequential.debug["cameras"].keys()
        for c, seq in sequential.debug["cameras"].items():
            thr = threaded.debug["cameras"][c]
            assert (thr["tracking_count"], thr["identification_count"]) == (seq["tracking_count"],
                                                                            seq["identification_count"])
            for name in ("keypoints_px", "descriptors", "labels", "ages_frames", "speeds_px"):
                np.testing.assert_array_equal(getattr(thr["features"], name), getattr(seq["features"], name))
    assert sum(s.debug["cameras"]["cam_3"]["tracking_count"] for s in runs[0]) > 100  # tracks were followed
    closed = [s.segment for s in runs[0] if s.segment is not None]
    assert len(closed) == 2 and closed[-1].identification_ranking[0] == "cam_3"


# --- The exact search as the default, the paper's K-means tree and its parameters, and the ablation without the
# filter.


def test_the_default_index_is_the_papers_kmeans_tree_with_flanns_defaults():
    assert fl.Params().flann_index == "kmeans"
    linear = fl.Params(flann_index="linear")
    assert fl.index_params(linear) == {"algorithm": 0}  # FLANN_INDEX_LINEAR, for the reference matcher
    assert fl.build_index(np.random.default_rng(0).random((64, 128), dtype=np.float32), linear) is None
    kmeans = fl.Params()
    assert fl.index_params(kmeans) == {"algorithm": 2, "branching": 32, "iterations": 11}
    assert fl.index_params(fl.Params(flann_index="kdtree")) == {"algorithm": 1, "trees": 5}
    index = fl.build_index(np.random.default_rng(0).random((64, 128), dtype=np.float32), kmeans)
    assert index.flann.getAlgorithm() == 2  # FLANN_INDEX_KMEANS, the id OpenCV 5 no longer exports


def _two_frames_descriptors(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """SIFT descriptors of two frames of a texture translated by SHIFT_XY_PX: (train, query)."""
    dx, dy = SHIFT_XY_PX
    canvas = texture(np.random.default_rng(seed), H + dy, W + dx)
    sift = fl.make_sift(fl.Params())
    _, train = fl.detect(view(canvas, 0, 0), sift)
    _, query = fl.detect(view(canvas, dx, dy), sift)
    return train, query


def test_the_exact_search_gives_brute_force_neighbours_and_distances_to_the_bit():
    """SIFT's descriptors are whole numbers in float32, so the matrix-product distances are those of a direct sum."""
    train, query = _two_frames_descriptors(5)
    np.testing.assert_array_equal(train, np.round(train))  # the premise: whole-valued descriptors
    neighbours, squared = fl.exact_two_nearest(query, train)
    pairs = cv2.BFMatcher(cv2.NORM_L2).knnMatch(query, train, k=2)
    np.testing.assert_array_equal(neighbours, [[p[0].trainIdx, p[1].trainIdx] for p in pairs])
    np.testing.assert_array_equal(np.sqrt(squared), np.float32([[p[0].distance, p[1].distance] for p in pairs]))
    flann_neighbours, flann_squared = cv2.flann_Index(train, {"algorithm": 0}).knnSearch(query, 2, params={})
    np.testing.assert_array_equal(neighbours, flann_neighbours)
    np.testing.assert_array_equal(squared, flann_squared)
    # of two equal train descriptors the lower index comes first, and the ratio test rejects the tie
    doubled = np.concatenate([train[:1], train])
    neighbours, squared = fl.exact_two_nearest(train[:1], doubled)
    assert neighbours.tolist() == [[0, 1]] and squared.tolist() == [[0.0, 0.0]]
    assert len(fl.ratio_matches(train[:1], doubled, fl.Params(flann_index="linear"))[0]) == 0


@pytest.mark.parametrize("field, value", [("flann_branching", 1), ("flann_iterations", 0), ("flann_iterations", -2),
                                          ("flann_checks", 0), ("flann_trees", 0), ("flann_branching", 8.0),
                                          ("lifetime_speed_filter", "no"), ("flann_index", "brute")])
def test_bad_flann_parameters_are_refused(field, value):
    with pytest.raises(ValueError, match=field):
        fl.Params(**{field: value})


def test_both_indexes_find_the_exact_neighbours_for_most_queries():
    """Against brute-force 2-NN (the truth the approximate search estimates), on two frames of a translating texture."""
    train, query = _two_frames_descriptors(4)
    exact = cv2.BFMatcher(cv2.NORM_L2).knnMatch(query, train, k=2)
    exact_first = np.array([pair[0].trainIdx for pair in exact])
    for flann_index in ("kmeans", "kdtree"):
        params = fl.Params(flann_index=flann_index)
        neighbours, _ = fl.build_index(train, params).flann.knnSearch(query, 2, params={"checks": params.flann_checks})
        assert np.mean(neighbours[:, 0] == exact_first) > 0.9, flann_index


def test_without_the_filter_every_matched_feature_counts(translating):
    unfiltered = fl.Params(lifetime_speed_filter=False)
    for features in translating:
        np.testing.assert_array_equal(features.stable(unfiltered), features.ages_frames > 0)
    # a still texture: long-lived but slow, so the filter keeps nothing and the ablation keeps every match
    still = texture(np.random.default_rng(0), H, W)
    tracked = _track([still] * 4, fl.Params())
    assert [int(f.stable(fl.Params()).sum()) for f in tracked] == [0] * 4
    counts = [int(f.stable(unfiltered).sum()) for f in tracked]
    assert counts[0] == 0 and min(counts[1:]) > 0.9 * len(tracked[-1].ages_frames)

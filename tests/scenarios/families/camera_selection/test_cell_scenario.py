"""camera_select/hrc_testbed as issue 13 sets it: the paper's counts as criteria, a visitor who is clutter, the
paper's K-means tree, and the ablation without the lifetime and speed filter (loaded, not run)."""

from __future__ import annotations

from rigbench.algorithms.camera_selection import load_policy
from rigbench.scenarios.families.camera_selection.metrics_select import SELECT_METRICS
from rigbench.scenarios.families.camera_selection.task import method_params
from rigbench.scenarios.loader import load

PAPER_SEGMENTS = 50
PAPER_FIRST_BEST, PAPER_SECOND_BEST = 18, 14  # paper 001, section 4, against a human's selection


def _criteria(spec) -> dict[str, tuple[str, str | None]]:
    return {c.metric: (c.success, c.acceptable) for c in spec.criteria}


def test_criteria_are_the_papers_counts_and_one_segment_better() -> None:
    criteria = _criteria(load("camera_select/hrc_testbed"))
    first, both = PAPER_FIRST_BEST / PAPER_SEGMENTS, (PAPER_FIRST_BEST + PAPER_SECOND_BEST) / PAPER_SEGMENTS
    assert criteria["top1_agreement"] == (f">= {first + 1 / PAPER_SEGMENTS:.2f}", f">= {first:.2f}")
    assert criteria["top2_agreement"] == (f">= {both + 1 / PAPER_SEGMENTS:.2f}", f">= {both:.2f}")
    # the paper's identification claim: the selected video never fails to show the object
    assert criteria["identification_shows_target"] == (">= 1.0", None)
    generic = {"frames_ratio_min"}
    assert set(criteria) - generic <= {m.name for m in SELECT_METRICS}


def test_the_visitor_is_not_an_object_of_interest_and_loiters_for_most_of_the_run() -> None:
    spec = load("camera_select/hrc_testbed")
    names = [p.name for p in spec.people.persons]
    # the operator first: jitter is drawn person by person in this order, so the visitor leaves it as it was
    assert names == ["operator", "visitor"]
    assert not any(obj.startswith("person.visitor") for obj in spec.oracle.objects)
    assert "person.operator" in spec.oracle.objects
    visitor = spec.people.persons[1]
    loiter_s = sum(a.duration_s for a in visitor.actions if a.do == "loiter")
    assert loiter_s >= 0.5 * spec.duration_s
    # outside the operator's round (|x| <= 1.25 m, |y| <= 1.2 m) and inside the 4 x 4 m fence, wherever it wanders
    radius = max(a.radius_m for a in visitor.actions if a.do == "loiter")
    x, y = visitor.start
    assert abs(y) - radius > 1.2 and abs(y) + radius < 2.0 and abs(x) + radius < 2.0


def test_the_default_is_the_kmeans_tree_and_the_ablation_loads() -> None:
    spec = load("camera_select/hrc_testbed")
    assert load_policy(spec.selection.import_path, method_params(spec)).params.flann_index == "kmeans"
    ablation = load("camera_select/hrc_testbed", ["selection.params.lifetime_speed_filter=false"])
    policy = load_policy(ablation.selection.import_path, method_params(ablation))
    assert policy.params.lifetime_speed_filter is False
    kdtree = load("camera_select/hrc_testbed", ["selection.params.flann_index=kdtree"])
    assert load_policy(kdtree.selection.import_path, method_params(kdtree)).params.flann_index == "kdtree"

"""The closed loop's Rerun view: DWA's candidate arcs come from the navigator's step, kept and rejected apart."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from rigbench.algorithms.navigation.dwa import DynamicWindow
from rigbench.algorithms.navigation.navigator import NavStep
from rigbench.algorithms.navigation.node import NavReport
from rigbench.algorithms.types import Pose2D
from rigbench.scenarios.families.slam.record import SlamViews


class _Recorder:
    def __init__(self) -> None:
        self.logged: dict[str, object] = {}

    def log(self, path: str, entity: object, **_: object) -> None:
        self.logged[path] = entity


def test_the_arcs_of_the_step_are_logged() -> None:
    wall = np.column_stack([np.full(41, 1.3), np.linspace(-2, 2, 41)])
    dwa = DynamicWindow().plan(Pose2D(0, 0, 0), (0.5, 0.0), np.array([3.0, 0.0]), wall, final=False)
    assert dwa.admissible.any() and not dwa.admissible.all()  # both kinds to draw
    step = NavStep(dwa.command, None, None, "driving", dwa)
    ctx = SimpleNamespace(spec=SimpleNamespace(slam=SimpleNamespace(floor_cameras=("floor",), primary="p")))
    views = SlamViews(ctx)
    views._true_logged = True  # the true grid needs a world; not what this test is about
    rec = _Recorder()
    views.log(rec, SimpleNamespace(node=SimpleNamespace(local_maps={}, backends={}), nav=NavReport((), step)))
    arcs = rec.logged["/world/nav/arcs"]
    colors = np.asarray(arcs.colors.as_arrow_array().to_pylist())
    assert len(colors) >= 20 and len(np.unique(colors)) == 2  # blue kept, grey rejected

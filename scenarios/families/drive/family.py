"""The drive family: a robot follows its scripted motion; raw odometry is scored against the true trajectory."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rigbench.scenarios.families.base import Family, Scorer
from rigbench.scenarios.families.drive.metrics import DRIVE_METRICS

if TYPE_CHECKING:
    from rigbench.scenarios.context import RunContext


def _scorer(ctx: RunContext) -> Scorer:
    from rigbench.scenarios.families.drive.scorer import DriveScorer  # evo: only when a run is scored

    return DriveScorer(ctx)


FAMILY = Family(name="drive", scorers={"drive": DRIVE_METRICS}, make_scorer=_scorer)

"""The families of experiments rigbench scores, in an explicit registry (no discovery, no import-time magic).

A new family is one folder here with a `family.py` that builds a `Family` (base.py), added to FAMILIES below.
Generic code asks the registry, by a scenario's `scorer:`, for the family that owns it.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from rigbench.scenarios.families.base import COMMON_METRICS, DRIVER_METRICS, Family, FamilyError, MetricDef
from rigbench.scenarios.families.camera_selection.family import FAMILY as CAMERA_SELECTION
from rigbench.scenarios.families.drive.family import FAMILY as DRIVE
from rigbench.scenarios.families.recognition.family import FAMILY as RECOGNITION
from rigbench.scenarios.families.slam.family import FAMILY as SLAM
from rigbench.scenarios.families.surveillance.family import FAMILY as SURVEILLANCE


class UnknownScorerError(FamilyError, KeyError):
    """A scorer name no family owns."""

    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0])


class FamilyRegistry:
    """Families by name, and the family owning each scorer. Duplicate family or scorer names are refused."""

    def __init__(self, families: Iterable[Family]) -> None:
        self._families: dict[str, Family] = {}
        self._by_scorer: dict[str, Family] = {}
        for family in families:
            if family.name in self._families:
                raise FamilyError(f"family {family.name!r} is registered twice")
            for scorer in family.scorers:
                if scorer in self._by_scorer:
                    raise FamilyError(f"scorer {scorer!r} of family {family.name!r} already belongs to family "
                                      f"{self._by_scorer[scorer].name!r}")
                self._by_scorer[scorer] = family
            self._families[family.name] = family

    def __iter__(self) -> Iterator[Family]:
        return iter(self._families.values())

    def __getitem__(self, name: str) -> Family:
        return self._families[name]

    def scorers(self) -> list[str]:
        return sorted(self._by_scorer)

    def for_scorer(self, scorer: str) -> Family:
        try:
            return self._by_scorer[scorer]
        except KeyError:
            raise UnknownScorerError(f"unknown scorer {scorer!r}; known: {', '.join(self.scorers())}") from None

    def metric(self, scorer: str | None, name: str) -> MetricDef | None:
        """The MetricDef of `name` for runs of `scorer`; for an unknown scorer (an old summary, a renamed family), the
        definition any family gives the name, if they all agree; else None."""
        if scorer in self._by_scorer:
            return next((m for m in self._by_scorer[scorer].metrics(scorer) if m.name == name), None)
        found = {m for f in self for s in f.scorers for m in f.metrics(s) if m.name == name}
        worse = {m.worse for m in found}
        return next(iter(found)) if len(worse) == 1 else None


FAMILIES = FamilyRegistry([DRIVE, CAMERA_SELECTION, RECOGNITION, SLAM, SURVEILLANCE])

__all__ = ["COMMON_METRICS", "DRIVER_METRICS", "FAMILIES", "Family", "FamilyError", "FamilyRegistry", "MetricDef",
           "UnknownScorerError"]

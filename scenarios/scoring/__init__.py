"""Scorers: turn what a run observed and what the simulator knows into flat metrics (name -> number)."""

from __future__ import annotations

from scenarios.scoring.drive import DRIVE_METRICS, DriveScorer

SCORERS = {"drive": DriveScorer}
SCORER_METRICS: dict[str, frozenset[str]] = {"drive": DRIVE_METRICS}

__all__ = ["SCORERS", "SCORER_METRICS", "DriveScorer"]

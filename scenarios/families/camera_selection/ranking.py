"""Camera rankings shared by the two oracles: best first, ties broken by rig order."""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence


def rank_cameras(scores: Mapping[str, float], cameras: Sequence[str],
                 exclude: Collection[str] = ()) -> tuple[str, ...]:
    """Cameras by score, best first; equal scores keep rig order (sorted() is stable)."""
    return tuple(sorted((name for name in cameras if name not in exclude), key=lambda name: -scores[name]))


def check_names(cameras: Sequence[str]) -> tuple[str, ...]:
    names = tuple(cameras)
    if not names or len(set(names)) != len(names):
        raise ValueError(f"cameras must be unique and non-empty, got {list(names)}")
    return names


def check_scores(scores: Mapping[str, float], cameras: tuple[str, ...]) -> None:
    unknown = sorted(set(scores) - set(cameras))
    if unknown:
        raise ValueError(f"scores for unknown cameras {unknown}; the oracle knows {list(cameras)}")



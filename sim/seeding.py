"""Seeded random generators: noise is drawn from a generator keyed by (scenario, seed, sensor), so the same seed
gives the same data whatever else a scenario enables."""

from __future__ import annotations

import zlib

import numpy as np


def stable_hash(text: str) -> int:
    return zlib.crc32(text.encode("utf-8"))


def rng_for(scenario: str, seed: int, stream: str) -> np.random.Generator:
    return np.random.default_rng([int(seed), stable_hash(scenario), stable_hash(stream)])

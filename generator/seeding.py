"""Random streams derived from the scene's one seed.

Every random choice in wavebench draws from ``rng_for(seed, stream, ...)``: a numpy
Generator keyed by the seed and a stream name (and optional integers such as a frame
index). Streams are independent, so adding trees never changes the shake, and the
people plug-in gets its own stream ("actors"). There is no global or default RNG.
"""
from __future__ import annotations

import zlib

import numpy as np


def stream_key(name: str) -> int:
    """A stable 32-bit key for a stream name (crc32: the same on every machine and run)."""
    return zlib.crc32(name.encode("utf-8"))


def rng_for(seed: int, stream: str, *extra: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([int(seed), stream_key(stream), *map(int, extra)]))

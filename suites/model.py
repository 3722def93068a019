"""What a loaded suite is: its clips, the versions they are rendered with, and the hashes
that name a clip (its cache key) and the suite (docs/suites.md).

Shared by benchmark/suites.py (suite files) and benchmark/real_footage.py (real suites),
so that neither imports the other for its types.
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from clipformat.names import SAFE_NAME

CLIP_ID_PATTERN = SAFE_NAME


@dataclass(frozen=True)
class SuiteClip:
    """One clip of a suite: a scene file, the overrides applied to it, and its resolved spec."""

    id: str
    scene: Path
    overrides: dict
    spec: dict
    tags: dict
    source: str  # "file:line" of the entry that made this clip

    def key(self, preset: str | None, versions: "Versions") -> str:
        """Content address of the rendered clip: resolved spec + preset + versions."""
        return canonical_hash({
            "spec": self.spec, "preset": preset,
            "generator": versions.generator, "blender": versions.blender,
        })


@dataclass(frozen=True)
class Versions:
    generator: str
    blender: str


@dataclass
class Suite:
    """A loaded suite: clips in their deterministic order and the hash that names them."""

    name: str
    path: Path
    description: str
    preset: str | None
    clips: list[SuiteClip]
    versions: Versions
    paper: dict = field(default_factory=dict)  # the paper's numbers this suite mirrors
    kind: str = "synthetic"
    whole: list[SuiteClip] | None = None  # when `clips` is a part (--only): every clip of the suite

    @property
    def hash(self) -> str:
        """The suite hash with the suite's own preset (a part has its whole suite's hash)."""
        return self.hash_for(None)

    def hash_for(self, preset: str | None) -> str:
        """The suite hash when rendered with `preset` (None: the suite's own)."""
        return suite_hash(self.whole or self.clips, preset if preset is not None else self.preset, self.versions)

    @property
    def clip_ids(self) -> list[str]:
        """The ids of every clip of the suite, a part's included, in suite order."""
        return [clip.id for clip in self.whole or self.clips]

    def part(self, clip_ids: list[str]) -> "Suite":
        """The clips named, in suite order, under the whole suite's name and hash: results of the
        parts of a suite scored in several sittings add up to one leaderboard."""
        wanted = set(clip_ids)
        return replace(self, clips=[c for c in self.clips if c.id in wanted], whole=self.whole or self.clips)

    def clip_keys(self, preset: str | None = None) -> list[str]:
        effective = preset if preset is not None else self.preset
        return [clip.key(effective, self.versions) for clip in self.clips]


def canonical_json(value: Any) -> str:
    """JSON with sorted keys and no whitespace; tuples as lists; NaN and infinities refused."""
    return json.dumps(_plain(value), sort_keys=True, separators=(",", ":"), allow_nan=False)


def canonical_hash(value: Any) -> str:
    return hashlib.sha256(canonical_json(value).encode()).hexdigest()


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "item") and callable(value.item):  # numpy scalars
        return value.item()
    if hasattr(value, "tolist") and callable(value.tolist):  # numpy arrays
        return value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"non-finite number {value!r} in a resolved spec")
    return value


def suite_hash(clips: list[SuiteClip], preset: str | None, versions: Versions) -> str:
    return canonical_hash({
        "clips": [[clip.id, clip.key(preset, versions)] for clip in clips],
        "generator": versions.generator, "blender": versions.blender,
    })

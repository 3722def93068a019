"""The adapter contract: how the harness starts a detector on one clip (docs/adapter-protocol.md)."""
from __future__ import annotations

from abc import ABC, abstractmethod
from pathlib import Path


class Adapter(ABC):
    """A detector the harness can run, one process per clip.

    Subclasses set `name` (the registry name) and `version`, and return the argv that
    processes one clip. `prepare` runs once per harness run, before the first clip
    (e.g. build or locate a binary); it raises with a clear message when it cannot.
    """

    name: str = ""
    version: str = "0"
    uses_ground_truth: bool = False  # True only for the oracle (the scorer's upper bound)
    description: str = ""

    def prepare(self) -> None:
        """Get ready to run clips; default: nothing to do."""

    @abstractmethod
    def command(self, frames_dir: Path, fps: float) -> list[str]:
        """The argv that writes one JSON line per frame of `frames_dir` to stdout."""

"""The adapter contract: how the harness starts a detector on one clip (docs/adapter-protocol.md)."""
from __future__ import annotations

import sys
from abc import ABC, abstractmethod
from pathlib import Path
from typing import TYPE_CHECKING, Iterator

if TYPE_CHECKING:
    import numpy as np

# docs/adapter-protocol.md. 1: frames and fps only. 2: also the platform's own facts in
# <frames>/platform.json (PLATFORM_FILE), its path in the environment as PLATFORM_ENV.
PROTOCOL_VERSION = 2
PLATFORM_FILE = "platform.json"
PLATFORM_ENV = "WAVEBENCH_PLATFORM"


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
    timeout_s: float | None = None  # per-clip wall-clock limit; None: the harness default

    def prepare(self) -> None:
        """Get ready to run clips; default: nothing to do."""

    @abstractmethod
    def command(self, frames_dir: Path, fps: float) -> list[str]:
        """The argv that writes one JSON line per frame of `frames_dir` to stdout."""


class FrameAdapter(Adapter):
    """A detector written in Python, run in its own process by `detector_adapters.run`.

    Subclasses implement `detect_clip`, a generator of one output record per frame
    (docs/adapter-protocol.md); the harness sees only the process and its stdout.
    """

    def command(self, frames_dir: Path, fps: float) -> list[str]:
        return [sys.executable, "-m", "detector_adapters.run", self.name,
                "--frames", str(frames_dir), "--fps", repr(float(fps))]

    @abstractmethod
    def detect_clip(self, frames_dir: Path, fps: float) -> Iterator[dict]:
        """Yield `{"frame": i, "tracks": [...], ...}` for every frame, in frame order."""


def platform_facts(frames_dir: Path) -> dict:
    """The clip's platform facts (docs/adapter-protocol.md, protocol 2): always `fps`,
    `width`, `height`; `camera` and `telemetry` only when the clip has them. {} without the file."""
    import json

    path = Path(frames_dir) / PLATFORM_FILE
    return json.loads(path.read_text()) if path.is_file() else {}


def frame_paths(frames_dir: Path) -> list[Path]:
    """The clip's frames in name order (the order the protocol defines)."""
    return sorted(Path(frames_dir).glob("*.png"))


def iter_frames(frames_dir: Path) -> Iterator[tuple[int, "np.ndarray | None"]]:
    """(index, BGR image) for every frame; the image is None when the file cannot be decoded
    (the adapter then writes a `skipped` line for it, docs/adapter-protocol.md)."""
    import cv2

    for index, path in enumerate(frame_paths(frames_dir)):
        yield index, cv2.imread(str(path), cv2.IMREAD_COLOR)

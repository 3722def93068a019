"""The null adapter: never detects anything (the scorer's floor)."""
from __future__ import annotations

from pathlib import Path
from typing import Iterator

from .base import FrameAdapter, frame_paths


class NullAdapter(FrameAdapter):
    name = "null"
    version = "1"
    description = "never detects (floor of every metric)"

    def detect_clip(self, frames_dir: Path, fps: float) -> Iterator[dict]:
        for index, _ in enumerate(frame_paths(frames_dir)):
            yield {"frame": index, "tracks": []}

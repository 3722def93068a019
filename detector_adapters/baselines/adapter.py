"""The frame loop every baseline shares: scale, find motion, track blobs, report tracks."""
from __future__ import annotations

from abc import abstractmethod
from pathlib import Path
from typing import Iterator

import cv2

from ..base import FrameAdapter, iter_frames
from .common import BaselineParams, PeriodicBlobDetector, Stopwatch, working_scale


class MotionSource:
    """Turns each working frame into (H_to_cur, motion map float32, moving-pixel mask uint8)."""

    @abstractmethod
    def step(self, image, gray, clock: Stopwatch) -> tuple:
        ...


class BaselineAdapter(FrameAdapter):
    params = BaselineParams()

    @abstractmethod
    def motion_source(self, fps: float) -> MotionSource:
        ...

    def detect_clip(self, frames_dir: Path, fps: float) -> Iterator[dict]:
        cv2.setNumThreads(1)  # one thread, like the reference detector's targets
        source = self.motion_source(fps)
        detector = None
        for index, frame in iter_frames(frames_dir):
            if frame is None:
                yield {"frame": index, "tracks": [], "skipped": "cannot decode the frame"}
                continue
            clock = Stopwatch()
            if detector is None:
                scale = working_scale(frame.shape[1], self.params)
                detector = PeriodicBlobDetector(fps, scale, self.params)
            image = cv2.resize(frame, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA) if scale < 1 else frame
            gray = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
            clock.lap("prepare")
            H, motion, mask = source.step(image, gray, clock)
            tracks = detector.step(H, motion, mask)
            clock.lap("tracking")
            yield {"frame": index, "tracks": tracks, "timings_ms": clock.result()}

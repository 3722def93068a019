"""OpenCV's HOG people detector, tracked, with the baselines' periodicity test.

OpenCV's default people detector (Dalal-Triggs HOG + linear SVM, shipped inside OpenCV)
finds people; its boxes are tracked like the other baselines' blobs (boxes warped by the
estimated camera motion, Hungarian assignment, `common.PeriodicBlobDetector`). The motion
signal of a track is the mean registered frame difference in its box: the previous frame
warped into the current one by the frame-to-frame homography, minus the current frame.

HOG's window is 64x128 px with the person about 96 px tall in it, and its pyramid only
shrinks the image: people in our clips are ~25-60 px tall, so the frame is upscaled by
`UPSCALE` before detection (x3: people from ~32 px tall), which makes HOG costly (~1-2 s
per 640x480 frame on one core), so it runs every `DETECT_EVERY_S`; between runs tracks
coast on ego-motion alone. HOG was trained on upright pedestrians with their arms down:
it often misses a person whose arms are up, so a track survives `KEEP_UNSEEN_S` without
a hit, and the reported box is the HOG box grown sideways and up to where raised arms are.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Iterator

import cv2
import numpy as np

from ..base import FrameAdapter, iter_frames
from .common import BaselineParams, EgoMotion, PeriodicBlobDetector, Stopwatch, working_scale

UPSCALE = 3.0  # HOG image = frame x UPSCALE: a 32 px person becomes the window's 96 px
HOG_SCALE_STEP = 1.05  # OpenCV's default pyramid step
HOG_LEVELS = 28  # pyramid levels: people from 32 px to 32 x 1.05^27 ~ 120 px tall (frame pixels)
HIT_THRESHOLD = 0.0  # SVM margin of a window; OpenCV's default
WIN_STRIDE = (8, 8)  # pixels of the upscaled image
DETECT_EVERY_S = 0.4
KEEP_UNSEEN_S = 2.0  # a track coasts this long without a HOG hit (HOG misses raised arms)
ARM_GROW_X = 0.5  # of the HOG box width, added on each side: arms held out sideways
ARM_GROW_TOP = 0.15  # of the HOG box height, added above it: hands above the head


def people_detector() -> cv2.HOGDescriptor:
    """OpenCV's default 64x128 people detector with a pyramid of HOG_LEVELS levels."""
    hog = cv2.HOGDescriptor((64, 128), (16, 16), (8, 8), (8, 8), 9, 1, -1.0,
                            cv2.HOGDescriptor_L2Hys, 0.2, True, HOG_LEVELS)
    hog.setSVMDetector(cv2.HOGDescriptor_getDefaultPeopleDetector())
    return hog


def detect_people(hog: cv2.HOGDescriptor, frame: np.ndarray) -> np.ndarray:
    """People boxes (x0, y0, x1, y1) in frame pixels, each grown to where raised arms reach."""
    big = cv2.resize(frame, None, fx=UPSCALE, fy=UPSCALE, interpolation=cv2.INTER_LINEAR)
    rects, _ = hog.detectMultiScale(big, hitThreshold=HIT_THRESHOLD, winStride=WIN_STRIDE,
                                    padding=(0, 0), scale=HOG_SCALE_STEP)
    boxes = []
    for x, y, w, h in np.asarray(rects, dtype=float).reshape(-1, 4) / UPSCALE:
        boxes.append((x - ARM_GROW_X * w, y - ARM_GROW_TOP * h, x + w + ARM_GROW_X * w, y + h))
    return np.asarray(boxes, dtype=float).reshape(-1, 4)


class HogTracks(PeriodicBlobDetector):
    """HOG boxes tracked between detector runs by ego-motion alone.

    Misses are counted in HOG runs (`keep_runs` of them end a track), and every live track
    is reported on every frame, coasting or not.
    """

    def __init__(self, fps: float, scale: float, params: BaselineParams, keep_runs: int):
        super().__init__(fps, scale, params)
        self.timeout = keep_runs

    def _associate(self, detections: np.ndarray | None) -> set:
        if detections is not None:
            super()._associate(detections)
        return {track.id for track in self.tracks}

    def _reported(self, track, matched: set) -> bool:
        return track.id in matched


def registered_difference(previous: np.ndarray | None, gray: np.ndarray, H_to_cur: np.ndarray) -> np.ndarray:
    """|current - previous warped into the current frame| in [0, 1]; zeros for the first frame."""
    if previous is None:
        return np.zeros(gray.shape, np.float32)
    h, w = gray.shape
    warped = cv2.warpPerspective(previous, H_to_cur, (w, h), borderMode=cv2.BORDER_REPLICATE)
    return cv2.absdiff(gray, warped).astype(np.float32) / 255.0


class HogPeriodic(FrameAdapter):
    name = "hog_periodic"
    version = "1"
    description = "OpenCV HOG people detector (frame x3, every 0.4 s), ego-motion tracking, Fisher periodicity test"
    params = BaselineParams()

    def refine(self, index: int, frame: np.ndarray, tracks: list[dict], clock: Stopwatch) -> list[dict]:
        """A later stage's look at the reported tracks (boxes in frame pixels); default: none."""
        return tracks

    def detect_clip(self, frames_dir: Path, fps: float) -> Iterator[dict]:
        cv2.setNumThreads(1)  # one thread, like the other baselines
        hog, ego = people_detector(), EgoMotion(self.params)
        every = max(1, round(DETECT_EVERY_S * fps))
        tracker, previous = None, None
        for index, frame in iter_frames(frames_dir):
            if frame is None:
                yield {"frame": index, "tracks": [], "skipped": "cannot decode the frame"}
                continue
            clock = Stopwatch()
            if tracker is None:
                scale = working_scale(frame.shape[1], self.params)
                tracker = HogTracks(fps, scale, self.params, keep_runs=math.ceil(KEEP_UNSEEN_S * fps / every))
            image = cv2.resize(frame, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA) if scale < 1 else frame
            gray = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
            clock.lap("prepare")
            H = ego.step(gray)
            motion = registered_difference(previous, gray, H)
            previous = gray
            clock.lap("ego_motion")
            boxes = detect_people(hog, frame) * scale if index % every == 0 else None
            clock.lap("hog")
            tracks = tracker.step_boxes(H, motion, boxes)
            clock.lap("tracking")
            tracks = self.refine(index, frame, tracks, clock)
            yield {"frame": index, "tracks": tracks, "timings_ms": clock.result()}

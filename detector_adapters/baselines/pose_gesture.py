"""A pose-based gesture detector: both arms above the shoulders, moving periodically.

Candidates are the `hog_periodic` tracks (hog.py: OpenCV's HOG people detector on the
upscaled frame every 0.4 s, boxes grown for raised arms, tracks coasting on ego-motion,
camera-compensated stationarity); motion blobs proved a poor candidate source: a near
person's motion falls apart into arm and head blobs whose tracks come and go, and the
still body is not in their box. Every `POSE_EVERY_S` each reported track's box is cropped
from the frame (a square `CROP_MARGIN` x its longer side), upscaled to `CROP_PX` and given to MediaPipe's legacy pose model (`mp.solutions.pose`, model
complexity 1: the one landmark model the wheel ships; complexities 0 and 2 download
theirs at run time). A track is periodic when, over the baselines' 4 s window, the pose was
found in at least `MIN_POSE_FRACTION` of the samples, both wrists were above their
shoulders (by `ARM_UP_MARGIN` torso lengths) in at least `ARMS_UP_FRACTION` of them, and
the arms' angles pass the baselines' Fisher test: their difference (arms opening and
closing, mirror-symmetric) or their sum (both swinging the same way). `frequency_hz` is
that signal's dominant frequency, an arm cycle rate (`frequency_kind: gesture`, also given
as `gesture_rate_hz`).

MediaPipe needs opencv-contrib-python, which cannot share .venv with
opencv-python-headless, so scripts/setup.sh installs it in its own environment
(`MEDIAPIPE_VENV`); `PoseGesture` runs this module there as the adapter's process:

    <mediapipe-venv>/bin/python -m detector_adapters.baselines.pose_gesture --frames DIR --fps F

Crop coordinates: pixels of the CROP_PX square, x right, y down; MediaPipe's landmarks
11/12 are the person's left/right shoulder, 15/16 the wrists, 23/24 the hips.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..base import Adapter

REPO = Path(__file__).resolve().parents[2]
MEDIAPIPE_VENV = Path(os.environ.get("WAVEBENCH_MEDIAPIPE_VENV", REPO / ".cache" / "adapters" / "mediapipe-venv"))

POSE_EVERY_S = 0.125  # pose sampling: 8 Hz, above twice the 3 Hz top of the band
CROP_PX = 256  # the pose landmark model's input size
CROP_MARGIN = 1.1  # crop side / the track box's longer side (a HOG box already grown for the arms)
MIN_POSE_FRACTION = 0.5
ARMS_UP_FRACTION = 0.5
ARM_UP_MARGIN = 0.2  # torso lengths (shoulder centre to hip centre) a wrist must be above its shoulder
MIN_VISIBILITY = 0.3  # MediaPipe's per-landmark visibility; below it the sample counts as no pose
SHOULDERS, WRISTS, HIPS = (11, 12), (15, 16), (23, 24)


@dataclass(frozen=True)
class ArmSample:
    arms_up: bool
    spread: float  # |left arm angle - right arm angle| in [0, pi], radians (angles from straight up, + towards image right)
    sway: float  # left arm angle + right arm angle


def arm_sample(landmarks: np.ndarray) -> ArmSample | None:
    """The arm facts of one pose, (33, 3) rows of x, y (crop pixels) and visibility; None if unsure."""
    used = [*SHOULDERS, *WRISTS, *HIPS]
    if landmarks[used, 2].min() < MIN_VISIBILITY:
        return None
    xy = landmarks[:, :2]
    torso = float(np.linalg.norm(xy[list(SHOULDERS)].mean(axis=0) - xy[list(HIPS)].mean(axis=0)))
    if torso <= 1e-6:
        return None
    lifts = [xy[s, 1] - xy[w, 1] for s, w in zip(SHOULDERS, WRISTS)]
    left, right = (math.atan2(xy[w, 0] - xy[s, 0], xy[s, 1] - xy[w, 1]) for s, w in zip(SHOULDERS, WRISTS))
    opening = abs(math.remainder(left - right, 2 * math.pi))  # the model swaps left and right now and then
    return ArmSample(arms_up=min(lifts) > ARM_UP_MARGIN * torso, spread=opening, sway=left + right)


class GestureJudge:
    """Per-track pose samples over the last window and the periodic-gesture verdict."""

    def __init__(self, fps: float, params, every: int):
        from .common import fisher_periodicity

        self.test, self.params = fisher_periodicity, params
        self.rate = fps / every  # pose samples per second
        self.samples_per_window = max(8, round(params.window_s * self.rate))
        self.histories: dict[int, deque] = {}

    def record(self, samples: dict) -> None:
        """One sampling instant: {track id: sample or None}; a known track not in it gets a gap (None).

        A history that has been gaps for a whole window is dropped.
        """
        for track_id in set(self.histories) | set(samples):
            history = self.histories.setdefault(track_id, deque(maxlen=self.samples_per_window))
            history.append(samples.get(track_id))
        self.histories = {k: h for k, h in self.histories.items()
                          if len(h) < h.maxlen or any(s is not None for s in h)}

    def verdict(self, track_id: int) -> tuple[bool, float | None, float]:
        """(periodic, arm cycle rate in Hz or None, p-value) from the track's last window of samples."""
        history = list(self.histories.get(track_id, ()))
        found = [(i, s) for i, s in enumerate(history) if s is not None]
        if len(history) < self.samples_per_window or len(found) < MIN_POSE_FRACTION * len(history):
            return False, None, 1.0
        arms_up = np.mean([s.arms_up for _, s in found]) >= ARMS_UP_FRACTION
        at = np.array([i for i, _ in found], dtype=float)
        everywhere = np.arange(len(history), dtype=float)
        results = [self.test(np.interp(everywhere, at, [getattr(s, kind) for _, s in found]), self.rate, self.params)
                   for kind in ("spread", "sway")]
        periodic, frequency, p_value = min(results, key=lambda r: r[2])
        return bool(arms_up and periodic), frequency, p_value


def crop_square(frame: np.ndarray, box) -> np.ndarray:
    """The CROP_PX square around `box` (frame pixels), CROP_MARGIN x its longer side; edges replicated."""
    import cv2

    side = CROP_MARGIN * max(box[2] - box[0], box[3] - box[1], 1.0)
    zoom = CROP_PX / side
    cx, cy = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2
    # box coordinates put pixel i's centre at i + 0.5 (docs/dataset-format.md); warpAffine maps pixel indices
    shift = CROP_PX / 2 - 0.5 - zoom * (np.array([cx, cy]) - 0.5)
    M = np.array([[zoom, 0.0, shift[0]], [0.0, zoom, shift[1]]])
    return cv2.warpAffine(frame, M, (CROP_PX, CROP_PX), flags=cv2.INTER_CUBIC, borderMode=cv2.BORDER_REPLICATE)


class PoseModel:
    """MediaPipe's bundled pose model on single images (its own person detector on every call)."""

    def __init__(self):
        import mediapipe as mp

        self.pose = mp.solutions.pose.Pose(static_image_mode=True, model_complexity=1)

    def landmarks(self, crop_bgr: np.ndarray) -> np.ndarray | None:
        """(33, 3): x, y in crop pixels and visibility; None when no person was found."""
        found = self.pose.process(np.ascontiguousarray(crop_bgr[:, :, ::-1])).pose_landmarks
        if found is None:
            return None
        h, w = crop_bgr.shape[:2]
        return np.array([(p.x * w, p.y * h, p.visibility) for p in found.landmark])


def pose_process_adapter():
    """The adapter that runs inside MEDIAPIPE_VENV (HOG tracks + pose on their crops)."""
    from .hog import HogPeriodic

    class PoseOnHogTracks(HogPeriodic):
        def detect_clip(self, frames_dir, fps):
            self.model, self.every = PoseModel(), max(1, round(POSE_EVERY_S * fps))
            self.judge = GestureJudge(fps, self.params, self.every)
            return super().detect_clip(frames_dir, fps)

        def refine(self, index, frame, tracks, clock):
            if index % self.every == 0:
                self.judge.record({track["id"]: self._sample(frame, track["box"]) for track in tracks})
            clock.lap("pose")
            return [self._judged(track) for track in tracks]

        def _sample(self, frame, box) -> ArmSample | None:
            points = self.model.landmarks(crop_square(frame, box))
            return None if points is None else arm_sample(points)

        def _judged(self, track: dict) -> dict:
            periodic, rate, p_value = self.judge.verdict(track["id"])
            rate = None if rate is None else round(rate, 3)
            return {**track, "periodic": periodic, "frequency_hz": rate, "frequency_kind": "gesture",
                    "gesture_rate_hz": rate, "score": round(1.0 - p_value, 4)}

    return PoseOnHogTracks()


class PoseGesture(Adapter):
    """The registered adapter: runs this module with MEDIAPIPE_VENV's Python (set up by scripts/setup.sh)."""

    name = "pose_gesture"
    version = "2"  # 1: crops of MOG2 tracks
    description = "MediaPipe pose (bundled model) on upscaled crops of hog_periodic tracks: both arms above the shoulders, periodic"
    env = {"PYTHONPATH": str(REPO)}

    def python(self) -> Path:
        return MEDIAPIPE_VENV / "bin" / "python"

    def prepare(self) -> None:
        if not self.python().exists():
            raise RuntimeError(f"pose_gesture needs MediaPipe in {MEDIAPIPE_VENV}: run scripts/setup.sh")

    def command(self, frames_dir: Path, fps: float) -> list[str]:
        return [str(self.python()), "-m", "detector_adapters.baselines.pose_gesture",
                "--frames", str(frames_dir), "--fps", repr(float(fps))]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", required=True, type=Path)
    parser.add_argument("--fps", required=True, type=float)
    args = parser.parse_args(argv)
    for record in pose_process_adapter().detect_clip(args.frames, args.fps):
        sys.stdout.write(json.dumps(record, separators=(",", ":")) + "\n")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())

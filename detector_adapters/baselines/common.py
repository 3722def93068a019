"""What the practitioner baselines share: ego-motion, blob tracking and the periodicity test.

A baseline is a *motion source* (background subtraction, dense flow) that turns each
frame into a motion map, plus this module's `PeriodicBlobDetector`: blobs of the map
are tracked (predictions warped by the estimated camera motion), each track's mean
motion per pixel is kept for the last N frames, and a track is reported periodic when
its dominant frequency is significant (Fisher's g test) and in band, and stationary when
its camera-independent displacement over those frames is small, after the paper's
Sec. III-C/D parameters. All coordinates are in the *working* image (the frame scaled
by `scale`); boxes are scaled back to frame pixels on output.

Homography convention, named as in annotations.json (where `H_to_prev` maps this frame's
pixel to the previous frame's): `H_to_cur` maps a pixel of the previous working frame to the
current one, `u_cur ~ H_to_cur @ u_prev` (the inverse of the working frame's `H_to_prev`).
"""
from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass

import cv2
import numpy as np
from scipy.optimize import linear_sum_assignment

from detector_adapters.reference_cpp.paper_defaults import paper_defaults

PAPER = paper_defaults()  # the paper's numbers, written once in the C++ detector's params.def


@dataclass(frozen=True)
class BaselineParams:
    """Every parameter of the baselines, with its one default."""

    work_width: int = 320  # frames wider than this are scaled down to it
    window_s: float = PAPER["window_seconds"]  # sequence length N = window_s * fps (paper: 4 x fps)
    f_min_hz: float = PAPER["band_min_hz"]  # band of the motion signal's dominant frequency (paper Sec. III-D)
    f_max_hz: float = PAPER["band_max_hz"]
    significance: float = PAPER["significance_alpha"]  # Fisher's g test, 99.5 % confidence (paper Sec. III-C)
    max_displacement_px: float = PAPER["max_displacement_px"]  # stationarity threshold, frame pixels (paper: delta_max)
    min_blob_area: float = 0.0004  # fraction of the working image
    max_blob_area: float = 0.2
    track_timeout_s: float = 0.5
    max_tracks: int = 30
    min_iou: float = 0.05  # association gate
    box_smoothing: float = 0.3  # weight of a new blob box in the track box
    ego_corners: int = 300
    ego_min_matches: int = PAPER["min_matches"]  # paper: the homography fails below 10 matches


def working_scale(width: int, params: BaselineParams) -> float:
    return min(1.0, params.work_width / float(width))


class EgoMotion:
    """Frame-to-frame homography from tracked corners (FAST-like corners, pyramidal LK, RANSAC)."""

    def __init__(self, params: BaselineParams):
        self.params = params
        self.previous = None

    def step(self, gray: np.ndarray) -> np.ndarray:
        """H_to_cur for this frame (identity for the first frame or when too few matches)."""
        previous, self.previous = self.previous, gray
        if previous is None:
            return np.eye(3)
        corners = cv2.goodFeaturesToTrack(previous, self.params.ego_corners, 0.01, 7)
        if corners is None or len(corners) < self.params.ego_min_matches:
            return np.eye(3)
        moved, status, _ = cv2.calcOpticalFlowPyrLK(previous, gray, corners, None, winSize=(15, 15), maxLevel=2)
        good = status.ravel() == 1
        if good.sum() < self.params.ego_min_matches:
            return np.eye(3)
        H, inliers = cv2.findHomography(corners[good], moved[good], cv2.RANSAC, 2.0)
        return H if plausible(H, inliers, max_scale_change=MAX_FRAME_SCALE_CHANGE) else np.eye(3)


MAX_FRAME_SCALE_CHANGE = 0.1  # a frame-to-frame homography that zooms more than this is a bad fit
MIN_INLIER_FRACTION = 0.5  # below it, RANSAC has fitted a moving object, not the ground


def plausible(H, inliers, max_scale_change: float | None = None) -> bool:
    """Whether a fitted homography describes the ground: most matches agree, little zoom."""
    if H is None or inliers is None or inliers.mean() < MIN_INLIER_FRACTION:
        return False
    if max_scale_change is not None:
        scale = np.sqrt(abs(np.linalg.det(H[:2, :2])))
        return abs(scale - 1.0) <= max_scale_change
    return True


def fisher_periodicity(signal: np.ndarray, fps: float, params: BaselineParams) -> tuple[bool, float | None, float]:
    """(periodic, dominant frequency in Hz, p-value) of a de-trended, Hann-windowed signal.

    Fisher's g = largest periodogram ordinate / sum of ordinates; p ~= m (1 - g)^(m - 1)
    for m ordinates (DC excluded). Periodic when p < significance and the frequency is in band.
    """
    n = len(signal)
    t = np.arange(n)
    slope, intercept = np.polyfit(t, signal, 1)
    x = (signal - (slope * t + intercept)) * np.hanning(n)
    power = np.abs(np.fft.rfft(x))[1:] ** 2
    total = power.sum()
    if total <= 1e-12:
        return False, None, 1.0
    k = int(np.argmax(power))
    g = power[k] / total
    m = len(power)
    p_value = float(min(1.0, m * (1.0 - g) ** (m - 1)))
    frequency = (k + 1) * fps / n
    periodic = p_value < params.significance and params.f_min_hz <= frequency <= params.f_max_hz
    return periodic, frequency, p_value


def _iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    x0 = np.maximum(a[:, None, 0], b[None, :, 0])
    y0 = np.maximum(a[:, None, 1], b[None, :, 1])
    x1 = np.minimum(a[:, None, 2], b[None, :, 2])
    y1 = np.minimum(a[:, None, 3], b[None, :, 3])
    inter = np.clip(x1 - x0, 0, None) * np.clip(y1 - y0, 0, None)
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    return inter / (area_a[:, None] + area_b[None, :] - inter + 1e-9)


def blobs(mask: np.ndarray, params: BaselineParams) -> np.ndarray:
    """Boxes (x0, y0, x1, y1) of the mask's connected components within the size limits."""
    count, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    area_px = mask.shape[0] * mask.shape[1]
    keep = [(x, y, x + w, y + h) for x, y, w, h, area in stats[1:count]
            if params.min_blob_area * area_px <= area <= params.max_blob_area * area_px]
    return np.asarray(keep, dtype=float).reshape(-1, 4)


class Track:
    def __init__(self, track_id: int, box: np.ndarray, window: int):
        self.id = track_id
        self.box = box.astype(float)
        self.centres = deque(maxlen=window)  # in the current working frame (re-warped every frame)
        self.signal = deque(maxlen=window)
        self.misses = 0

    def centre(self) -> np.ndarray:
        return np.array([(self.box[0] + self.box[2]) / 2, (self.box[1] + self.box[3]) / 2])

    def warp(self, H: np.ndarray) -> None:
        """Move the box and the centre history from the previous working frame into this one."""
        points = np.vstack([self.centre(), *self.centres]).reshape(-1, 1, 2)
        moved = cv2.perspectiveTransform(points, H).reshape(-1, 2)
        shift = moved[0] - self.centre()
        self.box = self.box + np.array([shift[0], shift[1], shift[0], shift[1]])
        self.centres = deque(moved[1:], maxlen=self.centres.maxlen)


class PeriodicBlobDetector:
    """Tracks blobs of a motion map and tests each track for stationary periodic motion."""

    def __init__(self, fps: float, scale: float, params: BaselineParams):
        self.fps, self.scale, self.params = fps, scale, params
        self.window = max(8, round(params.window_s * fps))
        self.timeout = max(1, round(params.track_timeout_s * fps))
        self.tracks: list[Track] = []
        self.next_id = 1

    def step(self, H_to_cur: np.ndarray, motion: np.ndarray, mask: np.ndarray) -> list[dict]:
        """Advance one frame; `motion` is the per-pixel motion map, `mask` its moving pixels."""
        return self.step_boxes(H_to_cur, motion, blobs(mask, self.params))

    def step_boxes(self, H_to_cur: np.ndarray, motion: np.ndarray, detections: np.ndarray | None) -> list[dict]:
        """Advance one frame with detected boxes (working pixels); None: no detector ran on this frame."""
        for track in self.tracks:
            track.warp(H_to_cur)
        matched = self._associate(detections)
        integral = cv2.integral(motion.astype(np.float32))
        out = []
        for track in self.tracks:
            track.centres.append(track.centre())
            track.signal.append(_mean_in_box(integral, track.box, motion.shape))
            if self._reported(track, matched):
                out.append(self._report(track))
        return out

    def _reported(self, track: Track, matched: set) -> bool:
        """Blob tracks are reported on the frames their blob was seen."""
        return track.misses == 0 and track.id in matched

    def _associate(self, detections: np.ndarray) -> set:
        p = self.params
        live = [t for t in self.tracks]
        used = set()
        matched = set()
        if live and len(detections):
            boxes = np.array([t.box for t in live])
            iou = _iou_matrix(boxes, detections)
            rows, cols = linear_sum_assignment(-iou)
            for r, c in zip(rows, cols):
                if iou[r, c] >= p.min_iou:
                    track = live[r]
                    track.box = (1 - p.box_smoothing) * track.box + p.box_smoothing * detections[c]
                    track.misses = 0
                    used.add(c)
                    matched.add(track.id)
        for track in live:
            if track.id not in matched:
                track.misses += 1
        self.tracks = [t for t in self.tracks if t.misses <= self.timeout]
        for c, box in enumerate(detections):
            if c not in used and len(self.tracks) < p.max_tracks:
                self.tracks.append(Track(self.next_id, box, self.window))
                matched.add(self.next_id)
                self.next_id += 1
        return matched

    def _report(self, track: Track) -> dict:
        full = len(track.signal) == self.window
        periodic, frequency, p_value = (fisher_periodicity(np.asarray(track.signal), self.fps, self.params)
                                        if full else (False, None, 1.0))
        displacement = float(np.linalg.norm(track.centres[-1] - track.centres[0])) / self.scale
        return {
            "id": track.id, "box": [round(float(v) / self.scale, 2) for v in track.box],
            "score": round(1.0 - p_value, 4), "periodic": bool(periodic),
            "frequency_hz": None if frequency is None else round(frequency, 3), "frequency_kind": "signal",
            "displacement_px": round(displacement, 2),
            "stationary": bool(full and displacement < self.params.max_displacement_px),
        }


def _mean_in_box(integral: np.ndarray, box: np.ndarray, shape: tuple) -> float:
    h, w = shape[:2]
    x0, y0 = int(np.clip(box[0], 0, w - 1)), int(np.clip(box[1], 0, h - 1))
    x1, y1 = int(np.clip(np.ceil(box[2]), x0 + 1, w)), int(np.clip(np.ceil(box[3]), y0 + 1, h))
    total = integral[y1, x1] - integral[y0, x1] - integral[y1, x0] + integral[y0, x0]
    return float(total) / ((x1 - x0) * (y1 - y0))


class Stopwatch:
    """Per-stage milliseconds of one frame, for `timings_ms`."""

    def __init__(self):
        self.times: dict[str, float] = {}
        self._last = time.perf_counter()

    def lap(self, stage: str) -> None:
        now = time.perf_counter()
        self.times[stage] = round((now - self._last) * 1000.0, 3)
        self._last = now

    def result(self) -> dict:
        return {**self.times, "total": round(sum(self.times.values()), 3)}

"""MOG2 background subtraction on stabilised frames, with per-blob periodicity.

The practitioner's recipe for a moving camera: estimate the frame-to-frame homography,
warp each frame into the coordinates of an anchor frame, and run OpenCV's MOG2 there.
When the view has drifted too far from the anchor, a second model anchored on the
current frame learns for `warmup` frames before it replaces the first. The foreground
is warped back into the current frame; its blobs are tracked, and the signal of a track
is the fraction of foreground pixels in its box.
"""
from __future__ import annotations

import cv2
import numpy as np

from .adapter import BaselineAdapter, MotionSource
from .common import EgoMotion

MAX_DRIFT = 0.5  # re-anchor when a corner of the view has moved this fraction of the width
WARMUP_S = 0.5
HISTORY_S = 10.0  # long enough that a waving arm is not learnt as a bimodal background
MERGE_FRACTION = 0.06  # blobs closer than this fraction of the width are one object (arms and body)
KERNEL = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))


class _AnchoredModel:
    def __init__(self, history: int):
        self.mog = cv2.createBackgroundSubtractorMOG2(history=history, varThreshold=16, detectShadows=True)
        self.H_anchor_cur = np.eye(3)  # maps a current working pixel to the anchor frame
        self.age = 0

    def drift(self, width: int, height: int) -> float:
        corners = np.array([[[0, 0]], [[width, 0]], [[0, height]], [[width, height]]], dtype=np.float64)
        moved = cv2.perspectiveTransform(corners, self.H_anchor_cur)
        return float(np.abs(moved - corners).max()) / width

    def apply(self, image: np.ndarray) -> np.ndarray:
        h, w = image.shape[:2]
        warped = cv2.warpPerspective(image, self.H_anchor_cur, (w, h))
        valid = cv2.warpPerspective(np.full((h, w), 255, np.uint8), self.H_anchor_cur, (w, h))
        foreground = self.mog.apply(warped)
        foreground[(valid < 255) | (foreground < 200)] = 0  # shadows (127) and pixels outside the view
        self.age += 1
        return cv2.warpPerspective(foreground, self.H_anchor_cur, (w, h), flags=cv2.WARP_INVERSE_MAP | cv2.INTER_NEAREST)


class Mog2Source(MotionSource):
    def __init__(self, fps: float, params):
        self.ego = EgoMotion(params)
        self.history = max(10, round(HISTORY_S * fps))
        self.warmup = max(2, round(WARMUP_S * fps))
        self.models = [_AnchoredModel(self.history)]

    def step(self, image, gray, clock):
        H = self.ego.step(gray)
        clock.lap("ego_motion")
        H_prev_cur = np.linalg.inv(H)
        for model in self.models:
            model.H_anchor_cur = model.H_anchor_cur @ H_prev_cur
        h, w = gray.shape
        if len(self.models) == 1 and self.models[0].drift(w, h) > MAX_DRIFT:
            self.models.append(_AnchoredModel(self.history))
        outputs = [model.apply(image) for model in self.models]
        if len(self.models) == 2 and self.models[1].age >= self.warmup:
            self.models.pop(0)
            outputs.pop(0)
        foreground = outputs[0]
        clock.lap("background")
        mask = cv2.morphologyEx(foreground, cv2.MORPH_CLOSE, KERNEL)
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, KERNEL)
        merge = 2 * round(MERGE_FRACTION * w / 2) + 1
        mask = cv2.dilate(mask, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (merge, merge)))
        clock.lap("morphology")
        return H, foreground.astype(np.float32) / 255.0, mask


class Mog2Periodic(BaselineAdapter):
    name = "mog2_periodic"
    version = "1"
    description = "MOG2 background subtraction on stabilised frames, blob tracking, Fisher periodicity test"

    def motion_source(self, fps: float) -> MotionSource:
        return Mog2Source(fps, self.params)

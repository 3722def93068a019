"""MOG2 background subtraction on stabilised frames, with per-blob periodicity.

The practitioner's recipe for a moving camera: register each frame to an anchor frame
(corners of the anchor tracked into the current frame, starting from the chained
frame-to-frame homography, so that errors do not accumulate), warp the frame into the
anchor's coordinates, and run OpenCV's MOG2 there.
When the view has drifted too far from the anchor, a second model anchored on the
current frame learns for `warmup` frames before it replaces the first. The foreground
is warped back into the current frame; its blobs are tracked, and the signal of a track
is the fraction of foreground pixels in its box.
"""
from __future__ import annotations

import cv2
import numpy as np

from .adapter import BaselineAdapter, MotionSource
from .common import EgoMotion, plausible

MAX_DRIFT = 0.5  # re-anchor when a corner of the view has moved this fraction of the width
WARMUP_S = 0.5
HISTORY_S = 10.0  # long enough that a waving arm is not learnt as a bimodal background
MERGE_FRACTION = 0.06  # blobs closer than this fraction of the width are one object (arms and body)
KERNEL = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))


class _AnchoredModel:
    def __init__(self, history: int, anchor_gray: np.ndarray, params):
        self.mog = cv2.createBackgroundSubtractorMOG2(history=history, varThreshold=16, detectShadows=True)
        self.H_anchor_cur = np.eye(3)  # maps a current working pixel to the anchor frame
        self.anchor_gray = anchor_gray
        self.anchor_corners = cv2.goodFeaturesToTrack(anchor_gray, params.ego_corners, 0.01, 7)
        self.min_matches = params.ego_min_matches
        self.age = 0

    def register(self, gray: np.ndarray, H_prev_cur: np.ndarray) -> None:
        """Update H_anchor_cur: chain the frame-to-frame motion, then re-fit to the anchor's corners."""
        self.H_anchor_cur = self.H_anchor_cur @ H_prev_cur
        if self.anchor_corners is None or len(self.anchor_corners) < self.min_matches:
            return
        guess = cv2.perspectiveTransform(self.anchor_corners, np.linalg.inv(self.H_anchor_cur)).astype(np.float32)
        moved, status, _ = cv2.calcOpticalFlowPyrLK(self.anchor_gray, gray, self.anchor_corners, guess,
                                                    winSize=(15, 15), maxLevel=2, flags=cv2.OPTFLOW_USE_INITIAL_FLOW)
        good = status.ravel() == 1
        if good.sum() < self.min_matches:
            return
        H_cur_anchor, inliers = cv2.findHomography(self.anchor_corners[good], moved[good], cv2.RANSAC, 2.0)
        if plausible(H_cur_anchor, inliers):
            self.H_anchor_cur = np.linalg.inv(H_cur_anchor)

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
        self.params = params
        self.ego = EgoMotion(params)
        self.history = max(10, round(HISTORY_S * fps))
        self.warmup = max(2, round(WARMUP_S * fps))
        self.models: list[_AnchoredModel] = []

    def step(self, image, gray, clock):
        H = self.ego.step(gray)
        clock.lap("ego_motion")
        H_prev_cur = np.linalg.inv(H)
        for model in self.models:
            model.register(gray, H_prev_cur)
        h, w = gray.shape
        if not self.models or (len(self.models) == 1 and self.models[0].drift(w, h) > MAX_DRIFT):
            self.models.append(_AnchoredModel(self.history, gray, self.params))
        outputs = [model.apply(image) for model in self.models]
        if len(self.models) == 2 and self.models[1].age >= self.warmup:
            self.models.pop(0)
            outputs.pop(0)
        foreground = outputs[0]
        clock.lap("background")
        # no opening: it erases arms a few pixels wide; the blob size limits drop the noise
        mask = cv2.morphologyEx(foreground, cv2.MORPH_CLOSE, KERNEL)
        merge = 2 * round(MERGE_FRACTION * w / 2) + 1
        mask = cv2.dilate(mask, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (merge, merge)))
        clock.lap("morphology")
        return H, foreground.astype(np.float32) / 255.0, mask


class Mog2Periodic(BaselineAdapter):
    name = "mog2_periodic"
    version = "3"
    description = "MOG2 background subtraction on stabilised frames, blob tracking, Fisher periodicity test"

    def motion_source(self, fps: float) -> MotionSource:
        return Mog2Source(fps, self.params)

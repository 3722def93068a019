"""Dense optical flow (OpenCV's Farneback) with ego-motion cancelled, and per-blob periodicity.

The flow from the previous to the current frame gives the camera motion too: a
homography fitted by RANSAC to a grid of flow vectors. The motion map is the magnitude
of the flow left after subtracting the homography's flow (the paper's motion image, from
dense flow instead of sparse features); pixels moving clearly more than the background
are blobs, and a track's signal is its mean residual motion per pixel.
"""
from __future__ import annotations

import cv2
import numpy as np

from .adapter import BaselineAdapter, MotionSource
from .common import MAX_FRAME_SCALE_CHANGE, plausible

GRID_STEP = 8  # pixels between the flow vectors that fit the homography
MIN_RESIDUAL_PX = 0.6  # moving pixels: residual above this and above RESIDUAL_FACTOR x the median
RESIDUAL_FACTOR = 4.0
# Farneback over DIS: on low-texture grass DIS (ultrafast to medium presets) loses thin,
# fast arms in noise; Farneback keeps them at about 2x the cost (measured on kth-like clips).
FARNEBACK = dict(pyr_scale=0.5, levels=3, winsize=9, iterations=3, poly_n=5, poly_sigma=1.1, flags=0)
KERNEL = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))


class FlowSource(MotionSource):
    def __init__(self, fps: float, params):
        self.previous = None
        self.grid = None

    def step(self, image, gray, clock):
        previous, self.previous = self.previous, gray
        h, w = gray.shape
        if previous is None:
            return np.eye(3), np.zeros((h, w), np.float32), np.zeros((h, w), np.uint8)
        flow = cv2.calcOpticalFlowFarneback(previous, gray, None, **FARNEBACK)  # previous(x) ~ current(x + flow(x))
        clock.lap("flow")
        if self.grid is None:
            ys, xs = np.mgrid[GRID_STEP // 2:h:GRID_STEP, GRID_STEP // 2:w:GRID_STEP]
            self.grid = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(np.float32)
        sampled = flow[self.grid[:, 1].astype(int), self.grid[:, 0].astype(int)]
        H, inliers = cv2.findHomography(self.grid, self.grid + sampled, cv2.RANSAC, 1.0)
        if not plausible(H, inliers, max_scale_change=MAX_FRAME_SCALE_CHANGE):
            H = np.eye(3)
        ys, xs = np.mgrid[0:h, 0:w].astype(np.float32)
        points = np.stack([xs, ys], axis=-1).reshape(-1, 1, 2)
        ego = cv2.perspectiveTransform(points, H).reshape(h, w, 2) - np.stack([xs, ys], axis=-1)
        residual = np.linalg.norm(flow - ego, axis=2).astype(np.float32)
        motion = cv2.warpPerspective(residual, H, (w, h))  # from previous-frame pixels to current ones
        clock.lap("ego_motion")
        threshold = max(MIN_RESIDUAL_PX, RESIDUAL_FACTOR * float(np.median(motion)))
        mask = (motion > threshold).astype(np.uint8) * 255
        mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, KERNEL)
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, KERNEL)
        clock.lap("morphology")
        return H, motion, mask


class FlowPeriodic(BaselineAdapter):
    name = "flow_periodic"
    version = "3"
    description = "Farneback dense optical flow minus the fitted camera homography, blob tracking, Fisher periodicity test"

    def motion_source(self, fps: float) -> MotionSource:
        return FlowSource(fps, self.params)

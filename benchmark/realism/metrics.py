"""Image statistics of the realism report, each on a grey 8-bit image and a boolean region mask.

Every function is plain NumPy/OpenCV and documented with what exactly it measures, so that a
number in the report can be reproduced by hand (docs/realism.md).
"""
from __future__ import annotations

import math

import cv2
import numpy as np

FAST_THRESHOLD = 30          # cv2.FastFeatureDetector_create(30): nonmax suppression on, TYPE_9_16
CANNY_LOW, CANNY_HIGH = 50, 150   # cv2.Canny(grey, 50, 150), aperture 3, L1 gradient
EDGE_MIN_STEP = 20.0         # an edge counts for the edge width if its step is at least this (grey levels)
EDGE_HALF_WINDOW = 5.0       # profile half-length along the gradient, px
EDGE_SAMPLES_MAX = 4000      # edges sampled per region and frame (seeded), for speed
RING_GAP, RING_WIDTH = 2, 8  # the ground ring around a person: from 2 to 10 px outside the box
STANDOUT_SIGMAS, STANDOUT_MIN = 3.0, 12.0  # a pixel stands out of the ring by > max(3 sigma, 12 levels)


def fast_points(grey: np.ndarray) -> np.ndarray:
    """FAST-30 keypoints (nonmax suppression on) as integer pixel (x, y), shape (N, 2)."""
    points = cv2.FastFeatureDetector_create(FAST_THRESHOLD).detect(grey)
    if not points:
        return np.zeros((0, 2), int)
    return np.array([kp.pt for kp in points]).astype(int)


def count_in(points: np.ndarray, mask: np.ndarray) -> int:
    if len(points) == 0:
        return 0
    return int(mask[points[:, 1], points[:, 0]].sum())


def canny(grey: np.ndarray) -> np.ndarray:
    return cv2.Canny(grey, CANNY_LOW, CANNY_HIGH) > 0


def edge_widths(grey: np.ndarray, edges: np.ndarray, mask: np.ndarray, seed: int = 0) -> np.ndarray:
    """Widths (px) of the edges that Canny finds in `mask`: step / peak slope along the gradient.

    At each edge pixel the grey profile is sampled (bilinear, 0.25 px apart) along the Sobel
    gradient direction over +-5 px; step = max - min of the profile, peak slope = the largest
    grey change per pixel. For a step blurred by a Gaussian of sigma s this is sqrt(2 pi) s =
    2.51 s, within 2 % of the 10-90 % rise distance (2.56 s); an unblurred pixel step gives 1.
    Edges whose step is below 20 grey levels or whose steepest point is more than 1.5 px from
    the edge pixel are skipped (noise, or another edge nearby).
    """
    ys, xs = np.nonzero(edges & mask)
    if len(xs) == 0:
        return np.zeros(0)
    if len(xs) > EDGE_SAMPLES_MAX:
        keep = np.random.default_rng(seed).choice(len(xs), EDGE_SAMPLES_MAX, replace=False)
        ys, xs = ys[keep], xs[keep]
    img = grey.astype(np.float32)
    gx = cv2.Sobel(img, cv2.CV_32F, 1, 0, ksize=3)[ys, xs]
    gy = cv2.Sobel(img, cv2.CV_32F, 0, 1, ksize=3)[ys, xs]
    norm = np.hypot(gx, gy)
    ok = norm > 0
    xs, ys, gx, gy, norm = xs[ok], ys[ok], gx[ok], gy[ok], norm[ok]
    if len(xs) == 0:
        return np.zeros(0)
    dt = 0.25
    t = np.arange(-EDGE_HALF_WINDOW, EDGE_HALF_WINDOW + dt / 2, dt, dtype=np.float32)
    nx, ny = (gx / norm)[:, None], (gy / norm)[:, None]
    map_x = (xs[:, None] + nx * t[None, :]).astype(np.float32)
    map_y = (ys[:, None] + ny * t[None, :]).astype(np.float32)
    profile = cv2.remap(img, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    step = profile.max(axis=1) - profile.min(axis=1)
    slopes = np.abs(np.diff(profile, axis=1)) / dt
    peak = slopes.max(axis=1)
    where = np.abs((slopes.argmax(axis=1) + 0.5) * dt - EDGE_HALF_WINDOW)
    use = (step >= EDGE_MIN_STEP) & (peak > 0) & (where <= 1.5)
    return (step[use] / peak[use]).astype(float)


def immerkaer_sigma(grey: np.ndarray, mask: np.ndarray) -> float | None:
    """Immerkaer's fast noise estimate (1996) over `mask`, in grey levels.

    sigma = sqrt(pi / 2) / 6 * mean |I * N| with N = [[1, -2, 1], [-2, 4, -2], [1, -2, 1]],
    the mean taken over mask pixels whose 3x3 neighbourhood is inside the mask. N cancels
    planes and most smooth shading, not texture: on textured ground it measures noise plus
    fine texture, an upper bound of the sensor noise.
    """
    inner = cv2.erode(mask.astype(np.uint8), np.ones((3, 3), np.uint8), borderValue=0).astype(bool)
    if inner.sum() < 100:
        return None
    kernel = np.array([[1, -2, 1], [-2, 4, -2], [1, -2, 1]], np.float32)
    response = cv2.filter2D(grey.astype(np.float32), -1, kernel, borderType=cv2.BORDER_REFLECT)
    return float(math.sqrt(math.pi / 2) / 6 * np.abs(response[inner]).mean())


REGISTER_CORNERS, REGISTER_MIN_MATCHES, REGISTER_RANSAC_PX = 400, 10, 1.0
TRIM_KEEP = 0.95
_Z = 1.959964  # the unit Gaussian's 97.5 % point: |x| <= _Z holds 95 % of it
TRIMMED_ABS_DEV = math.sqrt(2 / math.pi) * (1 - math.exp(-_Z * _Z / 2)) / TRIM_KEEP  # E[|x| : |x| <= _Z]


def homography_to_next(grey: np.ndarray, grey_next: np.ndarray) -> np.ndarray:
    """The homography from this frame's pixels to the next frame's (8-bit grey frames).

    Fitted by RANSAC (1 px) to Shi-Tomasi corners of this frame tracked by pyramidal LK;
    None when fewer than 10 corners track (a bare view: nothing to register against).
    """
    corners = cv2.goodFeaturesToTrack(grey, REGISTER_CORNERS, 0.01, 8)
    if corners is None or len(corners) < REGISTER_MIN_MATCHES:
        return None
    moved, status, _ = cv2.calcOpticalFlowPyrLK(grey, grey_next, corners, None)
    ok = status.ravel() == 1
    if ok.sum() < REGISTER_MIN_MATCHES:
        return None
    fitted, _ = cv2.findHomography(corners[ok], moved[ok], cv2.RANSAC, REGISTER_RANSAC_PX)
    return fitted


def _robust_sigma(values: np.ndarray) -> float:
    """sigma of the bulk of `values`: the mean |v - median| over the TRIM_KEEP nearest the
    median, over that mean for a unit Gaussian so trimmed."""
    deviation = np.abs(values - np.median(values))
    kept = deviation[deviation <= np.quantile(deviation, TRIM_KEEP)]
    return float(kept.mean() / TRIMMED_ABS_DEV)


def _difference_sigma(grey: np.ndarray, grey_next: np.ndarray, mask: np.ndarray, H) -> float | None:
    h, w = grey.shape
    if H is None:
        resampled, valid = grey_next.astype(np.float32), np.ones((h, w), bool)
    else:
        flags = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP
        resampled = cv2.warpPerspective(grey_next.astype(np.float32), H, (w, h), flags=flags)
        valid = cv2.warpPerspective(np.full((h, w), 255, np.uint8), H, (w, h),
                                    flags=cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP) == 255
    use = mask & valid
    if use.sum() < 100:
        return None
    return _robust_sigma(resampled[use] - grey[use].astype(np.float32))


def temporal_noise(grey: np.ndarray, grey_next: np.ndarray, mask: np.ndarray) -> float | None:
    """Noise that changes from one frame to the next, in grey levels (docs/realism.md).

    d = (next frame registered onto this one) - (this frame) over `mask`; the mean of
    |d - median d| over the 95 % of pixels nearest the median, divided by that mean's value
    for a unit Gaussian so trimmed (TRIMMED_ABS_DEV), and by sqrt 2 (d carries two frames'
    noise). Registered twice, with the identity (a static camera) and with a homography fitted
    to tracked corners (a moving one, `homography_to_next`); the smaller of the two is reported, as a
    registration error only adds to d. Continuous on 8-bit data, unlike the MAD. Static fine
    texture cancels, unlike Immerkaer's single-frame estimate; what moves (people, swaying
    leaves, a residual misregistration) is mostly in the trimmed 5 %, and adds to it when it
    covers more of the mask: an upper bound of the sensor's noise.
    """
    sigmas = [v for v in (_difference_sigma(grey, grey_next, mask, H) for H in (None, homography_to_next(grey, grey_next)))
              if v is not None]
    return min(sigmas) / math.sqrt(2) if sigmas else None


def blockiness(grey: np.ndarray) -> float | None:
    """JPEG 8x8 blockiness at native resolution: the mean |grey step| across the 8-px block
    boundaries (between columns 8k-1 and 8k, and the same for rows) over the mean |grey step|
    everywhere else. 1.0: no block grid; JPEG at moderate quality gives about 1.1-1.5. It only
    sees a grid that is still aligned with the pixels (not after a rescale)."""
    img = grey.astype(np.float32)
    ratios = []
    for d in (np.abs(np.diff(img, axis=1)), np.abs(np.diff(img, axis=0)).T):
        if d.shape[1] < 16:
            continue
        on = np.zeros(d.shape[1], bool)
        on[7::8] = True
        inside = d[:, ~on].mean()
        if inside > 0:
            ratios.append(d[:, on].mean() / inside)
    return float(np.mean(ratios)) if ratios else None


def ring_mask(shape: tuple, box: tuple, ground: np.ndarray) -> np.ndarray:
    """Ground pixels from RING_GAP to RING_GAP + RING_WIDTH px outside `box` (x0, y0, x1, y1)."""
    height, width = shape
    x0, y0, x1, y1 = box

    def rect(grow):
        m = np.zeros(shape, bool)
        m[max(0, math.floor(y0) - grow):min(height, math.ceil(y1) + grow),
          max(0, math.floor(x0) - grow):min(width, math.ceil(x1) + grow)] = True
        return m
    return rect(RING_GAP + RING_WIDTH) & ~rect(RING_GAP) & ground


def person_contrast(grey: np.ndarray, inside: np.ndarray, ring: np.ndarray) -> dict | None:
    """Grey-level contrast of a person against the ground ring around the person's box.

    ring median m and robust spread s = 1.4826 * MAD of the ring; the person's pixels are the
    pixels of `inside` (the box) that stand out of the ring, |g - m| > max(3 s, 12);
    contrast = median |g - m| over them (the median, not the mean: the outline's pixels are
    mixed with the ground), `standout` = their fraction of the box (0 when fewer than 4 stand out). Box-based, so it
    is computed the same way on rendered clips and on boxes drawn on real frames.
    `mask_contrast` (rendered clips, the exact instance mask in `inside_exact`) is added by
    the caller.
    """
    if ring.sum() < 20 or inside.sum() < 4:
        return None
    values = grey[ring].astype(float)
    median = float(np.median(values))
    spread = 1.4826 * float(np.median(np.abs(values - median)))
    deviation = np.abs(grey[inside].astype(float) - median)
    stands = deviation > max(STANDOUT_SIGMAS * spread, STANDOUT_MIN)
    contrast = float(np.median(deviation[stands])) if stands.sum() >= 4 else 0.0
    return {"contrast": contrast, "standout": float(stands.mean()), "ring_median": median, "ring_sigma": spread}


def mask_contrast(grey: np.ndarray, person: np.ndarray, ring: np.ndarray) -> float | None:
    """Median |g - ring median| over the exact person pixels (rendered clips only)."""
    if ring.sum() < 20 or person.sum() < 4:
        return None
    median = float(np.median(grey[ring]))
    return float(np.median(np.abs(grey[person].astype(float) - median)))

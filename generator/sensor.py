"""The camera's sensor: auto exposure, optical blur, read noise, 8-bit quantisation, Bayer
mosaic, compression.

Plain Python (numpy, OpenCV). Input is the renderer's linear RGB; output the 8-bit sRGB
frame stored as PNG. Noise is drawn per frame from the scene seed (stream "sensor").
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from generator.seeding import rng_for


# Auto exposure: the camera scales light so that sunlit grass under any light has the
# brightness it has under the "sunny" preset (ground radiance luminance ~1.33 render units).
AUTO_EXPOSURE_LUMINANCE = 1.33
REC709_LUMA = np.array([0.2126, 0.7152, 0.0722])


def ground_radiance(light: dict) -> np.ndarray:
    """RGB radiance of a white diffuse ground lit by the sun and a uniform sky (render units)."""
    sun = light["sun_strength"] * math.sin(math.radians(light["sun_elevation_deg"])) / math.pi
    return sun * np.array(light["sun_colour"]) + light["sky_strength"] * np.array(light["sky_colour"])


def auto_exposure(light: dict) -> float:
    """The gain that brings open ground under `light` to the reference brightness."""
    return AUTO_EXPOSURE_LUMINANCE / max(float(REC709_LUMA @ ground_radiance(light)), 1e-6)


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    linear = np.clip(linear, 0.0, 1.0)
    return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.power(linear, 1 / 2.4) - 0.055)


def expose(linear_rgb: np.ndarray, sensor: dict, exposure_ev: float, gain: float, seed: int, frame: int) -> np.ndarray:
    """(H, W, 3) linear float -> (H, W, 3) uint8 RGB."""
    image = linear_rgb.astype(np.float32) * np.float32(gain * 2.0**exposure_ev)
    if sensor["blur_sigma_px"] > 0:
        image = cv2.GaussianBlur(image, (0, 0), sensor["blur_sigma_px"], borderType=cv2.BORDER_REFLECT)
    levels = srgb_encode(image) * 255.0
    if sensor["noise_sigma"] > 0:
        rng = rng_for(seed, "sensor", frame)
        levels = levels + rng.standard_normal(levels.shape, dtype=np.float32) * np.float32(sensor["noise_sigma"])
    out = np.clip(np.rint(levels), 0, 255).astype(np.uint8)
    if sensor["bayer_mosaic"]:
        out = demosaic(bayer_mosaic(out))
    if sensor["jpeg_quality"] is not None:
        ok, data = cv2.imencode(".jpg", out[..., ::-1], [cv2.IMWRITE_JPEG_QUALITY, sensor["jpeg_quality"]])
        out = cv2.imdecode(data, cv2.IMREAD_COLOR)[..., ::-1]
    return np.ascontiguousarray(out)


def bayer_mosaic(rgb: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 RGB -> (H, W) uint8 raw frame through an RGGB filter: R at (even row,
    even column), G at (even, odd) and (odd, even), B at (odd, odd)."""
    raw = np.empty(rgb.shape[:2], np.uint8)
    raw[0::2, 0::2] = rgb[0::2, 0::2, 0]
    raw[0::2, 1::2] = rgb[0::2, 1::2, 1]
    raw[1::2, 0::2] = rgb[1::2, 0::2, 1]
    raw[1::2, 1::2] = rgb[1::2, 1::2, 2]
    return raw


def demosaic(raw: np.ndarray) -> np.ndarray:
    """RGGB raw frame -> (H, W, 3) uint8 RGB by bilinear interpolation. OpenCV names Bayer
    patterns by the second row's first two pixels, so RGGB is its BayerBG; its ...2BGR
    output order is reversed to RGB by asking for ...2RGB."""
    return cv2.cvtColor(raw, cv2.COLOR_BayerBG2RGB)

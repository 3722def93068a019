"""Procedural albedo textures (numpy): seamless ground, leaves, bark, rock and path dirt.

Plain Python. Every texture is a float32 (H, W, 3) array of linear albedo, tileable
(periodic noise made in the Fourier domain), drawn from an explicit rng. The ground's
FAST-corner statistics come from here: each ground kind is a soft field of shading (few
corners) sprinkled with small high-contrast features (flowers, gaps, straw, pebbles) at a
density calibrated per kind against real drone footage (docs/scene-format.md, `wavebench
realism`); `detail` scales that density.
"""
from __future__ import annotations

import numpy as np
from scipy import fft

from generator.presets import GROUND_KINDS

GROUND_TILE_M = 40.0                     # the ground texture repeats every ~40 m (or 2048 texels)
SOIL = [0.13, 0.11, 0.07]                # linear albedo of bare soil
LEAF_TILE_M = 5.0                        # foliage texture tile on the crowns (~1 cm per texel)
PREFILTER_PIXELS = 0.4                   # pre-filter sigma in image pixels at the view centre


def periodic_noise(rng: np.random.Generator, size: int, scale_px: float, slope: float = 0.0) -> np.ndarray:
    """Zero-mean, unit-std tileable noise with features of about `scale_px` pixels.

    A Gaussian low-pass at `scale_px` times an optional power-law (1/f^slope) spectrum."""
    white = rng.standard_normal((size, size)).astype(np.float32)
    fy = fft.fftfreq(size).astype(np.float32)[:, None]
    fx = fft.rfftfreq(size).astype(np.float32)[None, :]
    radius = np.sqrt(fx * fx + fy * fy)
    spectrum = np.exp(-0.5 * (radius * scale_px * 2.0) ** 2)
    if slope:
        spectrum = spectrum / np.maximum(radius * size, 1.0) ** slope
    field = fft.irfft2(fft.rfft2(white) * spectrum, s=(size, size)).astype(np.float32)
    return (field - field.mean()) / (field.std() + 1e-12)


def _blob_kernel_ft(size: int, radius_px: float) -> np.ndarray:
    fy = fft.fftfreq(size)[:, None]
    fx = fft.rfftfreq(size)[None, :]
    return np.exp(-2 * (np.pi * radius_px) ** 2 * (fx * fx + fy * fy))


def blobs(rng: np.random.Generator, size: int, count: int, radius_px: float) -> np.ndarray:
    """A tileable field of `count` soft round blobs of about `radius_px`, peak ~1."""
    impulses = np.zeros((size, size), np.float32)
    if count:
        ys, xs = rng.integers(0, size, count), rng.integers(0, size, count)
        np.add.at(impulses, (ys, xs), rng.uniform(0.7, 1.0, count).astype(np.float32))
    field = fft.irfft2(fft.rfft2(impulses) * _blob_kernel_ft(size, radius_px), s=(size, size))
    return np.clip(field * (2 * np.pi * radius_px**2), 0, 1).astype(np.float32)


def ground_size(texel_m: float) -> int:
    """Texels per side of the ground tile: a power of two covering GROUND_TILE_M, 256..2048."""
    size = 256
    while size * texel_m < GROUND_TILE_M and size < 2048:
        size *= 2
    return size


def prefilter(albedo: np.ndarray, sigma_texels: float) -> np.ndarray:
    """Gaussian low-pass (periodic) of each channel: the camera's pixel integration, applied
    once to the texture so that neither renderer aliases detail finer than a pixel."""
    if sigma_texels <= 0:
        return albedo
    size = albedo.shape[0]
    kernel = _blob_kernel_ft(size, sigma_texels).astype(np.float32)
    out = np.empty_like(albedo)
    for c in range(albedo.shape[2]):
        out[..., c] = fft.irfft2(fft.rfft2(albedo[..., c]) * kernel, s=(size, size))
    return np.clip(out, 0.0, 1.0)


def _sprinkle(albedo: np.ndarray, rng: np.random.Generator, texel_m: float, per_m2: float,
              features: list) -> None:
    """Blend small features into `albedo` in place: (share of the count, radius in metres,
    colour (linear albedo), strength) each; `per_m2` features per square metre in all."""
    size = albedo.shape[0]
    n = int(per_m2 * (size * texel_m) ** 2)
    for share, radius_m, colour, strength in features:
        mask = blobs(rng, size, int(share * n), max(radius_m / texel_m, 0.5)) * strength
        albedo += mask[..., None] * (np.array(colour, np.float32) - albedo)


def _shade(base: list, shade: np.ndarray, hue: np.ndarray, hue_gain: float) -> np.ndarray:
    albedo = np.array(base, np.float32)[None, None, :] * shade[..., None]
    albedo[..., 0] *= 1.0 + hue_gain * hue
    return albedo


def mown_lawn(rng: np.random.Generator, texel_m: float, detail: float, contrast: float, size: int) -> np.ndarray:
    """Short, even grass: fine blade grain, faint mowing stripes and patches, almost no point
    features (a real mown lawn from 10 m has ~0 FAST-30 corners off its markers and people)."""
    m = 1.0 / texel_m                                          # texels per metre
    patches = periodic_noise(rng, size, 2.0 * m, slope=0.5)
    stripes = np.sin(2 * np.pi * np.arange(size) * texel_m / 1.6).astype(np.float32)[None, :]
    blades = periodic_noise(rng, size, 0.6)
    hue = periodic_noise(rng, size, 3.0 * m)
    shade = 1.0 + contrast * (0.1 * patches + 0.03 * stripes + 0.15 * blades)
    albedo = _shade([0.085, 0.15, 0.04], shade, hue, 0.08 * contrast)
    _sprinkle(albedo, rng, texel_m, 0.01 * detail, [(0.6, 0.02, [0.03, 0.05, 0.015], 0.6),
                                                    (0.4, 0.1, SOIL, 0.5)])
    return albedo


def meadow(rng: np.random.Generator, texel_m: float, detail: float, contrast: float, size: int) -> np.ndarray:
    """Uncut grass with clumps, clover and flowers: a moderate carpet of FAST corners."""
    m = 1.0 / texel_m
    patches = periodic_noise(rng, size, 1.5 * m, slope=0.5)
    clumps = periodic_noise(rng, size, 0.08 * m)
    blades = periodic_noise(rng, size, 0.6)
    hue = periodic_noise(rng, size, 2.5 * m)
    shade = 1.0 + contrast * (0.12 * patches + 0.08 * clumps + 0.10 * blades)
    albedo = _shade([0.085, 0.155, 0.035], shade, hue, 0.15 * contrast)
    _sprinkle(albedo, rng, texel_m, 1.0 * detail, [
        (0.30, 0.015, [0.6, 0.6, 0.55], 1.0),      # white clover flowers
        (0.15, 0.015, [0.6, 0.5, 0.05], 1.0),      # yellow flowers (dandelions, buttercups)
        (0.35, 0.025, [0.02, 0.035, 0.01], 0.9),   # dark gaps between clumps
        (0.15, 0.05, [0.12, 0.2, 0.05], 0.7),      # clover patches
        (0.05, 0.12, SOIL, 0.8),                   # bare soil
    ])
    return albedo


def stubble(rng: np.random.Generator, texel_m: float, detail: float, contrast: float, size: int) -> np.ndarray:
    """A harvested cereal field: pale straw in drill rows, dark gaps of soil and shadow between
    the stalks, and broad harvester swaths (a dense static carpet of corners, like the real
    stubble field's 250-430 FAST-30 corners per 640x360)."""
    m = 1.0 / texel_m
    x = np.arange(size, dtype=np.float32) * texel_m
    rows = 0.5 + 0.5 * np.cos(2 * np.pi * x / 0.16)[:, None]   # drill rows every 16 cm (along x)
    swaths = periodic_noise(rng, size, 2.5 * m, slope=0.3)
    straw = periodic_noise(rng, size, 0.7)
    shade = 1.0 + contrast * (0.1 * swaths + 0.2 * straw + 0.1 * (rows - 0.5))
    albedo = _shade([0.32, 0.27, 0.15], shade, periodic_noise(rng, size, 3.0 * m), 0.05 * contrast)
    _sprinkle(albedo, rng, texel_m, 7.5 * detail, [
        (0.6, 0.035, [0.05, 0.045, 0.03], 0.9),    # gaps: soil and shadow between stalk clumps
        (0.4, 0.025, [0.55, 0.5, 0.34], 0.8),      # bright clumps of loose straw
    ])
    return albedo


def dirt_track(rng: np.random.Generator, texel_m: float, detail: float, contrast: float, size: int) -> np.ndarray:
    """Packed earth with wheel ruts along x, clods and pebbles."""
    m = 1.0 / texel_m
    y = np.arange(size, dtype=np.float32) * texel_m
    ruts = np.cos(2 * np.pi * y / 1.8).astype(np.float32)[:, None]
    patches = periodic_noise(rng, size, 1.0 * m, slope=0.5)
    grain = periodic_noise(rng, size, 0.8)
    shade = 1.0 + contrast * (0.1 * patches + 0.05 * ruts + 0.12 * grain)
    albedo = _shade([0.2, 0.16, 0.11], shade, periodic_noise(rng, size, 2.0 * m), 0.05 * contrast)
    _sprinkle(albedo, rng, texel_m, 25.0 * detail, [
        (0.6, 0.015, [0.08, 0.065, 0.045], 0.8),   # clods and their shadows
        (0.4, 0.012, [0.38, 0.35, 0.3], 0.8),      # pale pebbles
    ])
    return albedo


GROUND_RECIPES = {"mown_lawn": mown_lawn, "meadow": meadow, "stubble": stubble, "dirt_track": dirt_track}
assert tuple(GROUND_RECIPES) == GROUND_KINDS


def ground(rng: np.random.Generator, kind: str, texel_m: float, detail: float, contrast: float,
           size: int, pixel_m: float = 0.0) -> np.ndarray:
    """Ground albedo of one of GROUND_KINDS; `detail` scales the kind's calibrated density of
    small features, `contrast` its shading; `pixel_m` (metres of ground per image pixel) sets
    the pre-filter."""
    albedo = GROUND_RECIPES[kind](rng, texel_m, detail, contrast, size)
    return prefilter(np.clip(albedo, 0.0, 1.0), PREFILTER_PIXELS * pixel_m / texel_m)


def leaves(rng: np.random.Generator, pixel_m: float, size: int = 512) -> np.ndarray:
    """Tree foliage: dark gaps and leaf clusters (many corners, like real crowns), one tile
    covering LEAF_TILE_M, pre-filtered like the ground for `pixel_m` metres per pixel."""
    clusters = periodic_noise(rng, size, 6.0)
    fine = periodic_noise(rng, size, 2.0)
    value = np.clip(0.5 + 0.3 * clusters + 0.12 * fine, 0, 1)
    dark, light = np.array([0.01, 0.03, 0.008], np.float32), np.array([0.09, 0.16, 0.035], np.float32)
    albedo = dark + value[..., None] * (light - dark)
    return prefilter(albedo, PREFILTER_PIXELS * pixel_m / (LEAF_TILE_M / size))


def flat_noise(rng: np.random.Generator, colour: list, variation: float, scale_px: float,
               size: int = 256) -> np.ndarray:
    """A colour with multiplicative noise (bark, rock, path dirt)."""
    noise = 0.6 * periodic_noise(rng, size, scale_px) + 0.4 * periodic_noise(rng, size, scale_px / 4)
    return np.clip(np.array(colour, np.float32) * (1 + variation * noise[..., None]), 0, 1)

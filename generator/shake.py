"""Camera shake as a sum of sinusoids with a band-limited spectrum (not white noise per frame).

Plain Python. Rotational jitter (degrees, about the camera's own axes: pitch about x
right, yaw about y down, roll about z forward) comes from the gimbal's residual motion
(low band) and airframe vibration (high band); translational drift (metres, world x, y,
z) from the position hold. Each axis is a sum of sinusoids with log-uniform frequencies
in its band, pink weights and random phases, scaled to the requested rms.
"""
from __future__ import annotations

import math

import numpy as np

from generator.presets import SHAKE_COMPONENTS_PER_AXIS
from generator.schema import NUMBER, TEXT, Field
from generator.seeding import rng_for

ROTATION_AXES = ("pitch", "yaw", "roll")
TRANSLATION_AXES = ("x", "y", "z")
COMPONENT = {
    "axis": Field(TEXT, "pitch", choices=ROTATION_AXES + TRANSLATION_AXES),
    "hz": Field(NUMBER, 1.0, min=0, max=1000),
    "amplitude": Field(NUMBER, 0.0, min=0, max=10, help="degrees for rotations, metres for translations"),
    "phase": Field(NUMBER, 0.0, min=-10, max=10, help="radians"),
}


def _band(rng: np.random.Generator, axis: str, rms: float, band: list) -> list:
    low, high = sorted(band)
    n = SHAKE_COMPONENTS_PER_AXIS
    freqs = np.exp(rng.uniform(math.log(low), math.log(high), n))
    weights = rng.uniform(0.5, 1.0, n) / np.sqrt(freqs)
    phases = rng.uniform(0, 2 * math.pi, n)
    # rms of sum_i a_i sin(...) with distinct frequencies is sqrt(sum a_i^2 / 2)
    amplitudes = weights * rms / math.sqrt(float(np.sum(weights**2)) / 2) if rms > 0 else weights * 0
    return [{"axis": axis, "hz": float(f), "amplitude": float(a), "phase": float(p)}
            for f, a, p in zip(freqs, amplitudes, phases)]


def resolve_components(shake: dict, seed: int) -> list:
    """The explicit sinusoid list: the given one, else drawn from the shake section."""
    if shake["components"] is not None:
        return shake["components"]
    rng = rng_for(seed, "shake")
    out = []
    for axis in ROTATION_AXES:
        out += _band(rng, axis, shake["gimbal_deg"], shake["gimbal_band_hz"])
        out += _band(rng, axis, shake["vibration_deg"], shake["vibration_band_hz"])
    for axis in TRANSLATION_AXES:
        out += _band(rng, axis, shake["drift_m"] * (0.3 if axis == "z" else 1.0), shake["drift_band_hz"])
    return [c for c in out if c["amplitude"] > 0]


def offsets(components: list, time_s: float) -> dict:
    """Per-axis offsets at `time_s`: rotations in degrees, translations in metres."""
    out = dict.fromkeys(ROTATION_AXES + TRANSLATION_AXES, 0.0)
    for c in components:
        out[c["axis"]] += c["amplitude"] * math.sin(2 * math.pi * c["hz"] * time_s + c["phase"])
    return out

"""Vegetation sway without Blender: a damped oscillator driven by wind, not a metronome.

Real trees and bushes in leaf have damping ratios of ~0.1-0.3, so their sway in turbulent
wind is a narrow-band random motion around the natural rate: over the detectors' 4 s window
its phase wanders. A pure sinusoid (damping 0) stays available and keeps its old formula."""
from __future__ import annotations

import math

import numpy as np

from generator.spec import resolve_text
from generator.world import sway_angle_deg, sway_components

FPS = 15.0


def _item(seed: int = 12345, hz: float = 1.8) -> dict:
    return {"sway_hz": hz, "sway_amplitude_deg": 2.0, "sway_phase": 0.3, "gust_phase": 1.0, "shape_seed": seed}


def _wind(damping: float, gust: float = 0.0) -> dict:
    return {"gust_strength": gust, "gust_period_s": 8.0, "sway_damping": damping}


def _series(item: dict, wind: dict, seconds: float = 240.0) -> np.ndarray:
    return np.array([sway_angle_deg(item, wind, t) for t in np.arange(0.0, seconds, 1 / FPS)])


def _correlation_after(series: np.ndarray, lag_s: float) -> float:
    lag = round(lag_s * FPS)
    return float(np.corrcoef(series[:-lag], series[lag:])[0, 1])


def test_the_default_damping_is_the_one_in_the_schema_and_in_range():
    wind = resolve_text("world: {trees: {count: 1}}\n", "s.yaml")["world"]["wind"]
    assert 0.1 <= wind["sway_damping"] <= 0.3


def test_zero_damping_is_the_pure_sinusoid():
    item, wind = _item(), _wind(0.0, gust=0.3)
    for t in (0.0, 0.37, 5.0, 12.25):
        gust = 1 + 0.3 * math.sin(2 * math.pi * t / 8.0 + item["gust_phase"])
        expected = 2.0 * (gust * math.sin(2 * math.pi * 1.8 * t + 0.3) + 0.15 * gust)
        assert math.isclose(sway_angle_deg(item, wind, t), expected, rel_tol=1e-12, abs_tol=1e-12)


def test_damped_sway_keeps_the_sinusoids_rms_and_is_deterministic():
    damped = _series(_item(), _wind(0.2))
    assert abs(damped.std() - 2.0 / math.sqrt(2)) < 0.15 * 2.0 / math.sqrt(2)
    assert np.array_equal(damped, _series(_item(), _wind(0.2)))
    assert not np.allclose(damped, _series(_item(seed=999), _wind(0.2)))


def test_damped_sway_power_sits_around_the_natural_rate():
    components = sway_components(_item(hz=1.8), 0.2)
    hz = np.array([c[0] for c in components])
    power = np.array([c[1] for c in components]) ** 2
    assert math.isclose(power.sum(), 1.0, rel_tol=1e-9)
    assert hz.min() >= 1.8 * (1 - 4 * 0.2) - 1e-9 and hz.max() <= 1.8 * (1 + 4 * 0.2) + 1e-9
    peak = hz[np.argmax(power)]
    assert abs(peak - 1.8) < 0.2 * 1.8


def test_damped_sway_loses_its_phase_within_the_detectors_window():
    item = _item(hz=1.875)                    # 7 cycles = 3.73 s = 56 frames exactly
    pure, damped = _series(item, _wind(0.0)), _series(item, _wind(0.2))
    assert _correlation_after(pure, 7 / 1.875) > 0.99
    assert abs(_correlation_after(damped, 7 / 1.875)) < 0.5

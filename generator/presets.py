"""Named presets: the camera sensors, light conditions, shake levels and render presets,
and the scene's default length and ground size.

A scene names a preset and may override any of its values; ``generator.spec`` fills
every value the scene leaves out (null) from here. This table and ``generator.spec``'s
schema are the only places where defaults are written.
"""
from __future__ import annotations

# A scene's length in seconds and the side lengths [x, y] in metres of its ground, when the
# scene gives neither: the schema's defaults, which the people plug-in reads as well.
DURATION_S = 3.0
WORLD_EXTENT_M = (80.0, 80.0)

# The paper's camera (Sec. III-E): Point Grey Firefly MV, global shutter, 640x480, up to 60 fps,
# 6.0 um pixels. The paper does not name the lens; a 3.5 mm lens gives a 57.5 deg horizontal
# field of view, so that people 1.6-1.9 m tall span ~10-100 px from 10-15 m (paper Sec. IV).
SENSORS = {
    "firefly_mv": {"resolution": [640, 480], "pixel_um": 6.0, "focal_mm": 3.5, "max_fps": 60.0},
}

# Ground types, named after what they are; each is calibrated to real drone footage
# (docs/scene-format.md): mown lawn (~0 FAST-30 corners per 640x360 of open ground) to
# stubble (a dense static carpet, ~250-430). The recipes are in generator.texture.
GROUND_KINDS = ("mown_lawn", "meadow", "stubble", "dirt_track")

# Sun elevation/azimuth in degrees (azimuth counter-clockwise from +x, i.e. 90 = sun in +y),
# strengths in Blender units (sun: W/m^2-ish irradiance; sky: background strength).
LIGHT = {
    "sunny": {"sun_elevation_deg": 50.0, "sun_azimuth_deg": 200.0, "sun_strength": 3.0,
              "sun_angle_deg": 1.0, "sun_colour": [1.0, 0.96, 0.9],
              "sky_strength": 0.9, "sky_colour": [0.55, 0.7, 1.0]},
    "overcast": {"sun_elevation_deg": 50.0, "sun_azimuth_deg": 200.0, "sun_strength": 0.5,
                 "sun_angle_deg": 45.0, "sun_colour": [1.0, 1.0, 1.0],
                 "sky_strength": 2.6, "sky_colour": [0.86, 0.88, 0.92]},
    "noon": {"sun_elevation_deg": 72.0, "sun_azimuth_deg": 180.0, "sun_strength": 4.5,
             "sun_angle_deg": 1.0, "sun_colour": [1.0, 0.97, 0.93],
             "sky_strength": 0.9, "sky_colour": [0.55, 0.7, 1.0]},
    "late_afternoon": {"sun_elevation_deg": 18.0, "sun_azimuth_deg": 250.0, "sun_strength": 3.2,
                       "sun_angle_deg": 1.5, "sun_colour": [1.0, 0.78, 0.55],
                       "sky_strength": 0.8, "sky_colour": [0.6, 0.65, 0.85]},
}

# Residual camera motion. gimbal: the stabiliser's residual rotation (rms degrees per axis,
# band in Hz); vibration: airframe vibration leaking through (rms degrees, band in Hz, as
# sampled by a global-shutter camera); drift: position hold error (rms metres, band in Hz).
SHAKE = {
    "none": {"gimbal_deg": 0.0, "gimbal_band_hz": [0.3, 2.0], "vibration_deg": 0.0,
             "vibration_band_hz": [6.0, 14.0], "drift_m": 0.0, "drift_band_hz": [0.05, 0.5]},
    "low": {"gimbal_deg": 0.05, "gimbal_band_hz": [0.3, 2.0], "vibration_deg": 0.01,
            "vibration_band_hz": [6.0, 14.0], "drift_m": 0.02, "drift_band_hz": [0.05, 0.5]},
    "medium": {"gimbal_deg": 0.15, "gimbal_band_hz": [0.3, 3.0], "vibration_deg": 0.03,
               "vibration_band_hz": [6.0, 14.0], "drift_m": 0.05, "drift_band_hz": [0.05, 0.7]},
    "high": {"gimbal_deg": 0.4, "gimbal_band_hz": [0.3, 4.0], "vibration_deg": 0.08,
             "vibration_band_hz": [5.0, 14.0], "drift_m": 0.12, "drift_band_hz": [0.05, 1.0]},
}
SHAKE_COMPONENTS_PER_AXIS = 6

# Chosen by measurement on a 2-core machine at 640x480 (docs/scene-format.md, `make bench-render`).
# draft: Workbench colour (antialiasing: Workbench's own, "off" costs ~0.05 CPU-s per frame,
# "fxaa" ~0.17) plus a 1-sample Cycles pass for depth and instance ids. final: Cycles on the
# CPU (samples per pixel; antialiasing comes from the samples and Cycles' pixel filter).
RENDER = {
    "draft": {"engine": "workbench", "antialiasing": "off", "samples": 1, "denoise": False, "max_bounces": 0},
    "final": {"engine": "cycles", "antialiasing": "filter", "samples": 2, "denoise": False, "max_bounces": 0},
}
WORKBENCH_AA = {"off": "OFF", "fxaa": "FXAA", "5": "5", "8": "8", "11": "11", "16": "16", "32": "32"}

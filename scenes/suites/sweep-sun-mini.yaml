# Sweep of sun elevation (degrees above the horizon) (mini: one seed, 8 s clips).
# 640x480 at 30 fps: a drone hovering over a grass field with one
# person waving at it). A seed redraws the person, the ground and the vegetation.
name: sweep-sun-mini
description: "Sweep of sun elevation (degrees above the horizon), mini: one seed, 8 s clips"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-sun-sun{sun}-s{seed}"
      overrides: {duration: 8.0, light: {preset: sunny}}
      axes:
        sun: {key: light.sun_elevation_deg, values: [10, 30, 60, 90]}
        seed: {key: seed, values: [1]}

# Sweep of sun elevation (degrees above the horizon) (full: three seeds, 8 s clips at 15 fps,
# sized to render in about an hour with two workers on a 2-core machine).
# 640x480 at 15 fps: a drone hovering over a grass field with one
# person waving at it). A seed redraws the person, the ground and the vegetation.
name: sweep-sun
description: "Sweep of sun elevation (degrees above the horizon), full: three seeds, 8 s clips at 15 fps"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-sun-sun{sun}-s{seed}"
      overrides: {duration: 8.0, camera.fps: 15, light: {preset: sunny}}
      axes:
        sun: {key: light.sun_elevation_deg, values: [5, 15, 30, 45, 60, 75, 90]}
        seed: {key: seed, values: [1, 2, 3]}

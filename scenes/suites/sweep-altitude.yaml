# Sweep of altitude (5 to 40 m) (full: three seeds, 8 s clips at 15 fps,
# sized to render in about an hour with two workers on a 2-core machine).
# 640x480 at 15 fps: a drone hovering over a grass field with one
# person waving at it). A seed redraws the person, the ground and the vegetation.
name: sweep-altitude
description: "Sweep of altitude (5 to 40 m), full: three seeds, 8 s clips at 15 fps"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-altitude-alt{alt}-s{seed}"
      overrides: {duration: 8.0, camera.fps: 15}
      axes:
        alt: {key: flight.altitude_m, values: [5, 10, 15, 20, 25, 30, 40]}
        seed: {key: seed, values: [1, 2, 3]}

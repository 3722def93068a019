# Sweep of altitude (5 to 40 m) (mini: one seed, 8 s clips).
# 640x480 at 30 fps: a drone hovering over a grass field with one
# person waving at it). A seed redraws the person, the ground and the vegetation.
name: sweep-altitude-mini
description: "Sweep of altitude (5 to 40 m), mini: one seed, 8 s clips"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-altitude-alt{alt}-s{seed}"
      overrides: {duration: 8.0}
      axes:
        alt: {key: flight.altitude_m, values: [5, 10, 20, 40]}
        seed: {key: seed, values: [1]}

# Sweep of wind in the trees and bushes (0 calm to 3 strong) (full: three seeds, 8 s clips at 15 fps,
# sized to render in about an hour with two workers on a 2-core machine).
# 640x480 at 15 fps: a drone hovering over a grass field with one
# person waving at it). A seed redraws the person, the ground and the vegetation.
name: sweep-wind
description: "Sweep of wind in the trees and bushes (0 calm to 3 strong), full: three seeds, 8 s clips at 15 fps"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-wind-wind{wind}-s{seed}"
      overrides: {duration: 8.0, camera.fps: 15, world: {trees: {count: 8, side: north, distance_m: 3.0}, bushes: {count: 6, side: north, distance_m: 1.5}}}
      axes:
        wind: {key: world.wind.strength, values: [0.0, 0.5, 1.0, 1.5, 2.0, 3.0]}
        seed: {key: seed, values: [1, 2, 3]}

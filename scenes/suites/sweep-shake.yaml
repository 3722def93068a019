# Sweep of shake amplitude (gimbal residual, rms degrees per axis) (full: three seeds, 8 s clips at 15 fps,
# sized to render in about an hour with two workers on a 2-core machine).
# 640x480 at 15 fps: a drone hovering over a grass field with one
# person waving at it). A seed redraws the person, the ground and the vegetation.
name: sweep-shake
description: "Sweep of shake amplitude (gimbal residual, rms degrees per axis), full: three seeds, 8 s clips at 15 fps"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-shake-gimbal{gimbal}-s{seed}"
      overrides: {duration: 8.0, camera.fps: 15, shake: {level: medium}}
      axes:
        gimbal: {key: shake.gimbal_deg, values: [0.0, 0.1, 0.2, 0.4, 0.8, 1.6]}
        seed: {key: seed, values: [1, 2, 3]}

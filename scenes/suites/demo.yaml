# The built-in default of `make demo` / `wavebench demo`: three clips at the paper's
# 640x480 from 12 m, 8 s at 15 fps (120 frames, long enough for the detectors'
# periodicity window of 4 x fps frames to fill and decide).
name: demo
description: the main job's default - a waver among walkers, walkers alone, trees in wind
preset: draft
clips:
  - id: wave-among-walkers-12m
    scene: ../people-wave-walkers-12m.yaml
    overrides: {duration: 8.0, camera.fps: 15}
  - id: walkers-only-12m
    scene: ../people-wave-walkers-12m.yaml
    overrides:
      duration: 8.0
      camera.fps: 15
      actors:
        - {id: 2, path: [[-6.0, 2.5], [6.0, 2.5]], action: {name: walk, speed_mps: 1.4}}
        - {id: 4, path: [[-6.0, -3.0], [6.0, 4.0]], action: {name: run, speed_mps: 3.2}}
  - id: trees-wind-nobody
    scene: ../people-trees-wind-empty.yaml
    overrides: {duration: 8.0, camera.fps: 15}

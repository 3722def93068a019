# The built-in default of `make demo` / `wavebench demo`: three clips at the paper's
# 640x480 from 12 m, 12 s at 30 fps like the paper's UAV camera (Table I; 360 frames: the
# detectors need a full window of 4 x fps frames after the wave starts at 1 s; at 15 fps the
# window holds half the paper's samples), rendered final (Cycles: sun,
# cast shadows, clothing patterns; docs/scene-format.md "Cost and quality").
name: demo
description: the main job's default - a waver among walkers, walkers alone, trees in wind
preset: final
clips:
  - id: wave-among-walkers-12m
    scene: ../people-wave-walkers-12m.yaml
    overrides: {duration: 12.0, camera.fps: 30}
  - id: walkers-only-12m
    scene: ../people-wave-walkers-12m.yaml
    overrides:
      duration: 12.0
      camera.fps: 30
      actors:
        - {id: 2, path: [[-7.0, -4.0], [7.0, -4.0]], action: {name: walk, speed_mps: 1.4}}
        - {id: 3, path: [[-7.0, 5.0], [7.0, 5.0]], action: {name: walk, speed_mps: 1.1}}
        - {id: 4, path: [[7.0, -2.5], [7.0, 5.0]], action: {name: run, speed_mps: 3.2}}
  - id: trees-wind-nobody
    scene: ../people-trees-wind-empty.yaml
    overrides: {duration: 12.0, camera.fps: 30}

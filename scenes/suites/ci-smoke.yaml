# The suite CI renders and scores: four tiny clips (160x120, 10 fps, 4.5 s) that cover
# the signal, a walking distractor, a moving camera and swaying trees.
name: ci-smoke
description: CI smoke test - four tiny clips, renders and scores in a few minutes
preset: draft
definitions:
  tiny: &tiny {sensor: custom, resolution: [160, 120], hfov_deg: 57.5, fps: 10, gimbal_pitch_deg: -60}
clips:
  - id: wave-hover-10m
    scene: bases/field-hover.yaml
    overrides: {duration: 4.5, camera: *tiny, flight.altitude_m: 10.0}
  - id: walk-hover-10m
    scene: bases/field-hover.yaml
    overrides:
      duration: 4.5
      camera: *tiny
      flight.altitude_m: 10.0
      actors: [{id: 2, action: walk, path: [[-4.0, 0.5], [4.0, 0.5]]}]
  - id: wave-walker-legs-12m
    scene: bases/field-hover.yaml
    overrides:
      duration: 4.5
      camera: *tiny
      flight: {mode: legs, a: [-2.0, -7.0], b: [2.0, -7.0], speed_mps: 1.5, hover_s: 0.5}
      shake.level: medium
      actors:
        - {id: 1, action: wave_both, position: [0.5, 0.0], heading_deg: -90}
        - {id: 2, action: walk, path: [[-4.0, 2.0], [4.0, 2.0]]}
  - id: trees-wind-10m
    scene: bases/field-hover.yaml
    overrides:
      duration: 4.5
      camera: *tiny
      flight.altitude_m: 10.0
      world: {trees: {count: 6, side: north, distance_m: 2.0}, wind: {strength: 2.0}}
      actors: []

# The suite CI renders and scores: four tiny clips (160x120, 12 fps, 8 s = 96 frames; the
# hovering waver 12 s) that cover the signal, a walking distractor, a moving camera and
# swaying trees. The periodicity window is 4 x fps frames, and `wavebench` wants 10 frames of
# periodic, stationary track after it, counted again after any failed homography: on the
# hovering waver at 8 s, v10 reported the signal in the last frame only (a fit failed at
# frame 30), so the clip could not tell a regression from noise; at 12 s it has 4 s of margin.
name: ci-smoke
description: CI smoke test - four tiny clips, renders and scores in a few minutes
preset: final
definitions:
  tiny: &tiny {sensor: custom, resolution: [160, 120], hfov_deg: 40, fps: 12, gimbal_pitch_deg: -60}
clips:
  - id: wave-hover-9m
    scene: bases/field-hover.yaml
    overrides: {duration: 12.0, camera: *tiny, flight.altitude_m: 9.0, render.preview: false}
  - id: walk-hover-9m
    scene: bases/field-hover.yaml
    overrides:
      duration: 8.0
      camera: *tiny
      flight.altitude_m: 9.0
      render.preview: false
      actors: [{id: 2, action: walk, path: [[-3.0, 0.5], [3.0, 0.5]]}]
  - id: wave-walker-legs-10m
    scene: bases/field-hover.yaml
    overrides:
      duration: 8.0
      camera: *tiny
      render.preview: false
      flight: {mode: legs, a: [-1.5, -7.0], b: [1.5, -7.0], altitude_m: 10.0, speed_mps: 0.8, hover_s: 1.0}
      shake.level: medium
      layout.min_separation_m: 3.0      # the tiny 40 deg view is ~8 m wide: closer than the base's 4.5 m
      actors:
        - {id: 1, action: wave_both, position: [0.5, 0.3], heading_deg: -90}
        - {id: 2, action: walk, path: [[-3.0, -2.8], [3.0, -2.8]]}
  - id: trees-wind-9m
    scene: bases/field-hover.yaml
    overrides:
      duration: 8.0
      camera: *tiny
      flight.altitude_m: 9.0
      render.preview: false
      world: {trees: {count: 6, side: north, distance_m: 1.0}, wind: {strength: 2.0}}
      actors: []

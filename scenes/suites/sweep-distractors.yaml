# Sweep of the number of walking distractors (0 to 4) around the waving person, each at least 4.5 m from it (full: three seeds, 8 s clips at 15 fps,
# sized to render in about an hour with two workers on a 2-core machine).
# 640x480 at 15 fps: a drone hovering over a grass field with one
# person waving at it). A seed redraws the person, the ground and the vegetation.
name: sweep-distractors
description: "Sweep of the number of walking distractors (0 to 4) around the waving person, each at least 4.5 m from it, full: three seeds, 8 s clips at 15 fps"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-distractors-walkers{walkers}-s{seed}"
      overrides: {duration: 8.0, camera.fps: 15}
      axes:
        walkers:
          key: actors
          values:
            "0": [{id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}]
            "1": [{id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}, {id: 2, action: walk, path: [[-5.0, 4.5], [5.0, 4.5]]}]
            "2": [{id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}, {id: 2, action: walk, path: [[-5.0, 4.5], [5.0, 4.5]]}, {id: 3, action: walk, path: [[-5.0, -4.5], [5.0, -4.5]]}]
            "3": [{id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}, {id: 2, action: walk, path: [[-5.0, 4.5], [5.0, 4.5]]}, {id: 3, action: walk, path: [[-5.0, -4.5], [5.0, -4.5]]}, {id: 4, action: walk, path: [[-5.5, -3.0], [-5.5, 4.0]]}]
            "4": [{id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}, {id: 2, action: walk, path: [[-5.0, 4.5], [5.0, 4.5]]}, {id: 3, action: walk, path: [[-5.0, -4.5], [5.0, -4.5]]}, {id: 4, action: walk, path: [[-5.5, -3.0], [-5.5, 4.0]]}, {id: 5, action: walk, path: [[5.5, -3.0], [5.5, 4.0]]}]
        seed: {key: seed, values: [1, 2, 3]}

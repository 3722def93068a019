# UCF-ARG aerial analogue, mini: 1 actor; wave in 2 directions, walk and run in 1 = 4 clips of 8 s
# (8 s: the reference detector's periodicity window is 4 s at 30 fps).
# UCF-ARG aerial (paper Sec. IV-A): a camera under a helium balloon, 960x540 at 30 fps,
# fast and sudden camera motion, shadows, people under 5 % of the image. Each action is
# performed in four directions (here: the way the person faces or walks). An "actor" is
# a seed: it draws the person's body and outfit.
name: arg-like-mini
description: "UCF-ARG aerial analogue, mini: 1 actor; wave in 2 directions, walk and run in 1 = 4 clips of 8 s"
preset: final
paper: {table: "II, III", dataset: UCF-ARG aerial, clips_per_action: 48, detection_rate: 0.5625,
        fdr_wave: 0.0416, miss_rate: 0.3958, fdr_walk: 0.1667, fdr_run: 0.0}
clips:
  - sweep:
      scene: bases/arg.yaml
      id: "arg-wave-{direction}-a{actor}"
      tags: {action: wave_both}
      overrides: {duration: 8.0}
      axes:
        direction:
          key: actors
          values:
            south: [{id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}]
            east: [{id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: 0}]
        actor: {key: seed, values: [1]}
  - sweep:
      scene: bases/arg.yaml
      id: "arg-walk-{direction}-a{actor}"
      tags: {action: walk}
      overrides: {duration: 8.0}
      axes:
        direction:
          key: actors
          values:
            east: [{id: 1, action: walk, path: [[-4.0, 0.0], [4.0, 0.0]]}]
        actor: {key: seed, values: [1]}
  - sweep:
      scene: bases/arg.yaml
      id: "arg-run-{direction}-a{actor}"
      tags: {action: run}
      overrides: {duration: 8.0}
      axes:
        direction:
          key: actors
          values:
            east: [{id: 1, action: run, path: [[-4.0, 0.0], [4.0, 0.0]]}]
        actor: {key: seed, values: [1]}

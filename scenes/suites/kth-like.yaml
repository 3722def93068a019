# KTH analogue: 4 actors x 4 scenarios x wave, walk, run = 48 clips of 20 s (16 per action;
# the paper's Tables II, III have 100 per action). Sized to render in under an hour on two
# cores (24,000 frames at 160x120, ~0.19 s per frame per worker unloaded: ~40 min); actors 1
# and 2 are kth-like-mini's, so its 24 clips come from the same cache entries. Half the actors
# stand on the base's sparse ground, half on a speckled one: the two real KTH backgrounds
# measured (bases/kth.yaml). More actors: add values below (each adds 12 clips, ~10 min).
# KTH (paper Sec. IV-A): static camera, homogeneous background, 160x120 at 25 fps, four
# scenarios: plain (s1), scale change (s2: here the camera moves between 10 and 7.5 m from
# the person), other clothes (s3), light change (s4). An "actor" is a seed: it draws the
# person's body and outfit.
name: kth-like
description: "KTH analogue: 4 actors (2 on sparse, 2 on speckled ground) x 4 scenarios x wave, walk, run = 48 clips of 20 s (16 per action; the paper has 100)"
preset: final
paper: {table: "II, III", dataset: KTH, clips_per_action: 100, detection_rate: 0.78,
        fdr_wave: 0.0, miss_rate: 0.22, fdr_walk: 0.13, fdr_run: 0.0}
definitions:
  clothes: &clothes
    upper: {colour: [0.75, 0.12, 0.1], pattern: stripes, colour2: [0.95, 0.95, 0.9], length: long, thickness_cm: 2.0}
    lower: {colour: [0.12, 0.12, 0.3], length: long, thickness_cm: 1.0}
    headwear: {kind: cap, colour: [0.9, 0.9, 0.2]}
  scale: &scale {flight: {mode: legs, a: [0.0, -10.0], b: [0.0, -7.5], speed_mps: 0.7, accel_mps2: 0.5, hover_s: 0.5}}
  light: &light {light: {preset: late_afternoon}, camera: {exposure_ev: -0.3}}
  # KTH's handwaving: arms up from the sides, hands together over the head, down, a rest;
  # one cycle per ~2 s (docs/realism.md, "The wave's tempo"), not the overhead swing
  kth_wave: &kth_wave {name: wave_both, style: raise_lower}
  # KTH's people are dark on a bright field (bases/kth.yaml, its exposure): the wave, walk and
  # run actors dress dark; the clothes scenario (KTH's s3) puts on the light, striped outfit
  # KTH's people wear coats and jackets: real person15's forearms are 4 px thick at 160x120,
  # ours 2 with clothes painted on the skin; 2 cm of coat and 1 cm of trousers give 4.0-4.3
  # (docs/realism.md, "KTH's people and noise"); both outfits wear them
  dark: &dark {upper: {colour: [0.05, 0.05, 0.06], pattern: solid, length: long, thickness_cm: 2.0}, lower: {colour: [0.04, 0.04, 0.05], pattern: solid, length: long, thickness_cm: 1.0}}
  wave: &wave {id: 1, action: *kth_wave, position: [0.0, 0.0], heading_deg: -90, body: *dark}
  walk: &walk {id: 1, action: walk, path: [[-5.0, 0.5], [5.0, 0.5]], body: *dark}     # out of the 3.4 m wide view and back, as KTH actors do
  run: &run {id: 1, action: run, path: [[-8.0, 0.8], [8.0, 0.8]], body: *dark}        # off screen ~2 s at each end
  speckled: &speckled {kind: stubble, detail: 2.0, contrast: 0.6}   # FAST-30 13-27 per background frame at seeds 2, 4 (person04_running_d1: 24; detail 1.0, contrast 0.4-0.7 gave 4-14)
  # Odd actors: the base's sparse ground at +0.7 EV; even: speckled (already bright at 0 EV).
  # Real KTH people are dark on a bright field. Static-camera contrast (median |grey - the
  # clip's per-pixel median| over the person's pixels): person01_walking_d1 90 on a background
  # of grey 135, person04_running_d1 105 on 138, person15_handwaving 107 on 218. A walker in
  # the dark outfit on the sparse ground gives 71 on 104 at 0 EV, 86 on 131 at +0.7 (FAST-30
  # off the person 1 per frame, the walking clip's 1), 98 on 154 at +1.2; the speckled ground
  # at +0.7 would reach grey 194-196 and FAST-30 46-64 (the running clip: 24).
  # The actor axis comes before the scenario, so that the light scenario's exposure wins.
  actors: &actors
    values:
      "1": {seed: 1, camera: {exposure_ev: 0.7}}
      "2": {seed: 2, world: {ground: *speckled}}
      "3": {seed: 3, camera: {exposure_ev: 0.7}}
      "4": {seed: 4, world: {ground: *speckled}}
clips:
  - sweep:
      scene: bases/kth.yaml
      id: "kth-wave-{scenario}-a{actor}"
      tags: {action: wave_both}
      overrides: {duration: 20.0, actors: [*wave]}
      axes:
        actor: *actors
        scenario:
          values:
            plain: {}
            scale: *scale
            clothes: {actors: [{id: 1, action: *kth_wave, position: [0.0, 0.0], heading_deg: -90, body: *clothes}]}
            light: *light
  - sweep:
      scene: bases/kth.yaml
      id: "kth-walk-{scenario}-a{actor}"
      tags: {action: walk}
      overrides: {duration: 20.0, actors: [*walk]}
      axes:
        actor: *actors
        scenario:
          values:
            plain: {}
            scale: *scale
            clothes: {actors: [{id: 1, action: walk, path: [[-3.0, 0.5], [3.0, 0.5]], body: *clothes}]}
            light: *light
  - sweep:
      scene: bases/kth.yaml
      id: "kth-run-{scenario}-a{actor}"
      tags: {action: run}
      overrides: {duration: 20.0, actors: [*run]}
      axes:
        actor: *actors
        scenario:
          values:
            plain: {}
            scale: *scale
            clothes: {actors: [{id: 1, action: run, path: [[-4.0, 0.8], [4.0, 0.8]], body: *clothes}]}
            light: *light

# KTH analogue (paper Sec. IV-A): a static camera, a plain homogeneous background, 160x120
# at 25 fps. The camera stands 3 m high, 7.5 m from the person, looking 13.5 degrees down:
# a 1.6-1.75 m person stands 71-79 rows tall, and raised hands stay in view from 7.5 to 10 m
# (the scale scenario). Real KTH, measured (docs/realism.md, "KTH's people and noise"):
# person15_handwaving 73 rows standing, person01_walking_d1 92, person04_running_d1 78;
# at 9 m (before session 18) ours were 54-66.
# KTH's backgrounds are homogeneous but not flawless: an outdoor field with fine texture and
# the noise of an analogue camera. Measured on the background frames (no one in view) of
# ../shared/real/kth-ps, per 160x120 frame: FAST-30 corners 1 (person01_walking_d1) and 24
# (person04_running_d1); Immerkaer noise 3.9 / 5.9; high-pass (sigma 3) grey std 6.3 / 7.6.
# Whether the background holds 10 trackable corners decides whether ego-motion estimation
# runs while the person is out of view, and so whether a track survives the gap (a walker
# who leaves and comes back at the same edge then looks stationary to the paper's test).
# This base is the sparse kind (meadow, contrast 1.5); the suites give every second actor the
# speckled kind (kth-like.yaml). Those Immerkaer figures are a single frame's: on real KTH
# they are mostly static fine texture. The noise that changes from frame to frame
# (`wavebench realism`'s temporal noise on the top 20 rows, no one there) is 0.63
# (person15_handwaving), 1.21 (person01_walking_d1), 1.19 (person04_running_d1). Ours was
# 4.3 with sensor noise 5 and Cycles' 2-sample noise drawn anew every frame (that alone
# 2.6), and dense flow on it had a noise floor three times the real clip's. Session 18:
# the render noise stays put (`noise_per_frame: false`, a static pattern like KTH's fine
# texture) and sensor noise 1.3: temporal 0.97, high-pass std per frame 7.1 (real 3.4-8.1).
seed: 1
duration: 6.0
camera: {sensor: custom, resolution: [160, 120], hfov_deg: 24, fps: 25, gimbal_pitch_deg: -13.5}
flight: {mode: hover, a: [0.0, -7.5], altitude_m: 3.0, heading_deg: 90}
world:
  extent_m: [300, 300]
  ground: {kind: meadow, detail: 1.0, contrast: 1.5}
  wind: {strength: 0.0}
light: {preset: overcast}
shake: {level: none}
sensor: {noise_sigma: 1.3}
render: {noise_per_frame: false}
actors:
  - {id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}

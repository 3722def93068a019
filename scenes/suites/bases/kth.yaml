# KTH analogue (paper Sec. IV-A): a static camera at person height, a plain homogeneous
# background, 160x120 at 25 fps. The camera stands 3 m high, 9 m from the person, so the
# whole body with both arms raised fills about 70 of the 120 rows (like KTH's people).
# KTH's backgrounds are homogeneous but not flawless: an outdoor field with fine texture and
# the noise of an analogue camera. Measured on the background frames (no one in view) of
# ../shared/real/kth-ps, per 160x120 frame: FAST-30 corners 1 (person01_walking_d1) and 24
# (person04_running_d1); Immerkaer noise 3.9 / 5.9; high-pass (sigma 3) grey std 6.3 / 7.6.
# Whether the background holds 10 trackable corners decides whether ego-motion estimation
# runs while the person is out of view, and so whether a track survives the gap (a walker
# who leaves and comes back at the same edge then looks stationary to the paper's test).
# This base is the sparse kind (meadow, contrast 1.5, noise 5: FAST-30 3, noise 3.9, high-
# pass 7.0); the suites give every second actor the speckled kind (kth-like.yaml).
seed: 1
duration: 6.0
camera: {sensor: custom, resolution: [160, 120], hfov_deg: 24, fps: 25, gimbal_pitch_deg: -12}
flight: {mode: hover, a: [0.0, -9.0], altitude_m: 3.0, heading_deg: 90}
world:
  extent_m: [300, 300]
  ground: {kind: meadow, detail: 1.0, contrast: 1.5}
  wind: {strength: 0.0}
light: {preset: overcast}
shake: {level: none}
sensor: {noise_sigma: 5.0}
actors:
  - {id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}

# KTH analogue (paper Sec. IV-A): a static camera at person height, a plain homogeneous
# background, 160x120 at 25 fps. The camera stands 3 m high, 9 m from the person, so the
# whole body with both arms raised fills about 70 of the 120 rows (like KTH's people).
# The ground is evenly coloured but keeps its fine texture and sensor noise, as KTH's
# backgrounds do; a flawless plain gives the feature tracker nothing to hold on to.
seed: 1
duration: 6.0
camera: {sensor: custom, resolution: [160, 120], hfov_deg: 24, fps: 25, gimbal_pitch_deg: -12}
flight: {mode: hover, a: [0.0, -9.0], altitude_m: 3.0, heading_deg: 90}
world:
  extent_m: [300, 300]
  ground: {kind: mown_lawn, detail: 1.0, contrast: 1.0}
  wind: {strength: 0.0}
light: {preset: overcast}
shake: {level: none}
sensor: {noise_sigma: 1.0}
actors:
  - {id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}

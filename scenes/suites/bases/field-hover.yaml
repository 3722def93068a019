# A drone hovering over a grass field with one person facing it (sweeps and ci-smoke).
# The camera looks north (+y) from 7 m south of the field centre; suites override
# altitude, light, shake, wind and actors.
seed: 11
duration: 5.0
camera: {fps: 30, gimbal_pitch_deg: -60}
flight: {mode: hover, a: [0.0, -7.0], altitude_m: 12.0, heading_deg: 90}
world:
  extent_m: [200, 200]
  trees: {count: 5, side: north, distance_m: 9.0}
  wind: {strength: 0.5}
light: {preset: sunny}
shake: {level: low}
actors:
  - {id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}

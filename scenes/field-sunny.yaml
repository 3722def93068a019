# A field trial like the paper's (Sec. IV-B): an open lawn with trees and bushes at one side,
# sunny, the drone flying a 10 m leg back and forth at 12 m altitude with a fixed heading,
# the Firefly MV looking down at 60 degrees on its gimbal. No people: add `actors:`.
seed: 101
duration: 12.0
world:
  ground: {kind: mown_lawn, detail: 1.0}
  trees: {count: 7, side: north, distance_m: 3.0, spread_m: 5.0, height_m: [5.0, 10.0]}
  bushes: {count: 6, side: north, distance_m: 1.5}
  rocks: {count: 8}
  paths: {count: 1, width_m: 1.2}
  wind: {strength: 0.8, gust_strength: 0.4, gust_period_s: 6.0}
light: {preset: sunny}
camera: {sensor: firefly_mv, fps: 30, gimbal_pitch_deg: -60}
flight: {mode: legs, a: [-5, -7], b: [5, -7], altitude_m: 12, speed_mps: 1.5, hover_s: 1.0, heading_deg: 90}
shake: {level: low}
sensor: {noise_sigma: 1.5}
render: {preset: draft}

# No person at all: trees and bushes swaying in a strong, gusty wind. A pure false-positive
# test: any stationary periodic detection here is a false alarm.
seed: 21
duration: 4.0
world:
  ground: {kind: mown_lawn}
  markers: {count: 4, area_m: [-5.0, -3.0, 5.0, 3.0]}
  trees: {count: 8, side: north, distance_m: 3.0, spread_m: 6.0}
  bushes: {count: 6, side: north, distance_m: 1.0}
  wind: {strength: 2.0, gust_strength: 0.6, gust_period_s: 3.0}
light: {preset: sunny}
camera: {sensor: firefly_mv, fps: 30, gimbal_pitch_deg: -60}
flight: {mode: legs, a: [-3, -6.93], b: [3, -6.93], altitude_m: 12, speed_mps: 1.5, heading_deg: 90}
shake: {level: low}
render: {preset: final}

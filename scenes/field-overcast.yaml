# The second kind of day in the paper's trials: overcast (soft light, no hard shadows),
# a meadow with trees at one side, flown at 15 m with a little more shake.
seed: 202
duration: 12.0
world:
  ground: {kind: meadow, detail: 1.0}
  trees: {count: 6, side: north, distance_m: 4.0, spread_m: 5.0, height_m: [6.0, 11.0]}
  bushes: {count: 5, side: north, distance_m: 2.0}
  rocks: {count: 4}
  wind: {strength: 1.2, gust_strength: 0.5, gust_period_s: 5.0}
light: {preset: overcast}
camera: {sensor: firefly_mv, fps: 30, gimbal_pitch_deg: -60}
flight: {mode: legs, a: [-5, -8.7], b: [5, -8.7], altitude_m: 15, speed_mps: 1.5, hover_s: 1.0, heading_deg: 90}
shake: {level: medium}
render: {preset: draft}

# The built-in default (`make demo`): a few seconds over a lawn with trees at one side,
# the paper's camera (Firefly MV, 640x480) on a gimbal, one 10 m leg at 12 m altitude.
seed: 7
duration: 3.0
world:
  trees: {count: 5, side: north}
  bushes: {count: 4, side: north}
  rocks: {count: 6}
  wind: {strength: 0.6}
light: {preset: sunny}
camera: {sensor: firefly_mv, fps: 30, gimbal_pitch_deg: -60}
flight: {mode: legs, a: [-5, -7], b: [5, -7], altitude_m: 12, speed_mps: 2.0, heading_deg: 90}
shake: {level: low}
render: {preset: draft}

# Late afternoon: low warm sun and long shadows, dry grass, trees along the west side,
# flown at 10 m along a route of waypoints with a hover in the middle.
seed: 303
duration: 10.0
world:
  ground: {kind: mown_lawn}
  trees: {count: 6, side: west, distance_m: 4.0, spread_m: 4.0}
  bushes: {count: 4, side: west, distance_m: 2.5}
  wind: {strength: 0.5}
light: {preset: late_afternoon}
camera: {sensor: firefly_mv, fps: 30, gimbal_pitch_deg: -60}
flight:
  mode: waypoints
  altitude_m: 10
  speed_mps: 1.5
  heading_deg: 90
  waypoints:
    - {xy: [-5, -5.8]}
    - {xy: [0, -5.8], hover_s: 2.0}
    - {xy: [5, -5.8]}
shake: {level: low}
render: {preset: draft}

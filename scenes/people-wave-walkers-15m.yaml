# One subject waving both arms (after standing still for a second: the paper's trial script)
# among walking and running distractors, seen from 15 m by the paper's camera (640x480).
seed: 15
duration: 4.0
world:
  trees: {count: 4, side: north}
  wind: {strength: 0.5}
light: {preset: sunny}
camera: {sensor: firefly_mv, fps: 30, gimbal_pitch_deg: -60}
flight: {mode: legs, a: [-3, -8.66], b: [3, -8.66], altitude_m: 15, speed_mps: 1.5, heading_deg: 90}
shake: {level: low}
render: {preset: draft}
actors:
  - id: 1
    position: [0.0, 0.5]
    heading_deg: -90            # facing the drone (which looks north)
    timeline:
      - {action: stand, start_s: 0.0, end_s: 1.0}
      - {action: wave_both, start_s: 1.0, rate_hz: 1.2, amplitude_deg: 30}
  - id: 2
    path: [[-6.0, 2.5], [6.0, 2.5]]
    action: {name: walk, speed_mps: 1.4}
  - id: 3
    path: [[5.0, -2.0], [-5.0, -1.0]]
    action: {name: walk, speed_mps: 1.1}
  - id: 4
    path: [[-6.0, -3.0], [6.0, 4.0]]
    action: {name: run, speed_mps: 3.2}
  - id: 5
    position: [3.0, 1.0]
    heading_deg: 200
    action: stand

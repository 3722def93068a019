# One subject waving both arms (after standing still for a second: the paper's trial script)
# among walking, running and standing distractors, seen from 12 m by the paper's camera
# (640x480) on a drone flying a 4 m leg at 0.5 m/s. Laid out like the paper's trials
# (Sec. IV-B): a mown lawn, the workspace's corners marked with survey discs, the
# distractors at least 4.5 m from the subject (layout.min_separation_m), no path through
# the subject's spot, trees at one side in view.
seed: 12
duration: 4.0
layout: {min_separation_m: 4.5}
world:
  ground: {kind: mown_lawn}
  markers: {count: 4, area_m: [-5.0, -3.0, 5.0, 3.0]}
  trees: {count: 4, side: north, distance_m: 5.5, spread_m: 2.0}
  wind: {strength: 0.5}
light: {preset: sunny}
camera: {sensor: firefly_mv, fps: 30, gimbal_pitch_deg: -60}
flight: {mode: legs, a: [-2, -6.93], b: [2, -6.93], altitude_m: 12, speed_mps: 0.5, hover_s: 2.0, heading_deg: 90}
shake: {level: low}
render: {preset: final}
actors:
  - id: 1
    position: [0.5, 0.5]
    heading_deg: -90            # facing the drone (which looks north)
    timeline:
      - {action: stand, start_s: 0.0, end_s: 1.0}
      - {action: wave_both, start_s: 1.0, rate_hz: 1.2, amplitude_deg: 30}
  - id: 2
    path: [[-7.0, -4.0], [7.0, -4.0]]
    action: {name: walk, speed_mps: 1.4}
  - id: 3
    path: [[-7.0, 5.0], [7.0, 5.0]]
    action: {name: walk, speed_mps: 1.1}
  - id: 4
    path: [[7.0, -2.5], [7.0, 5.0]]
    action: {name: run, speed_mps: 3.2}
  - id: 5
    position: [5.5, 4.0]
    heading_deg: 200
    action: stand

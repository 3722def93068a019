# The demo scene (scenes/demo.yaml) with five people in view: the render-cost benchmark of
# issue 3 (python -m generator.bench --scene scenes/people-five.yaml) against the empty demo.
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
actors:
  - {id: 1, position: [0.0, 0.5], heading_deg: -90, action: {name: wave_both, rate_hz: 1.2}}
  - {id: 2, path: [[-5.0, 2.0], [5.0, 2.0]], action: {name: walk, speed_mps: 1.3}}
  - {id: 3, path: [[5.0, -2.0], [-5.0, -1.0]], action: {name: run, speed_mps: 3.0}}
  - {id: 4, position: [2.5, 0.0], heading_deg: -60, action: {name: dig}}
  - {id: 5, position: [-3.0, 1.0], heading_deg: 200, action: stand}

# A digger (a stationary periodic confounder, paper Sec. V) and a waver side by side, 2.5 m apart.
seed: 33
duration: 4.0
world:
  trees: {count: 3, side: north}
light: {preset: sunny}
camera: {sensor: firefly_mv, fps: 30, gimbal_pitch_deg: -60}
flight: {mode: legs, a: [-3, -6.93], b: [3, -6.93], altitude_m: 12, speed_mps: 1.5, heading_deg: 90}
shake: {level: low}
render: {preset: draft}
actors:
  - id: 1
    position: [-1.25, 0.0]
    heading_deg: -90
    action: {name: wave_both, rate_hz: 1.0}
  - id: 2
    position: [1.25, 0.0]
    heading_deg: -60
    action: {name: dig, rate_hz: 0.5, handedness: right}

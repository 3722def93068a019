# A drone hovering over a mown lawn with one person facing it (sweeps and ci-smoke). The
# camera looks north (+y) from 7 m south of the field centre; the workspace's corners are
# marked with survey discs and trees stand at one side in view (paper Sec. IV-B). Suites
# override altitude, light, shake, wind, ground and actors.
seed: 11
duration: 5.0
camera: {fps: 30, gimbal_pitch_deg: -60}
flight: {mode: hover, a: [0.0, -7.0], altitude_m: 12.0, heading_deg: 90}
layout: {min_separation_m: 4.5}
world:
  extent_m: [200, 200]
  ground: {kind: mown_lawn}
  markers: {count: 4, area_m: [-5.0, -3.0, 5.0, 3.0]}
  trees: {count: 5, side: north, distance_m: 5.5, spread_m: 3.0}
  wind: {strength: 0.5}
light: {preset: sunny}
shake: {level: low}
actors:
  - {id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}

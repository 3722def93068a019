# UAV field trial, condition C2 of Table IV: Location 1, noon, overcast.
# The drone flies 10 m legs A <-> B at a fixed altitude and heading, camera looking north
# at the workspace with the vegetation in view at the top of the image (paper Sec. IV-B:
# "the vegetation be visible at all times"). Suites set the
# altitude, the duration and the actors (subject and distractors).
seed: 101
duration: 27.5
camera: {fps: 30, gimbal_pitch_deg: -60}
flight: {mode: legs, a: [-5.0, -7.0], b: [5.0, -7.0], altitude_m: 12.0, heading_deg: 90,
         speed_mps: 1.5, accel_mps2: 1.0, hover_s: 1.0}
world:
  extent_m: [120, 120]
  ground: {kind: grass}
  trees: {count: 6, side: north, distance_m: 4.0}
  bushes: {count: 0}
  wind: {strength: 0.8}
light: {preset: overcast, sun_elevation_deg: 72.0, sun_azimuth_deg: 180.0}
shake: {level: low}

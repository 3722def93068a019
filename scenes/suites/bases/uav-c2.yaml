# UAV field trial, condition C2 of Table IV: Location 1, noon, overcast.
# The drone flies 10 m legs A <-> B at a fixed altitude and heading (1.25 m/s, 1.5 s hovers
# at the waypoints), camera looking north at the workspace with the vegetation in view at
# the top of the image (paper Sec. IV-B: "the vegetation be visible at all times"). Both
# locations were open grass fields with trees and bushes at one side; the workspace's edge is
# marked with survey discs, and the subject stays at least 4 m from every distractor.
# Geometry: at -55 deg pitch the view (44.7 deg tall) reaches the ground from ~2.2 m to ~15.6 m
# ahead of the drone at 10 m, so the walkers' lane 2.5 m north of the flight line is at the
# bottom and the bushes 12 m north at the top, in view at every altitude of Table IV (at -60
# deg no vegetation was in view at 10 m). 24 survey discs, as on the real drone lawn
# (../shared/real/uav-lawn: ~25 discs, ~39 of its ~52 FAST-30 corners per frame): on open lawn
# they are most of the static corners the ego-motion has (with 4, the homography followed the
# walkers). They stand in two columns of 12 down the workspace's west and east edges, beside the
# people rather than round them: a ring round the workspace chained every person into one DBSCAN
# cluster with the discs (paper preset: 1 cluster and 0.12 kept boxes per frame on trial 2),
# the columns give 2 and 0.92, the real lawn 2 and 0.82 (docs/realism.md, "Static corners in
# the trial scenes").
# Suites set the altitude, the duration and the actors (subject and distractors).
seed: 101
duration: 36.0
camera: {fps: 30, gimbal_pitch_deg: -55}
flight: {mode: legs, a: [-5.0, -7.0], b: [5.0, -7.0], altitude_m: 12.0, heading_deg: 90,
         speed_mps: 1.25, accel_mps2: 0.5, hover_s: 1.5}
layout: {min_separation_m: 4.0}
world:
  extent_m: [120, 120]
  ground: {kind: mown_lawn}
  trees: {count: 6, side: north, distance_m: 6.5, spread_m: 2.5}
  bushes: {count: 6, side: north, distance_m: 5.3, spread_m: 1.0}
  markers:
    area_m: [-5.5, -3.0, 5.5, 3.5]
    items: [
             {position: [-5.5, -3.0]}, {position: [-5.5, -2.409]}, {position: [-5.5, -1.818]}, {position: [-5.5, -1.227]},
             {position: [-5.5, -0.636]}, {position: [-5.5, -0.045]}, {position: [-5.5, 0.545]}, {position: [-5.5, 1.136]},
             {position: [-5.5, 1.727]}, {position: [-5.5, 2.318]}, {position: [-5.5, 2.909]}, {position: [-5.5, 3.5]},
             {position: [5.5, -3.0]}, {position: [5.5, -2.409]}, {position: [5.5, -1.818]}, {position: [5.5, -1.227]},
             {position: [5.5, -0.636]}, {position: [5.5, -0.045]}, {position: [5.5, 0.545]}, {position: [5.5, 1.136]},
             {position: [5.5, 1.727]}, {position: [5.5, 2.318]}, {position: [5.5, 2.909]}, {position: [5.5, 3.5]}]
  wind: {strength: 0.8}
light: {preset: overcast, sun_elevation_deg: 72.0, sun_azimuth_deg: 180.0}
shake: {level: low}
# The paper's Firefly MV is a single-chip colour camera: a Bayer mosaic, then JPEG at 90 as on
# a video link (person FAST-30 14.9 against 12.1 on ../shared/real/uav-lawn, 25.6 without;
# docs/realism.md, "The drone camera's sensor").
sensor: {bayer_mosaic: true, jpeg_quality: 90}

# UAV field trial, condition C3 of Table IV: Location 2, noon, overcast.
# The drone flies 10 m legs A <-> B at a fixed altitude and heading (1.25 m/s, 1.5 s hovers
# at the waypoints), camera looking north at the workspace with the vegetation in view at
# the top of the image (paper Sec. IV-B: "the vegetation be visible at all times"). Both
# locations were open grass fields with trees and bushes at one side; the workspace's edge is
# marked with survey discs, and the subject stays at least 4 m from every distractor.
# Geometry: at -55 deg pitch the view (44.7 deg tall) reaches the ground from ~2.2 m to ~15.6 m
# ahead of the drone at 10 m, so the walkers' lane 2.5 m north of the flight line is at the
# bottom and the bushes 12 m north at the top, in view at every altitude of Table IV (at -60
# deg no vegetation was in view at 10 m). 28 survey discs, laid out as on the real drone lawn
# (../shared/real/uav-lawn at 640x360: ~27 discs in view, nearest neighbour 42 px L1, in a
# loop open towards the camera; ~39 of its ~52 FAST-30 corners per frame): on open lawn they
# are most of the static corners the ego-motion has (with 4, the homography followed the
# walkers). Two columns of 7, 1.3 m apart, at x = -5 and 5, a row of 7 along the north edge
# and 7 inside give 21-25 in view from 10-15 m, 44-49 px apart (the layout's numbers: docs/realism.md,
# "Static corners in the trial scenes"). Earlier layouts: a ring round the workspace chained
# every person into one DBSCAN cluster with the discs; two dense columns (0.59 m, 24 px apart)
# formed tall thin disc clusters that the paper preset called periodic.
# Suites set the altitude, the duration and the actors (subject and distractors).
seed: 202
duration: 36.0
camera: {fps: 30, gimbal_pitch_deg: -55}
flight: {mode: legs, a: [-5.0, -7.0], b: [5.0, -7.0], altitude_m: 12.0, heading_deg: 90,
         speed_mps: 1.25, accel_mps2: 0.5, hover_s: 1.5}
layout: {min_separation_m: 4.0}
world:
  extent_m: [120, 120]
  ground: {kind: mown_lawn, contrast: 1.4}
  trees: {count: 4, side: north, distance_m: 6.0, spread_m: 2.0}
  bushes: {count: 6, side: north, distance_m: 5.0, spread_m: 1.0}
  markers:
    area_m: [-5.0, -3.0, 5.0, 4.8]
    items: [
             {position: [-5.0, -3.0]}, {position: [-5.0, -1.7]}, {position: [-5.0, -0.4]}, {position: [-5.0, 0.9]}, {position: [-5.0, 2.2]}, {position: [-5.0, 3.5]}, {position: [-5.0, 4.8]},
             {position: [5.0, -3.0]}, {position: [5.0, -1.7]}, {position: [5.0, -0.4]}, {position: [5.0, 0.9]}, {position: [5.0, 2.2]}, {position: [5.0, 3.5]}, {position: [5.0, 4.8]},
             {position: [-3.75, 4.8]}, {position: [-2.5, 4.8]}, {position: [-1.25, 4.8]}, {position: [0.0, 4.8]}, {position: [1.25, 4.8]}, {position: [2.5, 4.8]}, {position: [3.75, 4.8]},
             {position: [-3.0, 2.6]}, {position: [-1.5, 2.6]}, {position: [0.0, 2.6]}, {position: [1.5, 2.6]}, {position: [3.0, 2.6]}, {position: [-1.5, -2.6]}, {position: [1.5, -2.6]}]
  wind: {strength: 0.8}
light: {preset: overcast, sun_elevation_deg: 72.0, sun_azimuth_deg: 180.0}
shake: {level: low}
# The paper's Firefly MV is a single-chip colour camera: a Bayer mosaic, then JPEG at 90 as on
# a video link (person FAST-30 14.9 against 12.1 on ../shared/real/uav-lawn, 25.6 without;
# docs/realism.md, "The drone camera's sensor").
sensor: {bayer_mosaic: true, jpeg_quality: 90}

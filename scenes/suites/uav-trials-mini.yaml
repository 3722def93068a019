# Table IV analogue, mini: 6 of the 22 trials (1, 2, 4, 10, 14, 18: every condition, altitude and distractor kind) with faster legs (2.5 m/s) and no retry leg: still leg, then waving leg, 13 s.
# Generated from Table IV of the paper (one clip per trial row): condition C1-C4 (location,
# time of day, sky), altitude, subject (1 or 0) and distractors ((w) walking, (r) running).
# Script (Sec. IV-B): distractors act the whole time; the subject stands still during the
# first leg A->B and waves both arms from the start of the return leg (t = 6.5 s).
# Tags keep the paper's number of tries and outcome for the side-by-side table.
name: uav-trials-mini
description: "Table IV analogue, mini: 6 of the 22 trials (1, 2, 4, 10, 14, 18: every condition, altitude and distractor kind) with faster legs (2.5 m/s) and no retry leg: still leg, then waving leg, 13 s"
preset: draft
paper: {table: IV, trials: 22, success_rate: 0.818, false_positive_trials: 0}
clips:
  - id: trial-01
    scene: bases/uav-c1.yaml
    tags: {trial: 1, condition: C1, subjects: 1, distractors: 'none', altitude_m: 10, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1001
      duration: 13.0
      flight: {altitude_m: 10.0, speed_mps: 2.5, accel_mps2: 1.25, hover_s: 0.5}
      actors:
        - {id: 1, position: [-1.5, 0.8], heading_deg: -90, timeline: [{action: stand, end_s: 6.5}, {action: wave_both, start_s: 6.5}]}
  - id: trial-02
    scene: bases/uav-c1.yaml
    tags: {trial: 2, condition: C1, subjects: 1, distractors: '1(w)', altitude_m: 10, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1002
      duration: 13.0
      flight: {altitude_m: 10.0, speed_mps: 2.5, accel_mps2: 1.25, hover_s: 0.5}
      actors:
        - {id: 1, position: [2.0, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 6.5}, {action: wave_both, start_s: 6.5}]}
        - {id: 2, action: walk, path: [[-5.0, 2.2], [5.0, 2.2]]}
  - id: trial-04
    scene: bases/uav-c2.yaml
    tags: {trial: 4, condition: C2, subjects: 0, distractors: '2(r)', altitude_m: 10, paper_tries: null, paper_outcome: Success}
    overrides:
      seed: 1004
      duration: 13.0
      flight: {altitude_m: 10.0, speed_mps: 2.5, accel_mps2: 1.25, hover_s: 0.5}
      actors:
        - {id: 2, action: run, path: [[-6.0, -2.0], [6.0, -2.0]]}
        - {id: 3, action: run, path: [[-6.0, 2.6], [6.0, 2.6]]}
  - id: trial-10
    scene: bases/uav-c3.yaml
    tags: {trial: 10, condition: C3, subjects: 1, distractors: '1(w)', altitude_m: 12, paper_tries: 2, paper_outcome: Success}
    overrides:
      seed: 1010
      duration: 13.0
      flight: {altitude_m: 12.0, speed_mps: 2.5, accel_mps2: 1.25, hover_s: 0.5}
      actors:
        - {id: 1, position: [-2.8, -0.8], heading_deg: -90, timeline: [{action: stand, end_s: 6.5}, {action: wave_both, start_s: 6.5}]}
        - {id: 2, action: walk, path: [[-5.0, 2.2], [5.0, 2.2]]}
  - id: trial-14
    scene: bases/uav-c3.yaml
    tags: {trial: 14, condition: C3, subjects: 1, distractors: '1(r)', altitude_m: 15, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1014
      duration: 13.0
      flight: {altitude_m: 15.0, speed_mps: 2.5, accel_mps2: 1.25, hover_s: 0.5}
      actors:
        - {id: 1, position: [2.0, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 6.5}, {action: wave_both, start_s: 6.5}]}
        - {id: 2, action: run, path: [[-6.0, -2.0], [6.0, -2.0]]}
  - id: trial-18
    scene: bases/uav-c4.yaml
    tags: {trial: 18, condition: C4, subjects: 1, distractors: '2(w)', altitude_m: 15, paper_tries: 4, paper_outcome: Failure}
    overrides:
      seed: 1018
      duration: 13.0
      flight: {altitude_m: 15.0, speed_mps: 2.5, accel_mps2: 1.25, hover_s: 0.5}
      actors:
        - {id: 1, position: [0.0, 1.5], heading_deg: -90, timeline: [{action: stand, end_s: 6.5}, {action: wave_both, start_s: 6.5}]}
        - {id: 2, action: walk, path: [[-5.0, 2.2], [5.0, 2.2]]}
        - {id: 3, action: walk, path: [[-5.0, -2.4], [5.0, -2.4]]}

# Table IV analogue at the paper's size: the 22 field trials, each a still leg and a waving
# leg (10 m legs at 1.25 m/s with 1.5 s hovers, 24 s at 640x480, 30 fps). The paper allowed
# retries (5 of its successes took one more traversal); a retry leg would make each clip 36 s
# and the suite ~2 h of rendering on two cores, so success here means found in the first
# waving leg: stricter than the paper's. uav-trials-mini is 6 of these clips, unchanged, so
# its clips come from the same cache entries.
# Generated from Table IV of the paper (one clip per trial row): condition C1-C4 (location,
# time of day, sky), altitude, subject (1 or 0) and distractors ((w) walking, (r) running).
# Script (Sec. IV-B): distractors act the whole time, on paths outside the subject's part of
# the marked workspace (at least 4 m from the subject: layout.min_separation_m in the bases),
# crossing it at 60-90 degrees to the flight line on the side away from the subject: the
# paper's distractors acted anywhere in the workspace, and a walker on a lane parallel to the
# flight moves with the drone, so ego-motion cancellation sees him stand still;
# the subject stands still during the first leg A->B and waves both arms from the start of
# the return leg (t = 12 s). 30 fps as the paper's UAV stream (Table I): the detectors'
# 4 s window holds 120 samples (at 15 fps it held 60, and the waver's periodicity test lost
# power: on the demo waver 14 correct frames at 15 fps against 64 at 30).
# Tags keep the paper's number of tries and outcome.
name: uav-trials
description: "Table IV analogue at the paper's size: the 22 field trials, each a still leg and a waving leg, no retry leg (10 m legs at 1.25 m/s, 24 s at 640x480, 30 fps)"
preset: final
paper: {table: IV, trials: 22, success_rate: 0.818, false_positive_trials: 0}
clips:
  - id: trial-01
    scene: bases/uav-c1.yaml
    tags: {trial: 1, condition: C1, subjects: 1, distractors: 'none', altitude_m: 10, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1001
      duration: 24.0
      flight: {altitude_m: 10.0}
      actors:
        - {id: 1, position: [-1.5, 0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
  - id: trial-02
    scene: bases/uav-c1.yaml
    tags: {trial: 2, condition: C1, subjects: 1, distractors: '1(w)', altitude_m: 10, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1002
      duration: 24.0
      flight: {altitude_m: 10.0}
      actors:
        - {id: 1, position: [2.0, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
  - id: trial-03
    scene: bases/uav-c1.yaml
    tags: {trial: 3, condition: C1, subjects: 0, distractors: '1(w)', altitude_m: 10, paper_tries: null, paper_outcome: Success}
    overrides:
      seed: 1003
      duration: 24.0
      flight: {altitude_m: 10.0}
      actors:
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
  - id: trial-04
    scene: bases/uav-c2.yaml
    tags: {trial: 4, condition: C2, subjects: 0, distractors: '2(r)', altitude_m: 10, paper_tries: null, paper_outcome: Success}
    overrides:
      seed: 1004
      duration: 24.0
      flight: {altitude_m: 10.0}
      actors:
        - {id: 2, action: run, path: [[-7.0, -4.5], [-2.0, 5.0]]}
        - {id: 3, action: run, path: [[6.5, 4.5], [6.5, -4.5]]}
  - id: trial-05
    scene: bases/uav-c2.yaml
    tags: {trial: 5, condition: C2, subjects: 1, distractors: '1(w)', altitude_m: 12, paper_tries: 2, paper_outcome: Success}
    overrides:
      seed: 1005
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 1, position: [-2.2, 0.2], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[7.0, -4.5], [3.0, 4.5]]}
  - id: trial-06
    scene: bases/uav-c2.yaml
    tags: {trial: 6, condition: C2, subjects: 1, distractors: '1(w)', altitude_m: 12, paper_tries: 4, paper_outcome: Failure}
    overrides:
      seed: 1006
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 1, position: [0.0, 0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
  - id: trial-07
    scene: bases/uav-c2.yaml
    tags: {trial: 7, condition: C2, subjects: 1, distractors: '2(w)', altitude_m: 12, paper_tries: 3, paper_outcome: Failure}
    overrides:
      seed: 1007
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 1, position: [1.8, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
        - {id: 3, action: walk, path: [[6.5, 4.5], [6.5, -4.5]]}
  - id: trial-08
    scene: bases/uav-c2.yaml
    tags: {trial: 8, condition: C2, subjects: 0, distractors: '1(w)', altitude_m: 12, paper_tries: null, paper_outcome: Success}
    overrides:
      seed: 1008
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
  - id: trial-09
    scene: bases/uav-c2.yaml
    tags: {trial: 9, condition: C2, subjects: 1, distractors: 'none', altitude_m: 12, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1009
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 1, position: [2.5, 0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
  - id: trial-10
    scene: bases/uav-c3.yaml
    tags: {trial: 10, condition: C3, subjects: 1, distractors: '1(w)', altitude_m: 12, paper_tries: 2, paper_outcome: Success}
    overrides:
      seed: 1010
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 1, position: [-2.8, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[7.0, -4.5], [3.0, 4.5]]}
  - id: trial-11
    scene: bases/uav-c3.yaml
    tags: {trial: 11, condition: C3, subjects: 1, distractors: '1(w)', altitude_m: 12, paper_tries: 4, paper_outcome: Failure}
    overrides:
      seed: 1011
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 1, position: [0.8, 0.4], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
  - id: trial-12
    scene: bases/uav-c3.yaml
    tags: {trial: 12, condition: C3, subjects: 1, distractors: '1(w)', altitude_m: 12, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1012
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 1, position: [0.5, 0.0], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
  - id: trial-13
    scene: bases/uav-c3.yaml
    tags: {trial: 13, condition: C3, subjects: 0, distractors: '3(w)', altitude_m: 12, paper_tries: null, paper_outcome: Success}
    overrides:
      seed: 1013
      duration: 24.0
      flight: {altitude_m: 12.0}
      actors:
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
        - {id: 3, action: walk, path: [[6.5, 4.5], [6.5, -4.5]]}
        - {id: 4, action: walk, path: [[-1.0, 5.0], [4.0, -4.5]]}
  - id: trial-14
    scene: bases/uav-c3.yaml
    tags: {trial: 14, condition: C3, subjects: 1, distractors: '1(r)', altitude_m: 15, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1014
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [2.0, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: run, path: [[-7.0, -4.5], [-2.0, 5.0]]}
  - id: trial-15
    scene: bases/uav-c3.yaml
    tags: {trial: 15, condition: C3, subjects: 1, distractors: '1(r)', altitude_m: 15, paper_tries: 2, paper_outcome: Success}
    overrides:
      seed: 1015
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [-0.5, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: run, path: [[7.0, -4.5], [2.0, 5.0]]}
  - id: trial-16
    scene: bases/uav-c3.yaml
    tags: {trial: 16, condition: C3, subjects: 1, distractors: '1(r)', altitude_m: 15, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1016
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [1.2, 0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: run, path: [[-7.0, -4.5], [-2.0, 5.0]]}
  - id: trial-17
    scene: bases/uav-c3.yaml
    tags: {trial: 17, condition: C3, subjects: 1, distractors: '1(r)', altitude_m: 15, paper_tries: 2, paper_outcome: Success}
    overrides:
      seed: 1017
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [-2.2, 0.2], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: run, path: [[7.0, -4.5], [2.0, 5.0]]}
  - id: trial-18
    scene: bases/uav-c4.yaml
    tags: {trial: 18, condition: C4, subjects: 1, distractors: '2(w)', altitude_m: 15, paper_tries: 4, paper_outcome: Failure}
    overrides:
      seed: 1018
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [0.0, 0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[-7.0, -4.5], [-3.0, 4.5]]}
        - {id: 3, action: walk, path: [[6.5, 4.5], [6.5, -4.5]]}
  - id: trial-19
    scene: bases/uav-c4.yaml
    tags: {trial: 19, condition: C4, subjects: 1, distractors: '1(r)', altitude_m: 15, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1019
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [1.8, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: run, path: [[-7.0, -4.5], [-2.0, 5.0]]}
  - id: trial-20
    scene: bases/uav-c4.yaml
    tags: {trial: 20, condition: C4, subjects: 1, distractors: '1(r)', altitude_m: 15, paper_tries: 2, paper_outcome: Success}
    overrides:
      seed: 1020
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [-1.0, -0.3], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: run, path: [[7.0, -4.5], [2.0, 5.0]]}
  - id: trial-21
    scene: bases/uav-c4.yaml
    tags: {trial: 21, condition: C4, subjects: 1, distractors: '1(r)', altitude_m: 15, paper_tries: 1, paper_outcome: Success}
    overrides:
      seed: 1021
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [2.5, 0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: run, path: [[-7.0, -4.5], [-2.0, 5.0]]}
  - id: trial-22
    scene: bases/uav-c4.yaml
    tags: {trial: 22, condition: C4, subjects: 1, distractors: '1(w)', altitude_m: 15, paper_tries: 2, paper_outcome: Success}
    overrides:
      seed: 1022
      duration: 24.0
      flight: {altitude_m: 15.0}
      actors:
        - {id: 1, position: [-2.8, -0.5], heading_deg: -90, timeline: [{action: stand, end_s: 12.0}, {action: wave_both, start_s: 12.0}]}
        - {id: 2, action: walk, path: [[7.0, -4.5], [3.0, 4.5]]}

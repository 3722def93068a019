# Table IV analogue, mini: 6 of the 22 trials (1, 2, 4, 10, 14, 18: every condition, altitude
# and distractor kind), each a still leg and a waving leg (24 s at 640x480, 30 fps): the
# same clips as in uav-trials, so they share its cache entries.
# Generated from Table IV of the paper (one clip per trial row): condition C1-C4 (location,
# time of day, sky), altitude, subject (1 or 0) and distractors ((w) walking, (r) running).
# Script (Sec. IV-B): distractors act the whole time, at least 4 m from the subject, crossing
# the workspace at 60-90 degrees to the flight line (uav-trials says why); the
# subject stands still during the first leg A->B and waves both arms from the start of the
# return leg (t = 12 s). Tags keep the paper's number of tries and outcome.
name: uav-trials-mini
description: "Table IV analogue, mini: 6 of the 22 trials (1, 2, 4, 10, 14, 18: every condition, altitude and distractor kind), still leg then waving leg, no retry leg (24 s, 30 fps)"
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

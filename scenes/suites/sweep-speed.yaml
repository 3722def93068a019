# Sweep of the drone's speed along its leg (hover, 0.5, 1.0, 1.5 m/s): a waver on a mown
# lawn seen from 12 m while the drone flies 10 m legs across it. Arms 1.5-2 m above the
# ground plane that ego-motion cancellation assumes appear to move with the flight
# (parallax), which the paper's 30 px stationarity test over a 4 s window has to tolerate.
name: sweep-speed
description: "Sweep of the drone's speed (hover, 0.5, 1.0, 1.5 m/s on 10 m legs): two seeds, 12 s clips at 15 fps"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-speed-{speed}-s{seed}"
      overrides:
        duration: 12.0
        camera.fps: 15
        actors:
          - {id: 1, position: [0.0, 0.0], heading_deg: -90, timeline: [{action: stand, end_s: 1.0}, {action: wave_both, start_s: 1.0}]}
      axes:
        speed:
          values:
            hover: {}
            "0.5": {flight: {mode: legs, a: [-5.0, -7.0], b: [5.0, -7.0], speed_mps: 0.5, accel_mps2: 0.5, hover_s: 1.5}}
            "1.0": {flight: {mode: legs, a: [-5.0, -7.0], b: [5.0, -7.0], speed_mps: 1.0, accel_mps2: 0.5, hover_s: 1.5}}
            "1.5": {flight: {mode: legs, a: [-5.0, -7.0], b: [5.0, -7.0], speed_mps: 1.5, accel_mps2: 0.5, hover_s: 1.5}}
        seed: {key: seed, values: [1, 2]}

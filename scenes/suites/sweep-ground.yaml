# Sweep of the ground type (docs/scene-format.md "ground types"): the same hover over a
# waver with a walker 5 m to the side, on each calibrated ground from mown lawn (~0 FAST-30
# corners per 640x360 of open ground, like ../shared/real/uav-lawn) to stubble (~360, like
# ../shared/real/field-stubble). The paper's clustering chains people through a dense static
# carpet of corners, so its detection rate is expected to fall on stubble.
name: sweep-ground
description: "Sweep of the ground type (mown lawn, meadow, stubble, dirt track): three seeds, 8 s clips at 15 fps"
preset: final
clips:
  - sweep:
      scene: bases/field-hover.yaml
      id: "sweep-ground-{ground}-s{seed}"
      overrides:
        duration: 8.0
        camera.fps: 15
        actors:
          - {id: 1, position: [0.0, 0.0], heading_deg: -90, timeline: [{action: stand, end_s: 1.0}, {action: wave_both, start_s: 1.0}]}
          - {id: 2, path: [[5.0, -3.0], [5.0, 4.0]], action: {name: walk, speed_mps: 1.3}}
      axes:
        ground: {key: world.ground.kind, values: [mown_lawn, meadow, stubble, dirt_track]}
        seed: {key: seed, values: [1, 2, 3]}

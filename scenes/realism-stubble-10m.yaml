# The analogue of ../shared/real/field-stubble for `wavebench realism` (docs/realism.md): one
# person in a dark red top and jeans standing on a stubble field, seen from 10 m by the
# paper's camera, two survey discs beside them.
seed: 32
duration: 4.0
world:
  ground: {kind: stubble}
  markers: {items: [{position: [-2.0, 0.0]}, {position: [2.0, 0.0]}]}
light: {preset: overcast}
camera: {sensor: firefly_mv, fps: 15, gimbal_pitch_deg: -45}
flight: {mode: hover, a: [0.0, -10.0], altitude_m: 10, heading_deg: 90}
shake: {level: low}
render: {preset: final, preview: false}
actors:
  - id: 1
    position: [0.0, 0.0]
    heading_deg: -90
    action: clap
    body: {upper: {colour: [0.12, 0.02, 0.04], pattern: solid, length: short},
           lower: {colour: [0.08, 0.12, 0.25], pattern: solid, length: long}}

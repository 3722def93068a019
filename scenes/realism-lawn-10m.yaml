# The analogue of ../shared/real/uav-lawn for `wavebench realism` (docs/realism.md): one person
# in dark clothes (as in the real clip: black top, dark blue jeans) walking across a mown
# lawn with a ring of survey discs, seen from 10 m by the paper's camera.
seed: 31
duration: 4.0
world:
  ground: {kind: mown_lawn}
  markers: {count: 24, area_m: [-5.0, -2.0, 5.0, 4.0]}
light: {preset: overcast}
camera: {sensor: firefly_mv, fps: 15, gimbal_pitch_deg: -60}
flight: {mode: hover, a: [0.0, -5.8], altitude_m: 10, heading_deg: 90}
shake: {level: low}
sensor: {bayer_mosaic: true, jpeg_quality: 90}   # docs/realism.md, "The drone camera's sensor"
render: {preset: final, preview: false}
actors:
  - id: 1
    path: [[-3.0, -1.0], [3.0, -1.0]]
    action: {name: walk, speed_mps: 1.3}
    body: {upper: {colour: [0.06, 0.06, 0.07], pattern: solid, length: long},
           lower: {colour: [0.08, 0.1, 0.25], pattern: solid, length: long}}

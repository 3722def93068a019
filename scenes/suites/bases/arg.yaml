# UCF-ARG aerial analogue (paper Sec. IV-A): a camera under a helium balloon over an open
# parking-lot-like plain at 960x540, 30 fps, with fast, sudden camera motion (high
# shake, a strong gimbal wobble) and people under 5 % of the image.
seed: 1
duration: 4.0
camera: {sensor: custom, resolution: [960, 540], hfov_deg: 62, fps: 30, gimbal_pitch_deg: -50}
flight: {mode: hover, a: [0.0, -18.0], altitude_m: 20.0, heading_deg: 90}
world:
  extent_m: [300, 300]
  ground: {kind: dirt_track}
  wind: {strength: 0.3}
light: {preset: sunny, sun_elevation_deg: 40}
shake: {level: high, gimbal_deg: 1.2, gimbal_band_hz: [0.5, 4.0], drift_m: 0.3, drift_band_hz: [0.1, 1.5]}
actors:
  - {id: 1, action: wave_both, position: [0.0, 0.0], heading_deg: -90}

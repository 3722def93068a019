"""Synthetic clips for the reference detector's tests and benchmark, made with OpenCV.

A textured ground plane is filmed by a drifting, shaking camera (a homography per frame);
optionally a small stick figure stands on the plane and waves both arms overhead, and may
walk sideways while waving. Everything random comes from one explicit seed.

Conventions: world pixels are the texture's pixels; `camera_homography(t)` maps world
pixels to frame pixels at time t seconds.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

SCENARIOS = ("wave", "wave_translate", "static", "alternate")


@dataclass(frozen=True)
class ClipSpec:
    width: int = 320
    height: int = 240
    fps: float = 25.0
    seconds: float = 6.0
    scenario: str = "wave"          # one of SCENARIOS
    wave_hz: float = 1.0            # arm cycles per second (the gesture rate)
    walk_px_per_s: float = 25.0     # world px/s, only for "wave_translate"
    shake_px: float = 3.0           # camera shake amplitude, frame pixels
    drift_px_per_s: float = 6.0     # slow camera drift, frame pixels per second
    figure_scale: float = 0.3       # figure height / frame height
    seed: int = 0

    @property
    def frame_count(self) -> int:
        return int(round(self.seconds * self.fps))

    @property
    def figure_height(self) -> float:
        return self.figure_scale * self.height


def _texture(spec: ClipSpec, rng: np.random.Generator) -> np.ndarray:
    """A colour texture 1.6x the frame with blobs, edges and corners at several scales."""
    h, w = int(spec.height * 1.6), int(spec.width * 1.6)
    coarse = rng.uniform(60, 190, size=(max(2, h // 24), max(2, w // 24), 3)).astype(np.float32)
    img = cv2.resize(coarse, (w, h), interpolation=cv2.INTER_CUBIC)
    fine = rng.normal(0, 12, size=(h // 4, w // 4, 3)).astype(np.float32)
    img += cv2.resize(fine, (w, h), interpolation=cv2.INTER_LINEAR)
    for _ in range(int(w * h / 900)):
        x, y = int(rng.integers(0, w)), int(rng.integers(0, h))
        size = int(rng.integers(2, max(3, spec.height // 20)))
        colour = tuple(float(c) for c in rng.uniform(20, 235, size=3))
        cv2.rectangle(img, (x, y), (x + size, y + size), colour, -1)
    return np.clip(img, 0, 255).astype(np.uint8)


def camera_homography(spec: ClipSpec, t: float, texture_shape: tuple[int, int]) -> np.ndarray:
    """World (texture) pixels -> frame pixels at time t: drift, shake, small roll and zoom."""
    th, tw = texture_shape
    shake = spec.shake_px * np.array([np.sin(2 * np.pi * 1.7 * t), np.cos(2 * np.pi * 2.3 * t + 0.4)])
    drift = spec.drift_px_per_s * t * np.array([1.0, 0.4])
    angle = np.deg2rad(1.0) * np.sin(2 * np.pi * 0.25 * t)
    zoom = 1.0 + 0.02 * np.sin(2 * np.pi * 0.2 * t)
    c, s = np.cos(angle) * zoom, np.sin(angle) * zoom
    to_origin = np.array([[1, 0, -tw / 2 - drift[0]], [0, 1, -th / 2 - drift[1]], [0, 0, 1]])
    rotate = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    tilt = np.array([[1, 0, 0], [0, 1, 0], [2e-5 * np.sin(2 * np.pi * 0.3 * t), 0, 1]])
    to_frame = np.array([[1, 0, spec.width / 2 + shake[0]], [0, 1, spec.height / 2 + shake[1]], [0, 0, 1]])
    return to_frame @ tilt @ rotate @ to_origin


def figure_position(spec: ClipSpec, t: float, texture_shape: tuple[int, int]) -> tuple[float, float]:
    """World position of the figure's feet."""
    th, tw = texture_shape
    x = tw / 2 - (spec.walk_px_per_s * spec.seconds / 2 if spec.scenario == "wave_translate" else 0.0)
    if spec.scenario == "wave_translate":
        x += spec.walk_px_per_s * t
    return x, th / 2 + spec.figure_height / 2


def _draw_figure(img: np.ndarray, spec: ClipSpec, t: float) -> None:
    """Stick figure: both arms swing together between shoulder height and overhead ("alternate":
    the same swing with the arms half a cycle apart, one up while the other is down, as boxing
    alternates its fists - periodic and stationary, not the signal)."""
    hgt = spec.figure_height
    fx, fy = figure_position(spec, t, img.shape[:2])
    sub = 8  # fixed-point subdivision for smooth anti-aliased motion

    def pt(x: float, y: float) -> tuple[int, int]:
        return int(round(x * sub)), int(round(y * sub))

    thick = max(2, int(round(hgt / 10)))
    body = (40, 40, 220)
    hip, shoulder = (fx, fy - 0.45 * hgt), (fx, fy - 0.8 * hgt)
    for leg in (-1, 1):
        cv2.line(img, pt(*hip), pt(fx + leg * 0.15 * hgt, fy), body, thick, cv2.LINE_AA, 3)
    cv2.line(img, pt(*hip), pt(*shoulder), body, thick + 1, cv2.LINE_AA, 3)
    cv2.circle(img, pt(fx, fy - 0.9 * hgt), int(0.08 * hgt * sub), (60, 200, 240), -1, cv2.LINE_AA, 3)
    # Arm angle from straight down: 75 deg (out) to 165 deg (overhead), in phase for both arms.
    arm = 0.4 * hgt
    for side in (-1, 1):
        phase = np.pi if spec.scenario == "alternate" and side > 0 else 0.0
        angle = np.deg2rad(120 + 45 * np.sin(2 * np.pi * spec.wave_hz * t + phase))
        hand = (fx + side * arm * np.sin(angle), shoulder[1] + arm * np.cos(angle))
        cv2.line(img, pt(*shoulder), pt(*hand), (230, 240, 250), thick, cv2.LINE_AA, 3)


def render_frames(spec: ClipSpec):
    """Yields the clip's frames (BGR uint8), in order."""
    if spec.scenario not in SCENARIOS:
        raise ValueError(f"scenario must be one of {SCENARIOS}, got {spec.scenario!r}")
    rng = np.random.default_rng(spec.seed)
    texture = _texture(spec, rng)
    for i in range(spec.frame_count):
        t = i / spec.fps
        world = texture.copy()
        if spec.scenario != "static":
            _draw_figure(world, spec, t)
        frame = cv2.warpPerspective(world, camera_homography(spec, t, texture.shape[:2]),
                                    (spec.width, spec.height), flags=cv2.INTER_LINEAR)
        noise = rng.normal(0, 2.0, size=frame.shape)
        yield np.clip(frame + noise, 0, 255).astype(np.uint8)


def write_frames(spec: ClipSpec, out_dir: Path) -> Path:
    """Writes 000000.png, 000001.png, ... into out_dir; returns out_dir."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    for i, frame in enumerate(render_frames(spec)):
        cv2.imwrite(str(out_dir / f"{i:06d}.png"), frame, [cv2.IMWRITE_PNG_COMPRESSION, 1])
    return out_dir


def figure_box(spec: ClipSpec, t: float) -> tuple[float, float, float, float]:
    """The figure's box in frame pixels at time t (arms at full reach), for tests."""
    th, tw = int(spec.height * 1.6), int(spec.width * 1.6)
    hgt = spec.figure_height
    fx, fy = figure_position(spec, t, (th, tw))
    corners = np.array([[fx - 0.45 * hgt, fy - 1.25 * hgt, 1], [fx + 0.45 * hgt, fy - 1.25 * hgt, 1],
                        [fx - 0.45 * hgt, fy, 1], [fx + 0.45 * hgt, fy, 1]]).T
    mapped = camera_homography(spec, t, (th, tw)) @ corners
    xs, ys = mapped[0] / mapped[2], mapped[1] / mapped[2]
    return float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max())

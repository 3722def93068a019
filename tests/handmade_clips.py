"""Hand-made clip folders for the benchmark tests, exactly per docs/dataset-format.md.

Frames are drawn with OpenCV: a seeded noise texture and stick figures (head, torso,
legs, two arms). The ground truth is computed from the same drawing parameters, so it
is exact. The camera looks straight down (R_wc = diag(1, -1, -1)) from `altitude_m`;
`camera_x(t)` gives its world x in metres (default: hovering at 0).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from clipformat.check import FORMAT
from clipformat.writer import seal_clip_folder


@dataclass
class Figure:
    id: int
    action: str  # "wave_both", "walk", "run", "stand"
    x: float  # feet centre at frame 0, pixels
    y: float
    height: float = 40.0  # pixels
    vx: float = 0.0  # pixels per frame (walkers)
    rate_hz: float = 1.2  # arm cycles per second (wave) or gait cycles (walk/run)
    active_from: int = 0  # the wave starts here; before it the figure stands still ("stand")

    pan: int = 0  # pixels per frame the camera pans right (the ground moves left in the image)

    def pose(self, frame: int, fps: float) -> dict:
        """Joint positions in pixels at `frame`."""
        h, t = self.height, frame / fps
        x = self.x + (self.vx - self.pan) * frame
        top = self.y - h
        shoulder = (x, top + 0.22 * h)
        waving = self.action == "wave_both" and frame >= self.active_from
        arm = 0.38 * h
        if waving:
            sway = 0.7 * math.sin(2 * math.pi * self.rate_hz * t)
            angles = (-0.45 + sway, 0.45 + sway)  # from straight up, radians
            hands = [(shoulder[0] + arm * math.sin(a), shoulder[1] - arm * math.cos(a)) for a in angles]
        else:
            swing = 0.3 * math.sin(2 * math.pi * self.rate_hz * t) if self.action in ("walk", "run") else 0.0
            hands = [(shoulder[0] - 0.1 * h + arm * math.sin(s), shoulder[1] + arm * math.cos(s))
                     for s in (swing, -swing)]
        return {"x": x, "top": top, "shoulder": shoulder, "hands": hands, "waving": waving}

    def truth(self, frame: int, fps: float) -> dict:
        p = self.pose(frame, fps)
        h, x, top = self.height, p["x"], p["top"]
        xs = [x - 0.12 * h, x + 0.12 * h] + [hx for hx, _ in p["hands"]]
        upper_ys = [top, top + 0.55 * h] + [hy for _, hy in p["hands"]]
        upper = [min(xs), min(upper_ys), max(xs), max(upper_ys)]
        full = [min(xs), min(upper_ys), max(xs), max(max(upper_ys), self.y)]
        action = self.action if self.action != "wave_both" or p["waving"] else "stand"
        return {
            "id": self.id, "action": action, "box_visible": full, "box_amodal": full, "box_upper": upper,
            "hands": [{"side": side, "xy": list(xy), "visible": True} for side, xy in zip(("left", "right"), p["hands"])],
            "visible_fraction": 1.0, "gesture_active": p["waving"],
            "gesture_rate_hz": self.rate_hz if p["waving"] else None,
        }

    def draw(self, image: np.ndarray, frame: int, fps: float) -> None:
        p = self.pose(frame, fps)
        h, x, top = self.height, p["x"], p["top"]
        colour = (40, 40, 200)
        thick = max(1, round(0.08 * h))
        cv2.circle(image, (round(x), round(top + 0.08 * h)), max(1, round(0.08 * h)), (60, 160, 230), -1)
        cv2.rectangle(image, (round(x - 0.12 * h), round(top + 0.16 * h)), (round(x + 0.12 * h), round(top + 0.55 * h)), colour, -1)
        for dx in (-0.07, 0.07):
            cv2.line(image, (round(x + dx * h), round(top + 0.55 * h)), (round(x + dx * h), round(self.y)), (30, 30, 30), thick)
        for hand in p["hands"]:
            cv2.line(image, tuple(round(v) for v in p["shoulder"]), tuple(round(v) for v in hand), colour, thick)


def write_clip(root: Path, clip_id: str, figures: list[Figure], *, num_frames: int = 30, fps: float = 15.0,
               size: tuple = (160, 120), conditions: dict | None = None, camera_x=None,
               altitude_m: float = 12.0, seed: int = 0, flight_legs: list | None = None, pan: int = 0,
               frame_leg=None) -> Path:
    """Write a complete clip folder `root/clip_id` and return it; `pan` pans the camera (px/frame);
    `frame_leg(index)` writes the per-frame `flight.leg`."""
    width, height = size
    for figure in figures:
        figure.pan = pan
    clip = Path(root) / clip_id
    (clip / "frames").mkdir(parents=True)
    rng = np.random.default_rng(seed)
    ground = cv2.GaussianBlur(rng.integers(60, 200, (height, width + pan * num_frames, 3), dtype=np.uint8), (3, 3), 0)
    K = [[width * 0.8, 0.0, width / 2], [0.0, width * 0.8, height / 2], [0.0, 0.0, 1.0]]
    R = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
    frames = []
    for index in range(num_frames):
        image = ground[:, pan * index:pan * index + width].copy()
        for figure in figures:
            figure.draw(image, index, fps)
        cv2.imwrite(str(clip / "frames" / f"{index:06d}.png"), image)
        cx = camera_x(index / fps) if camera_x else 0.0
        centre = np.array([cx, 0.0, altitude_m])
        t_wc = (-np.asarray(R) @ centre).tolist()
        frames.append({
            "index": index, "time_s": index / fps, "camera": {"K": K, "R_wc": R, "t_wc": t_wc},
            "H_to_prev": None if index == 0 else [[1.0, 0, float(pan)], [0, 1.0, 0], [0, 0, 1.0]],
            "persons": [figure.truth(index, fps) for figure in figures],
        })
        if frame_leg is not None:  # per-frame flight state, as the generator writes it
            frames[-1]["flight"] = {"position_m": centre.tolist(), "leg": frame_leg(index), "hovering": False}
    annotations = {
        "format": FORMAT, "clip_id": clip_id, "seed": seed, "fps": fps,
        "width": width, "height": height, "num_frames": num_frames,
        "generator_version": "test-0", "blender_version": "none",
        "conditions": conditions or {"altitude_m": altitude_m, "light": "sunny", "shake": "none", "distractors": "none"},
        "persons_meta": [{"id": f.id, "instance_id": f.id} for f in figures],
        "frames": frames,
    }
    if flight_legs is not None:
        annotations["flight"] = {"legs": [{"start_frame": s} for s in flight_legs]}
    seal_clip_folder(clip, annotations)
    return clip


def back_and_forth(leg_s: float, length_m: float = 10.0):
    """camera_x(t) for A->B->A... legs of `leg_s` seconds each."""
    def camera_x(t: float) -> float:
        phase = (t / leg_s) % 2.0
        return length_m * (phase if phase <= 1.0 else 2.0 - phase)
    return camera_x

"""Benchmark of the scorer: 100 clips x 300 frames (target: under 2 s in total on this machine).

    .venv/bin/python -m benchmark.bench_score

Builds the ground truth of each clip (a waver and a walker per frame) and an adapter's
stdout (three tracks per frame: the waver's box, a walker box, an off-body box) in
memory, then times reading the ground truth, parsing the lines, scoring every clip and
building the leaderboard. Prints each stage and the total.
"""
from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path

import numpy as np

from .detections import parse_lines
from .leaderboard import build
from .scoring import score_clip
from .truth import truth_from_annotations

CLIPS, FRAMES, FPS = 100, 300, 30.0


def person(pid, action, x, y, active, t):
    sway = 6 * math.sin(2 * math.pi * 1.2 * t)
    hands = [[x - 8 + sway, y - 30], [x + 8 + sway, y - 30]]
    return {"id": pid, "action": action, "box_visible": [x - 10, y - 32, x + 10, y + 20],
            "box_amodal": [x - 10, y - 32, x + 10, y + 20], "box_upper": [x - 10, y - 32, x + 10, y],
            "hands": [{"side": s, "xy": h, "visible": True} for s, h in zip(("left", "right"), hands)],
            "visible_fraction": 1.0, "gesture_active": active, "gesture_rate_hz": 1.2 if active else None}


def annotations(index: int) -> dict:
    rng = np.random.default_rng(index)
    x, y = float(rng.uniform(100, 500)), float(rng.uniform(100, 400))
    frames = []
    for t in range(FRAMES):
        c = 5.0 * math.sin(t / FRAMES * 2 * math.pi)
        frames.append({"index": t, "time_s": t / FPS,
                       "camera": {"K": [[500, 0, 320], [0, 500, 240], [0, 0, 1]],
                                  "R_wc": [[1, 0, 0], [0, -1, 0], [0, 0, -1]], "t_wc": [-c, 0.0, 12.0]},
                       "H_to_prev": None, "persons": [person(1, "wave_both", x, y, t >= 30, t / FPS),
                                                      person(2, "walk", 20 + t, 300.0, False, t / FPS)]})
    return {"format": "wavebench-clip/1", "clip_id": f"c{index:03d}", "fps": FPS, "width": 640, "height": 480,
            "num_frames": FRAMES, "generator_version": "bench", "blender_version": "bench",
            "conditions": {"altitude_m": float(10 + index % 3 * 5), "light": "sunny", "shake": "low", "distractors": "walkers"},
            "frames": frames}


def adapter_lines(ann: dict) -> list[str]:
    lines = []
    for frame in ann["frames"]:
        waver, walker = frame["persons"]
        tracks = [{"id": 1, "box": waver["box_upper"], "periodic": frame["index"] > 60, "stationary": True, "score": 0.9},
                  {"id": 2, "box": walker["box_visible"], "periodic": True, "stationary": frame["index"] % 50 == 0},
                  {"id": 3, "box": [5.0, 5.0, 30.0, 40.0], "periodic": False, "stationary": True}]
        lines.append(json.dumps({"frame": frame["index"], "tracks": tracks, "timings_ms": {"total": 4.2}}))
    return lines


REPEATS = 3  # the machine is shared: every repetition is printed, the best is the verdict


def score_everything(raw: list, outputs: list) -> tuple[dict, float, dict]:
    """One timed pass: (stage -> wall seconds, CPU seconds, the leaderboard)."""
    stages = {}
    cpu_start = time.process_time()
    start = time.perf_counter()
    truths = [truth_from_annotations(a, Path(a["clip_id"])) for a in raw]
    stages["ground truth"] = time.perf_counter() - start
    start = time.perf_counter()
    detections = [parse_lines(lines, FRAMES) for lines in outputs]
    stages["parse adapter output"] = time.perf_counter() - start
    start = time.perf_counter()
    scores = [score_clip(t, d) for t, d in zip(truths, detections)]
    stages["score clips"] = time.perf_counter() - start
    start = time.perf_counter()
    results = [{"suite_hash": "bench", "adapter": "bench", "adapter_version": "0", "upper_bound": False,
                "generator_version": "bench", "blender_version": "bench", "status": "ok", "reason": "",
                "clip_id": t.clip_id, "conditions": t.conditions, "num_frames": FRAMES, "score": s,
                "runtime": {"wall_s": 1.0, "ms_total_reported": 4.2 * FRAMES, "frames_reported": FRAMES}}
               for t, s in zip(truths, scores)]
    board = build(results, "bench", "bench")
    stages["leaderboard"] = time.perf_counter() - start
    return stages, time.process_time() - cpu_start, board


def main() -> int:
    raw = [annotations(i) for i in range(CLIPS)]
    outputs = [adapter_lines(a) for a in raw]
    print(f"scoring {CLIPS} clips x {FRAMES} frames ({CLIPS * FRAMES} frames, 2 persons and 3 tracks per frame), "
          f"{REPEATS} repetitions; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    best = None
    for repeat in range(1, REPEATS + 1):
        stages, cpu, board = score_everything(raw, outputs)
        total = sum(stages.values())
        parts = ", ".join(f"{name} {seconds:.3f}" for name, seconds in stages.items())
        print(f"  run {repeat}: {total:.3f} s wall, {cpu:.3f} s CPU  ({parts})")
        best = total if best is None else min(best, total)
    print(f"  best: {best:.3f} s wall   (target < 2 s: {'met' if best < 2.0 else 'MISSED'})")
    m = board["rows"][0]["metrics"]
    print(f"  check: DR {m['dr']:.2f}, trials {m['trials']}, FA/min {m['false_alarms_per_min']:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Render benchmark (`make bench-render`): seconds per frame at 640x480, draft and final.

Renders the demo scene (trees, bushes, rocks, shake) with frames, EXR and ground truth
written, and prints per preset: seconds per frame (mean over frames after the first,
which warms caches), the worker's set-up time, and its peak resident memory. Also prints
FAST corners (threshold 30) per frame and saves a frame of each preset to /tmp.

Per-region statistics (open ground, people, shadows, vegetation, markers) of rendered clips
next to real frames: `wavebench realism` (docs/realism.md).
"""
from __future__ import annotations

import argparse
import os
import resource
import shutil
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

from generator.api import render_scene

REPO = Path(__file__).resolve().parent.parent
DEFAULT_SCENE = REPO / "scenes" / "demo.yaml"


def fast_corners(png: Path, threshold: int = 30) -> int:
    gray = cv2.cvtColor(cv2.imread(str(png)), cv2.COLOR_BGR2GRAY)
    return len(cv2.FastFeatureDetector_create(threshold).detect(gray))


def bench_preset(scene: Path, preset: str, frames: int, work: Path, overrides: dict) -> dict:
    seconds: list = []
    cpu: list = []
    started = time.perf_counter()

    def progress(done, total, *frame_seconds):
        if frame_seconds:
            seconds.append(frame_seconds[0])
            cpu.append(frame_seconds[1])

    clip = render_scene(scene, work / preset, preset=preset, frames=(0, frames), overrides=overrides,
                        progress=progress)
    wall = time.perf_counter() - started
    steady = seconds[1:] or seconds
    steady_cpu = cpu[1:] or cpu
    corners = [fast_corners(p) for p in sorted((clip / "frames").glob("*.png"))]
    return {"clip": clip, "s_per_frame": float(np.mean(steady)), "cpu_per_frame": float(np.mean(steady_cpu)),
            "first_frame_s": seconds[0],
            "setup_s": wall - sum(seconds), "corners": corners}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m generator.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--scene", type=Path, default=DEFAULT_SCENE)
    parser.add_argument("--frames", type=int, default=12)
    parser.add_argument("--presets", default="draft,final")
    parser.add_argument("--keep", type=Path, default=Path("out") / "bench-render",
                        help="where a frame of each preset is saved as PNG")
    args = parser.parse_args(argv)
    overrides = {"camera": {"resolution": [640, 480]}, "duration": max(3.0, args.frames / 30 + 0.5)}
    args.keep.mkdir(parents=True, exist_ok=True)
    load = os.getloadavg()[0]
    print(f"bench-render: {args.scene.name}, 640x480, {args.frames} frames per preset; "
          f"load average {load:.1f} on {os.cpu_count()} cores (wall times assume an otherwise idle machine)")
    with tempfile.TemporaryDirectory(prefix="wavebench-bench-") as tmp:
        for preset in args.presets.split(","):
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            r = bench_preset(args.scene, preset, args.frames, Path(tmp), overrides)
            peak_mb = max(before, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) / 1024
            still = args.keep / f"{preset}-frame.png"
            shutil.copy(r["clip"] / "frames" / "000001.png", still)
            per_360 = np.mean(r["corners"]) * 360 / 480
            print(f"  {preset:5s}: {r['s_per_frame']:.3f} s/frame wall, {r['cpu_per_frame']:.3f} CPU-s/frame "
                  f"(first frame {r['first_frame_s']:.2f} s, "
                  f"set-up {r['setup_s']:.1f} s), peak memory {peak_mb:.0f} MB (largest render worker so far), "
                  f"FAST(30) {np.mean(r['corners']):.0f}/frame = {per_360:.0f} per 640x360; frame: {still}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Render benchmark (`make bench-render`): seconds per frame at 640x480, draft and final.

Renders the demo scene (trees, bushes, rocks, shake) with frames, EXR and ground truth
written, and prints per preset: seconds per frame (mean over frames after the first,
which warms caches), the worker's set-up time, and its peak resident memory. Also prints
FAST corners (threshold 30) per frame and saves a frame of each preset to /tmp.

`python -m generator.bench --corners scenes/*.yaml` instead prints the FAST statistics of
example scenes (a few frames each, draft): all corners, and those on open lawn (ground
pixels at least 8 px from anything else), both per 640x360 of image area.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np
import OpenEXR

from generator.api import render_scene, resolve_scene
from generator.spec import num_frames

REPO = Path(__file__).resolve().parent.parent
DEFAULT_SCENE = REPO / "scenes" / "demo.yaml"


def fast_corners(png: Path, threshold: int = 30) -> int:
    gray = cv2.cvtColor(cv2.imread(str(png)), cv2.COLOR_BGR2GRAY)
    return len(cv2.FastFeatureDetector_create(threshold).detect(gray))


def lawn_mask(ids: np.ndarray, ground_id: int) -> np.ndarray:
    """Ground pixels whose 17x17 neighbourhood is ground only (no tree, bush, rock, path, person)."""
    ground = (ids == ground_id).astype(np.uint8)
    return cv2.erode(ground, np.ones((17, 17), np.uint8)).astype(bool)


def corner_stats(clip: Path) -> tuple[float, float]:
    """(corners per 640x360 of image, corners per 640x360 of open lawn), means over frames."""
    ann = json.loads((clip / "annotations.json").read_text())
    ground_id = ann["world"]["instance_ids"]["ground"]
    detector = cv2.FastFeatureDetector_create(30)
    per_image, per_lawn = [], []
    for frame in ann["frames"]:
        name = f"{frame['index']:06d}"
        gray = cv2.cvtColor(cv2.imread(str(clip / "frames" / f"{name}.png")), cv2.COLOR_BGR2GRAY)
        with OpenEXR.File(str(clip / "exr" / f"{name}.exr")) as f:
            ids = np.array(f.channels()[ann["exr_layers"]["instance_id"]].pixels)
        lawn = lawn_mask(ids, ground_id)
        points = [kp.pt for kp in detector.detect(gray)]
        on_lawn = sum(lawn[int(y), int(x)] for x, y in points)
        area_360 = 640 * 360
        per_image.append(len(points) * area_360 / gray.size)
        per_lawn.append(on_lawn * area_360 / max(lawn.sum(), 1))
    return float(np.mean(per_image)), float(np.mean(per_lawn))


def print_corners(scenes: list, preset: str, frames: int, work: Path) -> None:
    print(f"FAST corners (threshold 30) per 640x360 of image area, {preset}, 640x480, {frames} frames spread over each clip")
    for scene in scenes:
        total = num_frames(resolve_scene(scene))
        step = max(1, total // frames)
        counts = []
        for k in range(frames):
            first = min(k * step, total - 1)
            clip = render_scene(scene, work / f"{scene.stem}-{k}", preset=preset, frames=(first, first + 1),
                                overrides={"camera": {"resolution": [640, 480]}, "render": {"preview": False}})
            counts.append(corner_stats(clip))
        image, lawn = np.mean(counts, axis=0)
        print(f"  {scene.name:28s} all {image:5.0f}   open lawn {lawn:5.0f}   (per frame: "
              + ", ".join(f"{c[0]:.0f}" for c in counts) + ")")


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
    parser.add_argument("--corners", type=Path, nargs="+", metavar="SCENE",
                        help="print FAST statistics of these scenes instead of timing")
    args = parser.parse_args(argv)
    if args.corners:
        with tempfile.TemporaryDirectory(prefix="wavebench-corners-") as tmp:
            print_corners(args.corners, args.presets.split(",")[0], 4, Path(tmp))
        return 0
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

"""Speed of the reference detector per stage, one thread, on fixed synthetic clips.

    .venv/bin/python -m detector_adapters.reference_cpp.bench [--seconds S] [--reference-path]

Makes three clips (160x120 @ 25 fps, 640x480 @ 30, 960x540 @ 30: a waving figure under a
drifting, shaking camera, seed 0), runs `wavebench-refdet --threads 1` with the matching
Table I preset (kth, uav, arg) and prints mean and p95 milliseconds per frame for every
stage. Frame 0 (nothing to match yet) and skipped frames are left out; PNG decoding is
not part of any stage.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from detector_adapters.reference_cpp.synthetic import ClipSpec, write_frames
from detector_adapters.reference_cpp_adapter import build

STAGES = ("preprocess", "features", "homography", "motion_image", "salient", "tracking", "periodicity", "total")
SETUPS = (  # (width, height, fps, preset): the three sources of the paper's Table I
    (160, 120, 25.0, "kth"),
    (640, 480, 30.0, "uav"),
    (960, 540, 30.0, "arg"),
)


def stage_times(binary: Path, frames: Path, fps: float, preset: str, reference: bool) -> dict:
    argv = [str(binary), "--frames", str(frames), "--fps", repr(fps), "--preset", preset, "--threads", "1"]
    if reference:
        argv.append("--reference-path")
    done = subprocess.run(argv, capture_output=True, text=True, check=True)
    times = {stage: [] for stage in STAGES}
    periodic_frames = 0
    for line in done.stdout.splitlines():
        record = json.loads(line)
        if record["frame"] == 0 or "skipped" in record:
            continue
        for stage in STAGES:
            times[stage].append(record["timings_ms"][stage])
        periodic_frames += any(t["periodic"] and t["stationary"] for t in record["tracks"])
    return {"times": times, "periodic_frames": periodic_frames}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="clip length (default 5)")
    parser.add_argument("--reference-path", action="store_true",
                        help="time the straightforward reference implementations instead")
    args = parser.parse_args(argv)
    binary = build()
    print(f"wavebench-refdet: {binary} (--threads 1{', --reference-path' if args.reference_path else ''})")
    with tempfile.TemporaryDirectory(prefix="wavebench-bench-cpp-") as tmp:
        for width, height, fps, preset in SETUPS:
            spec = ClipSpec(width=width, height=height, fps=fps, seconds=args.seconds, seed=0)
            frames = write_frames(spec, Path(tmp) / f"{width}x{height}")
            result = stage_times(binary, frames, fps, preset, args.reference_path)
            n = len(result["times"]["total"])
            print(f"\n{width}x{height} @ {fps:g} fps, preset {preset}, {n} frames timed, "
                  f"{result['periodic_frames']} frames with a stationary periodic track")
            print(f"  {'stage':<14}{'mean ms':>10}{'p95 ms':>10}")
            for stage in STAGES:
                values = np.array(result["times"][stage])
                print(f"  {stage:<14}{values.mean():>10.3f}{np.percentile(values, 95):>10.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

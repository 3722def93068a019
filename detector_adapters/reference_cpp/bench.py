"""Speed of the reference detector per stage, one thread, on fixed synthetic clips.

    .venv/bin/python -m detector_adapters.reference_cpp.bench [--seconds S] [--reference-path]

Makes four clips (160x120 @ 25 fps, 640x360, 640x480 and 960x540 @ 30: a waving figure of
50 %, 30 %, 30 % and 15 % of the frame height under a drifting, shaking camera, seed 0), runs
`wavebench-refdet --threads 1` with the matching Table I preset (kth, uav, arg) and prints
mean and p95 milliseconds per frame for every stage, twice: by the wall clock (what the
paper reports; inflated when other jobs share the cores) and by the thread's CPU time
(`--clock cpu`; the work itself). Frame 0 (nothing to match yet) and skipped frames are
left out; PNG decoding is not part of any stage.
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
SETUPS = (  # (width, height, fps, figure scale, preset): the sources of the paper's Table I
    (160, 120, 25.0, 0.5, "kth"),
    (640, 360, 30.0, 0.3, "uav"),  # the size the original library was timed at here (~21 ms)
    (640, 480, 30.0, 0.3, "uav"),
    (960, 540, 30.0, 0.15, "arg"),
)


def stage_times(binary: Path, frames: Path, fps: float, preset: str, reference: bool, clock: str) -> dict:
    argv = [str(binary), "--frames", str(frames), "--fps", repr(fps), "--preset", preset, "--threads", "1",
            "--clock", clock]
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
        for width, height, fps, scale, preset in SETUPS:
            spec = ClipSpec(width=width, height=height, fps=fps, seconds=args.seconds, figure_scale=scale, seed=0)
            frames = write_frames(spec, Path(tmp) / f"{width}x{height}")
            wall = stage_times(binary, frames, fps, preset, args.reference_path, "wall")
            cpu = stage_times(binary, frames, fps, preset, args.reference_path, "cpu")
            n = len(wall["times"]["total"])
            print(f"\n{width}x{height} @ {fps:g} fps, preset {preset}, {n} frames timed, "
                  f"{wall['periodic_frames']} frames with a stationary periodic track")
            print(f"  {'stage':<14}{'wall mean':>10}{'wall p95':>10}{'cpu mean':>10}{'cpu p95':>10}   (ms/frame)")
            for stage in STAGES:
                w, c = np.array(wall["times"][stage]), np.array(cpu["times"][stage])
                print(f"  {stage:<14}{w.mean():>10.3f}{np.percentile(w, 95):>10.3f}"
                      f"{c.mean():>10.3f}{np.percentile(c, 95):>10.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

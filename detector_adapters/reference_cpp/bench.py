"""Speed of the reference detector per stage, and against the authors' library, one thread.

    .venv/bin/python -m detector_adapters.reference_cpp.bench [--seconds S] [--repeats R]
                     [--reference-path] [--no-stages] [--video FILE ...]

Makes four clips (160x120 @ 25 fps, 640x360, 640x480 and 960x540 @ 30: a waving figure of
50 %, 30 %, 30 % and 15 % of the frame height under a drifting, shaking camera, seed 0), runs
`wavebench-refdet --threads 1` with the matching Table I preset (kth, uav, arg) and prints
mean and p95 milliseconds per frame for every stage, twice: by the wall clock (what the
paper reports; inflated when other jobs share the cores) and by the thread's CPU time
(`--clock cpu`; the work itself). Frame 0 (nothing to match yet) and skipped frames are
left out; decoding is not part of any stage.

Then, at 640x480 and 160x120 (the sizes the authors' library was timed at, LIBRARY_MS),
it runs our presets on the same clip in turn, `--repeats` rounds interleaved, and prints
each one's median over the rounds of its CPU ms/frame (stage `total`), the library's figure
divided by it, its ratio to the `paper` preset, and `original`'s time over it with the range
that implies for the library's (ORIGINAL_OVER_LIBRARY: the library's figures come from another
day; that ratio comes from this run). `--video` adds real clips (any size; the library's
figure is shown only at those two sizes). The machine's load is printed
before and after: CPU time does not count waiting, but shared caches still slow the work.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import tempfile
from pathlib import Path

import cv2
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
# The authors' library, one thread, processing time per frame without decoding, measured on
# this project's machine (../shared/real/README.md): (ms/frame, its feature count).
LIBRARY_MS = {(640, 480): (6.14, 500), (160, 120): (1.66, 100)}
TARGET_SPEEDUP = 3.0  # issue 10: ours >= 3x faster than the library at the same size
# The library's figures were taken on another day, and this machine's speed moves from day to
# day (the unchanged `paper` preset: 13.3 then 21.1 ms at 640x480). What ties them to a run
# today: measured side by side, the `original` preset ran 1.1-1.5x faster than the library at
# equal feature counts (../shared/real/README.md). So ours / library, from one run, lies in
# [1.1, 1.5] x original / ours; the target holds for sure when original / ours >= 3 / 1.1.
ORIGINAL_OVER_LIBRARY = (1.1, 1.5)
# Our presets timed against the library: at 640x480 with its 500 features (original's own
# config is kth.ini's 100), at 160x120 as each preset ships (kth and original: 100).
# Entries are (preset, extra settings) or (label, preset, extra settings): the
# reference_cpp_wavebench_fast_small adapter is the wavebench preset with one setting.
FAST_SMALL = ("wavebench_fast_small", "wavebench", ("--set", "motion_small_stride=2"))
COMPARED = {
    (640, 480): (("wavebench", ()), ("paper", ()), ("original", ("--set", "max_features=500"))),
    (160, 120): (("kth", ()), ("wavebench", ()), FAST_SMALL, ("paper", ()), ("original", ())),
}


def labelled(presets) -> list[tuple]:
    """(label, preset, extra) per entry; a (preset, extra) pair is labelled by its preset."""
    return [(entry[0], *entry) if len(entry) == 2 else tuple(entry) for entry in presets]


def run_detector(binary: Path, source: list[str], preset: str, extra=(), reference=False, clock="cpu") -> list[dict]:
    """The processed frames' records (frame 0 and skipped frames left out)."""
    argv = [str(binary), *source, "--preset", preset, *extra, "--threads", "1", "--clock", clock]
    if reference:
        argv.append("--reference-path")
    done = subprocess.run(argv, capture_output=True, text=True, check=True)
    records = (json.loads(line) for line in done.stdout.splitlines())
    return [r for r in records if r["frame"] != 0 and "skipped" not in r]


def stage_times(records: list[dict]) -> dict[str, np.ndarray]:
    return {stage: np.array([r["timings_ms"][stage] for r in records]) for stage in STAGES}


def print_stage_table(binary: Path, frames: Path, fps: float, preset: str, reference: bool) -> None:
    source = ["--frames", str(frames), "--fps", repr(fps)]
    wall_records = run_detector(binary, source, preset, reference=reference, clock="wall")
    wall, cpu = stage_times(wall_records), stage_times(run_detector(binary, source, preset, reference=reference))
    periodic = sum(any(t["periodic"] and t["stationary"] for t in r["tracks"]) for r in wall_records)
    print(f"  preset {preset}, {len(wall_records)} frames timed, {periodic} frames with a stationary periodic track")
    print(f"  {'stage':<14}{'wall mean':>10}{'wall p95':>10}{'cpu mean':>10}{'cpu p95':>10}   (ms/frame)")
    for stage in STAGES:
        w, c = wall[stage], cpu[stage]
        print(f"  {stage:<14}{w.mean():>10.3f}{np.percentile(w, 95):>10.3f}{c.mean():>10.3f}{np.percentile(c, 95):>10.3f}")


def preset_config(binary: Path, preset: str, extra=()) -> dict[str, str]:
    """The preset's parameters as the binary resolves them (`--dump-config`), as text."""
    dump = subprocess.run([str(binary), "--dump-config", "--preset", preset, *extra],
                          capture_output=True, text=True, check=True).stdout
    return dict(line.split(" = ", 1) for line in dump.splitlines() if " = " in line)


def corner_budget(binary: Path, preset: str, extra, size: tuple[int, int]) -> int:
    """Corners the preset keeps per frame of this size (feature_tracker.cpp: corner_budget)."""
    config = preset_config(binary, preset, extra)
    most, per_kpx = int(config["max_features"]), float(config["max_features_per_kpx"])
    if per_kpx <= 0:
        return most
    return max(4, min(most, math.floor(per_kpx * size[0] * size[1] / 1000.0 + 0.5)))  # std::lround


def interleaved_medians(binary: Path, source: list[str], presets, repeats: int, reference: bool) -> dict[str, float]:
    """Per preset: the median over `repeats` interleaved rounds of its mean CPU ms/frame."""
    entries = labelled(presets)
    means = {label: [] for label, _, _ in entries}
    for _ in range(repeats):
        for label, preset, extra in entries:
            means[label].append(stage_times(run_detector(binary, source, preset, extra, reference))["total"].mean())
    return {label: statistics.median(values) for label, values in means.items()}


def print_comparison(binary: Path, label: str, source: list[str], size: tuple[int, int], repeats: int,
                     reference: bool) -> None:
    presets = COMPARED.get(size, COMPARED[(640, 480)])
    medians = interleaved_medians(binary, source, presets, repeats, reference)
    library = LIBRARY_MS.get(size)
    heading = f"library {library[0]:.2f} ms/frame with {library[1]} features" if library else "no library figure"
    print(f"\n{label} ({size[0]}x{size[1]}): {heading}; median of {repeats} interleaved runs, CPU time")
    low, high = ORIGINAL_OVER_LIBRARY
    print(f"  {'preset':<22}{'features':>9}{'ms/frame':>10}{'library/ours':>14}{'ours/paper':>12}"
          f"{'original/ours':>15}{'library/ours via original':>27}")
    for label, preset, extra in labelled(presets):
        speedup = f"{library[0] / medians[label]:.2f}x" if library else "-"
        via = medians["original"] / medians[label]
        print(f"  {label:<22}{corner_budget(binary, preset, extra, size):>9}{medians[label]:>10.3f}{speedup:>14}"
              f"{medians[label] / medians['paper']:>12.2f}{via:>14.2f}x{f'{low * via:.2f}-{high * via:.2f}x':>27}")
    if library:
        print(f"  target: <= {library[0] / TARGET_SPEEDUP:.2f} ms/frame ({TARGET_SPEEDUP:g}x faster than the library's "
              f"figure, another day); from this run alone: original/ours >= {TARGET_SPEEDUP / low:.2f}x "
              f"(original ran {low:g}-{high:g}x faster than the library side by side)")


def video_size(path: Path) -> tuple[int, int]:
    capture = cv2.VideoCapture(str(path))
    size = int(capture.get(cv2.CAP_PROP_FRAME_WIDTH)), int(capture.get(cv2.CAP_PROP_FRAME_HEIGHT))
    capture.release()
    return size


def load() -> str:
    with open("/proc/loadavg") as f:
        return f"load average {' '.join(f.read().split()[:3])} on {os.cpu_count()} cores"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="clip length (default 5)")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved rounds per preset (default 3)")
    parser.add_argument("--reference-path", action="store_true",
                        help="time the straightforward reference implementations instead")
    parser.add_argument("--no-stages", action="store_true", help="skip the per-stage tables")
    parser.add_argument("--video", type=Path, action="append", default=[], help="a real clip to compare on too")
    args = parser.parse_args(argv)
    binary = build()
    print(f"wavebench-refdet: {binary} (--threads 1{', --reference-path' if args.reference_path else ''})")
    print(f"before: {load()}")
    with tempfile.TemporaryDirectory(prefix="wavebench-bench-cpp-") as tmp:
        for width, height, fps, scale, preset in SETUPS:
            compared = (width, height) in COMPARED
            if args.no_stages and not compared:
                continue
            spec = ClipSpec(width=width, height=height, fps=fps, seconds=args.seconds, figure_scale=scale, seed=0)
            frames = write_frames(spec, Path(tmp) / f"{width}x{height}")
            if not args.no_stages:
                print(f"\n{width}x{height} @ {fps:g} fps, synthetic")
                print_stage_table(binary, frames, fps, preset, args.reference_path)
            if compared:
                print_comparison(binary, "synthetic", ["--frames", str(frames), "--fps", repr(fps)],
                                 (width, height), args.repeats, args.reference_path)
    for video in args.video:
        print_comparison(binary, video.name, ["--video", str(video)], video_size(video), args.repeats,
                         args.reference_path)
    print(f"\nafter: {load()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Scale benchmark of suite rendering; prints numbers, asserts nothing.

    python -m suites.bench_scale                 # all three parts
    python -m suites.bench_scale --part memory --memory-clips 50

- throughput: the same tiny clips rendered by 1 and by 2 local workers into fresh caches;
  clips per hour and the ratio (target >= 1.7x on a 2-core machine).
- memory: N clips in a row through one worker; the peak RSS of each clip's render
  process (the Blender worker), first tenth vs last tenth (target: not growing).
- cache: `wavebench render-suite` on a suite into a fresh cache, then again unchanged;
  the second run must render nothing (target: under 10 % of the first run's time).

Run it on a quiet machine: the load average is printed before and after.
"""
from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from suites.cache import render_suite
from suites.loader import load_suite

REPO = Path(__file__).resolve().parent.parent
BASE_SCENE = REPO / "scenes" / "suites" / "bases" / "field-hover.yaml"
TINY_SUITE = """\
name: bench-{label}
preset: draft
clips:
  - sweep:
      scene: {scene}
      id: "bench-{label}-s{{seed}}"
      overrides:
        duration: {duration}
        camera: {{sensor: custom, resolution: [{width}, {height}], hfov_deg: 57.5, fps: 10}}
        render: {{preview: false}}
      axes:
        seed: {{key: seed, values: {seeds}}}
"""


def load_average() -> str:
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} {five:.2f} {fifteen:.2f} ({os.cpu_count()} cores)"


def tiny_suite(folder: Path, label: str, clips: int, duration: float, size: tuple[int, int]):
    path = folder / f"bench-{label}.yaml"
    path.write_text(TINY_SUITE.format(label=label, scene=BASE_SCENE, duration=duration, width=size[0],
                                      height=size[1], seeds=list(range(1, clips + 1))))
    return load_suite(path)


def bench_throughput(work: Path, clips: int, duration: float, size: tuple[int, int]) -> None:
    suite = tiny_suite(work, "throughput", clips, duration, size)
    rates = {}
    for workers in (1, 2):
        cache = work / f"cache-throughput-{workers}"
        report = render_suite(suite, workers=workers, cache_dir=cache, progress=False)
        assert len(report.rendered) == clips, "every clip must be rendered for a fair comparison"
        rates[workers] = clips / report.seconds * 3600.0
        print(f"throughput: {workers} worker(s): {clips} clips ({size[0]}x{size[1]}, "
              f"{round(duration * 10)} frames) in {report.seconds:.1f} s = {rates[workers]:.0f} clips/hour")
        shutil.rmtree(cache)
    print(f"throughput: 2 workers / 1 worker = {rates[2] / rates[1]:.2f}x (target >= 1.7x)")


def bench_memory(work: Path, clips: int, size: tuple[int, int]) -> None:
    suite = tiny_suite(work, "memory", clips, 0.3, size)
    cache = work / "cache-memory"
    driver_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    report = render_suite(suite, workers=1, cache_dir=cache, progress=False)
    driver_after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    order = {clip.id: i for i, clip in enumerate(suite.clips)}
    peaks = [r.peak_rss_mb for r in sorted(report.rendered, key=lambda r: order[r.clip_id])]
    tenth = max(1, len(peaks) // 10)
    first, last = statistics.mean(peaks[:tenth]), statistics.mean(peaks[-tenth:])
    print(f"memory: {len(peaks)} clips in a row, one worker, {report.seconds:.0f} s")
    print(f"memory: peak RSS per clip's render process: min {min(peaks):.0f} MB, max {max(peaks):.0f} MB, "
          f"first {tenth} mean {first:.0f} MB, last {tenth} mean {last:.0f} MB, change {last - first:+.0f} MB "
          f"({(last - first) / first * 100:+.1f} %)")
    print("memory: per clip (MB): " + " ".join(f"{p:.0f}" for p in peaks))
    print(f"memory: the driver process's peak RSS: {driver_before:.0f} MB before, {driver_after:.0f} MB after")
    shutil.rmtree(cache)


def bench_cache(work: Path, suite_name: str, workers: int) -> None:
    cache = work / "cache-rerun"
    command = [sys.executable, "-m", "benchmark.cli", "render-suite", suite_name, "--cache-dir", str(cache),
               "--workers", str(workers), "--no-progress"]
    times = []
    for run in ("first", "second"):
        start = time.monotonic()
        done = subprocess.run(command, cwd=REPO, capture_output=True, text=True)
        times.append(time.monotonic() - start)
        if done.returncode != 0:
            raise SystemExit(f"cache: {run} run failed:\n{done.stderr[-2000:]}")
        print(f"cache: {run} run {times[-1]:.1f} s: {done.stdout.strip().splitlines()[-1]}")
    print(f"cache: second / first = {times[1] / times[0] * 100:.1f} % (target < 10 %)")
    shutil.rmtree(cache)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m suites.bench_scale", description=__doc__.splitlines()[0])
    parser.add_argument("--part", choices=("throughput", "memory", "cache", "all"), default="all")
    parser.add_argument("--clips", type=int, default=8, help="clips for the throughput part")
    parser.add_argument("--duration", type=float, default=3.0, help="seconds per throughput clip (10 fps)")
    parser.add_argument("--size", default="320x240", help="throughput and memory clip size")
    parser.add_argument("--memory-clips", type=int, default=50)
    parser.add_argument("--cache-suite", default="ci-smoke")
    parser.add_argument("--workers", type=int, default=2, help="workers for the cache part")
    args = parser.parse_args(argv)
    size = tuple(int(v) for v in args.size.split("x"))
    print(f"bench_scale: start, {load_average()}")
    with tempfile.TemporaryDirectory(prefix="wavebench-bench-") as tmp:
        work = Path(tmp)
        if args.part in ("throughput", "all"):
            bench_throughput(work, args.clips, args.duration, size)
        if args.part in ("memory", "all"):
            bench_memory(work, args.memory_clips, size)
        if args.part in ("cache", "all"):
            bench_cache(work, args.cache_suite, args.workers)
    print(f"bench_scale: end, {load_average()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Speed of the C++ presets side by side on rendered or real clip folders, one thread.

    .venv/bin/python -m benchmark.bench_cpp_clips CLIP_DIR [CLIP_DIR ...] [--repeats R]
                     [--presets wavebench,paper]

Each clip folder's frames go through `wavebench-refdet --threads 1 --clock cpu` with the
platform facts its adapter would be given (benchmark.sandbox.platform_facts), every preset
in turn, `--repeats` rounds interleaved. Prints, per clip, each preset's median over the
rounds of its mean CPU ms per processed frame (stage `total`: decoding excluded) and its
ratio to the first preset, with the machine's load before and after: CPU time does not
count waiting, but shared caches still slow the work. Issue 10 asks that `wavebench` be
no slower than `paper` on any suite: give it one clip of each.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from detector_adapters.reference_cpp.bench import interleaved_medians, load
from detector_adapters.reference_cpp_adapter import build

from .clip_truth import ClipError, checked_annotations
from .sandbox import platform_facts


def detector_input(clip_dir: Path, annotations: dict, scratch: Path) -> list[str]:
    """The binary's input arguments for a clip folder (its platform facts written to `scratch`)."""
    facts = scratch / f"{clip_dir.name}-platform.json"
    facts.write_text(json.dumps(platform_facts(annotations)))
    return ["--frames", str(clip_dir / "frames"), "--fps", repr(float(annotations["fps"])), "--platform", str(facts)]


def clip_source(clip_dir: Path, scratch: Path) -> tuple[str, list[str]]:
    """The clip's id, and the binary's input arguments for it."""
    annotations = checked_annotations(clip_dir)
    return str(annotations.get("clip_id", clip_dir.name)), detector_input(clip_dir, annotations, scratch)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("clips", type=Path, nargs="+", help="clip folders (frames/ and annotations.json)")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved rounds per preset (default 3)")
    parser.add_argument("--presets", default="wavebench,paper", help="comma-separated presets; ratios are to the first")
    args = parser.parse_args(argv)
    presets = [(name, ()) for name in args.presets.split(",") if name]
    binary = build()
    print(f"wavebench-refdet: {binary} (--threads 1, --clock cpu)")
    print(f"before: {load()}")
    with tempfile.TemporaryDirectory(prefix="wavebench-bench-clips-") as tmp:
        for clip in args.clips:
            try:
                clip_id, source = clip_source(clip, Path(tmp))
            except ClipError as exc:
                print(f"bench_cpp_clips: {exc}", file=sys.stderr)
                return 2
            medians = interleaved_medians(binary, source, presets, args.repeats, reference=False)
            first = presets[0][0]
            print(f"\n{clip_id} ({clip}): median of {args.repeats} interleaved runs")
            print(f"  {'preset':<12}{'ms/frame':>9}{'/ ' + first:>14}")
            for name, _ in presets:
                print(f"  {name:<12}{medians[name]:>9.3f}{medians[name] / medians[first]:>14.2f}")
    print(f"\nafter: {load()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

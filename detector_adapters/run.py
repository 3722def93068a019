"""Run a registered Python adapter as a protocol process on one clip.

    python -m detector_adapters.run NAME --frames DIR --fps F

Writes one JSON line per frame to stdout (docs/adapter-protocol.md), flushed as each frame
is done. When the adapter gives no `timings_ms.total`, the time spent producing the record
(including reading the frame) is filled in.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from .base import FrameAdapter
from .registry import AdapterError, Registry


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m detector_adapters.run", description=__doc__.splitlines()[0])
    parser.add_argument("name", help="registered adapter name")
    parser.add_argument("--frames", required=True, type=Path, help="folder of numbered PNG frames")
    parser.add_argument("--fps", required=True, type=float, help="frame rate of the clip")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    if not args.frames.is_dir():
        print(f"{args.frames}: not a folder of frames", file=sys.stderr)
        return 2
    if not (math.isfinite(args.fps) and args.fps > 0):
        print(f"--fps: must be a positive number, got {args.fps}", file=sys.stderr)
        return 2
    try:
        adapter = Registry().get(args.name)
    except AdapterError as exc:
        print(exc, file=sys.stderr)
        return 2
    if not isinstance(adapter, FrameAdapter):
        print(f"adapter '{args.name}' is not a Python frame adapter; the harness runs its own command",
              file=sys.stderr)
        return 2
    try:
        adapter.prepare()
        write_records(adapter.detect_clip(args.frames, args.fps), sys.stdout)
    except OSError as exc:  # an unreadable frame: a clear message and a non-zero exit
        print(f"{args.name}: {exc}", file=sys.stderr)
        return 1
    return 0


def write_records(records, out) -> None:
    """One JSON line per record, flushed; fills timings_ms.total when the adapter gave none."""
    started = time.perf_counter()
    for record in records:
        now = time.perf_counter()
        if "skipped" not in record:  # a skipped frame has no processing time to report
            record.setdefault("timings_ms", {}).setdefault("total", round((now - started) * 1000.0, 3))
        out.write(json.dumps(record, separators=(",", ":")) + "\n")
        out.flush()
        started = time.perf_counter()


if __name__ == "__main__":
    sys.exit(main())

"""`wavebench render-suite SUITE`: render what the cache lacks, optionally export the suite.

    wavebench render-suite ci-smoke --workers 2
    wavebench render-suite uav-trials-mini --executor ray --ray-address 10.0.0.5:6379
    wavebench render-suite ci-smoke --export coco,mot,ava --export-dir out/ci-smoke
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from suites.executors import EXECUTORS


def throughput(report, clips: Path, workers: int) -> str:
    """Clips per hour and seconds per frame per worker of what this run rendered (wall clock
    over the whole run, the machine's load included)."""
    frames = sum(_frames_of(clips / result.key) for result in report.rendered if result.ok)
    hours = report.seconds / 3600.0
    per_frame = report.seconds * workers / frames if frames else float("nan")
    return (f"rendered {len(report.rendered)} clips ({frames} frames) in {report.seconds / 60.0:.1f} min with "
            f"{workers} worker(s): {len(report.rendered) / hours:.1f} clips/hour, {per_frame:.2f} s per frame "
            f"per worker; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at the end")


def _frames_of(folder: Path) -> int:
    try:
        return int(json.loads((folder / "COMPLETE").read_text()).get("frames") or 0)
    except (OSError, ValueError, AttributeError):
        return 0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("suite", help="a suite name (scenes/suites/<name>.yaml) or the path of a suite file")
    parser.add_argument("--executor", choices=EXECUTORS, default="local",
                        help="local: a process pool on this machine (default); ray: one Ray task per clip")
    parser.add_argument("--ray-address", default=None,
                        help="address of a running Ray cluster (default: start a local Ray instance)")
    parser.add_argument("--workers", type=int, default=1, help="clips rendered at once (default 1)")
    parser.add_argument("--preset", default=None, help="render preset for every clip (default: the suite's)")
    parser.add_argument("--cache-dir", type=Path, default=None,
                        help="cache folder (default: the generator's cache dir); clips go to <cache>/clips")
    parser.add_argument("--only", metavar="IDS",
                        help="render only these clips: comma-separated ids or patterns such as 'trial-1*' (a suite "
                             "too long for one sitting, in parts; `wavebench run --only` scores a part)")
    parser.add_argument("--list", action="store_true", help="list the suite's clips and keys; render nothing")
    parser.add_argument("--export", default="", help="comma-separated formats to export: coco, mot, ava")
    parser.add_argument("--export-dir", type=Path, default=None, help="where exports go (default out/<suite>)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")


def run(args: argparse.Namespace) -> int:
    from suites.cache import RenderError, cache_root, clips_dir, render_suite
    from clipformat.files import writable_folder
    from suites.loader import load_suite, select_clips

    suite = load_suite(args.suite)
    if args.only:
        try:
            suite = select_clips(suite, args.only)
        except ValueError as exc:
            print(f"wavebench render-suite: {exc}", file=sys.stderr)
            return 2
    if args.list:
        for clip, key in zip(suite.clips, suite.clip_keys(args.preset)):
            print(f"{clip.id}\t{key}\t{clip.source}")
        count = f"{len(suite.clips)} of {len(suite.clip_ids)}" if suite.whole else f"{len(suite.clips)}"
        print(f"suite {suite.name}: {count} clips, hash {suite.hash_for(args.preset)}")
        return 0
    formats = [f for f in args.export.split(",") if f]
    if formats:
        from suites.export import EXPORTERS
        unknown = [f for f in formats if f not in EXPORTERS]
        if unknown:
            print(f"wavebench render-suite: unknown export format {unknown[0]!r} "
                  f"(known: {', '.join(EXPORTERS)})", file=sys.stderr)
            return 2
        writable_folder(args.export_dir or Path("out") / suite.name, "--export-dir")
    writable_folder(cache_root(args.cache_dir), "--cache-dir")
    try:
        report = render_suite(suite, executor=args.executor, workers=args.workers, preset=args.preset,
                              cache_dir=args.cache_dir, ray_address=args.ray_address,
                              progress=not args.no_progress)
    except RenderError as exc:
        print(f"wavebench render-suite: {exc}", file=sys.stderr)
        return 1
    print(f"suite {suite.name} ({suite.hash_for(args.preset)[:16]}): {len(report.folders)} clips, "
          f"rendered {len(report.rendered)}, reused {report.reused}, {report.seconds:.1f} s; "
          f"clips in {clips_dir(args.cache_dir) if suite.kind != 'real' else 'the real-footage cache'}")
    if report.rendered and suite.kind != "real":
        print(throughput(report, clips_dir(args.cache_dir), args.workers))
    if formats:
        from suites.export import export_suite
        out = args.export_dir or Path("out") / suite.name
        written = export_suite([(c.id, f) for c, f in zip(suite.clips, report.folders)], out, formats, suite.name)
        for fmt, path in written.items():
            print(f"export {fmt}: {path}")
    return 0

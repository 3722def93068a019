"""`wavebench demo`: the whole job on the built-in default.

Renders the demo suite (scenes/suites/demo.yaml, through the suite cache), runs every
shipped adapter on it, prints the leaderboard and the path of the HTML page.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from detector_adapters.registry import AdapterError, Registry

import suites.loader as suites
from suites.cache import ensure_rendered
from ..harness import SuiteInfo
from clipformat.files import writable_folder
from ..clip_truth import ClipError, load_clip
from .run import DEFAULT_RESULTS, print_leaderboard, score_and_publish

REPO_ROOT = Path(__file__).resolve().parents[2]
DEMO_SUITE = REPO_ROOT / "scenes" / "suites" / "demo.yaml"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--results", type=Path, default=DEFAULT_RESULTS, help="parent of results/<suite>/")
    parser.add_argument("--timeout", type=float, help="per-clip timeout in seconds")


def demo_clips() -> tuple[list[Path], SuiteInfo]:
    suite = suites.load_suite(DEMO_SUITE)
    return [Path(p) for p in ensure_rendered(suite)], SuiteInfo(suite.name, suite.hash)


def shipped_adapters(registry: Registry) -> list:
    """Every adapter registered by entry point; one that cannot load is reported and left out."""
    adapters = []
    for name in registry.names():
        try:
            adapters.append(registry.get(name))
        except AdapterError as exc:
            print(f"wavebench demo: left out: {exc}", file=sys.stderr)
    return adapters


def run(args) -> int:
    writable_folder(args.results, "--results")
    try:
        clips, suite = demo_clips()
        for clip in clips:
            load_clip(clip)
    except ClipError as exc:
        print(f"wavebench demo: {exc}", file=sys.stderr)
        return 2
    args.jobs, args.previews = 1, len(clips)
    adapters = shipped_adapters(Registry())
    try:
        board, page, results = score_and_publish(args, clips, suite, adapters)
    except ClipError as exc:  # a clip that fails its checks, before any adapter runs
        print(f"wavebench demo: {exc}", file=sys.stderr)
        return 2
    print_leaderboard("demo", args, suite, results)
    print(f"clips: {', '.join(str(c) for c in clips)}")
    print(f"leaderboard page: {page.resolve()}")
    return 0

"""`wavebench demo`: the whole job on the built-in default.

Renders the demo suite (scenes/suites/demo.yaml through the suite cache when it exists,
else the scene scenes/demo.yaml into out/demo/), runs every shipped adapter on it,
prints the leaderboard and the path of the HTML page.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from detector_adapters.registry import AdapterError, Registry

from ..harness import SuiteInfo, describe_failures, hash_of_clips
from ..truth import ClipError, load_clip
from .run import DEFAULT_RESULTS, score_and_publish

REPO_ROOT = Path(__file__).resolve().parents[2]
DEMO_SUITE = REPO_ROOT / "scenes" / "suites" / "demo.yaml"
DEMO_SCENE = REPO_ROOT / "scenes" / "demo.yaml"
DEMO_CLIP_DIR = Path("out") / "demo" / "clips" / "demo"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--results", type=Path, default=DEFAULT_RESULTS, help="parent of results/<suite>/")
    parser.add_argument("--timeout", type=float, help="per-clip timeout in seconds")
    parser.add_argument("--preset", help="render preset for the demo scene (default: the scene's)")


def demo_clips(args) -> tuple[list[Path], SuiteInfo]:
    if DEMO_SUITE.exists():
        from .. import suites
        from ..cache import ensure_rendered
        suite = suites.load_suite(DEMO_SUITE)
        return [Path(p) for p in ensure_rendered(suite)], SuiteInfo(suite.name, suite.hash)
    from tqdm import tqdm

    from generator.api import render_scene
    print(f"wavebench demo: rendering {DEMO_SCENE.relative_to(REPO_ROOT)} into {DEMO_CLIP_DIR}", file=sys.stderr)
    with tqdm(desc="frames", unit="frame", file=sys.stderr) as bar:
        def progress(done: int, total: int, *_seconds: float) -> None:
            bar.total = total
            bar.update(done - bar.n)
        clip = Path(render_scene(DEMO_SCENE, DEMO_CLIP_DIR, preset=args.preset, progress=progress))
    return [clip], SuiteInfo("demo", hash_of_clips([clip]))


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
    try:
        clips, suite = demo_clips(args)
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
    print((args.results / suite.name / "leaderboard.md").read_text())
    for line in describe_failures(results):
        print(f"wavebench demo: failed: {line}", file=sys.stderr)
    print(f"clips: {', '.join(str(c) for c in clips)}")
    print(f"leaderboard page: {page.resolve()}")
    return 0

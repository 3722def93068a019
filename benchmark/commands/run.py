"""`wavebench run`: run detector adapters over a suite (or a folder of clips) and score them."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from detector_adapters.registry import AdapterError, Registry, valid_timeout

from ..harness import SuiteInfo, describe_failures, hash_of_clips, run_adapters
from ..publish import DEFAULT_MAX_PREVIEWS, publish
from clipformat.files import writable_folder
from clipformat.names import SAFE_NAME
from ..clip_truth import ClipError, find_clips, load_clip

DEFAULT_RESULTS = Path("results")


def suite_argument(text: str) -> str:
    """--suite: a folder stands for its labels.yaml (a real suite, docs/real-footage.md)."""
    path = Path(text)
    if not path.is_dir():
        return text
    if (path / "labels.yaml").is_file():
        return str(path / "labels.yaml")
    raise argparse.ArgumentTypeError(f"{path}: a folder without labels.yaml (a real suite is a folder with "
                                     f"labels.yaml, docs/real-footage.md; a synthetic suite is a YAML file)")


def add_source_arguments(parser: argparse.ArgumentParser, results_default: Path = DEFAULT_RESULTS) -> None:
    """--suite / --clips and where results go (shared by run, leaderboard, regress)."""
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--suite", type=suite_argument,
                        help="suite name (scenes/suites/NAME.yaml), suite file, or a real suite's folder "
                             "(holding labels.yaml); rendered via the cache")
    source.add_argument("--clips", type=Path, help="a folder of clip folders (docs/dataset-format.md)")
    parser.add_argument("--name", help="suite name for --clips (default: the folder's name)")
    parser.add_argument("--results", type=Path, default=results_default,
                        help=f"parent folder of <suite>/ (default: {results_default})")
    parser.add_argument("--only", metavar="IDS",
                        help="with --suite: only these clips (comma-separated ids or patterns such as 'trial-1*'), "
                             "scored under the whole suite's hash, so that parts run in several sittings add up "
                             "to one leaderboard (it says which clips are still missing)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_source_arguments(parser)
    parser.add_argument("--adapters", required=True,
                        help="comma-separated adapter names or YAML registration files (docs/adapters.md); "
                             "'all': every registered adapter")
    parser.add_argument("--register", action="append", default=[], type=Path, metavar="YAML",
                        help="register an external adapter from a YAML file (repeatable)")
    parser.add_argument("--timeout", type=float, help="per-clip timeout in seconds (default: the adapter's, "
                        "else 60 s + 1 s per frame)")
    parser.add_argument("--jobs", type=int, default=1, help="clips run at the same time (default 1)")
    parser.add_argument("--executor", default="local", help="render executor for --suite (default local)")
    parser.add_argument("--workers", type=int, default=1, help="render workers for --suite (default 1)")
    parser.add_argument("--ray-address", help="Ray cluster address for --executor ray")
    parser.add_argument("--previews", type=int, default=DEFAULT_MAX_PREVIEWS, help="clips with a preview image")


def resolve_source(args, render: bool = True) -> tuple[list[Path], SuiteInfo]:
    """The clip folders and the suite's name and hash, from --suite or --clips.

    With `render=False` a suite is only loaded (for its name and hash) and no clip is listed.
    """
    if args.clips is not None:
        if getattr(args, "only", None):
            raise ClipError("--only picks clips of a suite (--suite); with --clips, point it at a folder "
                            "holding only the clips to score")
        clips = find_clips(args.clips)
        name = args.name or args.clips.resolve().name
        if not SAFE_NAME.match(name):
            raise ClipError(f"--clips {args.clips}: suite name {name!r} is not letters, digits, '.', '_' or '-'; "
                            f"give one with --name")
        return clips, SuiteInfo(name, hash_of_clips(clips))
    import suites.loader as suites
    from suites.cache import ensure_rendered
    suite = suites.load_suite(args.suite)
    info = SuiteInfo(suite.name, suite.hash, tuple(suite.clip_ids))
    if getattr(args, "only", None):
        try:
            suite = suites.select_clips(suite, args.only)
        except ValueError as exc:
            raise ClipError(str(exc)) from None
    if not render:
        return [], info
    clips = ensure_rendered(suite, executor=getattr(args, "executor", "local"), workers=getattr(args, "workers", 1),
                            ray_address=getattr(args, "ray_address", None))
    return [Path(c) for c in clips], info


def adapters_from(args):
    registry = Registry(args.register)
    tokens = [t.strip() for t in args.adapters.split(",") if t.strip()]
    if not tokens:
        raise AdapterError("--adapters: give at least one adapter name")
    if "all" in tokens:  # every registered adapter, where 'all' stands, next to the others named
        at = tokens.index("all")
        tokens = tokens[:at] + registry.names() + [t for t in tokens[at + 1:] if t != "all"]
    adapters, seen = [], set()
    for adapter in registry.resolve(tokens):
        if adapter.name not in seen:  # named twice (e.g. 'all' and a --register file): run once
            seen.add(adapter.name)
            adapters.append(adapter)
    return adapters


def score_and_publish(args, clips, suite, adapters) -> tuple[dict, Path, list[dict]]:
    """Run and publish. The previous leaderboard stays until the new one replaces it (an
    interrupted run leaves it as it was); raises ClipError before any adapter starts."""
    out_dir = args.results / suite.name
    results = run_adapters(clips, adapters, out_dir, suite, timeout_s=args.timeout, jobs=args.jobs)
    board, page = publish(out_dir, suite.name, suite.hash, [load_clip(c) for c in clips], args.previews, results,
                          expected_clips=suite.clip_ids)
    return board, page, results


def print_leaderboard(command: str, args, suite, results: list[dict]) -> None:
    """The leaderboard just published, on stdout; every failed run of an adapter on a clip
    on stderr, as `wavebench <command>: failed: ...`."""
    print((args.results / suite.name / "leaderboard.md").read_text())
    for line in describe_failures(results):
        print(f"wavebench {command}: failed: {line}", file=sys.stderr)


def check_timeout(args) -> None:
    if args.timeout is not None and not valid_timeout(args.timeout):
        raise AdapterError(f"--timeout: must be a positive finite number of seconds, got {args.timeout!r}")


def run(args) -> int:
    try:
        check_timeout(args)
        writable_folder(args.results, "--results")
        clips, suite = resolve_source(args)
        adapters = adapters_from(args)
        print(f"wavebench run: suite {suite.name} ({suite.hash}), {len(clips)} clips, "
              f"adapters {', '.join(a.name for a in adapters)}", file=sys.stderr)
        board, page, results = score_and_publish(args, clips, suite, adapters)
    except (ClipError, AdapterError) as exc:
        print(f"wavebench run: {exc}", file=sys.stderr)
        return 2
    print_leaderboard("run", args, suite, results)
    print(f"leaderboard page: {page.resolve()}")
    return 0

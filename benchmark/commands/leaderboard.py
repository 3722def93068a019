"""`wavebench leaderboard`: rebuild leaderboard.json / .md and the page from stored per-clip results."""
from __future__ import annotations

import sys

from ..publish import publish
from ..clip_truth import ClipError
from .run import add_source_arguments, resolve_source


def add_arguments(parser) -> None:
    add_source_arguments(parser)


def run(args) -> int:
    try:
        _, suite = resolve_source(args, render=False)
    except ClipError as exc:
        print(f"wavebench leaderboard: {exc}", file=sys.stderr)
        return 2
    out_dir = args.results / suite.name
    if not (out_dir / "clips").is_dir():
        print(f"wavebench leaderboard: {out_dir}: no scored clips; run `wavebench run` first", file=sys.stderr)
        return 2
    board, page = publish(out_dir, suite.name, suite.hash, expected_clips=suite.clip_ids)
    if not board["rows"]:
        print(f"wavebench leaderboard: {out_dir}: no results for suite hash {suite.hash}", file=sys.stderr)
        return 2
    print((out_dir / "leaderboard.md").read_text())
    print(f"leaderboard page: {page.resolve()}")
    return 0

"""`wavebench regress`: score a suite with the baseline's adapters and fail on a regression.

Exit status: 0 when every metric is within its tolerance (docs/metrics.md), 1 on a
regression, 2 on bad input.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from detector_adapters.registry import AdapterError, Registry

from ..harness import run_adapters
from ..publish import publish
from ..regression import compare
from ..clip_truth import ClipError
from .run import add_source_arguments, resolve_source


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_source_arguments(parser, results_default=Path("out") / "regress")
    parser.add_argument("--baseline", required=True, type=Path, help="a stored leaderboard.json")
    parser.add_argument("--no-run", action="store_true",
                        help="compare the existing <results>/<suite>/leaderboard.json instead of running")
    parser.add_argument("--timeout", type=float, help="per-clip timeout in seconds")
    parser.add_argument("--verbose", action="store_true", help="print every comparison, not only regressions")
    parser.add_argument("--runtime-tolerance", type=float,
                        help="also fail when ms/frame grows by more than this fraction (e.g. 0.5)")
    parser.add_argument("--allow-different-suite", action="store_true",
                        help="compare even when the baseline was scored on another suite hash (other clips, "
                             "scenes, generator or Blender version): a note, not a refusal")


def _refuse_constant(name: str):
    raise ValueError(f"{name} is not a number a leaderboard holds")


def _load_baseline(path: Path) -> dict:
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise ClipError(f"{path}: baseline not found") from None
    except IsADirectoryError:
        raise ClipError(f"{path}: is a folder; give its leaderboard.json") from None
    except OSError as exc:
        raise ClipError(f"{path}: cannot read: {exc.strerror}") from None
    try:
        board = json.loads(data.decode("utf-8"), parse_constant=_refuse_constant)
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise ClipError(f"{path}:{line}: not UTF-8 text (byte {exc.start}); not a leaderboard.json") from None
    except json.JSONDecodeError as exc:
        raise ClipError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg})") from None
    except (ValueError, RecursionError) as exc:
        raise ClipError(f"{path}: not a leaderboard.json ({exc})") from None
    if not isinstance(board, dict) or not isinstance(board.get("rows"), list):
        raise ClipError(f"{path}: key 'rows': not a leaderboard.json")
    return board


def _check_same_suite(args, baseline: dict, suite_hash: str) -> None:
    """A baseline scored on other clips compares nothing like with like: refused, unless asked."""
    if baseline.get("suite_hash") != suite_hash and not args.allow_different_suite:
        raise ClipError(f"{args.baseline}: key 'suite_hash': the baseline was scored on suite hash "
                        f"{baseline.get('suite_hash')}, this suite is {suite_hash} (its clips, scenes, generator "
                        f"or Blender version differ); give --allow-different-suite to compare anyway")


def run(args) -> int:
    try:
        baseline = _load_baseline(args.baseline)
        clips, suite = resolve_source(args)
        _check_same_suite(args, baseline, suite.hash)
        out_dir = args.results / suite.name
        if args.no_run:
            current = _load_baseline(out_dir / "leaderboard.json")
        else:
            registry = Registry()
            adapters = [registry.get(row["adapter"]) for row in baseline["rows"]]
            run_adapters(clips, adapters, out_dir, suite, timeout_s=args.timeout)
            current, _ = publish(out_dir, suite.name, suite.hash)
    except (ClipError, AdapterError) as exc:
        print(f"wavebench regress: {exc}", file=sys.stderr)
        return 2
    if baseline.get("suite_hash") != current.get("suite_hash"):
        print(f"wavebench regress: note: suite hash {current.get('suite_hash')} differs from the baseline's "
              f"{baseline.get('suite_hash')} (the suite or the generator changed)", file=sys.stderr)
    findings = compare(baseline, current, args.runtime_tolerance)
    regressions = [f for f in findings if f.regressed]
    changed = [f for f in findings if f.changed and not f.regressed]
    for finding in findings if args.verbose else [f for f in findings if f.regressed or f.changed]:
        print(finding.line())
    print(f"wavebench regress: {len(regressions)} regression(s) in {len(findings)} comparisons "
          f"against {args.baseline}" + (f"; {len(changed)} change(s) beyond the tolerance but within the "
                                        f"baseline's 95 % interval (not flagged)" if changed else ""))
    return 1 if regressions else 0

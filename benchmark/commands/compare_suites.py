"""`wavebench compare-suites SYN REAL`: rank correlation of the adapters' scores, synthetic vs real.

    wavebench compare-suites kth-like real-kth-ps --metric dr

SYN and REAL are scored results folders: a suite name under --results, or a folder path
holding leaderboard.json. Writes <SYN>/sim-vs-real-<REAL suite>.json / .md and rewrites
<SYN>/index.html to show it (benchmark/sim_real.py).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from .. import page, sim_real
from ..metrics import CLIP_RATES
from ..stats import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED


def add_arguments(parser) -> None:
    parser.add_argument("synthetic", help="synthetic suite: a name under --results or a results folder")
    parser.add_argument("real", help="real suite: a name under --results or a results folder")
    parser.add_argument("--results", type=Path, default=Path("results"), help="parent of the suites' folders")
    parser.add_argument("--metric", default=sim_real.DEFAULT_METRIC, choices=list(CLIP_RATES),
                        help=f"the clip rate to rank by (default {sim_real.DEFAULT_METRIC}; another metric writes its own files)")
    parser.add_argument("--seed", type=int, default=BOOTSTRAP_SEED, help=f"bootstrap seed (default {BOOTSTRAP_SEED})")
    parser.add_argument("--resamples", type=int, default=BOOTSTRAP_RESAMPLES,
                        help=f"bootstrap resamples (default {BOOTSTRAP_RESAMPLES})")


def folder(name: str, results: Path) -> Path:
    path = Path(name)
    return path if (path / "leaderboard.json").is_file() else results / name


def run(args) -> int:
    syn_dir = folder(args.synthetic, args.results)
    try:
        comparison = sim_real.compare(syn_dir, folder(args.real, args.results), args.metric,
                                      seed=args.seed, resamples=args.resamples)
    except sim_real.CompareError as exc:
        print(f"wavebench compare-suites: {exc}", file=sys.stderr)
        return 2
    path = sim_real.write(comparison, syn_dir)
    page_path = page.write_page(json.loads((syn_dir / "leaderboard.json").read_text()), syn_dir)
    print(sim_real.markdown(comparison))
    print(f"written: {path}, {path.with_suffix('.md')}; page: {page_path}")
    return 0

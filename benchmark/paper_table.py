"""The reproduction table: scored paper-analogue suites next to the paper's Tables II-IV.

    python -m benchmark.paper_table --adapters reference_cpp_paper,reference_cpp_original

Reads results/<suite>/leaderboard.json (written by `wavebench run`) and each suite's
`paper:` block (scenes/suites/<suite>.yaml); prints a Markdown table.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from suites.loader import suite_path
from generator.spec_errors import load_yaml

DEFAULT_SUITES = ("kth-like-mini", "arg-like-mini", "uav-trials-mini")


def percent(value) -> str:
    return "n/a" if value is None else f"{100 * value:.1f} %"


def table_rows(suite: str, results: Path, adapters: list[str]) -> list[str]:
    paper = load_yaml(suite_path(suite)).data.get("paper") or {}
    board_path = results / suite / "leaderboard.json"
    if not board_path.is_file():
        return [f"| {suite} | (not scored: no {board_path}) | | | | | | |"]
    board = json.loads(board_path.read_text())
    rows = {row["adapter"]: row for row in board["rows"]}
    if not paper:
        lines = []
    elif "success_rate" in paper:
        lines = [f"| {suite} | paper (Table IV, {paper['trials']} trials; never drawn to a false positive) | "
                 f"| | | | {percent(paper['success_rate'])} | |"]
    else:
        lines = [f"| {suite} | paper ({paper['dataset']}, {paper['clips_per_action']} clips/action) | "
                 f"{percent(paper['detection_rate'])} | {percent(paper['fdr_wave'])} | {percent(paper['miss_rate'])} | "
                 f"{percent(paper['fdr_walk'])} / {percent(paper['fdr_run'])} | | |"]
    for name in adapters:
        row = rows.get(name)
        if row is None:
            lines.append(f"| {suite} | {name}: not in the leaderboard | | | | | | |")
            continue
        m = row["metrics"]
        walk = (m.get("table3") or {}).get("walk", {})
        run = (m.get("table3") or {}).get("run", {})
        lines.append(
            f"| {suite} | {name} ({m['signal_clips']} wave, {m['no_signal_clips']} other) | {percent(m['dr'])} | "
            f"{percent(m['fdr'])} | {percent(m['mr'])} | {percent(walk.get('fdr'))} / {percent(run.get('fdr'))} | "
            f"{percent(m.get('trial_success'))} | {m.get('trial_mean_tries') or 'n/a'} |")
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmark.paper_table", description=__doc__.splitlines()[0])
    parser.add_argument("--suites", default=",".join(DEFAULT_SUITES))
    parser.add_argument("--adapters", default="reference_cpp_paper,reference_cpp_original")
    parser.add_argument("--results", type=Path, default=Path("results"))
    args = parser.parse_args(argv)
    print("| suite | detector | DR (wave) | FDR (wave) | MR (wave) | FDR walk / run | trial success | mean tries |")
    print("|---|---|---|---|---|---|---|---|")
    for suite in args.suites.split(","):
        for line in table_rows(suite, args.results, args.adapters.split(",")):
            print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())

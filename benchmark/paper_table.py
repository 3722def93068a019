"""The reproduction table: scored paper-analogue suites next to the paper's Tables II-IV.

    python -m benchmark.paper_table --adapters reference_cpp_paper,reference_cpp_original

Reads results/<suite>/leaderboard.json (written by `wavebench run`) and each suite's
`paper:` block (scenes/suites/<suite>.yaml); prints a Markdown table.

Table IV next to clips without a retry leg: the paper's 81.8 % counts a trial found after one
more traversal as a success, a clip here ends after the first waving leg. The table also
gives the paper's first-try success, from each clip's `paper_tries` / `paper_outcome` tags
(a trial found in try 1, or a trial without a subject never drawn to a false positive), and
per adapter the trials whose outcome agrees with the paper's first try.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from benchmark.results import load_clip_results
from clipformat.yaml_loader import load_yaml
from suites.loader import suite_path

DEFAULT_SUITES = ("kth-like-mini", "arg-like-mini", "uav-trials-mini")


def percent(value) -> str:
    return "n/a" if value is None else f"{100 * value:.1f} %"


def paper_first_try(clips: list) -> dict[str, bool]:
    """Per clip id: whether the paper's trial succeeded in its first try."""
    out = {}
    for clip in clips:
        tags = clip.get("tags") or {} if isinstance(clip, dict) else {}
        if "paper_outcome" in tags:
            out[clip["id"]] = tags["paper_outcome"] == "Success" and tags.get("paper_tries") in (1, None)
    return out


def paper_success(clips: list) -> dict[str, bool]:
    """Per clip id: whether the paper's trial succeeded (Table IV, one retry allowed)."""
    return {clip["id"]: clip["tags"]["paper_outcome"] == "Success" for clip in clips
            if isinstance(clip, dict) and "paper_outcome" in (clip.get("tags") or {})}


def first_try_agreement(out_dir: Path, adapter: str, suite_hash: str, first_try: dict[str, bool]) -> str:
    """'k/n': trials where the adapter's outcome (success or not) is the paper's first try's."""
    outcomes = {r["clip_id"]: (r["score"].get("trial") or {}).get("outcome") == "success"
                for r in load_clip_results(out_dir) if r["adapter"] == adapter and r["suite_hash"] == suite_hash}
    shared = [clip for clip in first_try if clip in outcomes]
    return f"{sum(outcomes[c] == first_try[c] for c in shared)}/{len(shared)}" if shared else "n/a"


def table_rows(suite: str, results: Path, adapters: list[str]) -> list[str]:
    document = load_yaml(suite_path(suite)).data
    paper = document.get("paper") or {}
    first_try = paper_first_try(document.get("clips") or [])
    board_path = results / suite / "leaderboard.json"
    if not board_path.is_file():
        return [f"| {suite} | (not scored: no {board_path}) | | | | | | | |"]
    board = json.loads(board_path.read_text())
    if board.get("missing_clips"):
        return partial_rows(suite, board, document.get("clips") or [], first_try, results, adapters)
    if not paper:
        lines = []
    elif "success_rate" in paper:
        lines = [f"| {suite} | paper (Table IV, {paper['trials']} trials, one retry allowed; never drawn to a "
                 f"false positive) | | | | | {percent(paper['success_rate'])} | | |"]
        if first_try:
            found = sum(first_try.values())
            lines.append(f"| {suite} | paper, first try only (what a clip without a retry leg shows) | | | | | "
                         f"{percent(found / len(first_try))} ({found}/{len(first_try)}) | 1 | |")
    else:
        lines = [f"| {suite} | paper ({paper['dataset']}, {paper['clips_per_action']} clips/action) | "
                 f"{percent(paper['detection_rate'])} | {percent(paper['fdr_wave'])} | {percent(paper['miss_rate'])} | "
                 f"{percent(paper['fdr_walk'])} / {percent(paper['fdr_run'])} | | | |"]
    return lines + adapter_lines(suite, suite, board, adapters, results, first_try)


def adapter_lines(label: str, suite: str, board: dict, adapters: list[str], results: Path,
                  first_try: dict[str, bool]) -> list[str]:
    """One row per adapter named: its rates on the board, and its agreement with the paper's first tries."""
    rows = {row["adapter"]: row for row in board["rows"]}
    lines = []
    for name in adapters:
        row = rows.get(name)
        if row is None:
            lines.append(f"| {label} | {name}: not in the leaderboard | | | | | | | |")
            continue
        m = row["metrics"]
        walk = (m.get("table3") or {}).get("walk", {})
        run = (m.get("table3") or {}).get("run", {})
        lines.append(
            f"| {label} | {name} ({m['signal_clips']} wave, {m['no_signal_clips']} other) | {percent(m['dr'])} | "
            f"{percent(m['fdr'])} | {percent(m['mr'])} | {percent(walk.get('fdr'))} / {percent(run.get('fdr'))} | "
            f"{percent(m.get('trial_success'))} | {m.get('trial_mean_tries') or 'n/a'} | "
            f"{first_try_agreement(results / suite, name, board['suite_hash'], first_try) if first_try else ''} |")
    return lines


def partial_rows(suite: str, board: dict, clips: list, first_try: dict, results: Path, adapters: list[str]) -> list[str]:
    """A suite scored in parts: the paper's outcomes on the scored trials only, never its total."""
    scored = board["clips"]
    label = f"{suite} (partial: {len(scored)} of {len(scored) + len(board['missing_clips'])} clips)"
    success = {c: ok for c, ok in paper_success(clips).items() if c in scored}
    first = {c: ok for c, ok in first_try.items() if c in scored}
    lines = []
    if success:
        lines.append(f"| {label} | paper, Table IV on these {len(success)} trials (one retry allowed) | | | | | "
                     f"{percent(sum(success.values()) / len(success))} ({sum(success.values())}/{len(success)}) | | |")
        lines.append(f"| {label} | paper, first try only, these trials | | | | | "
                     f"{percent(sum(first.values()) / len(first))} ({sum(first.values())}/{len(first)}) | 1 | |")
    return lines + adapter_lines(label, suite, board, adapters, results, first)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmark.paper_table", description=__doc__.splitlines()[0])
    parser.add_argument("--suites", default=",".join(DEFAULT_SUITES))
    parser.add_argument("--adapters", default="reference_cpp_paper,reference_cpp_original")
    parser.add_argument("--results", type=Path, default=Path("results"))
    args = parser.parse_args(argv)
    print("| suite | detector | DR (wave) | FDR (wave) | MR (wave) | FDR walk / run | trial success | mean tries "
          "| trials agreeing with the paper's first try |")
    print("|---|---|---|---|---|---|---|---|---|")
    for suite in args.suites.split(","):
        for line in table_rows(suite, args.results, args.adapters.split(",")):
            print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""After a run: leaderboard.json / .md, clip previews and the HTML page of a results folder.

Only results the harness recorded in the folder's ledger count (benchmark/results.py);
any other file under clips/ is left out and named on stderr. A preview that cannot be
drawn is left out with one line; it never stops the leaderboard. The previous leaderboard
files stay in place until each new one is complete and renamed over it.
"""
from __future__ import annotations

import sys
from pathlib import Path

from . import leaderboard, page
from .previews import write_preview
from .results import LEDGER, clip_result_path, load_clip_results, restore_result
from .clip_truth import ClipTruth

DEFAULT_MAX_PREVIEWS = 24


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _previews(out_dir: Path, board: dict, results: list[dict], suite_hash: str,
              truths: list[ClipTruth]) -> None:
    status = {(r["adapter"], r["clip_id"]): r["status"] == "ok" for r in results if r["suite_hash"] == suite_hash}
    for truth in truths:
        rows = [(row["adapter"], leaderboard.display_name(row), status.get((row["adapter"], truth.clip_id), False))
                for row in board["rows"]]
        try:
            write_preview(out_dir, truth, rows)
        except Exception as exc:  # a preview is an illustration: its failure costs that image only
            _log(f"wavebench: preview of clip {truth.clip_id} left out: {type(exc).__name__}: {exc}")


def _names(out_dir: Path, paths: list[Path]) -> str:
    return ", ".join(str(p.relative_to(out_dir)) for p in paths[:5]) + (", ..." if len(paths) > 5 else "")


def recorded_results(out_dir: Path, fresh: list[dict] | None = None) -> list[dict]:
    """The results the ledger vouches for. `fresh`: this run's results, in memory; one whose
    file was changed after the harness wrote it is written back (and named)."""
    left_out: list[Path] = []
    results = load_clip_results(out_dir, left_out)
    by_path = {clip_result_path(out_dir, r["adapter"], r["clip_id"]): r for r in fresh or [] if r}
    restored = [path for path in left_out if path in by_path]
    for path in restored:
        restore_result(out_dir, by_path[path])
    if restored:
        _log(f"wavebench: restored {len(restored)} result file(s) of this run that were changed after the "
             f"harness wrote them: {_names(out_dir, restored)}")
        results = load_clip_results(out_dir)
    foreign = [path for path in left_out if path not in by_path]
    if foreign:
        _log(f"wavebench: left out {len(foreign)} result file(s) the harness did not write (not in "
             f"{out_dir / LEDGER}, or changed since): {_names(out_dir, foreign)}")
    return results


def publish(out_dir: Path, suite_name: str, suite_hash: str, truths: list[ClipTruth] | None = None,
            max_previews: int = DEFAULT_MAX_PREVIEWS, fresh: list[dict] | None = None,
            expected_clips: tuple[str, ...] = ()) -> tuple[dict, Path]:
    """Rebuild the leaderboard from every recorded per-clip result in `out_dir` (`fresh`: this
    run's results, see recorded_results); previews when clips are given. `expected_clips`: the
    suite's clip ids, so that a board of a suite scored in parts names the clips it lacks."""
    out_dir = Path(out_dir)
    results = recorded_results(out_dir, fresh)
    board = leaderboard.build(results, suite_name, suite_hash, expected_clips)
    if truths:
        _previews(out_dir, board, results, suite_hash, truths[:max_previews])
        page.copy_videos(out_dir, truths)  # videos/<clip>.mp4, linked from the per-clip table
    page_path = page.write_page(board, out_dir)
    leaderboard.write(board, out_dir)  # last: its presence means the folder is complete
    return board, page_path

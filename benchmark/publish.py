"""After a run: leaderboard.json / .md, clip previews and the HTML page of a results folder."""
from __future__ import annotations

from pathlib import Path

from . import leaderboard, report
from .previews import write_preview
from .results import load_clip_results
from .truth import ClipTruth

DEFAULT_MAX_PREVIEWS = 24


def publish(out_dir: Path, suite_name: str, suite_hash: str, truths: list[ClipTruth] | None = None,
            max_previews: int = DEFAULT_MAX_PREVIEWS) -> tuple[dict, Path]:
    """Rebuild the leaderboard from every per-clip result in `out_dir`; previews when clips are given."""
    results = load_clip_results(out_dir)
    board = leaderboard.build(results, suite_name, suite_hash)
    if truths:
        status = {(r["adapter"], r["clip_id"]): r["status"] == "ok" for r in results if r["suite_hash"] == suite_hash}
        for truth in truths[:max_previews]:
            rows = [(row["adapter"], leaderboard.display_name(row), status.get((row["adapter"], truth.clip_id), False))
                    for row in board["rows"]]
            write_preview(out_dir, truth, rows)
        report.copy_videos(out_dir, truths)  # videos/<clip>.mp4, linked from the per-clip table
    page = report.write_page(board, out_dir)
    leaderboard.write(board, out_dir)  # last: its presence means the folder is complete
    return board, page

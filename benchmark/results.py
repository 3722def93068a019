"""The results folder of one suite (docs/metrics.md, "Results layout").

    results/<suite>/
      clips/<adapter>/<clip_id>.json          per-clip, per-adapter score, status and stamps
      detections/<adapter>/<clip_id>.jsonl.gz the adapter's raw stdout (re-scoring, previews)
      previews/<clip_id>.jpg                  frames with ground truth and each adapter's boxes
      plots/*.png                             the page's plots
      leaderboard.json, leaderboard.md        written last, from the per-clip files
      index.html                              the static page

Every file is written to a temporary name and renamed, so a half-written result never
looks complete.
"""
from __future__ import annotations

import gzip
import json
import os
from pathlib import Path

RESULT_SCHEMA = "wavebench-result/1"


def atomic_write_bytes(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def atomic_write_json(path: Path, data) -> None:
    atomic_write_bytes(path, (json.dumps(data, indent=1, sort_keys=True) + "\n").encode())


def clip_result_path(out_dir: Path, adapter: str, clip_id: str) -> Path:
    return out_dir / "clips" / adapter / f"{clip_id}.json"


def detections_path(out_dir: Path, adapter: str, clip_id: str) -> Path:
    return out_dir / "detections" / adapter / f"{clip_id}.jsonl.gz"


def write_detections(out_dir: Path, adapter: str, clip_id: str, raw: bytes) -> None:
    atomic_write_bytes(detections_path(out_dir, adapter, clip_id), gzip.compress(raw, mtime=0))


def read_detection_lines(out_dir: Path, adapter: str, clip_id: str) -> list[str] | None:
    path = detections_path(out_dir, adapter, clip_id)
    if not path.exists():
        return None
    return gzip.decompress(path.read_bytes()).decode("utf-8", "replace").splitlines()


def load_clip_results(out_dir: Path) -> list[dict]:
    """Every per-clip result in the folder, in (adapter, clip) order."""
    out = []
    for path in sorted((Path(out_dir) / "clips").glob("*/*.json")):
        data = json.loads(path.read_text())
        if data.get("schema") == RESULT_SCHEMA:
            out.append(data)
    return out

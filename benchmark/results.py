"""The results folder of one suite (docs/metrics.md, "Results layout").

    results/<suite>/
      clips/<adapter>/<clip_id>.json          per-clip, per-adapter score, status and stamps
      detections/<adapter>/<clip_id>.jsonl.gz the adapter's raw stdout (re-scoring, previews)
      ledger.json                             what the harness wrote: sha256 of each of the two
      previews/<clip_id>.jpg                  frames with ground truth and each adapter's boxes
      plots/*.png                             the page's plots
      leaderboard.json, leaderboard.md        written last, from the per-clip files
      index.html                              the static page

Every file is written to a temporary name and renamed, so a half-written result never
looks complete. Adapter names, clip ids and suite names are path components: they must
match SAFE_NAME (no '/', no '..'), checked here as well as where they are read.

The ledger: the harness records the sha256 of every result and detections file it writes
for an adapter it ran (`Ledger.record`, after the file is in place). Leaderboards are built
only from recorded files whose content still matches (`load_clip_results`); a file an
adapter (or anyone) dropped into clips/, or changed, is left out and named. Folders
scored before the ledger existed are adopted once, by hand: `python -m benchmark.results
adopt results/<suite>` records the files as they are.
"""
from __future__ import annotations

import fcntl
import gzip
import hashlib
import json
import sys
import threading
from contextlib import contextmanager
from pathlib import Path

from clipformat.files import atomic_write_bytes, atomic_write_json
from clipformat.names import SAFE_NAME

RESULT_SCHEMA = "wavebench-result/1"
LEDGER_SCHEMA = "wavebench-ledger/1"
LEDGER = "ledger.json"


def check_name(value: str, what: str) -> str:
    """`value` when it is a safe path component; ValueError otherwise."""
    if not isinstance(value, str) or not SAFE_NAME.match(value):
        raise ValueError(f"{what} must be letters, digits, '.', '_' or '-' (no '/' or '..'), got {value!r}")
    return value


def clip_result_path(out_dir: Path, adapter: str, clip_id: str) -> Path:
    return out_dir / "clips" / check_name(adapter, "adapter name") / f"{check_name(clip_id, 'clip id')}.json"


def detections_path(out_dir: Path, adapter: str, clip_id: str) -> Path:
    return out_dir / "detections" / check_name(adapter, "adapter name") / f"{check_name(clip_id, 'clip id')}.jsonl.gz"


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _entry_key(adapter: str, clip_id: str) -> str:
    return f"{adapter}/{clip_id}"


class Ledger:
    """results/<suite>/ledger.json: {"adapter/clip_id": {"result": sha256, "detections": sha256|None}}.

    Updated under a thread lock and a file lock (two runs may share a results folder)."""

    _threads = threading.Lock()

    def __init__(self, out_dir: Path):
        self.path = Path(out_dir) / LEDGER

    @contextmanager
    def _locked(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._threads, open(self.path.with_name(LEDGER + ".lock"), "a") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    def entries(self) -> dict:
        try:
            data = json.loads(self.path.read_bytes())
        except (FileNotFoundError, json.JSONDecodeError, UnicodeDecodeError):
            return {}
        ok = isinstance(data, dict) and data.get("schema") == LEDGER_SCHEMA and isinstance(data.get("results"), dict)
        return data["results"] if ok else {}

    def record(self, adapter: str, clip_id: str, result: bytes, detections: bytes | None) -> None:
        self._update(_entry_key(adapter, clip_id), result=_sha256(result),
                     detections=None if detections is None else _sha256(detections))

    def record_result(self, adapter: str, clip_id: str, result: bytes) -> None:
        """Record a result file anew, keeping the entry's detections checksum."""
        self._update(_entry_key(adapter, clip_id), result=_sha256(result))

    def _update(self, key: str, **fields) -> None:
        with self._locked():
            entries = self.entries()
            entries[key] = {"detections": None, **(entries.get(key) or {}), **fields}
            atomic_write_json(self.path, {"schema": LEDGER_SCHEMA, "results": entries})


def result_bytes(data: dict) -> bytes:
    return (json.dumps(data, indent=1, sort_keys=True) + "\n").encode()


def write_result(out_dir: Path, result: dict, raw_output: bytes | None) -> None:
    """Write one adapter's result (and raw stdout) for one clip and record both in the ledger."""
    adapter, clip_id = result["adapter"], result["clip_id"]
    detections = gzip.compress(raw_output, compresslevel=6, mtime=0) if raw_output else None  # 6: 4x faster than 9 for 4 % more bytes
    if detections is not None:
        atomic_write_bytes(detections_path(out_dir, adapter, clip_id), detections)
    else:
        detections_path(out_dir, adapter, clip_id).unlink(missing_ok=True)
    data = result_bytes(result)
    atomic_write_bytes(clip_result_path(out_dir, adapter, clip_id), data)
    Ledger(out_dir).record(adapter, clip_id, data, detections)


def restore_result(out_dir: Path, result: dict) -> None:
    """Write back a result of the current run whose file was changed after it was written."""
    data = result_bytes(result)
    atomic_write_bytes(clip_result_path(out_dir, result["adapter"], result["clip_id"]), data)
    Ledger(out_dir).record_result(result["adapter"], result["clip_id"], data)


def read_detection_lines(out_dir: Path, adapter: str, clip_id: str) -> list[str] | None:
    """The stored raw stdout, when the ledger records this very file; else None."""
    path = detections_path(out_dir, adapter, clip_id)
    entry = Ledger(out_dir).entries().get(_entry_key(adapter, clip_id)) or {}
    if not path.exists() or entry.get("detections") is None:
        return None
    data = path.read_bytes()
    if _sha256(data) != entry["detections"]:
        return None
    return gzip.decompress(data).decode("utf-8", "replace").splitlines()


def _recorded_result(path: Path, entries: dict) -> dict | None:
    """The result in `path` when the ledger records its exact bytes under its own name."""
    key = _entry_key(path.parent.name, path.stem)
    try:
        data = path.read_bytes()
    except OSError:  # a folder or an unreadable file under a result's name
        return None
    if (entries.get(key) or {}).get("result") != _sha256(data):
        return None
    result = json.loads(data)
    if not isinstance(result, dict) or result.get("schema") != RESULT_SCHEMA or _entry_key(result.get("adapter"), result.get("clip_id")) != key:
        return None
    return result


def load_clip_results(out_dir: Path, left_out: list | None = None) -> list[dict]:
    """Every per-clip result the ledger records, in (adapter, clip) order; the paths of the
    others are appended to `left_out` when given."""
    entries = Ledger(out_dir).entries()
    out = []
    for path in sorted((Path(out_dir) / "clips").glob("*/*.json")):
        result = _recorded_result(path, entries)
        if result is not None:
            out.append(result)
        elif left_out is not None:
            left_out.append(path)
    return out


def adopt(out_dir: Path) -> int:
    """Record every result file of `out_dir` as it is now (for folders scored before the
    ledger); returns how many were added. A deliberate step, never done by a run."""
    ledger = Ledger(out_dir)
    added = 0
    for path in sorted((Path(out_dir) / "clips").glob("*/*.json")):
        adapter, clip_id = path.parent.name, path.stem
        if _entry_key(adapter, clip_id) in ledger.entries():
            continue
        detections = detections_path(out_dir, adapter, clip_id)
        ledger.record(adapter, clip_id, path.read_bytes(), detections.read_bytes() if detections.exists() else None)
        added += 1
    return added


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] != "adopt":
        sys.exit("usage: python -m benchmark.results adopt results/<suite>")
    print(f"{sys.argv[2]}: {adopt(Path(sys.argv[2]))} result file(s) recorded in {LEDGER}")

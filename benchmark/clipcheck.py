"""Checking a clip folder before it is reused or scored, and the checksums of its files.

`clip_problem` says why a folder with COMPLETE cannot be used as it is: COMPLETE or
annotations.json unreadable, annotations.json not the one COMPLETE names (sha256), not
JSON, or its `num_frames` not what COMPLETE says; frames/ not exactly 000000.png up to
num_frames - 1; a file that differs from the checksums recorded for the folder.

Checksums ("sums": {"annotations.json": sha256, "frames/000000.png": sha256, ...}) are
recorded next to the folder, in `<folder>.sums.json` (a harness file: the generator's
folder format is untouched). The render cache records them when a clip is rendered, or the
first time an older clip passes the other checks; a folder without that file (a `--clips`
folder) is summed when a run starts. Every adapter's copy of the frames is checked
against them (benchmark/sandbox.py), so a clip changed during a run is never scored.
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from .results import atomic_write_json

SUMS_SUFFIX = ".sums.json"
SUMS_SCHEMA = "wavebench-sums/1"
ANNOTATIONS = "annotations.json"


def sha256_file(path: Path) -> str:
    with open(path, "rb") as handle:
        return hashlib.file_digest(handle, "sha256").hexdigest()


def frame_name(index: int) -> str:
    return f"frames/{index:06d}.png"


def sums_path(folder: Path) -> Path:
    return folder.with_name(folder.name + SUMS_SUFFIX)


def _read_json(path: Path, what: str):
    """(data, None) or (None, why it cannot be read)."""
    try:
        return json.loads(path.read_bytes()), None
    except FileNotFoundError:
        return None, f"{what} is missing"
    except (OSError, UnicodeDecodeError) as exc:
        return None, f"{what} cannot be read ({exc})"
    except json.JSONDecodeError as exc:
        return None, f"{what} is not valid JSON (line {exc.lineno}: {exc.msg}; truncated?)"


def _annotations_problem(folder: Path, complete: dict) -> tuple[int | None, str | None]:
    """(num_frames, None) when annotations.json is whole, else (None, why)."""
    path = folder / ANNOTATIONS
    expected = complete.get("annotations_sha256")
    if expected and path.is_file() and sha256_file(path) != expected:
        return None, f"{ANNOTATIONS} does not match the sha256 in COMPLETE (changed or truncated)"
    annotations, why = _read_json(path, ANNOTATIONS)
    if why:
        return None, why
    num_frames = annotations.get("num_frames") if isinstance(annotations, dict) else None
    if not isinstance(num_frames, int) or isinstance(num_frames, bool) or num_frames < 1:
        return None, f"{ANNOTATIONS}: key 'num_frames' is not a positive integer"
    if complete.get("frames") not in (None, num_frames):
        return None, f"COMPLETE says {complete['frames']} frames, {ANNOTATIONS} says {num_frames}"
    return num_frames, None


def _frames_problem(folder: Path, num_frames: int) -> str | None:
    frames_dir = folder / "frames"
    present = {f"frames/{n}" for n in os.listdir(frames_dir) if n.endswith(".png")} if frames_dir.is_dir() else set()
    expected = {frame_name(i) for i in range(num_frames)}
    missing, extra = sorted(expected - present), sorted(present - expected)
    if missing:
        return (f"frames/ holds {len(present)} frames, {ANNOTATIONS} says {num_frames} "
                f"(missing {', '.join(missing[:3])}{', ...' if len(missing) > 3 else ''})")
    if extra:
        return f"frames/ holds frames {ANNOTATIONS} does not list ({', '.join(extra[:3])})"
    return None


def structure_problem(folder: Path) -> str | None:
    """Why the folder is not a whole clip (without checksums), or None."""
    complete, why = _read_json(folder / "COMPLETE", "COMPLETE")
    if why:
        return why
    if not isinstance(complete, dict):
        return "COMPLETE is not a JSON object"
    num_frames, why = _annotations_problem(folder, complete)
    return why or _frames_problem(folder, num_frames)


def compute_sums(folder: Path) -> dict[str, str]:
    names = [ANNOTATIONS] + sorted(f"frames/{n}" for n in os.listdir(folder / "frames") if n.endswith(".png"))
    return {name: sha256_file(folder / name) for name in names}


def recorded_sums(folder: Path) -> dict[str, str] | None:
    """The sums recorded next to the folder; None when there are none (or they are unreadable)."""
    data, why = _read_json(sums_path(folder), "sums")
    if why or not isinstance(data, dict) or data.get("schema") != SUMS_SCHEMA or not isinstance(data.get("files"), dict):
        return None
    return data["files"]


def record_sums(folder: Path, sums: dict[str, str] | None = None) -> dict[str, str]:
    sums = sums or compute_sums(folder)
    atomic_write_json(sums_path(folder), {"schema": SUMS_SCHEMA, "files": sums})
    return sums


def sums_problem(expected: dict[str, str], actual: dict[str, str]) -> str | None:
    changed = sorted(name for name in expected.keys() | actual.keys() if expected.get(name) != actual.get(name))
    if not changed:
        return None
    return f"{len(changed)} file(s) differ from the checksums recorded for the clip ({', '.join(changed[:3])})"


def clip_problem(folder: Path) -> str | None:
    """Why a clip folder cannot be reused or scored as it is, or None (docstring above)."""
    why = structure_problem(folder)
    if why:
        return why
    expected = recorded_sums(folder)
    return sums_problem(expected, compute_sums(folder)) if expected is not None else None


def checked_sums(folder: Path, record: bool = False) -> dict[str, str]:
    """The folder's sums after clip_problem passed: the recorded ones, else computed now
    (and recorded when `record`: trust on first check, for cache folders only)."""
    expected = recorded_sums(folder)
    if expected is not None:
        return expected
    return record_sums(folder) if record else compute_sums(folder)

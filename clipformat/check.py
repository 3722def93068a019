"""Checking a clip folder before it is reused or scored, and the checksums of its files.

A folder without COMPLETE is an unfinished clip and is never used (``is_complete``).
``read_annotations`` reads a finished clip's annotations.json after the checks of COMPLETE
and of the annotations themselves, raising ``ClipFolderError``: COMPLETE or annotations.json
unreadable, annotations.json not the one COMPLETE names (sha256), not JSON, of another
`format` than FORMAT, or its `num_frames` not what COMPLETE says. `clip_problem` adds the
folder's checks to those: frames/ not exactly 000000.png up to num_frames - 1; a file that
differs from the checksums recorded for the folder.

Checksums ("sums": {"annotations.json": sha256, "frames/000000.png": sha256, ...}) are
recorded next to the folder, in `<folder>.sums.json` (a harness file: the generator's
folder format is untouched). The render cache records them when a clip is rendered, or the
first time an older clip passes the other checks; a folder without that file (a `--clips`
folder) is summed when a run starts. Every adapter's copy of the frames is checked
against them (benchmark/sandbox.py), so a clip changed during a run is never scored.
"""
from __future__ import annotations

import gc
import hashlib
import os
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import orjson

from .files import atomic_write_json

FORMAT = "wavebench-clip/1"  # annotations.json `format`: the one this package reads and writes
SUMS_SUFFIX = ".sums.json"
SUMS_SCHEMA = "wavebench-sums/1"
ANNOTATIONS = "annotations.json"
COMPLETE = "COMPLETE"


class ClipFolderError(ValueError):
    """A clip folder that cannot be read: `folder` and `problem`, what is wrong with it."""

    def __init__(self, folder: Path, problem: str):
        self.folder, self.problem = folder, problem
        super().__init__(f"{folder}: {problem}")


def sha256_file(path: Path | str, dir_fd: int | None = None) -> str:
    """Plain os.open/os.read: a suite's many small frame files make per-file overhead count.
    With `dir_fd`, `path` is a name inside that open folder (no path walk per file)."""
    digest = hashlib.sha256()
    fd = os.open(path, os.O_RDONLY, dir_fd=dir_fd)
    try:
        while chunk := os.read(fd, 1 << 20):
            digest.update(chunk)
    finally:
        os.close(fd)
    return digest.hexdigest()


def frame_name(index: int) -> str:
    return f"frames/{index:06d}.png"


def sums_path(folder: Path) -> Path:
    return folder.with_name(folder.name + SUMS_SUFFIX)


def _read_bytes(path: Path, what: str) -> tuple[bytes | None, str | None]:
    """(content, None) or (None, why it cannot be read)."""
    try:
        return path.read_bytes(), None
    except FileNotFoundError:
        return None, f"{what} is missing"
    except OSError as exc:
        return None, f"{what} cannot be read ({exc})"


@contextmanager
def paused_gc():
    """Python's cycle collector off while cycle-free objects are made by the million (parsed
    JSON, per-frame truth): each collection would walk every object alive, and on a suite's
    annotations that cost 15x the parse itself."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def _parse_json(data: bytes, what: str):
    """(value, None) or (None, why not). Strict JSON (no NaN), as the clip format is written;
    orjson because a suite's annotations are tens of MB that every run parses."""
    try:
        with paused_gc():
            return orjson.loads(data), None
    except orjson.JSONDecodeError as exc:
        return None, f"{what} is not valid JSON (line {exc.lineno}: {exc.msg}; truncated?)"


def _read_json(path: Path, what: str):
    """(data, None) or (None, why it cannot be read)."""
    data, why = _read_bytes(path, what)
    return (None, why) if why else _parse_json(data, what)


def _annotations_problem(folder: Path, complete: dict) -> tuple[dict | None, str | None]:
    """(the parsed annotations, None) when annotations.json is whole, else (None, why)."""
    data, why = _read_bytes(folder / ANNOTATIONS, ANNOTATIONS)
    if why:
        return None, why
    expected = complete.get("annotations_sha256")
    if expected and hashlib.sha256(data).hexdigest() != expected:
        return None, f"{ANNOTATIONS} does not match the sha256 in COMPLETE (changed or truncated)"
    annotations, why = _parse_json(data, ANNOTATIONS)
    if why:
        return None, why
    if not isinstance(annotations, dict) or annotations.get("format") != FORMAT:
        found = annotations.get("format") if isinstance(annotations, dict) else None
        return None, f"{ANNOTATIONS}: key 'format' is {found!r}, not {FORMAT!r} (a format this reader does not know)"
    num_frames = annotations.get("num_frames")
    if not isinstance(num_frames, int) or isinstance(num_frames, bool) or num_frames < 1:
        return None, f"{ANNOTATIONS}: key 'num_frames' is not a positive integer"
    if complete.get("frames") not in (None, num_frames):
        return None, f"COMPLETE says {complete['frames']} frames, {ANNOTATIONS} says {num_frames}"
    return annotations, None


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


def is_complete(folder: Path) -> bool:
    """Whether the clip was finished; only clip_problem or read_annotations say it is whole."""
    return (folder / COMPLETE).is_file()


def _complete_problem(folder: Path) -> tuple[dict | None, str | None]:
    """(COMPLETE's content, None), else (None, why not)."""
    if not is_complete(folder):
        return None, "no COMPLETE marker; an unfinished clip is never used"
    complete, why = _read_json(folder / COMPLETE, COMPLETE)
    if why:
        return None, why
    if not isinstance(complete, dict):
        return None, "COMPLETE is not a JSON object"
    return complete, None


def _found_or_raise(folder: Path, found: tuple[dict | None, str | None]) -> dict:
    """The value of a (value, why not) pair; raises ClipFolderError(folder, why) when there is a why."""
    value, why = found
    if why:
        raise ClipFolderError(folder, why)
    return value


def read_complete(folder: Path) -> dict:
    """COMPLETE's content (frames, annotations_sha256); raises ClipFolderError."""
    return _found_or_raise(folder, _complete_problem(folder))


def _checked_annotations(folder: Path) -> tuple[dict | None, str | None]:
    complete, why = _complete_problem(folder)
    return (None, why) if why else _annotations_problem(folder, complete)


def read_annotations(folder: Path) -> dict:
    """The parsed annotations.json of a finished clip, checked against COMPLETE (module
    docstring); raises ClipFolderError. The frames are not looked at: clip_problem does that."""
    return _found_or_raise(folder, _checked_annotations(folder))


def _checked_structure(folder: Path) -> tuple[dict | None, str | None]:
    """(the parsed annotations, None) for a whole clip, else (None, why not)."""
    annotations, why = _checked_annotations(folder)
    why = why or _frames_problem(folder, annotations["num_frames"])
    return (None, why) if why else (annotations, None)


def compute_sums(folder: Path) -> dict[str, str]:
    sums = {ANNOTATIONS: sha256_file(folder / ANNOTATIONS)}
    frames_fd = os.open(folder / "frames", os.O_RDONLY | os.O_DIRECTORY)
    try:
        for name in sorted(n for n in os.listdir(frames_fd) if n.endswith(".png")):
            sums[f"frames/{name}"] = sha256_file(name, dir_fd=frames_fd)
    finally:
        os.close(frames_fd)
    return sums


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
    return checked_clip(folder).problem


@dataclass(frozen=True)
class CheckedClip:
    """What checking a folder found: its problem, or its parsed annotations and its sums
    (the recorded ones when there are, else None: nothing to compare with)."""
    problem: str | None
    annotations: dict | None = None
    sums: dict[str, str] | None = None


def checked_clip(folder: Path) -> CheckedClip:
    """clip_problem's checks, each file read once; the annotations come back parsed."""
    annotations, why = _checked_structure(folder)
    if why:
        return CheckedClip(why)
    expected = recorded_sums(folder)
    why = sums_problem(expected, compute_sums(folder)) if expected is not None else None
    return CheckedClip(why) if why else CheckedClip(None, annotations, expected)


def checked_sums(folder: Path, record: bool = False) -> dict[str, str]:
    """The folder's sums after clip_problem passed: the recorded ones, else computed now
    (and recorded when `record`: trust on first check, for cache folders only)."""
    expected = recorded_sums(folder)
    if expected is not None:
        return expected
    return record_sums(folder) if record else compute_sums(folder)

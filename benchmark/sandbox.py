"""The private view of a clip one adapter run gets: the frames and nothing else.

    <tmp>/wavebench-view-XXXX/clip/frames/000000.png ...   copies, read-only
    <tmp>/wavebench-view-XXXX/clip/annotations.json         only for an adapter with
                                                            uses_ground_truth (the oracle)

Frames are copied (not hard-linked: a hard link would let the adapter write into the
cache's file) and every copy is checked against the clip's checksums on the way
(benchmark/clipcheck.py), so the adapter sees exactly the frames that are scored, and a
clip changed since it was checked is an error for that run, never scored. The folder
holds no truth: `../annotations.json` of the frames folder does not exist for a detector.
The oracle's door to the truth is explicit: the harness puts annotations.json there for
an adapter whose class sets `uses_ground_truth`, and such an adapter's rows are marked
"upper bound" everywhere. The view is removed when the run ends.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path

from .clipcheck import ANNOTATIONS
from .truth import ClipError

READ_ONLY_FILE = stat.S_IRUSR | stat.S_IRGRP | stat.S_IROTH
READ_ONLY_DIR = READ_ONLY_FILE | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH


class ClipChanged(ClipError):
    """A clip file no longer matches the checksum taken when the clip was checked."""


def _copy_checked(source: Path, target: Path, expected: str, name: str) -> None:
    data = source.read_bytes()
    if hashlib.sha256(data).hexdigest() != expected:
        raise ClipChanged(f"{name} changed since the clip was checked (sha256 differs); not scored")
    target.write_bytes(data)
    os.chmod(target, READ_ONLY_FILE)


def _fill(view: Path, clip_dir: Path, sums: dict[str, str], with_truth: bool) -> Path:
    frames = view / "frames"
    frames.mkdir(parents=True)
    for name, digest in sums.items():
        if name.startswith("frames/"):
            _copy_checked(clip_dir / name, view / name, digest, name)
        elif name == ANNOTATIONS and with_truth:
            _copy_checked(clip_dir / name, view / name, digest, name)
    os.chmod(frames, READ_ONLY_DIR)
    os.chmod(view, READ_ONLY_DIR)
    return frames


def _remove(root: Path) -> None:
    """Remove the view whatever the adapter did to its modes."""
    for folder, _, _ in os.walk(root):
        try:
            os.chmod(folder, stat.S_IRWXU)
        except OSError:
            pass
    shutil.rmtree(root, ignore_errors=True)


@contextmanager
def private_view(clip_dir: Path, sums: dict[str, str], with_truth: bool = False):
    """Yields the frames folder of a fresh checked copy of the clip; raises ClipChanged."""
    root = Path(tempfile.mkdtemp(prefix="wavebench-view-"))
    try:
        yield _fill(root / "clip", Path(clip_dir), sums, with_truth)
    finally:
        _remove(root)

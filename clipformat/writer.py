"""Writing a clip folder (docs/dataset-format.md), the one way every writer finishes one.

A writer fills `<clip>.partial/` (``partial_dir``) with frames/ and whatever else it makes,
then ``finish_clip_folder`` writes annotations.json, removes the writer's scratch files,
writes COMPLETE last (the frame count and the annotations' sha256) and renames the folder
to `<clip>/`, replacing an older one. ``seal_clip_folder`` is the same without the rename,
for a folder written in place that nobody reads before it is sealed (the tests' hand-made
clips). Every file is written atomically; clipformat.check reads what this writes.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path

from .check import ANNOTATIONS, COMPLETE, FORMAT
from .files import atomic_write_bytes


def partial_dir(out_dir: Path) -> Path:
    return out_dir.with_name(out_dir.name + ".partial")


def annotations_bytes(annotations: dict) -> bytes:
    """annotations.json as written: JSON with one-space indentation, keys in the writer's order."""
    if annotations.get("format") != FORMAT:
        raise ValueError(f"annotations of format {annotations.get('format')!r}; this writer writes {FORMAT!r}")
    return json.dumps(annotations, indent=1).encode()


def seal_clip_folder(folder: Path, annotations: dict, scratch: tuple[str, ...] = ()) -> None:
    """annotations.json, then the `scratch` entries of `folder` removed, then COMPLETE."""
    data = annotations_bytes(annotations)
    atomic_write_bytes(folder / ANNOTATIONS, data)
    for name in scratch:
        _remove(folder / name)
    marker = {"frames": annotations["num_frames"], "annotations_sha256": hashlib.sha256(data).hexdigest()}
    atomic_write_bytes(folder / COMPLETE, (json.dumps(marker) + "\n").encode())


def finish_clip_folder(partial: Path, out_dir: Path, annotations: dict, scratch: tuple[str, ...] = ()) -> Path:
    """Seal `partial` and rename it to `out_dir` (returned), which it replaces."""
    seal_clip_folder(partial, annotations, scratch)
    if out_dir.exists():
        shutil.rmtree(out_dir)
    os.replace(partial, out_dir)
    return out_dir


def _remove(path: Path) -> None:
    if path.is_dir():
        shutil.rmtree(path)
    else:
        path.unlink(missing_ok=True)

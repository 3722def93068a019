"""Reading finished clip folders for export (docs/dataset-format.md)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from clipformat.check import ClipFolderError, read_annotations


class ExportError(ValueError):
    """A clip folder that cannot be exported; the message names the file and key."""


@dataclass(frozen=True)
class ExportClip:
    id: str  # the suite's clip id (names files and sequences in the export)
    folder: Path
    annotations: dict

    @property
    def fps(self) -> float:
        return float(self.annotations["fps"])

    @property
    def size(self) -> tuple[int, int]:
        return int(self.annotations["width"]), int(self.annotations["height"])

    @property
    def frames(self) -> list[dict]:
        """Per-frame records in frame order."""
        return sorted(self.annotations["frames"], key=lambda frame: frame["index"])


def read_clip(clip_id: str, folder: Path) -> ExportClip:
    folder = Path(folder)
    try:
        annotations = read_annotations(folder)
    except ClipFolderError as exc:
        raise ExportError(str(exc)) from None
    for key in ("fps", "width", "height", "frames"):
        if key not in annotations:
            raise ExportError(f"{folder / 'annotations.json'}: key '{key}' missing")
    return ExportClip(id=clip_id, folder=folder, annotations=annotations)


def read_clips(clips: list[tuple[str, Path]]) -> list[ExportClip]:
    ids = [clip_id for clip_id, _ in clips]
    if len(set(ids)) != len(ids):
        raise ExportError(f"clip ids must be unique for export, got {ids}")
    return [read_clip(clip_id, folder) for clip_id, folder in clips]


def visible_persons(frame: dict) -> list[dict]:
    """Persons of a frame with at least one visible pixel (a non-null box_visible)."""
    return [p for p in frame.get("persons") or [] if p.get("box_visible") is not None]


def xywh(box) -> list[float]:
    """[x_min, y_min, x_max, y_max] -> [x_min, y_min, width, height] (same pixel conventions)."""
    return [float(box[0]), float(box[1]), float(box[2]) - float(box[0]), float(box[3]) - float(box[1])]

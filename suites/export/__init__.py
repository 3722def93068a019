"""Export a rendered suite to common formats: COCO JSON (boxes), MOT text (tracks) and
AVA-style CSV (action boxes). Each exporter reads only clip folders (docs/dataset-format.md).

    from suites.export import export_suite
    export_suite([("wave-10m", folder), ...], out_dir, formats=("coco", "mot", "ava"))
"""
from __future__ import annotations

from pathlib import Path

from suites.export.ava import export_ava
from suites.export.clips import ExportClip, read_clips
from suites.export.coco import export_coco
from suites.export.mot import export_mot

EXPORTERS = {"coco": export_coco, "mot": export_mot, "ava": export_ava}


def export_suite(clips: list[tuple[str, Path]], out_dir: Path, formats=tuple(EXPORTERS),
                 name: str = "suite") -> dict[str, Path]:
    """Write each format under out_dir; returns {format: the file or folder written}."""
    unknown = [f for f in formats if f not in EXPORTERS]
    if unknown:
        raise ValueError(f"unknown export format(s) {', '.join(unknown)} (known: {', '.join(EXPORTERS)})")
    loaded = read_clips(clips)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return {fmt: EXPORTERS[fmt](loaded, out_dir, name) for fmt in formats}


__all__ = ["EXPORTERS", "ExportClip", "export_suite", "read_clips"]

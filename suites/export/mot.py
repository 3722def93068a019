"""MOT Challenge text: one sequence folder per clip, ground-truth tracks of visible persons.

Layout written (MOT17/MOT20 style)::

    <out>/mot/<name>/<clip id>/seqinfo.ini
    <out>/mot/<name>/<clip id>/gt/gt.txt
    <out>/mot/<name>/<clip id>/img1 -> the clip's frames/ (a symbolic link)

Each gt.txt line: ``frame, id, bb_left, bb_top, bb_width, bb_height, conf, class,
visibility`` with frames numbered from 1 (MOT's convention; the clip's frame 0 is MOT
frame 1), id the person's id, the visible box in pixels with MOT's 1-based corner
(``bb_left = x_min + 1``, ``bb_top = y_min + 1``: MOT numbers the top-left pixel (1, 1);
motmetrics subtracts the 1 again when it loads), conf 1 (a box to evaluate),
class 1 (pedestrian) and visibility the person's visible fraction. Note that img1 holds
the clip's frames under their own names (000000.png, ...), not MOT's 000001.jpg.
"""
from __future__ import annotations

import os
from pathlib import Path

from suites.export.clips import ExportClip, visible_persons, xywh

PEDESTRIAN = 1


def export_mot(clips: list[ExportClip], out_dir: Path, name: str) -> Path:
    root = Path(out_dir) / "mot" / name
    for clip in clips:
        _write_sequence(clip, root / clip.id)
    return root


def gt_lines(clip: ExportClip) -> list[str]:
    lines = []
    for frame in clip.frames:
        for person in sorted(visible_persons(frame), key=lambda p: p["id"]):
            left, top, width, height = xywh(person["box_visible"])
            left, top = left + 1.0, top + 1.0  # MOT's 1-based pixel numbering
            visibility = person.get("visible_fraction")
            lines.append(f"{frame['index'] + 1},{person['id']},{left:.2f},{top:.2f},{width:.2f},{height:.2f},"
                         f"1,{PEDESTRIAN},{1.0 if visibility is None else float(visibility):.3f}")
    return lines


def _write_sequence(clip: ExportClip, folder: Path) -> None:
    (folder / "gt").mkdir(parents=True, exist_ok=True)
    width, height = clip.size
    (folder / "seqinfo.ini").write_text(
        "[Sequence]\n"
        f"name={clip.id}\nimDir=img1\nframeRate={clip.fps:g}\nseqLength={len(clip.frames)}\n"
        f"imWidth={width}\nimHeight={height}\nimExt=.png\n")
    (folder / "gt" / "gt.txt").write_text("".join(line + "\n" for line in gt_lines(clip)))
    link = folder / "img1"
    if link.is_symlink():
        link.unlink()
    os.symlink((clip.folder / "frames").resolve(), link, target_is_directory=True)

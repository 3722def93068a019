"""The regions file of real footage (`wavebench-regions/1`, docs/realism.md): named boxes and
polygons for every frame or per frame, checked with file:line messages (SpecError)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from clipformat.yaml_loader import SpecDocument, load_yaml

from .regions import NAMED, Shape

FORMAT = "wavebench-regions/1"
FILE_KEYS = {"format", "description", "image_size", "all_frames", "frames"}


@dataclass
class RegionsFile:
    path: str
    doc: SpecDocument
    image_size: tuple | None
    all_frames: dict          # region name -> list[Shape]; "markers_auto": bool
    frames: dict              # frame key (as written) -> the same
    by_index: dict = field(default_factory=dict)  # frame index -> the same, after resolve()

    def resolve(self, frame_names: list, source: str) -> None:
        """Map the `frames:` keys (file names or 0-based indices) to frame indices."""
        index_of = {name: i for i, name in enumerate(frame_names)}
        for key, regions in self.frames.items():
            if isinstance(key, int) or (isinstance(key, str) and key.isdigit() and key not in index_of):
                index = int(key)
                if not 0 <= index < len(frame_names):
                    raise self.doc.error(("frames", key), f"frame index {index} is outside {source} "
                                                          f"(frames 0..{len(frame_names) - 1})")
            elif key in index_of:
                index = index_of[key]
            else:
                raise self.doc.error(("frames", key), f"no frame named '{key}' in {source}")
            if index in self.by_index:
                raise self.doc.error(("frames", key), f"frame {index} is given twice")
            self.by_index[index] = regions

    def for_frame(self, index: int) -> dict:
        out = {name: list(shapes) for name, shapes in self.all_frames.items() if name != "markers_auto"}
        out["markers_auto"] = self.all_frames.get("markers_auto", False)
        extra = self.by_index.get(index, {})
        for name, shapes in extra.items():
            if name == "markers_auto":
                out["markers_auto"] = out["markers_auto"] or shapes
            else:
                out.setdefault(name, []).extend(shapes)
        return out


def load_regions(path: str | Path) -> RegionsFile:
    """Load and check a regions file; raises SpecError naming file, line and key."""
    doc = load_yaml(path)
    data = doc.data
    doc.check_keys((), data, FILE_KEYS, required={"format"})
    if data["format"] != FORMAT:
        raise doc.error(("format",), f"must be {FORMAT!r}, got {data['format']!r}")
    size = data.get("image_size")
    if size is not None:
        if not (isinstance(size, list) and len(size) == 2 and all(_is_number(v) and v > 0 for v in size)):
            raise doc.error(("image_size",), f"must be [width, height] in pixels, got {size!r}")
        size = (float(size[0]), float(size[1]))
    all_frames = _region_set(doc, ("all_frames",), data.get("all_frames") or {})
    frames = {}
    raw_frames = data.get("frames") or {}
    if not isinstance(raw_frames, dict):
        raise doc.error(("frames",), "must be a mapping: frame (file name or index) -> regions")
    for key, value in raw_frames.items():
        frames[key] = _region_set(doc, ("frames", key), value)
    return RegionsFile(str(path), doc, size, all_frames, frames)


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _region_set(doc: SpecDocument, path: tuple, value) -> dict:
    if not isinstance(value, dict):
        raise doc.error(path, "must be a mapping of region names to shapes")
    for key in value:
        if key not in NAMED:
            hint = " (open ground is everything not in another region; it is not named)" if key == "ground" else ""
            raise doc.error(path + (key,), f"unknown region (known: {', '.join(NAMED)}){hint}")
    out = {}
    for name, shapes in value.items():
        where = path + (name,)
        if shapes == "auto" and name == "markers":
            out["markers_auto"] = True
            continue
        if isinstance(shapes, list) and len(shapes) == 4 and all(_is_number(v) for v in shapes):
            shapes = [shapes]  # one box
        if not isinstance(shapes, list):
            raise doc.error(where, "must be a list of boxes [x0, y0, x1, y1] or polygons [[x, y], ...]"
                            + (", or 'auto'" if name == "markers" else ""))
        parsed = []
        for i, shape in enumerate(shapes):
            if shape == "auto" and name == "markers":
                out["markers_auto"] = True
            else:
                parsed.append(_shape(doc, where + (i,), shape))
        out[name] = parsed
    return out


def _shape(doc: SpecDocument, path: tuple, value) -> Shape:
    if isinstance(value, list) and len(value) == 4 and all(_is_number(v) for v in value):
        x0, y0, x1, y1 = value
        if not (x1 > x0 and y1 > y0):
            raise doc.error(path, f"a box is [x0, y0, x1, y1] with x1 > x0 and y1 > y0, got {value}")
        return Shape("box", np.array(value, float))
    if (isinstance(value, list) and len(value) >= 3
            and all(isinstance(p, list) and len(p) == 2 and all(_is_number(v) for v in p) for p in value)):
        return Shape("polygon", np.array(value, float))
    raise doc.error(path, f"must be a box [x0, y0, x1, y1] or a polygon [[x, y], [x, y], [x, y], ...], got {value!r}")

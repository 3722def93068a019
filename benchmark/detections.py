"""Parsing an adapter's stdout (docs/adapter-protocol.md) into per-frame tracks.

Two kinds of problem, treated differently (docs/metrics.md, "Malformed output"):
- a line that is not JSON of the protocol's shape (not an object, `frame` not an
  integer, `tracks` not a list, a track not an object, a box not a list of four numbers,
  a flag not a boolean) is fatal: `MalformedOutput`, and the clip is an error;
- values the scorer cannot use are dropped and counted in `warnings`: a box with a
  non-finite coordinate (NaN, Infinity, null) or without positive area; a frame index
  outside the clip; a duplicate frame (the first line for an index wins; the boxes of
  lines that are not kept are not counted as dropped boxes); a line whose
  frame comes before one already seen (kept, counted as out of order); frames with no
  line at all (scored as frames without tracks).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field


class MalformedOutput(ValueError):
    """Adapter output that is not the protocol's shape; names the stdout line."""


@dataclass(frozen=True)
class Track:
    box: tuple  # (x_min, y_min, x_max, y_max), pixels
    periodic: bool
    stationary: bool
    id: object = None
    score: float | None = None

    @property
    def is_signal(self) -> bool:
        """The paper's protocol counts a track as a detection when periodic and stationary."""
        return self.periodic and self.stationary


@dataclass
class Detections:
    frames: list  # per frame: tuple[Track, ...]
    total_ms: list  # per frame: adapter-reported timings_ms.total, or None
    warnings: dict = field(default_factory=dict)
    lines: int = 0

    def warn(self, kind: str, count: int = 1) -> None:
        self.warnings[kind] = self.warnings.get(kind, 0) + count


def _reject_constant(token: str) -> float:
    return float("nan")  # NaN / Infinity tokens parse as non-finite numbers, dropped as boxes


_decoder = json.JSONDecoder(parse_constant=_reject_constant)


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _flag(track: dict, key: str, where: str) -> bool:
    value = track.get(key, False)
    if not isinstance(value, bool):
        raise MalformedOutput(f"{where}: key '{key}' must be true or false, got {value!r}")
    return value


def _track(raw, where: str, out: Detections) -> Track | None:
    if not isinstance(raw, dict):
        raise MalformedOutput(f"{where}: a track must be an object, got {type(raw).__name__}")
    box = raw.get("box")
    if not (isinstance(box, list) and len(box) == 4 and all(v is None or _is_number(v) for v in box)):
        raise MalformedOutput(f"{where}: key 'box' must be a list of four numbers, got {box!r}")
    periodic, stationary = _flag(raw, "periodic", where), _flag(raw, "stationary", where)
    if any(v is None or not math.isfinite(v) for v in box):
        out.warn("non_finite_boxes")
        return None
    x0, y0, x1, y1 = (float(v) for v in box)
    if not (x1 > x0 and y1 > y0):
        out.warn("empty_or_inverted_boxes")
        return None
    score = raw.get("score")
    return Track(box=(x0, y0, x1, y1), periodic=periodic, stationary=stationary,
                 id=raw.get("id"), score=float(score) if _is_number(score) else None)


def parse_lines(lines, num_frames: int) -> Detections:
    """Parse protocol lines (strings) for a clip of `num_frames` frames."""
    out = Detections(frames=[()] * num_frames, total_ms=[None] * num_frames)
    seen = [False] * num_frames
    latest = -1
    for number, line in enumerate(lines, start=1):
        out.lines = number
        where = f"stdout line {number}"
        text = line.strip()
        if not text:
            out.warn("blank_lines")
            continue
        try:
            record = _decoder.decode(text)
        except json.JSONDecodeError as exc:
            raise MalformedOutput(f"{where}: not valid JSON ({exc.msg}): {text[:80]!r}") from None
        if not isinstance(record, dict):
            raise MalformedOutput(f"{where}: must be a JSON object, got {type(record).__name__}")
        frame = record.get("frame")
        if not isinstance(frame, int) or isinstance(frame, bool):
            raise MalformedOutput(f"{where}: key 'frame' must be an integer, got {frame!r}")
        raw_tracks = record.get("tracks")
        if not isinstance(raw_tracks, list):
            raise MalformedOutput(f"{where}: key 'tracks' must be a list, got {raw_tracks!r}")
        dropped = Detections(frames=[], total_ms=[])  # value warnings count only for lines that are kept
        tracks = tuple(t for t in (_track(r, f"{where} tracks[{i}]", dropped) for i, r in enumerate(raw_tracks)) if t)
        if not 0 <= frame < num_frames:
            out.warn("frames_out_of_range")
            continue
        if seen[frame]:
            out.warn("duplicate_frames")
            continue
        if frame < latest:
            out.warn("out_of_order_frames")
        latest = max(latest, frame)
        seen[frame] = True
        for kind, count in dropped.warnings.items():
            out.warn(kind, count)
        out.frames[frame] = tracks
        timings = record.get("timings_ms")
        if isinstance(timings, dict) and _is_number(timings.get("total")) and math.isfinite(timings["total"]):
            out.total_ms[frame] = float(timings["total"])
    missing = seen.count(False)
    if missing:
        out.warn("missing_frames", missing)
    return out

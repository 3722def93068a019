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
from typing import NamedTuple

import orjson


class MalformedOutput(ValueError):
    """Adapter output that is not the protocol's shape; names the stdout line."""


class Track(NamedTuple):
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
    stage_ms: dict = field(default_factory=dict)  # stage -> [sum of ms, frames reporting it]
    warnings: dict = field(default_factory=dict)
    lines: int = 0

    def warn(self, kind: str, count: int = 1) -> None:
        self.warnings[kind] = self.warnings.get(kind, 0) + count


def _reject_constant(token: str) -> float:
    return float("nan")  # NaN / Infinity tokens parse as non-finite numbers, dropped as boxes


_decoder = json.JSONDecoder(parse_constant=_reject_constant)


def _decode(text: str):
    """One protocol line: orjson for speed (a suite's output is millions of lines); what it
    refuses (NaN, Infinity, 1e400, lone surrogates) goes through the standard decoder, so a
    line is accepted exactly when json accepts it. One difference: orjson reads an integer
    beyond 64 bits as a float (a frame number of 2^70 is then 'not an integer', not 'out of
    range')."""
    try:
        return orjson.loads(text)
    except orjson.JSONDecodeError:
        return _decoder.decode(text)


_COORD_TYPES = frozenset({int, float, type(None)})  # bool is its own type, so never a coordinate


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _flag(track: dict, key: str, where: str) -> bool:
    value = track.get(key, False)
    if type(value) is not bool:
        raise MalformedOutput(f"{where}: key '{key}' must be true or false, got {value!r}")
    return value


def _where(number: int, index: int) -> str:
    return f"stdout line {number} tracks[{index}]"


def _track(raw, number: int, index: int, dropped: dict) -> Track | None:
    """One track of stdout line `number`; None (counted in `dropped`) when its box is unusable."""
    if type(raw) is not dict:
        raise MalformedOutput(f"{_where(number, index)}: a track must be an object, got {type(raw).__name__}")
    box = raw.get("box")
    if not (type(box) is list and len(box) == 4 and type(box[0]) in _COORD_TYPES and type(box[1]) in _COORD_TYPES
            and type(box[2]) in _COORD_TYPES and type(box[3]) in _COORD_TYPES):
        raise MalformedOutput(f"{_where(number, index)}: key 'box' must be a list of four numbers, got {box!r}")
    periodic, stationary = raw.get("periodic", False), raw.get("stationary", False)
    if type(periodic) is not bool or type(stationary) is not bool:
        _flag(raw, "periodic", _where(number, index))
        _flag(raw, "stationary", _where(number, index))
    if None in box or not math.isfinite(box[0] + box[1] + box[2] + box[3]):
        dropped["non_finite_boxes"] = dropped.get("non_finite_boxes", 0) + 1
        return None
    x0, y0, x1, y1 = box
    if not (x1 > x0 and y1 > y0):
        dropped["empty_or_inverted_boxes"] = dropped.get("empty_or_inverted_boxes", 0) + 1
        return None
    score = raw.get("score")
    return Track((x0, y0, x1, y1), periodic, stationary, raw.get("id"), score if _is_number(score) else None)


def _add_timings(out: Detections, frame: int, timings: dict) -> None:
    """Per-stage milliseconds of one frame; values that are not finite numbers are ignored."""
    for stage, ms in timings.items():
        if _is_number(ms) and math.isfinite(ms):
            if stage == "total":
                out.total_ms[frame] = float(ms)
            else:
                entry = out.stage_ms.setdefault(stage, [0.0, 0])
                entry[0] += ms
                entry[1] += 1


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
            record = _decode(text)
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
        dropped: dict = {}  # value warnings count only for lines that are kept
        tracks = []
        for index, raw in enumerate(raw_tracks):
            track = _track(raw, number, index, dropped)
            if track is not None:
                tracks.append(track)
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
        for kind, count in dropped.items():
            out.warn(kind, count)
        if record.get("skipped"):
            out.warn("skipped_frames")
        out.frames[frame] = tuple(tracks)
        timings = record.get("timings_ms")
        if type(timings) is dict:
            _add_timings(out, frame, timings)
    missing = seen.count(False)
    if missing:
        out.warn("missing_frames", missing)
    return out

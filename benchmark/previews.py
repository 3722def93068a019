"""Clip previews: a few frames of a clip, one row per adapter, ground truth and boxes drawn.

Ground truth: upper-body boxes of signalling persons in green, other persons' bodies in
grey, hands as yellow dots. Signal boxes (periodic and stationary): blue when correct,
orange when on the signaller without a hand, red when false; other tracks thin white.
"""
from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

from .detections import MalformedOutput, parse_lines
from clipformat.files import atomic_write_bytes

from .results import read_detection_lines
from .scoring import CORRECT, FALSE, classify
from .clip_truth import ClipTruth

TILE_WIDTH = 200
DRAW_LIMIT = 4 * TILE_WIDTH  # tile pixels; anything farther is drawn at this distance
SAMPLE_FRACTIONS = (0.25, 0.6, 0.95)
COLOURS = {CORRECT: (255, 120, 0), FALSE: (0, 0, 255), "on_signaller": (0, 160, 255)}  # BGR


def _coordinate(value: float, scale: float) -> int:
    """A tile pixel coordinate, clamped to a few tile widths around the tile: OpenCV's
    drawing overflows int32 on far-away points (a box of [-1e9, -1e9, 1e9, 1e9] is legal)."""
    scaled = value * scale
    if not math.isfinite(scaled):
        return 0
    return round(min(max(scaled, -DRAW_LIMIT), DRAW_LIMIT))


def _point(xy, scale):
    return (_coordinate(xy[0], scale), _coordinate(xy[1], scale))


def _draw_truth(image, persons, scale):
    for person in persons:
        if person.body is None:
            continue
        if person.signalling:
            cv2.rectangle(image, _point(person.upper[:2], scale), _point(person.upper[2:], scale), (0, 200, 0), 1)
        else:
            cv2.rectangle(image, _point(person.body[:2], scale), _point(person.body[2:], scale), (160, 160, 160), 1)
        for hand in person.hands:
            cv2.circle(image, _point(hand, scale), 2, (0, 230, 230), -1)


def _draw_tracks(image, tracks, persons, scale):
    signallers = [p for p in persons if p.signalling]
    for track in tracks:
        a, b = _point(track.box[:2], scale), _point(track.box[2:], scale)
        if track.is_signal:
            cv2.rectangle(image, a, b, COLOURS[classify(track.box, signallers)], 2)
        else:
            cv2.rectangle(image, a, b, (255, 255, 255), 1)


def _label(image, text):
    cv2.putText(image, text, (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 3, cv2.LINE_AA)
    cv2.putText(image, text, (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (255, 255, 255), 1, cv2.LINE_AA)


def render_preview(truth: ClipTruth, rows: list[tuple[str, list | None]]) -> np.ndarray:
    """rows: (adapter label, per-frame tracks or None when the run failed)."""
    indices = sorted({min(truth.num_frames - 1, int(f * truth.num_frames)) for f in SAMPLE_FRACTIONS})
    frames = [cv2.imread(str(truth.path / "frames" / f"{i:06d}.png")) for i in indices]
    height, width = frames[0].shape[:2]
    scale = TILE_WIDTH / width
    size = (TILE_WIDTH, max(1, round(height * scale)))
    grid = []
    for label, tracks in rows:
        tiles = []
        for index, frame in zip(indices, frames):
            tile = cv2.resize(frame, size, interpolation=cv2.INTER_AREA)
            _draw_truth(tile, truth.frames[index], scale)
            if tracks is not None:
                _draw_tracks(tile, tracks[index], truth.frames[index], scale)
            _label(tile, f"{label}  t={index / truth.fps:.1f}s" + ("  (failed)" if tracks is None else ""))
            tiles.append(tile)
        grid.append(np.hstack(tiles))
    return np.vstack(grid)


def write_preview(out_dir: Path, truth: ClipTruth, adapters: list[tuple[str, str, bool]]) -> Path:
    """adapters: (name, label, run ok); reads each adapter's stored raw output for this clip."""
    rows = []
    for name, label, ok in adapters:
        lines = read_detection_lines(out_dir, name, truth.clip_id) if ok else None
        try:
            tracks = parse_lines(lines, truth.num_frames).frames if lines is not None else None
        except MalformedOutput:
            tracks = None
        rows.append((label, tracks))
    image = render_preview(truth, rows)
    ok, encoded = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, 80])
    path = Path(out_dir) / "previews" / f"{truth.clip_id}.jpg"
    atomic_write_bytes(path, encoded.tobytes())
    return path

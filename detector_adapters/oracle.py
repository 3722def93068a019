"""The oracle adapter: reads the ground truth and reports every signalling person exactly.

It is the one labelled exception to "adapters never see ground truth": it exists to check
the scorer and is the upper bound of every metric, marked as such wherever it appears.
It reads `<frames>/../annotations.json`. Per frame it reports one track per person who
is signalling (action `wave_both`, `gesture_active`, some pixel visible): the upper-body
box grown to include both hand points, periodic and stationary, with the true arm-cycle
rate as `gesture_rate_hz`.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterator

from .base import FrameAdapter, frame_paths
from .signalling import is_signalling


def signal_box(person: dict) -> list[float]:
    """The upper-body box, grown to contain every hand point."""
    x0, y0, x1, y1 = person["box_upper"]
    for hand in person.get("hands") or []:
        hx, hy = hand["xy"]
        x0, y0, x1, y1 = min(x0, hx), min(y0, hy), max(x1, hx), max(y1, hy)
    return [x0, y0, x1, y1]


class OracleAdapter(FrameAdapter):
    name = "oracle"
    version = "1"
    uses_ground_truth = True
    description = "reads the ground truth: the upper bound of every metric, not a detector"

    def detect_clip(self, frames_dir: Path, fps: float) -> Iterator[dict]:
        annotations = json.loads((Path(frames_dir).parent / "annotations.json").read_text())
        truth = {frame["index"]: frame.get("persons", []) for frame in annotations["frames"]}
        for index, _ in enumerate(frame_paths(frames_dir)):
            tracks = [
                {"id": person["id"], "box": signal_box(person), "score": 1.0,
                 "periodic": True, "stationary": True, "frequency_hz": person.get("gesture_rate_hz"),
                 "frequency_kind": "gesture", "gesture_rate_hz": person.get("gesture_rate_hz")}
                for person in truth.get(index, []) if is_signalling(person)
            ]
            yield {"frame": index, "tracks": tracks}

"""AVA-style CSV: action boxes of visible persons at keyframes.

Layout written::

    <out>/ava/<name>.csv                 video_id, timestamp, x1, y1, x2, y2, action_id, person_id
    <out>/ava/<name>_action_list.pbtxt   the action ids (AVA's label-map format)

As in AVA, box corners are normalised to [0, 1] by the image width and height (clipped
to the image) and rows come at keyframes, by default one per second (timestamps 0, 1,
2, ... s, each taken at the frame nearest that time; ``keyframe_hz=None`` gives a row
for every frame). Unlike AVA, timestamps are seconds from the clip's start with three
decimals, and a person has exactly one action per keyframe. The box is the visible box.
"""
from __future__ import annotations

import csv
from pathlib import Path

from generator.humans.actions import ACTIONS as GENERATOR_ACTIONS
from suites.export.clips import ExportClip, ExportError, visible_persons

# Action ids (docs/dataset-format.md), numbered from 1 as in AVA. The ids first published stay
# what they were; an action added to the generator (generator/humans/actions.py, the one list
# of actions) takes the next id, so adding one touches no file here.
PUBLISHED_ORDER = ("wave_both", "wave_one", "walk", "run", "stand", "dig", "jumping_jacks", "arm_circles", "clap")
ACTIONS = tuple(name for name in PUBLISHED_ORDER if name in GENERATOR_ACTIONS) + tuple(
    name for name in GENERATOR_ACTIONS if name not in PUBLISHED_ORDER)
ACTION_IDS = {name: index for index, name in enumerate(ACTIONS, start=1)}


def export_ava(clips: list[ExportClip], out_dir: Path, name: str, keyframe_hz: float | None = 1.0) -> Path:
    folder = Path(out_dir) / "ava"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.csv"
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        for clip in clips:
            writer.writerows(ava_rows(clip, keyframe_hz))
    (folder / f"{name}_action_list.pbtxt").write_text("".join(
        f'item {{\n  name: "{action}"\n  id: {index}\n}}\n' for action, index in ACTION_IDS.items()))
    return path


def keyframes(clip: ExportClip, keyframe_hz: float | None) -> list[dict]:
    frames = clip.frames
    if keyframe_hz is None:
        return frames
    by_index = {frame["index"]: frame for frame in frames}
    count = len(frames)
    picked, step = [], 0
    while True:
        index = round(step / keyframe_hz * clip.fps)
        if index >= count:
            return picked
        if index in by_index:
            picked.append(by_index[index])
        step += 1


def ava_rows(clip: ExportClip, keyframe_hz: float | None) -> list[list]:
    width, height = clip.size
    rows = []
    for frame in keyframes(clip, keyframe_hz):
        time_s = frame.get("time_s", frame["index"] / clip.fps)
        for person in sorted(visible_persons(frame), key=lambda p: p["id"]):
            action = person.get("action")
            if action not in ACTION_IDS:
                raise ExportError(f"{clip.folder / 'annotations.json'}: frame {frame['index']}, person "
                                  f"{person['id']}: action {action!r} has no AVA id (known: {', '.join(ACTIONS)})")
            x0, y0, x1, y1 = person["box_visible"]
            rows.append([clip.id, f"{time_s:.3f}", _unit(x0 / width), _unit(y0 / height),
                         _unit(x1 / width), _unit(y1 / height), ACTION_IDS[action], person["id"]])
    return rows


def _unit(value: float) -> str:
    return f"{min(1.0, max(0.0, value)):.4f}"

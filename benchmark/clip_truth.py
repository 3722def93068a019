"""Reading a clip folder (docs/dataset-format.md) into the compact ground truth the scorer uses.

Boxes are tuples `(x_min, y_min, x_max, y_max)` in pixels, conventions of the dataset
format. Camera centres are in the world frame, metres: `C = -R_wc^T t_wc`.
"""
from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import NamedTuple

import numpy as np
import yaml

from detector_adapters.signalling import SIGNAL_ACTION, is_signalling

from clipformat.check import ClipFolderError, read_annotations, read_complete
from clipformat.names import SAFE_NAME

# A clip's conditions: from annotations.json's "conditions"; gimbal_shake_deg and ground, when it
# does not state them, from the rendered clip's scene.resolved.yaml (sweep axes; n/a on real
# footage); distractor_people, when it does not state it, counted from its labelled people.
CONDITION_KEYS = ("altitude_m", "light", "sun_elevation_deg", "wind_strength", "shake", "distractors",
                  "gimbal_shake_deg", "ground", "distractor_people")
SCENE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's parser when built in: read per clip
SCENE_CONDITIONS = {"gimbal_shake_deg": ("shake", "gimbal_deg"), "ground": ("world", "ground", "kind")}
# Numeric conditions the sweeps vary: the page plots DR against each that takes two values or more.
SWEPT_CONDITIONS = {"altitude_m": "altitude (m)", "sun_elevation_deg": "sun elevation (degrees)",
                    "gimbal_shake_deg": "gimbal shake (rms degrees per axis)", "wind_strength": "wind strength",
                    "distractor_people": "people who never wave both arms"}


class ClipError(ValueError):
    """A clip folder that cannot be used: names the folder (and file) at fault."""


def union(a, b):
    if a is None:
        return b
    if b is None:
        return a
    return (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))


class Person(NamedTuple):
    id: int
    action: str
    signalling: bool
    body: tuple | None  # visible box united with the upper-body box; None when unseen
    upper: tuple | None
    hands: tuple  # ((x, y), ...), clamped to the image: no box can include what is out of view


@dataclass
class ClipTruth:
    clip_id: str
    path: Path
    fps: float
    width: int
    height: int
    num_frames: int
    conditions: dict
    generator_version: str
    blender_version: str
    frames: list  # per frame: tuple[Person, ...]
    camera_centres: np.ndarray | None = None  # (num_frames, 3) world-frame camera centres
    legs: list | None = None  # leg start frames the clip states (flight.legs, or per-frame flight.leg)
    actions: frozenset = field(default_factory=frozenset)
    # Real footage (docs/real-footage.md): which frames carry boxes ("all", "partial", "none");
    # for "partial", labelled[t] says whether frame t does; for "none", the clip-level gesture
    # window [start, end) in frames (None for a clip that does not signal).
    box_labels: str = "all"
    labelled: list | None = None
    clip_gesture: tuple | None = None

    @property
    def duration_s(self) -> float:
        return self.num_frames / self.fps

    @cached_property
    def _signal_frames(self) -> list[int]:
        return [t for t, persons in enumerate(self.frames) if any(p.signalling for p in persons)]

    def signal_frames(self) -> list[int]:
        """Frames in which somebody is signalling (docs/metrics.md), in order."""
        if self.clip_gesture is not None:
            return list(range(*self.clip_gesture))
        return self._signal_frames

    def has_subject(self) -> bool:
        """Whether anyone in the clip ever waves both arms (the trial's subject)."""
        return SIGNAL_ACTION in self.actions


def _box(value):
    return None if value is None else tuple(value)  # JSON numbers already; ints work as they are


def _person(raw: dict, width: float, height: float) -> Person:
    upper = _box(raw.get("box_upper"))
    visible = _box(raw.get("box_visible"))
    return Person(
        id=raw.get("id"), action=raw.get("action", ""), signalling=is_signalling(raw),
        body=union(visible, upper) if visible is not None else None, upper=upper,
        hands=tuple(_in_image(h["xy"], width, height) for h in raw.get("hands") or ()),
    )


def _in_image(xy, width: float, height: float) -> tuple:
    """A point moved to the nearest point of the image when it lies outside."""
    x, y = xy
    if not 0.0 <= x <= width:
        x = min(max(x, 0.0), width)
    if not 0.0 <= y <= height:
        y = min(max(y, 0.0), height)
    return (x, y)


def check_complete(clip_dir: Path) -> dict:
    """The clip's COMPLETE marker (clipformat.check.read_complete); raises ClipError."""
    try:
        return read_complete(clip_dir)
    except ClipFolderError as exc:
        raise ClipError(str(exc)) from None


def checked_annotations(clip_dir: Path) -> dict:
    """annotations.json checked against COMPLETE (clipformat.check.read_annotations); raises ClipError."""
    try:
        return read_annotations(clip_dir)
    except ClipFolderError as exc:
        raise ClipError(str(exc)) from None


def load_clip(clip_dir: str | Path) -> ClipTruth:
    """Load and check one clip folder; raises ClipError naming the file and key at fault."""
    clip_dir = Path(clip_dir)
    return truth_from_annotations(checked_annotations(clip_dir), clip_dir)


def clip_conditions(ann: dict, clip_dir: Path) -> dict:
    written = ann.get("conditions") or {}
    conditions = {k: written.get(k) for k in CONDITION_KEYS}
    scene_path = Path(clip_dir) / "scene.resolved.yaml"
    scene = {}
    if scene_path.is_file() and any(conditions[k] is None for k in SCENE_CONDITIONS):
        try:
            scene = yaml.load(scene_path.read_text(), Loader=SCENE_LOADER) or {}
        except (OSError, yaml.YAMLError) as exc:
            raise ClipError(f"{scene_path}: cannot read: {exc}") from None
    for key, path in SCENE_CONDITIONS.items():
        if conditions[key] is not None:
            continue
        value = scene
        for part in path:
            value = value.get(part) if isinstance(value, dict) else None
        conditions[key] = value if isinstance(value, (int, float, str)) and not isinstance(value, bool) else None
    if conditions["distractor_people"] is None:
        conditions["distractor_people"] = distractor_people(ann)
    return conditions


def distractor_people(ann: dict) -> int | None:
    """How many labelled people never wave both arms in the clip (walkers, runners, standers,
    confounders); None when no frame labels a person (a box-less real clip)."""
    actions_by_id = defaultdict(set)
    for frame in ann.get("frames") or []:
        for person in frame.get("persons") or []:
            actions_by_id[person.get("id")].add(person.get("action"))
    if not actions_by_id:
        return None
    return sum(SIGNAL_ACTION not in actions for actions in actions_by_id.values())


def truth_from_annotations(ann: dict, clip_dir: Path) -> ClipTruth:
    ann_path = clip_dir / "annotations.json"
    for key in ("fps", "num_frames", "frames"):
        if key not in ann:
            raise ClipError(f"{ann_path}: key '{key}' missing")
    clip_id = ann.get("clip_id", clip_dir.name)
    if not isinstance(clip_id, str) or not SAFE_NAME.match(clip_id):
        raise ClipError(f"{ann_path}: key 'clip_id': must be letters, digits, '.', '_' or '-' "
                        f"(no '/' or '..'), got {clip_id!r}")
    num_frames = int(ann["num_frames"])
    width, height = float(ann.get("width") or math.inf), float(ann.get("height") or math.inf)
    frames: list = [()] * num_frames
    rotations = np.full((num_frames, 3, 3), np.nan)
    translations = np.full((num_frames, 3), np.nan)
    actions = set()
    frame_legs = [None] * num_frames  # per-frame flight.leg (docs/dataset-format.md), when written
    for position, frame in enumerate(ann["frames"]):
        index = frame.get("index", position)
        if not 0 <= index < num_frames:
            raise ClipError(f"{ann_path}: key 'frames[{position}].index': {index} outside 0..{num_frames - 1}")
        persons = tuple(_person(p, width, height) for p in frame.get("persons") or [])
        actions.update(p.action for p in persons)
        frames[index] = persons
        leg = (frame.get("flight") or {}).get("leg")
        frame_legs[index] = leg if isinstance(leg, int) else None
        camera = frame.get("camera") or {}
        if "R_wc" in camera and "t_wc" in camera:
            rotations[index], translations[index] = camera["R_wc"], camera["t_wc"]
    centres = -np.einsum("nji,nj->ni", rotations, translations)  # C = -R_wc^T t_wc per frame
    legs = _leg_starts_written(ann, frame_legs)
    labels = ann.get("labels") or {}
    if labels.get("clip_action"):
        actions.add(labels["clip_action"])
    box_labels = labels.get("boxes", "all")
    return ClipTruth(
        clip_id=clip_id, path=clip_dir, fps=float(ann["fps"]),
        width=int(ann.get("width", 0)), height=int(ann.get("height", 0)), num_frames=num_frames,
        conditions=clip_conditions(ann, clip_dir),
        generator_version=str(ann.get("generator_version", "?")),
        blender_version=str(ann.get("blender_version", "?")),
        frames=frames, camera_centres=None if np.isnan(centres).all() else centres,
        legs=legs,
        actions=frozenset(actions), box_labels=box_labels,
        labelled=[bool(persons) for persons in frames] if box_labels == "partial" else None,
        clip_gesture=_clip_gesture(labels, float(ann["fps"]), num_frames) if box_labels == "none" else None,
    )


def _leg_starts_written(ann: dict, frame_legs: list) -> list | None:
    """First frame of every leg as the clip states it: annotations["flight"]["legs"], else the
    frames where the per-frame `flight.leg` changes; None when the clip says nothing."""
    listed = (ann.get("flight") or {}).get("legs")
    if listed:
        return [int(leg["start_frame"]) for leg in listed]
    if not frame_legs or any(leg is None for leg in frame_legs):
        return None
    return [0] + [t for t in range(1, len(frame_legs)) if frame_legs[t] != frame_legs[t - 1]]


def _clip_gesture(labels: dict, fps: float, num_frames: int) -> tuple | None:
    """[start, end) frames of a box-less clip's signal, from labels.gesture (seconds)."""
    if labels.get("clip_action") != SIGNAL_ACTION:
        return None
    gesture = labels.get("gesture") or {}
    start = gesture.get("start_s") or 0.0
    end = gesture.get("end_s")
    return (math.ceil(start * fps), num_frames if end is None else min(num_frames, math.ceil(end * fps)))


def find_clips(folder: str | Path) -> list[Path]:
    """Clip folders directly inside `folder` (those holding annotations.json), in name order."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ClipError(f"{folder}: not a folder")
    clips = sorted(p for p in folder.iterdir() if p.is_dir() and (p / "annotations.json").exists()
                   and not p.name.endswith(".partial"))
    if not clips:
        hint = "; it is a clip folder itself: give its parent" if (folder / "annotations.json").exists() else ""
        raise ClipError(f"{folder}: holds no clip folders (folders with annotations.json){hint}")
    return clips

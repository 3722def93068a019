"""Real footage as a suite: a folder of videos plus a small labels file (docs/real-footage.md).

``load_suite`` hands a labels file (``format: wavebench-real/1``), or a suite file with
``real_footage: <labels file>``, to ``load_real_suite``. ``ensure_rendered`` then calls
``ensure_converted``, which decodes each video once into a clip folder of the dataset
format (docs/dataset-format.md) under ``<cache>/real/<key>/``, keyed by the video's
bytes, its labels and this converter's version. Clips without boxes carry
``labels.boxes: "none"`` so the scorer marks box-dependent metrics n/a.
"""
from __future__ import annotations

import csv
import hashlib
import shutil
from pathlib import Path

import cv2

from clipformat.check import FORMAT as CLIP_FORMAT, is_complete
from clipformat.writer import finish_clip_folder, partial_dir
from suites.export.ava import ACTIONS
from suites.model import CLIP_ID_PATTERN, Suite, SuiteClip, Versions
from generator import assets
from generator.humans.actions import SIGNAL_ACTIONS
from clipformat.yaml_loader import SpecDocument, SpecError, load_yaml

FORMAT = "wavebench-real/1"
CONVERTER_VERSION = "real-footage/1"
LABEL_KEYS = {"format", "name", "description", "fps", "clips"}
CLIP_KEYS = {"id", "video", "action", "fps", "conditions", "gesture", "boxes"}
BOX_COLUMNS = ("frame", "person", "action", "x_min", "y_min", "x_max", "y_max")
OPTIONAL_COLUMNS = ("upper_x_min", "upper_y_min", "upper_x_max", "upper_y_max",
                    "left_hand_x", "left_hand_y", "right_hand_x", "right_hand_y")


def load_real_suite(doc: SpecDocument, path: Path) -> Suite:
    """A Suite of real clips from a suite file naming a labels file, or the labels file itself."""
    if "real_footage" in doc.data:
        extra = set(doc.data) - {"real_footage", "name", "description"}
        if extra:
            raise doc.error((sorted(extra)[0],), "a real-footage suite has only name, description and real_footage")
        labels_path = (path.parent / str(doc.data["real_footage"])).resolve()
        if not labels_path.is_file():
            raise doc.error(("real_footage",), f"labels file not found: {labels_path}")
        suite = load_real_suite(load_yaml(labels_path), labels_path)
        suite.name = doc.data.get("name", path.stem)
        suite.path = path
        return suite
    labels = doc.data
    doc.check_keys((), labels, LABEL_KEYS, required={"format", "clips"})
    if labels["format"] != FORMAT:
        raise doc.error(("format",), f"must be {FORMAT!r}, got {labels['format']!r}")
    entries = labels["clips"]
    if not isinstance(entries, list) or not entries:
        raise doc.error(("clips",), "must be a non-empty list of videos")
    clips, seen = [], set()
    for index, entry in enumerate(entries):
        clip = _real_clip(doc, ("clips", index), entry, path.parent, labels.get("fps"))
        if clip.id in seen:
            raise doc.error(("clips", index, "id"), f"clip id '{clip.id}' is used twice")
        seen.add(clip.id)
        clips.append(clip)
    return Suite(name=str(labels.get("name", path.parent.name)), path=path,
                 description=str(labels.get("description", "")), preset=None, clips=clips,
                 versions=Versions(generator=CONVERTER_VERSION, blender="none"), kind="real")


def _real_clip(doc: SpecDocument, where: tuple, entry, base: Path, default_fps) -> SuiteClip:
    doc.check_keys(where, entry, CLIP_KEYS, required={"id", "video", "action"})
    clip_id = entry["id"]
    if not isinstance(clip_id, str) or not CLIP_ID_PATTERN.match(clip_id):
        raise doc.error(where + ("id",), f"must be letters, digits, '.', '_' or '-', got {clip_id!r}")
    video = base / str(entry["video"])
    if not video.is_file():
        raise doc.error(where + ("video",), f"video not found: {video}")
    if entry["action"] not in ACTIONS:
        raise doc.error(where + ("action",), f"unknown action {entry['action']!r} (known: {', '.join(ACTIONS)})")
    fps = entry.get("fps", default_fps)
    if fps is not None and (isinstance(fps, bool) or not isinstance(fps, (int, float)) or fps <= 0):
        raise doc.error(where + ("fps",), f"must be a frame rate > 0, got {fps!r}")
    gesture = entry.get("gesture")
    if gesture is not None:
        doc.check_keys(where + ("gesture",), gesture, {"start_s", "end_s"}, required={"start_s"})
        for key in ("start_s", "end_s"):
            value = gesture.get(key)
            if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0):
                raise doc.error(where + ("gesture", key), f"must be seconds from the start, got {value!r}")
    boxes_file = base / str(entry["boxes"]) if entry.get("boxes") else None
    boxes = _read_boxes(doc, where + ("boxes",), boxes_file) if boxes_file else None
    conditions = entry.get("conditions") or {}
    if not isinstance(conditions, dict):
        raise doc.error(where + ("conditions",), "must be a mapping such as {altitude_m: 12, light: overcast}")
    spec = {"id": clip_id, "video": str(entry["video"]), "video_sha256": _sha256(video),
            "action": entry["action"], "fps": fps, "conditions": conditions, "gesture": gesture,
            "boxes": boxes, "converter": CONVERTER_VERSION}
    return SuiteClip(id=clip_id, scene=video, overrides={}, spec=spec, tags=dict(conditions),
                     source=f"{doc.file}:{doc.line_of(where)}")


def _read_boxes(doc: SpecDocument, where: tuple, path: Path) -> list[dict]:
    """Rows of a boxes CSV as dicts; errors name the CSV's line and column."""
    if not path.is_file():
        raise doc.error(where, f"boxes file not found: {path}")
    with open(path, newline="") as handle:
        reader = csv.DictReader(handle)
        missing = [c for c in BOX_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise SpecError(str(path), 1, missing[0], f"missing column (needed: {', '.join(BOX_COLUMNS)})")
        rows = []
        for row in reader:
            rows.append(_box_row(path, reader.line_num, row))
    return rows


def _box_row(path: Path, line: int, row: dict) -> dict:
    def number(column: str, required: bool):
        text = (row.get(column) or "").strip()
        if not text:
            if required:
                raise SpecError(str(path), line, column, "must be a number, got an empty cell")
            return None
        try:
            return float(text)
        except ValueError:
            raise SpecError(str(path), line, column, f"must be a number, got {text!r}") from None

    action = (row.get("action") or "").strip()
    if action not in ACTIONS:
        raise SpecError(str(path), line, "action", f"unknown action {action!r} (known: {', '.join(ACTIONS)})")
    frame, person = number("frame", True), number("person", True)
    if not frame.is_integer() or frame < 0 or not person.is_integer() or person < 1:
        raise SpecError(str(path), line, "frame", "frame must be a whole number >= 0 and person >= 1")
    box = [number(c, True) for c in BOX_COLUMNS[3:]]
    if box[2] <= box[0] or box[3] <= box[1]:
        raise SpecError(str(path), line, "x_max", f"the box {box} is empty or inverted")
    extra = {c: number(c, False) for c in OPTIONAL_COLUMNS}
    upper = [extra[c] for c in OPTIONAL_COLUMNS[:4]]
    return {"frame": int(frame), "person": int(person), "action": action, "box": box,
            "upper": upper if None not in upper else None,
            "hands": [{"side": side, "xy": [extra[f"{side}_hand_x"], extra[f"{side}_hand_y"]], "visible": True}
                      for side in ("left", "right") if extra[f"{side}_hand_x"] is not None
                      and extra[f"{side}_hand_y"] is not None]}


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def ensure_converted(suite: Suite, cache_dir: Path | None = None) -> list[Path]:
    """Decode each real video into a clip folder (once); the folders in suite order."""
    root = Path(cache_dir or assets.cache_dir()) / "real"
    folders = []
    for clip in suite.clips:
        folder = root / clip.key(None, suite.versions)
        if not is_complete(folder):
            convert_video(clip, folder)
        folders.append(folder)
    return folders


def convert_video(clip: SuiteClip, out_dir: Path) -> Path:
    """Frames as PNG in <out>.partial, then clipformat's finish (annotations.json, COMPLETE, the rename)."""
    partial = partial_dir(out_dir)
    if partial.exists():
        shutil.rmtree(partial)
    (partial / "frames").mkdir(parents=True)
    capture = cv2.VideoCapture(str(clip.scene))
    if not capture.isOpened():
        raise SpecError(str(clip.scene), None, "video", "OpenCV cannot open this video")
    fps = clip.spec["fps"] or capture.get(cv2.CAP_PROP_FPS)
    if not fps or fps <= 0:
        raise SpecError(clip.source, None, "fps", f"the video {clip.scene.name} has no frame rate; give fps")
    count, size = 0, None
    while True:
        ok, image = capture.read()
        if not ok:
            break
        size = size or (image.shape[1], image.shape[0])
        cv2.imwrite(str(partial / "frames" / f"{count:06d}.png"), image)
        count += 1
    capture.release()
    if count == 0:
        raise SpecError(str(clip.scene), None, "video", "no frame could be decoded")
    return finish_clip_folder(partial, out_dir, real_annotations(clip, float(fps), count, size))


def real_annotations(clip: SuiteClip, fps: float, count: int, size: tuple) -> dict:
    spec = clip.spec
    boxes = spec["boxes"]
    per_frame: dict[int, list] = {}
    for row in boxes or []:
        if row["frame"] < count:
            per_frame.setdefault(row["frame"], []).append(row)
    gesture = spec["gesture"] or {}
    start, end = gesture.get("start_s", 0.0 if spec["action"] in SIGNAL_ACTIONS else None), gesture.get("end_s")
    frames = []
    for index in range(count):
        time_s = index / fps
        active = start is not None and time_s >= start and (end is None or time_s < end)
        frames.append({"index": index, "time_s": time_s, "camera": None, "H_to_prev": None,
                       "persons": [_person(row, active) for row in per_frame.get(index, [])]})
    coverage = "none" if not boxes else "all" if len(per_frame) == count else "partial"
    return {
        "format": CLIP_FORMAT, "clip_id": clip.id, "seed": None, "fps": fps,
        "width": size[0], "height": size[1], "num_frames": count,
        "generator_version": CONVERTER_VERSION, "blender_version": "none",
        "conditions": spec["conditions"],
        "source": {"kind": "real", "video": spec["video"], "video_sha256": spec["video_sha256"]},
        "labels": {"clip_action": spec["action"], "boxes": coverage,
                   "gesture": {"start_s": start, "end_s": end} if start is not None else None},
        "frames": frames,
    }


def _person(row: dict, gesture_window: bool) -> dict:
    signalling = row["action"] in SIGNAL_ACTIONS and gesture_window
    return {"id": row["person"], "action": row["action"], "box_visible": row["box"], "box_amodal": row["box"],
            "box_upper": row["upper"], "hands": row["hands"], "visible_fraction": None,
            "gesture_active": signalling, "gesture_rate_hz": None}


def box_metrics_available(annotations: dict) -> bool:
    """False for a real clip labelled without boxes: box-dependent metrics are n/a for it."""
    labels = annotations.get("labels") or {}
    return labels.get("boxes", "all") != "none"

"""COCO JSON: one image per frame, one annotation per visible person (category 'person').

Layout written::

    <out>/coco/<name>.json         images, annotations, categories (+ videos, track ids)
    <out>/coco/images/<clip id>    a symbolic link to the clip's frames/ folder

``bbox`` is the visible box as COCO's ``[x, y, width, height]`` in the dataset's pixel
conventions (origin at the top-left corner of the top-left pixel). Keypoints are the two
hands: ``[x, y, v]`` with v = 2 visible, 1 labelled but hidden. Beyond plain COCO each
image carries ``video_id``/``frame_index`` and each annotation ``track_id``, ``action``,
``bbox_amodal`` and ``bbox_upper`` (pycocotools ignores keys it does not use).
"""
from __future__ import annotations

import json
import os
from pathlib import Path

from suites.export.clips import ExportClip, visible_persons, xywh

PERSON = {"id": 1, "name": "person", "supercategory": "person",
          "keypoints": ["left_hand", "right_hand"], "skeleton": []}


def export_coco(clips: list[ExportClip], out_dir: Path, name: str) -> Path:
    folder = Path(out_dir) / "coco"
    (folder / "images").mkdir(parents=True, exist_ok=True)
    videos, images, annotations = [], [], []
    for video_id, clip in enumerate(clips, start=1):
        _link_frames(clip, folder / "images" / clip.id)
        width, height = clip.size
        videos.append({"id": video_id, "name": clip.id, "fps": clip.fps, "width": width, "height": height,
                       "conditions": clip.annotations.get("conditions") or {}})
        for frame in clip.frames:
            image_id = len(images) + 1
            images.append({"id": image_id, "file_name": f"{clip.id}/{frame['index']:06d}.png",
                           "width": width, "height": height, "video_id": video_id,
                           "frame_index": frame["index"], "time_s": frame.get("time_s")})
            for person in visible_persons(frame):
                annotations.append(_annotation(len(annotations) + 1, image_id, video_id, person))
    path = folder / f"{name}.json"
    document = {"info": {"description": f"wavebench suite {name}", "version": "1"},
                "licenses": [], "categories": [PERSON], "videos": videos,
                "images": images, "annotations": annotations}
    path.write_text(json.dumps(document))
    return path


def _annotation(ann_id: int, image_id: int, video_id: int, person: dict) -> dict:
    bbox = xywh(person["box_visible"])
    keypoints = []
    for side in ("left", "right"):
        hand = next((h for h in person.get("hands") or [] if h.get("side") == side), None)
        if hand is None:
            keypoints += [0.0, 0.0, 0]
        else:
            keypoints += [float(hand["xy"][0]), float(hand["xy"][1]), 2 if hand.get("visible") else 1]
    return {
        "id": ann_id, "image_id": image_id, "category_id": PERSON["id"], "bbox": bbox,
        "area": bbox[2] * bbox[3], "iscrowd": 0, "keypoints": keypoints,
        "num_keypoints": sum(1 for v in keypoints[2::3] if v > 0),
        "track_id": person["id"], "video_id": video_id, "action": person.get("action"),
        "visible_fraction": person.get("visible_fraction"),
        "bbox_amodal": xywh(person["box_amodal"]) if person.get("box_amodal") else None,
        "bbox_upper": xywh(person["box_upper"]) if person.get("box_upper") else None,
    }


def _link_frames(clip: ExportClip, link: Path) -> None:
    target = (clip.folder / "frames").resolve()
    if link.is_symlink() or link.exists():
        if link.is_symlink() and Path(os.readlink(link)) == target:
            return
        link.unlink()
    link.symlink_to(target, target_is_directory=True)

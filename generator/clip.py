"""The clip folder (docs/dataset-format.md): resumable partial folders, annotations, the finish.

Plain Python. A clip is rendered into `<clip>.partial/`; the worker fills frames/, exr/
and gt/ (per-frame ground truth); ``finish_clip`` assembles the annotations (adding each
frame's ground-plane homography to the previous frame) and writes the preview video, then
hands the folder to clipformat.writer, which writes annotations.json and COMPLETE and
renames the folder to `<clip>/`. While a clip folder is written, its writer holds
`<clip>.lock` (``out_lock``), so two renders never write one folder at once.
"""
from __future__ import annotations

import fcntl
import json
import os
import shutil
import threading
from contextlib import contextmanager
from pathlib import Path

import cv2
import numpy as np
import yaml

from clipformat.check import FORMAT, is_complete
from clipformat.writer import finish_clip_folder, partial_dir
from generator import source_version
from generator.camera import homography_to_prev
from generator.spec import scene_conditions
from generator.world import world_ground_truth

EXR_CHANNELS = {"depth": "Depth.V", "instance_id": "IndexOB.V"}
_held_locks = threading.local()  # .files: (st_dev, st_ino) of the lock files this thread holds


class FolderBusy(RuntimeError):
    """Another process holds the lock of the clip folder (out_lock with wait=False)."""


def frame_name(index: int) -> str:
    return f"{index:06d}"


@contextmanager
def out_lock(out_dir: Path, wait: bool = True):
    """Hold the exclusive lock `<out_dir>.lock` while the clip folder `out_dir` is written.
    Another process waits for it, or with wait=False gets FolderBusy at once. A thread that
    holds it already goes on (the suite executor holds it and then calls the renderer, which
    takes it again); the lock file is known by its inode, whatever path names it."""
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    lock_path = out_dir.with_name(out_dir.name + ".lock")
    held = _held_locks.__dict__.setdefault("files", set())
    with open(lock_path, "a") as handle:
        info = os.fstat(handle.fileno())
        identity = (info.st_dev, info.st_ino)
        if identity in held:
            yield
            return
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        except BlockingIOError:
            raise FolderBusy(f"another render is writing this clip folder now (it holds {lock_path})") from None
        held.add(identity)
        try:
            yield
        finally:
            held.discard(identity)
            fcntl.flock(handle, fcntl.LOCK_UN)


def dump_spec(spec: dict) -> str:
    return yaml.safe_dump(spec, sort_keys=False, default_flow_style=None, width=100)


def prepare_partial(out_dir: Path, spec: dict) -> Path:
    """The partial folder for `spec`: kept (to resume) when it was started for the same
    resolved spec, else emptied and restarted."""
    partial = partial_dir(out_dir)
    text = dump_spec(spec)
    spec_file = partial / "scene.resolved.yaml"
    if partial.exists() and not (spec_file.is_file() and spec_file.read_text() == text):
        shutil.rmtree(partial)
    partial.mkdir(parents=True, exist_ok=True)
    if not spec_file.exists():
        tmp = partial / "scene.resolved.tmp.yaml"
        tmp.write_text(text)
        os.replace(tmp, spec_file)
    return partial


def same_clip(out_dir: Path, spec: dict) -> bool:
    """True if `out_dir` is a complete clip of exactly this resolved spec."""
    spec_file = out_dir / "scene.resolved.yaml"
    return is_complete(out_dir) and spec_file.is_file() and spec_file.read_text() == dump_spec(spec)


def assemble_annotations(partial: Path, spec: dict) -> dict:
    first, end = spec["frames"]
    width, height = spec["camera"]["resolution"]
    frames, prev = [], None
    for index in range(end - first):
        record = json.loads((partial / "gt" / f"{frame_name(index)}.json").read_text())
        cam = record["camera"]
        pose = (np.array(cam["R_wc"]), np.array(cam["t_wc"]))
        K = np.array(cam["K"])
        record["H_to_prev"] = None if prev is None else homography_to_prev(K, pose, prev).tolist()
        frames.append(record)
        prev = pose
    meta_file = partial / "gt" / "persons_meta.json"
    engine = json.loads((partial / "gt" / "engine.json").read_text())
    return {
        "format": FORMAT, "clip_id": spec["clip_id"], "seed": spec["seed"], "fps": spec["camera"]["fps"],
        "width": width, "height": height, "num_frames": end - first, "first_timeline_frame": first,
        "generator_version": source_version(), "blender_version": engine["blender_version"],
        "conditions": scene_conditions(spec),
        "world": world_ground_truth(spec),
        "exr_layers": dict(EXR_CHANNELS),
        "persons_meta": json.loads(meta_file.read_text()) if meta_file.exists() else [],
        "frames": frames,
    }


def write_preview(partial: Path, count: int, fps: float) -> None:
    """preview.mp4 (lossy, for people to look at; never used for scoring)."""
    first = cv2.imread(str(partial / "frames" / f"{frame_name(0)}.png"))
    height, width = first.shape[:2]
    tmp = partial / "preview.tmp.mp4"
    writer = cv2.VideoWriter(str(tmp), cv2.VideoWriter_fourcc(*"mp4v"), fps, (width, height))
    if not writer.isOpened():
        raise OSError(f"cannot write a preview video to {tmp}")
    for index in range(count):
        writer.write(cv2.imread(str(partial / "frames" / f"{frame_name(index)}.png")))
    writer.release()
    os.replace(tmp, partial / "preview.mp4")


def finish_clip(partial: Path, out_dir: Path, spec: dict) -> Path:
    """The preview, then annotations.json and COMPLETE; the worker's gt/ and render.log go."""
    annotations = assemble_annotations(partial, spec)
    if spec["render"]["preview"]:
        write_preview(partial, annotations["num_frames"], spec["camera"]["fps"])
    return finish_clip_folder(partial, out_dir, annotations, scratch=("gt", "render.log"))

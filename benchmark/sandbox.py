"""The private view of a clip one adapter run gets: the frames, the platform's facts, nothing else.

    <tmp>/wavebench-view-XXXX/clip/frames/000000.png ...   copies, read-only
    <tmp>/wavebench-view-XXXX/clip/frames/platform.json     what the drone knows about itself
                                                            (protocol 2, docs/adapter-protocol.md)
    <tmp>/wavebench-view-XXXX/clip/annotations.json         only for an adapter with
                                                            uses_ground_truth (the oracle)

Frames are copied (not hard-linked: a hard link would let the adapter write into the
cache's file) and every copy is checked against the clip's checksums on the way
(benchmark/clipcheck.py), so the adapter sees exactly the frames that are scored, and a
clip changed since it was checked is an error for that run, never scored. The folder
holds no truth: `../annotations.json` of the frames folder does not exist for a detector.
The oracle's door to the truth is explicit: the harness puts annotations.json there for
an adapter whose class sets `uses_ground_truth`, and such an adapter's rows are marked
"upper bound" everywhere. The view is removed when the run ends.

`platform.json` holds what a drone knows about itself and nothing about the scene: the frame
rate and size, the camera intrinsics K, and per frame the altitude above the ground plane
and the gimbal pitch (its telemetry), taken from the clip's per-frame `camera` record. Each
key is picked by name (`platform_facts`); no person, box, world or condition field is read.
A clip without camera records (real footage) gives only the frame rate and size.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import stat
import tempfile
from contextlib import contextmanager
from pathlib import Path

from detector_adapters.base import PLATFORM_FILE, PROTOCOL_VERSION

from clipformat.check import ANNOTATIONS
from .clip_truth import ClipError

READ_ONLY_FILE = stat.S_IRUSR | stat.S_IRGRP | stat.S_IROTH
READ_ONLY_DIR = READ_ONLY_FILE | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH


class ClipChanged(ClipError):
    """A clip file no longer matches the checksum taken when the clip was checked."""


def _copy_checked(source: Path, target: Path, expected: str, name: str) -> None:
    data = _read_checked(source, expected, name)
    target.write_bytes(data)
    os.chmod(target, READ_ONLY_FILE)


def _read_checked(source: Path, expected: str, name: str) -> bytes:
    data = source.read_bytes()
    if hashlib.sha256(data).hexdigest() != expected:
        raise ClipChanged(f"{name} changed since the clip was checked (sha256 differs); not scored")
    return data


def _pitch_and_altitude(camera: dict) -> tuple[float, float] | None:
    """(gimbal pitch in degrees, altitude in metres) of one frame's camera pose, or None.

    The optical axis in the world frame is R_wc's third row (camera z = R_wc @ X_world);
    pitch is its angle to the horizontal, negative below it (-90: straight down, the
    gimbal convention of DJI's telemetry). Altitude is the camera centre's height above
    the ground plane z = 0: C = -R_wc^T t_wc.
    """
    try:
        r, t = camera["R_wc"], camera["t_wc"]
        axis_z = float(r[2][2])
        height = -sum(float(r[row][2]) * float(t[row]) for row in range(3))
    except (KeyError, IndexError, TypeError, ValueError):
        return None
    if not (math.isfinite(axis_z) and math.isfinite(height)):
        return None
    return math.degrees(math.asin(max(-1.0, min(1.0, axis_z)))), height


def _intrinsics(camera: dict) -> list | None:
    try:
        k = [[float(v) for v in row] for row in camera["K"]]
    except (KeyError, TypeError, ValueError):
        return None
    return k if len(k) == 3 and all(len(row) == 3 for row in k) and all(map(math.isfinite, sum(k, []))) else None


def platform_facts(annotations: dict) -> dict:
    """What the drone knows about itself, picked by name from a clip's annotations.

    Always: `protocol`, `fps`, `width`, `height`. `camera.K` when every frame records the
    same intrinsics; `telemetry` (per frame, in frame order: `altitude_m`, `gimbal_pitch_deg`)
    when every frame records a camera pose. Rounded as telemetry is (1 cm, 0.1 degree).
    Nothing else of the annotations is read: no person, box, world or condition field.
    """
    facts = {"protocol": PROTOCOL_VERSION, "fps": float(annotations["fps"]),
             "width": int(annotations.get("width") or 0), "height": int(annotations.get("height") or 0)}
    frames = sorted(annotations.get("frames") or [], key=lambda f: f.get("index", 0))
    cameras = [f.get("camera") if isinstance(f.get("camera"), dict) else None for f in frames]
    if not frames or len(frames) != int(annotations.get("num_frames", len(frames))) or None in cameras:
        return facts
    intrinsics = [_intrinsics(c) for c in cameras]
    if intrinsics[0] is not None and all(k == intrinsics[0] for k in intrinsics):
        facts["camera"] = {"K": intrinsics[0]}
    poses = [_pitch_and_altitude(c) for c in cameras]
    if None not in poses:
        facts["telemetry"] = {"altitude_m": [round(h, 2) for _, h in poses],
                              "gimbal_pitch_deg": [round(p, 1) for p, _ in poses]}
    return facts


def _fill(view: Path, clip_dir: Path, sums: dict[str, str], with_truth: bool) -> Path:
    frames = view / "frames"
    frames.mkdir(parents=True)
    for name, digest in sums.items():
        if name.startswith("frames/"):
            _copy_checked(clip_dir / name, view / name, digest, name)
        elif name == ANNOTATIONS:
            data = _read_checked(clip_dir / name, digest, name)
            (frames / PLATFORM_FILE).write_text(json.dumps(platform_facts(json.loads(data))) + "\n")
            os.chmod(frames / PLATFORM_FILE, READ_ONLY_FILE)
            if with_truth:
                (view / name).write_bytes(data)
                os.chmod(view / name, READ_ONLY_FILE)
    os.chmod(frames, READ_ONLY_DIR)
    os.chmod(view, READ_ONLY_DIR)
    return frames


def _remove(root: Path) -> None:
    """Remove the view whatever the adapter did to its modes."""
    for folder, _, _ in os.walk(root):
        try:
            os.chmod(folder, stat.S_IRWXU)
        except OSError:
            pass
    shutil.rmtree(root, ignore_errors=True)


@contextmanager
def private_view(clip_dir: Path, sums: dict[str, str], with_truth: bool = False):
    """Yields the frames folder of a fresh checked copy of the clip; raises ClipChanged."""
    root = Path(tempfile.mkdtemp(prefix="wavebench-view-"))
    try:
        yield _fill(root / "clip", Path(clip_dir), sums, with_truth)
    finally:
        _remove(root)

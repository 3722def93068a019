"""The render worker: `python -m generator.blender.worker PARTIAL_DIR` (one clip, fresh Blender).

Reads PARTIAL_DIR/scene.resolved.yaml, builds the scene and renders every frame of its
range that is not yet done, writing per clip frame i (= timeline frame - first):
frames/i.png, exr/i.exr, then gt/i.json last (a frame is done when its json exists).
Progress goes to stdout as lines "@@wavebench frame DONE TOTAL [WALL_S CPU_S]" (that frame's
render, sensor and file writing: wall-clock and CPU seconds of all threads); everything else
Blender prints is left for the parent to log.
"""
from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import bpy
import cv2
import numpy as np
import OpenEXR
import yaml

from generator import sensor
from generator.blender import camera as blender_camera
from generator.blender.light import add_sun_and_sky
from generator.blender.render import Renderer
from generator.blender.world import BuiltWorld, build_world
from generator.camera import camera_pose, camera_record, frame_time, intrinsics
from generator.clip import EXR_CHANNELS, frame_name
from generator.flight import flight_state

PROTOCOL = "@@wavebench"


def write_atomic(path: Path, write) -> None:
    """Write through a temporary name in the same folder (keeping the suffix), then rename."""
    tmp = path.with_name(f"{path.stem}.tmp{path.suffix}")
    write(tmp)
    os.replace(tmp, path)


def write_png(path: Path, rgb: np.ndarray) -> None:
    if not cv2.imwrite(str(path), rgb[..., ::-1], [cv2.IMWRITE_PNG_COMPRESSION, 3]):
        raise OSError(f"cannot write {path}")


def write_exr(path: Path, depth: np.ndarray, instance_id: np.ndarray) -> None:
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    channels = {EXR_CHANNELS["depth"]: depth.astype(np.float32),
                EXR_CHANNELS["instance_id"]: instance_id.astype(np.uint32)}
    with OpenEXR.File(header, channels) as f:
        f.write(str(path))


def load_people(spec: dict):
    """The people plug-in's scene handle, or None for a clip without actors."""
    if not spec.get("actors"):
        return None
    from generator.blender import people
    return people.add_people(spec)


def frame_record(spec: dict, frame: int, K: np.ndarray, pose: tuple, persons: list) -> dict:
    state = flight_state(spec["flight"], spec["flight"]["start_s"] + frame_time(spec, frame))
    return {"index": frame - spec["frames"][0], "timeline_frame": frame, "time_s": frame_time(spec, frame),
            "camera": camera_record(K, *pose),
            "flight": {"position_m": list(state.position), "leg": state.leg, "hovering": state.hovering},
            "persons": persons}


@dataclass
class Stage:
    """The built Blender scene of one clip."""
    spec: dict
    scene: bpy.types.Scene
    world: BuiltWorld
    camera: bpy.types.Object
    K: np.ndarray
    people: object          # the people plug-in's handle, or None


def build_stage(spec: dict, partial: Path) -> Stage:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    width, height = spec["camera"]["resolution"]
    K = intrinsics(width, height, spec["camera"]["hfov_deg"])
    world = build_world(spec, scene.collection)
    add_sun_and_sky(scene, spec["light"])
    cam = blender_camera.add_camera(scene, K, width, height)
    people = load_people(spec)
    if people is not None:
        write_atomic(partial / "gt" / "persons_meta.json",
                     lambda p: p.write_text(json.dumps(people.persons_meta())))
    return Stage(spec, scene, world, cam, K, people)


def render_frame(stage: Stage, renderer: Renderer, partial: Path, frame: int) -> None:
    """Render timeline frame `frame` and write its PNG, EXR and (last) its ground truth."""
    spec = stage.spec
    width, height = spec["camera"]["resolution"]
    pose = camera_pose(spec, frame)
    blender_camera.set_pose(stage.camera, *pose)
    stage.world.set_time(frame_time(spec, frame))
    if stage.people is not None:
        stage.people.pose_frame(frame)
    out = renderer.render(frame)
    rgb = sensor.expose(out.colour, spec["sensor"], spec["camera"]["exposure_ev"],
                        sensor.auto_exposure(spec["light"]), spec["seed"], frame)
    name = frame_name(frame - spec["frames"][0])
    write_atomic(partial / "frames" / f"{name}.png", lambda p: write_png(p, rgb))
    write_atomic(partial / "exr" / f"{name}.exr", lambda p: write_exr(p, out.depth, out.instance_id))
    persons = []
    if stage.people is not None:
        cam_dict = {**camera_record(stage.K, *pose), "width": width, "height": height}
        persons = stage.people.frame_ground_truth(frame, cam_dict, out.instance_id)
    record = frame_record(spec, frame, stage.K, pose, persons)
    write_atomic(partial / "gt" / f"{name}.json", lambda p: p.write_text(json.dumps(record)))


def render_clip(partial: Path) -> None:
    spec = yaml.safe_load((partial / "scene.resolved.yaml").read_text())
    first, end = spec["frames"]
    for sub in ("frames", "exr", "gt"):
        (partial / sub).mkdir(exist_ok=True)
    todo = [f for f in range(first, end) if not (partial / "gt" / f"{frame_name(f - first)}.json").exists()]
    done = (end - first) - len(todo)
    print(f"{PROTOCOL} frame {done} {end - first}", flush=True)
    if not todo:
        return
    stage = build_stage(spec, partial)
    write_atomic(partial / "gt" / "engine.json",
                 lambda p: p.write_text(json.dumps({"blender_version": bpy.app.version_string})))
    shm = Path("/dev/shm")
    with tempfile.TemporaryDirectory(prefix="wavebench-render-", dir=shm if shm.is_dir() else None) as scratch:
        renderer = Renderer(spec, stage.scene, Path(scratch))
        for frame in todo:
            started, cpu_started = time.perf_counter(), time.process_time()
            render_frame(stage, renderer, partial, frame)
            done += 1
            print(f"{PROTOCOL} frame {done} {end - first} {time.perf_counter() - started:.4f} "
                  f"{time.process_time() - cpu_started:.4f}", flush=True)


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python -m generator.blender.worker PARTIAL_DIR", file=sys.stderr)
        return 2
    render_clip(Path(argv[0]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

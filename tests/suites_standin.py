"""A stand-in for generator.api used by the suite, cache and executor tests where the thing
under test is the suite machinery, not Blender. It writes real clip folders in the
dataset format (docs/dataset-format.md) with tiny PNG frames, counting its renders in a
log file so the tests can see what was rendered. The real renderer is exercised by the
tests marked as such in test_executors.py.
"""
from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np
import yaml

from clipformat.check import FORMAT
from clipformat.writer import finish_clip_folder, partial_dir

def resolve_scene(scene_path, overrides=None) -> dict:
    spec = yaml.safe_load(Path(scene_path).read_text())
    _merge(spec, overrides or {})
    spec["frames"] = [0, spec["num_frames"]]
    return spec


def _merge(target: dict, overrides: dict) -> None:
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(target.get(key), dict):
            _merge(target[key], value)
        else:
            target[key] = value


def render_scene(scene_path, out_dir, preset=None, overrides=None) -> Path:
    spec = resolve_scene(scene_path, overrides)
    if spec.get("fail"):
        raise RuntimeError(f"stand-in asked to fail for {spec.get('name')}")
    out_dir = Path(out_dir)
    partial = partial_dir(out_dir)
    (partial / "frames").mkdir(parents=True, exist_ok=True)
    count = spec["num_frames"]
    value = int(spec.get("brightness", 100))
    for index in range(count):
        image = np.full((12, 16, 3), (value + index) % 256, np.uint8)
        cv2.imwrite(str(partial / "frames" / f"{index:06d}.png"), image)
        time.sleep(float(spec.get("seconds_per_frame", 0.0)))
    (partial / "scene.resolved.yaml").write_text(yaml.safe_dump(spec))
    finish_clip_folder(partial, out_dir, clip_annotations(spec, count, preset))
    if spec.get("render_log"):  # tests count renders here
        with open(spec["render_log"], "a") as handle:
            handle.write(f"{spec.get('name')} {preset}\n")
    return out_dir


def clip_annotations(spec: dict, count: int, preset) -> dict:
    persons = [{"id": 1, "action": spec.get("action", "wave_both"),
                "box_visible": [2.0, 3.0, 8.0, 11.0], "box_amodal": [2.0, 3.0, 8.0, 11.0],
                "box_upper": [2.0, 3.0, 8.0, 7.0], "hands": [], "visible_fraction": 1.0,
                "gesture_active": True, "gesture_rate_hz": 1.2}]
    frames = [{"index": i, "time_s": i / 10.0, "camera": {}, "H_to_prev": None, "persons": persons}
              for i in range(count)]
    annotations = {"format": FORMAT, "clip_id": spec.get("name"), "seed": 1, "fps": 10.0,
            "width": 16, "height": 12, "num_frames": count, "preset": preset,
            "conditions": {"altitude_m": spec.get("altitude_m")}, "frames": frames}
    if "generator_version" in spec:  # tests make a clip look made by other generator code
        annotations["generator_version"] = spec["generator_version"]
    return annotations


def rendered_names(log: Path) -> list[str]:
    return log.read_text().split("\n")[:-1] if log.exists() else []

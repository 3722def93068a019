"""Real (tiny) renders through the worker: determinism, resume after an interrupt, and camera
ground truth checked against the pixels (homography) and the depth pass (analytic ground)."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import OpenEXR
import pytest

from generator.api import render_scene, resolve_scene
from generator.clip import prepare_partial

REPO = Path(__file__).resolve().parent.parent
TINY = """\
seed: 3
duration: 0.14
camera: {resolution: [160, 120]}
world:
  extent_m: [60, 60]
  ground: {texel_m: 0.08}
  trees: {count: 3}
  bushes: {count: 2}
  rocks: {count: 5}
  paths: {count: 1}
shake: {level: medium}
flight: {start_s: 2.0}
render: {preview: false}
"""


def pixels(clip: Path) -> list:
    return [cv2.imread(str(p), cv2.IMREAD_UNCHANGED) for p in sorted((clip / "frames").glob("*.png"))]


def exr_channels(path: Path) -> dict:
    with OpenEXR.File(str(path)) as f:
        return {name: np.array(c.pixels) for name, c in f.channels().items()}


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    root = tmp_path_factory.mktemp("tiny")
    scene = root / "tiny.yaml"
    scene.write_text(TINY)
    return scene, render_scene(scene, root / "a")


def test_clip_folder_follows_the_format(tiny):
    scene, clip = tiny
    ann = json.loads((clip / "annotations.json").read_text())
    marker = json.loads((clip / "COMPLETE").read_text())
    assert marker["frames"] == ann["num_frames"] == 4 == len(pixels(clip))
    assert not (clip.parent / "a.partial").exists()
    assert ann["frames"][0]["H_to_prev"] is None and len(ann["frames"][1]["H_to_prev"]) == 3
    assert [t["sway_hz"] > 0 for t in ann["world"]["trees"]] == [True] * 3
    ids = exr_channels(clip / "exr" / "000000.exr")[ann["exr_layers"]["instance_id"]]
    assert ids.dtype == np.uint32 and set(np.unique(ids)) <= {1000, 1001} | set(range(1100, 3010))
    assert resolve_scene(clip / "scene.resolved.yaml") == resolve_scene(scene)


def test_same_scene_and_seed_give_identical_pixels_and_ground_truth(tiny, tmp_path):
    scene, first = tiny
    second = render_scene(scene, tmp_path / "b")
    assert all(np.array_equal(a, b) for a, b in zip(pixels(first), pixels(second), strict=True))
    assert (first / "annotations.json").read_text() == (second / "annotations.json").read_text()
    for a, b in zip(sorted((first / "exr").iterdir()), sorted((second / "exr").iterdir()), strict=True):
        ca, cb = exr_channels(a), exr_channels(b)
        assert all(np.array_equal(ca[k], cb[k]) for k in ca)


def test_final_preset_is_deterministic_too(tiny, tmp_path):
    scene, _ = tiny
    a = render_scene(scene, tmp_path / "a", preset="final", frames=(0, 2))
    b = render_scene(scene, tmp_path / "b", preset="final", frames=(0, 2))
    assert all(np.array_equal(x, y) for x, y in zip(pixels(a), pixels(b), strict=True))
    assert json.loads((a / "annotations.json").read_text())["num_frames"] == 2


def test_render_noise_can_stay_put_on_a_static_camera(tmp_path):
    """Cycles' 2-sample noise changes every frame by default; with `noise_per_frame: false` a
    static view's frames are the same pixels (no sensor noise, nothing moving)."""
    still = ("seed: 2\nduration: 0.14\ncamera: {resolution: [80, 60]}\nflight: {mode: hover}\n"
             "world: {wind: {strength: 0.0}}\nshake: {level: none}\nsensor: {noise_sigma: 0.0}\nactors: []\n")
    frames = {}
    for per_frame in (True, False):
        scene = tmp_path / f"still-{per_frame}.yaml"
        scene.write_text(still + f"render: {{preview: false, noise_per_frame: {str(per_frame).lower()}}}\n")
        frames[per_frame] = pixels(render_scene(scene, tmp_path / f"clip-{per_frame}", preset="final", frames=(0, 2)))
    changed = {k: np.abs(v[1].astype(int) - v[0].astype(int)).mean() for k, v in frames.items()}
    assert changed[True] > 0.1 and changed[False] == 0.0


def test_interrupted_render_resumes_to_the_same_clip(tiny, tmp_path):
    """Ctrl-C after two frames: nothing looks finished; the re-run keeps those frames and ends
    with the frames an uninterrupted render gives (the tiny clip is this scene's first 4)."""
    _, reference = tiny
    scene = tmp_path / "longer.yaml"
    scene.write_text(TINY.replace("duration: 0.14", "duration: 0.4"))
    out = tmp_path / "clip"
    cmd = [sys.executable, "-m", "benchmark.cli", "render", str(scene), "--out", str(out)]
    proc = subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    partial = tmp_path / "clip.partial"
    deadline = time.time() + 60
    while not (partial / "gt" / "000001.json").exists() and proc.poll() is None and time.time() < deadline:
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGINT)                 # Ctrl-C: the CLI and its worker
    proc.wait(timeout=30)
    assert proc.returncode != 0
    assert not out.exists()                            # nothing that looks finished
    kept = partial / "frames" / "000000.png"
    stamp = kept.stat().st_mtime_ns
    resumed = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert (out / "COMPLETE").exists() and not partial.exists()
    assert (out / "frames" / "000000.png").stat().st_mtime_ns == stamp     # resumed, not restarted
    frames = pixels(out)
    assert len(frames) == 12
    assert all(np.array_equal(a, b) for a, b in zip(pixels(reference), frames[:4], strict=True))


def test_a_partial_folder_of_another_spec_is_restarted(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text(TINY)
    partial = prepare_partial(tmp_path / "clip", resolve_scene(scene))
    (partial / "frames").mkdir()
    (partial / "frames" / "000000.png").write_bytes(b"stale")
    assert prepare_partial(tmp_path / "clip", resolve_scene(scene)) == partial
    assert (partial / "frames" / "000000.png").exists()          # same spec: kept, to resume
    prepare_partial(tmp_path / "clip", resolve_scene(scene, {"seed": 4}))
    assert not (partial / "frames").exists()                      # another spec: restarted


def test_homography_and_depth_match_the_pixels_at_640x480(tmp_path):
    """Track ground corners from frame t to t-1 and compare with H_to_prev (draft, 3 frames)."""
    scene = tmp_path / "h.yaml"
    scene.write_text("seed: 11\nduration: 0.1\nworld: {extent_m: [60, 60]}\nshake: {level: medium}\n"
                     "flight: {speed_mps: 3.0, start_s: 3.0}\nrender: {preview: false}\n")
    clip = render_scene(scene, tmp_path / "clip")
    ann = json.loads((clip / "annotations.json").read_text())
    frames = [cv2.imread(str(p), cv2.IMREAD_GRAYSCALE) for p in sorted((clip / "frames").glob("*.png"))]
    assert frames[0].shape == (480, 640)
    errors, motion = [], []
    for t in (1, 2):
        corners = cv2.goodFeaturesToTrack(frames[t], 300, 0.01, 10)
        tracked, status, _ = cv2.calcOpticalFlowPyrLK(frames[t], frames[t - 1], corners, None, winSize=(21, 21),
                                                       maxLevel=3)
        ok = status.ravel() == 1
        here, there = corners.reshape(-1, 2)[ok], tracked.reshape(-1, 2)[ok]
        H = np.array(ann["frames"][t]["H_to_prev"])
        # pixel indices -> the format's pixel coordinates (+0.5), map, and back
        predicted = cv2.perspectiveTransform((here + 0.5).reshape(-1, 1, 2), H).reshape(-1, 2) - 0.5
        errors.append(np.linalg.norm(predicted - there, axis=1))
        motion.append(np.linalg.norm(there - here, axis=1))
    errors, motion = np.concatenate(errors), np.concatenate(motion)
    assert len(errors) > 200 and motion.mean() > 2.0                # a real image motion to explain
    assert errors.mean() <= 0.5, f"mean error {errors.mean():.3f} px"

    cam = ann["frames"][1]["camera"]
    K, R, t = np.array(cam["K"]), np.array(cam["R_wc"]), np.array(cam["t_wc"])
    channels = exr_channels(clip / "exr" / "000001.exr")
    depth, ids = channels[ann["exr_layers"]["depth"]], channels[ann["exr_layers"]["instance_id"]]
    rows, cols = np.mgrid[0:480, 0:640]
    rays = R.T @ np.linalg.inv(K) @ np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5, np.ones(rows.size)])
    centre = -R.T @ t
    z_cam = -centre[2] / rays[2]                  # rays have camera z = 1, so the hit's depth is the parameter
    ground = ids.ravel() == 1000
    assert ground.mean() > 0.99
    assert np.abs(depth.ravel()[ground] - z_cam[ground]).max() < 1e-3

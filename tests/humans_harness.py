"""A minimal Blender scene for the people tests: ground, sun, a fixed camera, Cycles at a tiny
size, an instance-id pass. Run as a script (fresh Blender state per run):

    python tests/humans_harness.py SCENE.yaml OUT_DIR --width 160 --height 120 --altitude 8

Writes OUT_DIR/frames/NNNNNN.png, OUT_DIR/ids.npy (F x H x W object indices) and
OUT_DIR/truth.json ({"camera", "fps", "persons_meta", "frames": [{"persons": [...]}]}).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from generator.camera import intrinsics, look_rotation  # noqa: E402
from generator.humans.spec import resolve_actors  # noqa: E402
from generator.spec_errors import load_yaml  # noqa: E402


def setup_scene(bpy, width, height, camera, samples):
    scene = bpy.context.scene
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene.render.engine = "CYCLES"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 2
    scene.cycles.device = "CPU"
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.view_layers[0].use_pass_object_index = True
    bpy.ops.mesh.primitive_plane_add(size=200)
    ground = bpy.context.active_object
    mat = bpy.data.materials.new("ground")
    mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.15, 0.3, 0.1, 1)
    ground.data.materials.append(mat)
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 4.0
    sun.rotation_euler = (math.radians(35), 0, math.radians(30))
    scene.collection.objects.link(sun)
    world = bpy.data.worlds.new("sky")
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.8
    scene.world = world
    cam_data = bpy.data.cameras.new("cam")
    cam = bpy.data.objects.new("cam", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    K, R_wc, t_wc = (np.asarray(camera[k]) for k in ("K", "R_wc", "t_wc"))
    from mathutils import Matrix
    R_cw_blender = R_wc.T @ np.diag([1.0, -1.0, -1.0])   # Blender cameras look along -z, y up
    m = np.eye(4)
    m[:3, :3] = R_cw_blender
    m[:3, 3] = -R_wc.T @ t_wc
    cam.matrix_world = Matrix(m.tolist())
    cam_data.sensor_fit = "HORIZONTAL"
    cam_data.sensor_width = 36.0
    cam_data.lens = K[0, 0] * 36.0 / width
    scene.render.image_settings.media_type = "MULTI_LAYER_IMAGE"
    scene.render.image_settings.file_format = "OPEN_EXR_MULTILAYER"
    return scene


def read_channels(path: Path) -> dict:
    """All channels of a (multi-part) EXR by full name."""
    import OpenEXR
    with OpenEXR.File(str(path), separate_channels=True) as f:
        return {name: ch.pixels.copy() for part in f.parts for name, ch in part.channels.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("out", type=Path)
    ap.add_argument("--width", type=int, default=160)
    ap.add_argument("--height", type=int, default=120)
    ap.add_argument("--hfov", type=float, default=40.0)
    ap.add_argument("--altitude", type=float, default=8.0)
    ap.add_argument("--pitch", type=float, default=-60.0)
    ap.add_argument("--look-at", type=float, nargs=2, default=[0.0, 0.0])
    ap.add_argument("--fps", type=float, default=15.0)
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--samples", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    import bpy
    import cv2
    from generator.blender.people import add_people

    doc = load_yaml(args.scene)
    scene_spec = {"duration": args.frames / args.fps, "world": {"extent_m": [60.0, 60.0]},
                  "camera": {"fps": args.fps}}
    actors = resolve_actors(doc, ("actors",), scene_spec, np.random.default_rng(args.seed))
    K = intrinsics(args.width, args.height, args.hfov)
    heading = 90.0
    R_cw = look_rotation(heading, args.pitch)
    back = args.altitude / math.tan(math.radians(-args.pitch))
    centre = np.array([args.look_at[0], args.look_at[1] - back, args.altitude])
    R_wc = R_cw.T
    camera = {"K": K.tolist(), "R_wc": R_wc.tolist(), "t_wc": (-R_wc @ centre).tolist(),
              "width": args.width, "height": args.height}
    scene = setup_scene(bpy, args.width, args.height, camera, args.samples)
    people = add_people({**scene_spec, "actors": actors})
    (args.out / "frames").mkdir(parents=True, exist_ok=True)
    ids_all, frames = [], []
    for f in range(args.frames):
        people.pose_frame(f)
        exr = args.out / "exr.exr"
        scene.render.filepath = str(exr)
        bpy.ops.render.render(write_still=True)
        ch = read_channels(exr)
        ids = np.rint(ch["ViewLayer.Object Index.X"]).astype(np.int64)
        rgb = np.stack([ch[f"ViewLayer.Combined.{c}"] for c in "RGB"], axis=-1)
        img = np.clip(rgb, 0, 1) ** (1 / 2.2) * 255
        cv2.imwrite(str(args.out / "frames" / f"{f:06d}.png"), cv2.cvtColor(img.astype(np.uint8), cv2.COLOR_RGB2BGR))
        ids_all.append(ids)
        frames.append({"index": f, "persons": people.frame_ground_truth(f, camera, ids)})
    np.save(args.out / "ids.npy", np.stack(ids_all))
    (args.out / "truth.json").write_text(json.dumps(
        {"camera": camera, "fps": args.fps, "actors": actors, "persons_meta": people.persons_meta(),
         "frames": frames}))
    return 0


if __name__ == "__main__":
    sys.exit(main())

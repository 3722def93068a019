"""Render engines and passes: one call renders a frame and returns colour, depth and ids.

final: Cycles on the CPU renders the colour (sun with cast shadows, sky fill).
draft: Workbench renders unlit albedo, scaled by the light's ground radiance so that a
draft frame is as bright as a final one (no cast shadows, no shading).
In both, a second scene that shares every object ("gt": Cycles, 1 sample, no bounces,
a near-point pixel filter) renders the ground-truth passes, so both presets define depth
and instance id identically: at the pixel centre, of the first surface the ray hits.
Depth is Cycles' Z pass: distance along the optical axis (camera z), in metres.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import bpy
import numpy as np
import OpenEXR

from generator.blender import light as light_setup
from generator.presets import WORKBENCH_AA


@dataclass
class RenderedFrame:
    colour: np.ndarray           # (H, W, 3) float32, linear
    depth: np.ndarray            # (H, W) float32, metres along the optical axis; >= 1e9: sky
    instance_id: np.ndarray      # (H, W) uint32 object pass index (0: sky)


def _common(scene: bpy.types.Scene, width: int, height: int, exr_path: Path) -> None:
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = width, height, 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    r.film_transparent = False
    r.use_compositing = False
    r.use_sequencer = False
    r.filepath = str(exr_path)
    r.image_settings.media_type = "MULTI_LAYER_IMAGE"
    r.image_settings.file_format = "OPEN_EXR_MULTILAYER"
    r.image_settings.color_depth = "32"
    r.image_settings.exr_codec = "NONE"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0


def _cycles(scene: bpy.types.Scene, samples: int, denoise: bool, bounces: int, seed: int,
            noise_per_frame: bool) -> None:
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = samples
    c.use_adaptive_sampling = False
    c.use_denoising = denoise
    c.max_bounces = c.diffuse_bounces = bounces
    c.glossy_bounces = c.transmission_bounces = c.volume_bounces = 0
    c.transparent_max_bounces = 0
    c.caustics_reflective = c.caustics_refractive = False
    c.use_light_tree = False
    c.seed = seed
    c.use_animated_seed = noise_per_frame  # true: a different (still deterministic) noise per frame
    scene.render.use_persistent_data = True


def _workbench(scene: bpy.types.Scene, antialiasing: str) -> None:
    """Draft colour: unlit albedo (no cast shadows, no shading)."""
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.render_aa = WORKBENCH_AA[antialiasing]
    shading = scene.display.shading
    shading.light = "FLAT"                       # albedo as is; Renderer scales it by the light
    shading.color_type = "TEXTURE"
    shading.show_shadows = False
    shading.show_cavity = False
    shading.show_object_outline = False
    shading.show_specular_highlight = False


def _flat_material() -> bpy.types.Material:
    """Plain black emission: the ground-truth scene shades nothing, it only needs hits."""
    material = bpy.data.materials.new("gt-flat")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Strength"].default_value = 0.0
    out = nodes.new("ShaderNodeOutputMaterial")
    material.node_tree.links.new(emission.outputs["Emission"], out.inputs["Surface"])
    return material


def read_exr(path: Path) -> dict:
    """Channels of a Blender multilayer EXR keyed by pass name ('Combined', 'Depth', 'Object Index')."""
    out = {}
    with OpenEXR.File(str(path), separate_channels=False) as f:
        for part in f.parts:
            for name, channel in part.channels.items():
                out[name.split(".")[1]] = np.array(channel.pixels)
    return out


class Renderer:
    def __init__(self, spec: dict, scene: bpy.types.Scene, scratch: Path):
        self.spec = spec
        width, height = spec["camera"]["resolution"]
        render = spec["render"]
        self.colour_scene = scene
        self.colour_exr, self.gt_exr = scratch / "colour.exr", scratch / "gt.exr"
        _common(scene, width, height, self.colour_exr)
        if render["engine"] == "cycles":
            _cycles(scene, render["samples"], render["denoise"], render["max_bounces"], spec["seed"],
                    render["noise_per_frame"])
            self.gain = np.ones(3, np.float32)
        else:
            _workbench(scene, render["antialiasing"])
            self.gain = light_setup.draft_gain(spec["light"])
        scene.view_layers[0].use_pass_z = False
        self.gt_scene = self._gt_scene(scene, width, height)

    def _gt_scene(self, scene: bpy.types.Scene, width: int, height: int) -> bpy.types.Scene:
        gt = bpy.data.scenes.new("gt")
        for obj in scene.collection.objects:
            if obj.type != "LIGHT":
                gt.collection.objects.link(obj)
        for child in scene.collection.children:
            gt.collection.children.link(child)
        gt.camera = scene.camera
        gt.world = bpy.data.worlds.new("black")
        _common(gt, width, height, self.gt_exr)
        _cycles(gt, 1, False, 0, self.spec["seed"], noise_per_frame=True)
        gt.cycles.filter_width = 0.01
        layer = gt.view_layers[0]
        layer.use_pass_combined = True
        layer.use_pass_z = True
        layer.use_pass_object_index = True
        layer.material_override = _flat_material()
        return gt

    def render(self, frame: int) -> RenderedFrame:
        for scene in (self.colour_scene, self.gt_scene):
            scene.frame_set(frame)
        bpy.ops.render.render(write_still=True, scene=self.colour_scene.name)
        bpy.ops.render.render(write_still=True, scene=self.gt_scene.name)
        colour = read_exr(self.colour_exr)["Combined"][..., :3].astype(np.float32)
        gt = read_exr(self.gt_exr)
        return RenderedFrame(colour * self.gain, gt["Depth"].astype(np.float32),
                             np.rint(gt["Object Index"]).astype(np.uint32))

"""Images from numpy arrays and diffuse materials that use them (Cycles and Workbench)."""
from __future__ import annotations

import bpy
import numpy as np


def image_from_array(name: str, rgb: np.ndarray) -> bpy.types.Image:
    """A float (linear) image from an (H, W, 3) array whose row 0 is the top row."""
    height, width, _ = rgb.shape
    image = bpy.data.images.new(name, width, height, alpha=False, float_buffer=True)
    rgba = np.ones((height, width, 4), np.float32)
    rgba[..., :3] = rgb[::-1]                       # Blender stores the bottom row first
    image.pixels.foreach_set(rgba.ravel())
    image.pack()
    return image


def textured_material(name: str, image: bpy.types.Image) -> bpy.types.Material:
    """Diffuse BSDF with the image as albedo, read through the mesh's UV map (repeat)."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.interpolation = "Linear"
    tex.extension = "REPEAT"
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    out = nodes.new("ShaderNodeOutputMaterial")
    links.new(tex.outputs["Color"], bsdf.inputs["Color"])
    links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    nodes.active = tex                              # Workbench shows the active image texture
    return material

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


def textured_material(name: str, image: bpy.types.Image, sky_radiance: tuple) -> bpy.types.Material:
    """Albedo from the image (through the mesh's UV map, repeating), lit by the sun through a
    diffuse BSDF and by the sky as a noise-free term: a uniform sky of radiance L makes a
    Lambertian surface of albedo a glow with radiance a * L. (Sampling the sky as a light
    costs thousands of spurious FAST corners per frame at the few samples we can afford;
    the price is that the sky fill is not occluded under trees.)"""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    material.cycles.emission_sampling = "NONE"      # the sky term lights nothing else
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.interpolation = "Linear"
    tex.extension = "REPEAT"
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    links.new(tex.outputs["Color"], bsdf.inputs["Color"])
    sky = nodes.new("ShaderNodeVectorMath")
    sky.operation = "MULTIPLY"
    sky.inputs[1].default_value = sky_radiance
    links.new(tex.outputs["Color"], sky.inputs[0])
    glow = nodes.new("ShaderNodeEmission")
    links.new(sky.outputs["Vector"], glow.inputs["Color"])
    add = nodes.new("ShaderNodeAddShader")
    links.new(bsdf.outputs["BSDF"], add.inputs[0])
    links.new(glow.outputs["Emission"], add.inputs[1])
    out = nodes.new("ShaderNodeOutputMaterial")
    links.new(add.outputs["Shader"], out.inputs["Surface"])
    nodes.active = tex                              # Workbench shows the active image texture
    return material

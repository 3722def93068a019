"""Materials of a person: skin, clothing (solid, stripes or checks), shoes, hair, headwear.

Cycles reads the node trees; Workbench (draft) reads each material's diffuse colour. Patterns
use Generated coordinates, which follow the undeformed body, so stripes move with the cloth.
"""
from __future__ import annotations

import bpy

from generator.humans.body import skin_colour
from generator.humans.regions import REGIONS, face_regions, vertex_regions

SHOE_COLOUR = [0.06, 0.05, 0.05]
PATTERN_SCALE = {"stripes": 14.0, "checks": 9.0}


def _principled(name: str, colour, roughness: float):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    bsdf = nodes.get("Principled BSDF")
    bsdf.inputs["Base Color"].default_value = (*colour, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    mat.diffuse_color = (*colour, 1.0)
    return mat, bsdf


def _garment(name: str, garment: dict):
    mat, bsdf = _principled(name, garment["colour"], 0.85)
    if garment["pattern"] == "solid":
        return mat
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    coords = nodes.new("ShaderNodeTexCoord")
    if garment["pattern"] == "stripes":
        tex = nodes.new("ShaderNodeTexWave")
        tex.wave_type = "BANDS"
        tex.bands_direction = "Z"
        tex.inputs["Scale"].default_value = PATTERN_SCALE["stripes"]
        tex.inputs["Distortion"].default_value = 0.0
        ramp = nodes.new("ShaderNodeValToRGB")
        ramp.color_ramp.interpolation = "CONSTANT"
        ramp.color_ramp.elements[0].color = (*garment["colour"], 1.0)
        ramp.color_ramp.elements[1].position = 0.5
        ramp.color_ramp.elements[1].color = (*garment["colour2"], 1.0)
        links.new(coords.outputs["Generated"], tex.inputs["Vector"])
        links.new(tex.outputs["Fac"], ramp.inputs["Fac"])
        links.new(ramp.outputs["Color"], bsdf.inputs["Base Color"])
    else:
        tex = nodes.new("ShaderNodeTexChecker")
        tex.inputs["Scale"].default_value = PATTERN_SCALE["checks"]
        tex.inputs["Color1"].default_value = (*garment["colour"], 1.0)
        tex.inputs["Color2"].default_value = (*garment["colour2"], 1.0)
        links.new(coords.outputs["Generated"], tex.inputs["Vector"])
        links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    return mat


def assign_materials(obj, body, look: dict, name: str) -> None:
    """One material slot per region, each face assigned by its region."""
    skin = skin_colour(look["skin_tone"])
    mats = {
        "skin": _principled(f"{name}_skin", skin, 0.6)[0],
        "upper": _garment(f"{name}_upper", look["upper"]),
        "lower": _garment(f"{name}_lower", look["lower"]),
        "shoes": _principled(f"{name}_shoes", SHOE_COLOUR, 0.7)[0],
        "hair": _principled(f"{name}_hair", look["hair"]["colour"], 0.5)[0],
        "headwear": _principled(f"{name}_headwear", look["headwear"]["colour"], 0.8)[0],
    }
    for region in REGIONS:
        obj.data.materials.append(mats[region])
    regions = face_regions(vertex_regions(body, look), body.polygons)
    obj.data.polygons.foreach_set("material_index", regions.tolist())
    obj.data.update()

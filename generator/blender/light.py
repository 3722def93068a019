"""Sun and sky: a sun lamp for Cycles, the sky's radiance (a term of every material), and the
matching brightness for Workbench drafts."""
from __future__ import annotations

import math

import bpy
import numpy as np
from mathutils import Vector

from generator import sensor


def sun_direction(light: dict) -> Vector:
    """Unit vector from the ground towards the sun (world frame)."""
    el, az = math.radians(light["sun_elevation_deg"]), math.radians(light["sun_azimuth_deg"])
    return Vector((math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)))


def add_sun_and_sky(scene: bpy.types.Scene, light: dict) -> None:
    data = bpy.data.lights.new("sun", type="SUN")
    data.energy = light["sun_strength"]
    data.color = light["sun_colour"]
    data.angle = math.radians(light["sun_angle_deg"])
    sun = bpy.data.objects.new("sun", data)
    sun.rotation_euler = sun_direction(light).to_track_quat("Z", "Y").to_euler()   # the lamp shines along -z
    scene.collection.objects.link(sun)
    # The sky lights the ground through the materials' sky term (generator.blender.materials);
    # the world itself is dark so Cycles never samples it (the camera never sees it either:
    # the spec checks that every image corner sees the ground).
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = (*light["sky_colour"], 1.0)
    background.inputs["Strength"].default_value = 0.0
    world.color = light["sky_colour"]
    scene.world = world


def draft_gain(light: dict) -> np.ndarray:
    """Workbench (flat lighting) shows albedo; multiplying it by the ground's radiance brings
    draft frames to the brightness of sunlit ground in final (Cycles) frames."""
    return sensor.ground_radiance(light).astype(np.float32)

"""Sun and sky: a sun lamp and a uniform sky for Cycles, the same direction for Workbench's shadows."""
from __future__ import annotations

import math

import bpy
from mathutils import Vector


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
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = (*light["sky_colour"], 1.0)
    background.inputs["Strength"].default_value = light["sky_strength"]
    world.color = light["sky_colour"]
    scene.world = world


def ground_irradiance_gain(light: dict) -> float:
    """Radiance of a white diffuse ground under this light (sun + uniform sky), in render units.

    Workbench shows albedo under a studio light; multiplying its output by this gain brings
    draft frames to the brightness of final (Cycles) frames."""
    sun = light["sun_strength"] * math.sin(math.radians(light["sun_elevation_deg"])) / math.pi
    return sun + light["sky_strength"]


def workbench_shadow_intensity(light: dict) -> float:
    """How dark Workbench's shadows are: the sky's share of the light on the ground."""
    sun = light["sun_strength"] * math.sin(math.radians(light["sun_elevation_deg"])) / math.pi
    return sun / (sun + light["sky_strength"] + 1e-9)

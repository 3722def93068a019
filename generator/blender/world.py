"""Builds the field in Blender: textured ground, paths, rocks, and trees and bushes that sway.

Object pass indices are the instance ids of generator.world (1..999 are people's).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import bpy
import numpy as np
from mathutils import Matrix

from generator import texture, world as world_model
from generator.world import ID_BUSHES, ID_GROUND, ID_MARKERS, ID_PATHS, ID_ROCKS, ID_TREES
from generator.blender import materials, meshes
from generator.camera import ground_sample_distance
from generator.seeding import rng_for

BARK, ROCK, DIRT = [0.1, 0.075, 0.05], [0.28, 0.27, 0.25], [0.22, 0.17, 0.11]


@dataclass
class Swaying:
    root: bpy.types.Object       # an empty at the item's base; its children are the meshes
    item: dict
    axis: tuple                  # world axis the sway rotates about (horizontal, across the wind)


@dataclass
class BuiltWorld:
    spec: dict
    swaying: list = field(default_factory=list)

    def set_time(self, time_s: float) -> None:
        """Poses every tree and bush for clip time `time_s` (seconds)."""
        wind = self.spec["world"]["wind"]
        for s in self.swaying:
            angle = math.radians(world_model.sway_angle_deg(s.item, wind, time_s))
            x, y = s.item["position"]
            s.root.matrix_world = Matrix.Translation((x, y, 0.0)) @ Matrix.Rotation(angle, 4, s.axis)


def _attach(obj: bpy.types.Object, pass_index: int, parent: bpy.types.Object) -> None:
    obj.pass_index = pass_index
    obj.parent = parent


def _ground_and_clutter(spec: dict, collection, material) -> None:
    """The textured ground, dirt paths, marker discs and rocks (static)."""
    seed, w = spec["seed"], spec["world"]
    ground_cfg = w["ground"]
    size = texture.ground_size(ground_cfg["texel_m"])
    albedo = texture.ground(rng_for(seed, "ground"), ground_cfg["kind"], ground_cfg["texel_m"],
                            ground_cfg["detail"], ground_cfg["contrast"], size, ground_sample_distance(spec))
    ground = meshes.mesh_object("ground", meshes.ground(w["extent_m"], ground_cfg["texel_m"], size),
                                material("ground", albedo), collection)
    ground.pass_index = ID_GROUND
    textures = rng_for(seed, "clutter-textures")
    dirt = material("dirt", texture.flat_noise(textures, DIRT, 0.35, 2.0, 256))
    for i, path in enumerate(w["paths"]["items"]):
        strip = meshes.mesh_object(f"path-{i}", meshes.path_strip(path["start"], path["end"], path["width_m"], 2.5),
                                   dirt, collection)
        strip.pass_index = ID_PATHS + i
    markers = w["markers"]
    disc_material = material("marker", np.full((4, 4, 3), markers["albedo"], np.float32))
    for i, item in enumerate(markers["items"]):
        obj = meshes.mesh_object(f"marker-{i}", meshes.disc(markers["radius_m"]), disc_material, collection)
        obj.location = (*item["position"], 0.0)
        obj.pass_index = ID_MARKERS + i
    rock_material = material("rock", texture.flat_noise(textures, ROCK, 0.3, 6.0, 128))
    for i, item in enumerate(w["rocks"]["items"]):
        obj = meshes.mesh_object(f"rock-{i}", meshes.rock(item["size_m"], np.random.default_rng(item["shape_seed"])),
                                 rock_material, collection)
        obj.location = (*item["position"], 0.0)
        obj.rotation_euler = (0.0, 0.0, math.radians(item["yaw_deg"]))
        obj.pass_index = ID_ROCKS + i


def _vegetation(spec: dict, collection, material, built: BuiltWorld) -> None:
    """Trees (trunk and crown) and bushes, each under an empty at its base that sways."""
    w = spec["world"]
    textures = rng_for(spec["seed"], "vegetation-textures")
    leaves = material("leaves", texture.leaves(textures, ground_sample_distance(spec)))
    bark = material("bark", texture.flat_noise(textures, BARK, 0.4, 3.0, 128))
    wind_direction = math.radians(w["wind"]["direction_deg"])
    axis = (-math.sin(wind_direction), math.cos(wind_direction), 0.0)   # z x wind: tilts the top downwind
    for kind, first_id, bush in (("trees", ID_TREES, False), ("bushes", ID_BUSHES, True)):
        for i, item in enumerate(w[kind]["items"]):
            root = bpy.data.objects.new(f"{kind}-{i}", None)
            collection.objects.link(root)
            shape_rng = np.random.default_rng(item["shape_seed"])
            foliage = meshes.mesh_object(f"{kind}-{i}-crown", meshes.crown(item["height_m"], item["radius_m"],
                                                                           shape_rng, bush, texture.LEAF_TILE_M),
                                   leaves, collection)
            _attach(foliage, first_id + i, root)
            if not bush:
                stem = meshes.mesh_object(f"{kind}-{i}-trunk", meshes.trunk(item["height_m"] - item["radius_m"],
                                                                            0.04 * item["height_m"]), bark, collection)
                _attach(stem, first_id + i, root)
            built.swaying.append(Swaying(root, item, axis))


def build_world(spec: dict, collection) -> BuiltWorld:
    """Every static and swaying part of the field, posed for time 0."""
    sky = tuple(c * spec["light"]["sky_strength"] for c in spec["light"]["sky_colour"])

    def material(name: str, albedo: np.ndarray) -> bpy.types.Material:
        return materials.textured_material(name, materials.image_from_array(name, albedo), sky)

    _ground_and_clutter(spec, collection, material)
    built = BuiltWorld(spec)
    _vegetation(spec, collection, material, built)
    built.set_time(0.0)
    return built

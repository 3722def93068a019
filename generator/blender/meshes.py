"""Procedural meshes with UV maps: ground plane, path strips, marker discs, rocks, trees and bushes.

Object origins: the ground's at the world origin; a tree's, bush's or rock's at its base
on the ground, so that sway is a rotation about the origin.
"""
from __future__ import annotations

import math

import bmesh
import bpy
import numpy as np


def mesh_object(name: str, bm: bmesh.types.BMesh, material: bpy.types.Material, collection) -> bpy.types.Object:
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    mesh.materials.append(material)
    obj = bpy.data.objects.new(name, mesh)
    collection.objects.link(obj)
    return obj


def set_uvs(bm: bmesh.types.BMesh, uv_of) -> None:
    """UVs from a function of the vertex position (per face corner)."""
    layer = bm.loops.layers.uv.verify()
    for face in bm.faces:
        for loop in face.loops:
            loop[layer].uv = uv_of(loop.vert.co)


def ground(extent: list, texel_m: float, tile_texels: int) -> bmesh.types.BMesh:
    """A flat quad covering the world; UV 1.0 = one texture tile."""
    bm = bmesh.new()
    hx, hy = extent[0] / 2, extent[1] / 2
    verts = [bm.verts.new(v) for v in ((-hx, -hy, 0), (hx, -hy, 0), (hx, hy, 0), (-hx, hy, 0))]
    bm.faces.new(verts)
    tile = tile_texels * texel_m
    set_uvs(bm, lambda co: (co.x / tile, co.y / tile))
    return bm


def path_strip(start: list, end: list, width: float, tile_m: float) -> bmesh.types.BMesh:
    """A flat strip 3 mm above the ground (so it never fights with the ground's depth)."""
    bm = bmesh.new()
    d = np.subtract(end, start)
    length = float(np.linalg.norm(d))
    u = d / length
    n = np.array([-u[1], u[0]]) * width / 2
    steps = max(2, int(length / 2))
    rows = []
    for i in range(steps + 1):
        c = np.asarray(start) + d * i / steps
        rows.append([bm.verts.new((*(c - n), 0.003)), bm.verts.new((*(c + n), 0.003))])
    for a, b in zip(rows, rows[1:]):
        bm.faces.new((a[0], b[0], b[1], a[1]))
    set_uvs(bm, lambda co: (co.x / tile_m, co.y / tile_m))
    return bm


def disc(radius: float, segments: int = 24) -> bmesh.types.BMesh:
    """A flat disc in the plane z = 0.01 m (just above the ground), centred on the origin."""
    bm = bmesh.new()
    ring = [bm.verts.new((radius * math.cos(2 * math.pi * k / segments),
                          radius * math.sin(2 * math.pi * k / segments), 0.01)) for k in range(segments)]
    bm.faces.new(ring)
    set_uvs(bm, lambda co: (0.5 + co.x / (2 * radius), 0.5 + co.y / (2 * radius)))
    return bm


def _displaced_sphere(bm, rng, centre, radius, subdivisions, roughness, squash=1.0):
    made = bmesh.ops.create_icosphere(bm, subdivisions=subdivisions, radius=radius)
    for v in made["verts"]:
        direction = v.co.normalized()
        v.co = direction * radius * (1.0 + roughness * float(rng.uniform(-1, 1)))
        v.co.z *= squash
        v.co.x += centre[0]
        v.co.y += centre[1]
        v.co.z += centre[2]
    return made["verts"]


def _sphere_uv(co):
    r = max(co.length, 1e-6)
    return (math.atan2(co.y, co.x) / (2 * math.pi) * 3, math.acos(max(-1, min(1, co.z / r))) / math.pi * 2)


def rock(size: float, rng: np.random.Generator) -> bmesh.types.BMesh:
    bm = bmesh.new()
    _displaced_sphere(bm, rng, (0, 0, size * 0.15), size / 2, 2, 0.25, squash=0.6)
    set_uvs(bm, _sphere_uv)
    return bm


def crown(height: float, radius: float, rng: np.random.Generator, bush: bool, tile_m: float) -> bmesh.types.BMesh:
    """Foliage: a cluster of rough spheres; trees on top of a trunk, bushes on the ground.
    UVs project the texture straight down (one tile per `tile_m`): the camera sees crowns
    from above, where this mapping has no seam and no pole."""
    bm = bmesh.new()
    blobs = 4 if bush else 6
    centre_z = radius * 0.6 if bush else height - radius
    for i in range(blobs):
        offset = rng.normal(0, radius * 0.35, 3)
        r = radius * rng.uniform(0.55, 0.8)
        z = max(centre_z + offset[2], r * 0.5)
        _displaced_sphere(bm, rng, (offset[0], offset[1], z), r, 3, 0.12)
    set_uvs(bm, lambda co: ((co.x + 0.3 * co.z) / tile_m, (co.y + 0.3 * co.z) / tile_m))
    return bm


def trunk(height: float, radius: float) -> bmesh.types.BMesh:
    bm = bmesh.new()
    bmesh.ops.create_cone(bm, cap_ends=False, segments=8, radius1=radius, radius2=radius * 0.6, depth=height)
    bmesh.ops.translate(bm, verts=bm.verts, vec=(0, 0, height / 2))
    set_uvs(bm, lambda co: (math.atan2(co.y, co.x) / math.pi, co.z / 2))
    return bm

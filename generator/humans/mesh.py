"""The MakeHuman CC0 base mesh as plain arrays: body only, macro targets applied, joints located.

Plain Python (numpy, no Blender). Frames and units:
- The OBJ is y up, decimetres, facing +z. Everything returned here is in the **body frame**:
  metres, z up, the person faces -y, their left is +x, the soles touch z = 0 and the body is
  centred on x = y = 0 at the pelvis. This is the frame the rig's rest pose is built in.
"""
from __future__ import annotations

import gzip
import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from generator.assets import mpfb2_dir

RIG_NAME = "game_engine"
MACRO_BREAKS = {"age": (0.0, 0.1875, 0.5, 1.0), "muscle": (0.0, 0.5, 1.0), "weight": (0.0, 0.5, 1.0)}
MACRO_NAMES = {"age": ("baby", "child", "young", "old"),
               "muscle": ("minmuscle", "averagemuscle", "maxmuscle"),
               "weight": ("minweight", "averageweight", "maxweight")}


@dataclass(frozen=True)
class BaseMesh:
    """The body part of the base mesh (helper geometry and joint cubes stripped)."""
    vertices: np.ndarray          # (N, 3) OBJ frame, decimetres
    polygons: list[list[int]]     # vertex indices into `vertices`
    joint_cubes: dict[str, np.ndarray]  # cube name -> vertex indices into the *full* mesh
    full_vertices: np.ndarray     # (M, 3) all OBJ vertices (joint cubes need them)


def obj_to_body_frame(v: np.ndarray) -> np.ndarray:
    """OBJ (x, y up, z forward; dm) -> body frame (x, -z, y; m)."""
    return np.stack([v[:, 0], -v[:, 2], v[:, 1]], axis=1) * 0.1


@lru_cache(maxsize=1)
def load_base_mesh(root: str | None = None) -> BaseMesh:
    root_path = Path(root) if root else mpfb2_dir()
    groups = json.loads((root_path / "mesh_metadata" / "basemesh_vertex_groups.json").read_text())
    body_end = groups["body"][0][1] + 1
    if groups["body"] != [[0, body_end - 1]]:
        raise ValueError("unexpected base mesh layout: body vertices are not one leading range")
    verts, polys = [], []
    for line in (root_path / "3dobjs" / "base.obj").read_text().splitlines():
        if line.startswith("v "):
            verts.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            idx = [int(tok.split("/")[0]) - 1 for tok in line.split()[1:]]
            if max(idx) < body_end:
                polys.append(idx)
    full = np.asarray(verts, dtype=np.float64)
    cubes = {name: np.concatenate([np.arange(a, b + 1) for a, b in ranges])
             for name, ranges in groups.items() if name.startswith("joint-")}
    return BaseMesh(full[:body_end].copy(), polys, cubes, full)


@lru_cache(maxsize=256)
def read_target(path: str) -> tuple[np.ndarray, np.ndarray]:
    """A MakeHuman .target(.gz): (vertex indices, OBJ-frame offsets in decimetres)."""
    opener = gzip.open if path.endswith(".gz") else open
    idx, offs = [], []
    with opener(path, "rt") as fh:
        for line in fh:
            parts = line.split()
            if len(parts) == 4 and not line.startswith("#"):
                idx.append(int(parts[0]))
                offs.append([float(p) for p in parts[1:]])
    return np.asarray(idx, dtype=np.int64), np.asarray(offs, dtype=np.float64).reshape(-1, 3)


def _neighbours(value: float, name: str) -> list[tuple[str, float]]:
    """Piecewise-linear weights of the two categories around `value` (MakeHuman's macro rule)."""
    breaks, names = MACRO_BREAKS[name], MACRO_NAMES[name]
    value = float(np.clip(value, 0.0, 1.0))
    for i in range(len(breaks) - 1):
        lo, hi = breaks[i], breaks[i + 1]
        if value <= hi or i == len(breaks) - 2:
            w = (value - lo) / (hi - lo)
            return [(names[i], 1.0 - w), (names[i + 1], w)]
    raise AssertionError("unreachable")


def macro_target_weights(macros: dict) -> dict[str, float]:
    """{target file stem: weight} for the universal gender-age-muscle-weight targets."""
    genders = [("female", 1.0 - macros["gender"]), ("male", macros["gender"])]
    out: dict[str, float] = {}
    for g, wg in genders:
        for a, wa in _neighbours(macros["age"], "age"):
            for m, wm in _neighbours(macros["muscle"], "muscle"):
                for w, ww in _neighbours(macros["weight"], "weight"):
                    weight = wg * wa * wm * ww
                    if weight > 1e-6:
                        out[f"universal-{g}-{a}-{m}-{w}"] = weight
    return out


def shaped_vertices(macros: dict, root: str | None = None) -> tuple[np.ndarray, BaseMesh]:
    """All OBJ-frame vertices (body, helpers, joint cubes) with the macro targets applied."""
    base = load_base_mesh(root)
    folder = (Path(root) if root else mpfb2_dir()) / "targets" / "macrodetails"
    full = base.full_vertices.copy()
    for stem, weight in macro_target_weights(macros).items():
        idx, offs = read_target(str(folder / f"{stem}.target.gz"))
        full[idx] += weight * offs
    return full, base


def rig_definition(root: str | None = None) -> dict:
    return json.loads(((Path(root) if root else mpfb2_dir()) / "rigs" / "standard" / f"rig.{RIG_NAME}.json").read_text())


def rig_weights(root: str | None = None) -> dict[str, list]:
    path = (Path(root) if root else mpfb2_dir()) / "rigs" / "standard" / f"weights.{RIG_NAME}.json"
    return json.loads(path.read_text())["weights"]


@dataclass
class BodyModel:
    """A shaped body in the body frame (metres), with its rig's rest joints."""
    vertices: np.ndarray                       # (N, 3)
    polygons: list[list[int]]
    bones: dict[str, dict]                     # name -> {"head","tail","roll","parent"}
    weights: dict[str, list]                   # bone -> [[vertex, weight], ...] (body vertices only)
    height_m: float


def _joint_point(spec: dict, full_body: np.ndarray, cubes: dict) -> np.ndarray:
    if spec.get("strategy") == "CUBE":
        return full_body[cubes[spec["cube_name"]]].mean(axis=0)
    if spec.get("strategy") == "MEAN":
        return full_body[np.asarray(spec["vertex_indices"])].mean(axis=0)
    return np.asarray(spec["default_position"], dtype=np.float64)


def build_body(macros: dict, height_m: float, root: str | None = None) -> BodyModel:
    """Shape the base mesh with `macros`, scale it to `height_m` exactly, and place the rig."""
    full_obj, base = shaped_vertices(macros, root)
    full = obj_to_body_frame(full_obj)
    n_body = len(base.vertices)
    body = full[:n_body]
    scale = height_m / (body[:, 2].max() - body[:, 2].min())
    offset = np.array([0.0, 0.0, -body[:, 2].min()])
    full = (full + offset) * scale
    rig = rig_definition(root)
    pelvis = _joint_point(rig["pelvis"]["head"], full, base.joint_cubes)
    full[:, :2] -= pelvis[:2]
    bones = {name: {"head": _joint_point(b["head"], full, base.joint_cubes),
                    "tail": _joint_point(b["tail"], full, base.joint_cubes),
                    "roll": float(b.get("roll", 0.0)), "parent": b.get("parent") or None}
             for name, b in rig.items()}
    weights = {bone: [[int(v), float(w)] for v, w in pairs if v < n_body]
               for bone, pairs in rig_weights(root).items()}
    return BodyModel(full[:n_body].copy(), base.polygons, bones, weights, float(height_m))


def vertex_normals(vertices: np.ndarray, polygons: list[list[int]]) -> np.ndarray:
    """Unit outward normal per vertex: the sum of the area vectors of the polygons it is a
    corner of (a polygon's: the sum over the triangles fanned from its first corner; corners
    counter-clockwise seen from outside), normalised; zero for a vertex no polygon uses."""
    sums = np.zeros((len(vertices), 3))
    by_size: dict[int, list] = {}
    for poly in polygons:
        by_size.setdefault(len(poly), []).append(poly)
    for size, group in by_size.items():
        idx = np.asarray(group)
        area = sum(np.cross(vertices[idx[:, k]] - vertices[idx[:, 0]], vertices[idx[:, k + 1]] - vertices[idx[:, 0]])
                   for k in range(1, size - 1)) / 2
        for j in range(size):
            np.add.at(sums, idx[:, j], area)
    length = np.linalg.norm(sums, axis=1, keepdims=True)
    return np.divide(sums, length, out=np.zeros_like(sums), where=length > 0)


def dressed(body: BodyModel, offsets_m: np.ndarray) -> BodyModel:
    """The body with each vertex moved `offsets_m[i]` metres along its outward normal (clothes
    that stand off the skin); the rig, weights and polygons are the body's."""
    moved = body.vertices + vertex_normals(body.vertices, body.polygons) * np.asarray(offsets_m)[:, None]
    return BodyModel(moved, body.polygons, body.bones, body.weights, body.height_m)

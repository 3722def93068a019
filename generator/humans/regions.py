"""Which part of the body each face belongs to (skin, shirt, trousers, shoes, hair, headwear).

Plain Python. Regions come from each vertex's strongest rig bone and, for hair and headwear,
from the position on the head (body frame: z up, the face looks along -y).
"""
from __future__ import annotations

import numpy as np

REGIONS = ("skin", "upper", "lower", "shoes", "hair", "headwear")
SKIN_BONES = ("head", "neck_01", "hand", "thumb", "index", "middle", "ring", "pinky")
UPPER_BONES = ("spine", "clavicle", "upperarm")
LOWER_BONES = ("pelvis", "thigh", "Root")
SHOE_BONES = ("foot", "ball")


def dominant_bones(weights: dict, n_vertices: int) -> list[str]:
    best_w = np.zeros(n_vertices)
    best = ["Root"] * n_vertices
    for bone, pairs in weights.items():
        for v, w in pairs:
            if v < n_vertices and w > best_w[v]:
                best_w[v], best[v] = w, bone
    return best


def vertex_regions(body, look: dict) -> np.ndarray:
    """Region index (into REGIONS) per vertex of the body model."""
    n = len(body.vertices)
    bones = dominant_bones(body.weights, n)
    out = np.zeros(n, dtype=np.int64)
    long_sleeves = look["upper"]["length"] == "long"
    long_legs = look["lower"]["length"] == "long"
    for i, b in enumerate(bones):
        if b.startswith(SHOE_BONES):
            out[i] = 3
        elif b.startswith(UPPER_BONES) or (long_sleeves and b.startswith("lowerarm")):
            out[i] = 1
        elif b.startswith(LOWER_BONES) or (long_legs and b.startswith("calf")):
            out[i] = 2
        else:
            out[i] = 0
    head = body.bones["head"]
    zh, zt = float(head["head"][2]), float(head["tail"][2])
    yh = float(head["head"][1])
    span = zt - zh
    v = body.vertices
    on_head = np.array([b in ("head", "neck_01") for b in bones])
    rel = (v[:, 2] - zh) / span
    back = v[:, 1] > yh - 0.02 * span / 0.15
    if look["hair"]["style"] != "bald":
        hair = on_head & (((rel > 0.45) & back) | (rel > 0.72))
        if look["hair"]["style"] == "long":
            hair |= on_head & back & (rel > -0.35) & (v[:, 1] > yh + 0.01)
        out[hair] = 4
    if look["headwear"]["kind"] != "none":
        top = 0.62 if look["headwear"]["kind"] == "cap" else 0.55
        out[on_head & (rel > top)] = 5
    return out


def face_regions(vertex_region: np.ndarray, polygons: list[list[int]]) -> np.ndarray:
    """Majority region of each polygon's corners (ties: the earliest corner's region)."""
    width = max(len(p) for p in polygons)
    corners = np.full((len(polygons), width), -1, dtype=np.int64)
    for k, poly in enumerate(polygons):
        corners[k, :len(poly)] = poly
    regions = np.where(corners >= 0, vertex_region[np.maximum(corners, 0)], -1 - np.arange(width))
    counts = (regions[:, :, None] == regions[:, None, :]).sum(axis=2)
    best = np.argmax(counts, axis=1)
    return regions[np.arange(len(polygons)), best]


def garment_offsets(body, look: dict) -> np.ndarray:
    """Per vertex, how far its garment stands off the skin, in metres (0 off the garments)."""
    region = vertex_regions(body, look)
    offsets = np.zeros(len(region))
    for name in ("upper", "lower"):
        offsets[region == REGIONS.index(name)] = look[name].get("thickness_cm", 0.0) / 100.0
    return offsets

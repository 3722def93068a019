"""Per-person ground truth from posed geometry and the rendered instance-id pass.

Plain Python (numpy, OpenCV). Conventions of docs/dataset-format.md: X_cam = R_wc @ X_world +
t_wc, u ~ K @ X_cam, pixel (i, j) covers [i, i+1) x [j, j+1) and has its centre at
(i + 0.5, j + 0.5); boxes are [x_min, y_min, x_max, y_max] in those coordinates.
"""
from __future__ import annotations

import numpy as np

MIN_DEPTH_M = 0.05


def project_points(camera: dict, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World points (N, 3) -> pixel coordinates (N, 2) and camera depths (N,)."""
    R = np.asarray(camera["R_wc"], dtype=float)
    t = np.asarray(camera["t_wc"], dtype=float)
    K = np.asarray(camera["K"], dtype=float)
    cam = points @ R.T + t
    z = cam[:, 2]
    uvw = cam @ K.T
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = uvw[:, :2] / uvw[:, 2:3]
    return uv, z


def point_box(uv: np.ndarray) -> list[float] | None:
    if len(uv) == 0:
        return None
    return [round(float(v), 3) for v in (*uv.min(axis=0), *uv.max(axis=0))]


def instance_pixels(instance_ids: np.ndarray, lo: int = 1, hi: int = 999) -> dict[int, tuple[list, int]]:
    """{instance id: (box of its pixels, pixel count)} for ids in [lo, hi] (people), one pass."""
    flat = instance_ids.ravel()
    where = np.flatnonzero((flat >= lo) & (flat <= hi))
    if len(where) == 0:
        return {}
    ids = flat[where].astype(np.int64)
    ys, xs = np.divmod(where, instance_ids.shape[1])
    out = {}
    for pid in np.unique(ids):
        sel = ids == pid
        x, y = xs[sel], ys[sel]
        out[int(pid)] = ([float(x.min()), float(y.min()), float(x.max() + 1), float(y.max() + 1)], int(sel.sum()))
    return out


def mask_box(mask: np.ndarray) -> list[float] | None:
    """Box of the True pixels of an HxW mask, in pixel-edge coordinates; None if empty."""
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        return None
    return [float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1)]


def silhouette_pixels(uv: np.ndarray, z: np.ndarray, triangles: np.ndarray, cull_back: bool = True) -> int:
    """Pixels whose centre lies inside a projected triangle, as if nothing occluded the person
    and the image had no edges: the same sampling as the instance-id pass (one ray through
    each pixel centre). For a closed mesh the faces turned away from the camera lie inside
    the outline of those turned towards it, so they are skipped (`cull_back`)."""
    keep = np.all(z[triangles] > MIN_DEPTH_M, axis=1)
    tri = uv[triangles]                                          # (T, 3, 2)
    if cull_back:
        keep &= _cross2(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]) <= 0
    tri = tri[keep]
    if len(tri) == 0:
        return 0
    first = np.ceil(tri.min(axis=1) - 0.5).astype(np.int64)     # first pixel whose centre >= min
    last = np.floor(tri.max(axis=1) - 0.5).astype(np.int64)
    origin = first.min(axis=0)
    size = last.max(axis=0) - origin + 1
    if size[0] * size[1] > 4e7:
        raise ValueError("a person covers an implausible area; is the camera inside them?")
    canvas = np.zeros((max(size[1], 1), max(size[0], 1)), dtype=bool)
    span = (last - first + 1).max(axis=1)
    span[np.any(last < first, axis=1)] = 0                       # no pixel centre inside
    for k in np.unique(span[span > 0]):
        group = span == k
        _mark_centres(canvas, tri[group], first[group] - origin, last[group] - origin, int(k), origin)
    return int(canvas.sum())


def _cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _mark_centres(canvas, tri, first, last, k, origin):
    """Set canvas pixels whose centres lie inside the triangles (either winding); `first` and
    `last` are each triangle's pixel range relative to the canvas (whose pixel (0, 0) is image
    pixel `origin`), at most k wide."""
    if len(tri) == 0:
        return
    off = np.stack(np.meshgrid(np.arange(k), np.arange(k), indexing="xy"), axis=-1).reshape(-1, 2)
    pix = first[:, None, :] + off[None, :, :]                    # (T, k*k, 2), canvas coords
    centre = pix + origin + 0.5
    e0 = _cross2(tri[:, None, 1] - tri[:, None, 0], centre - tri[:, None, 0])
    e1 = _cross2(tri[:, None, 2] - tri[:, None, 1], centre - tri[:, None, 1])
    e2 = _cross2(tri[:, None, 0] - tri[:, None, 2], centre - tri[:, None, 2])
    inside = np.all(pix <= last[:, None, :], axis=2) & (
        ((e0 >= 0) & (e1 >= 0) & (e2 >= 0)) | ((e0 <= 0) & (e1 <= 0) & (e2 <= 0)))
    hit = pix[inside]
    canvas[hit[:, 1], hit[:, 0]] = True


def person_truth(*, person_id: int, instance_id: int, state, vertices: np.ndarray,
                 triangles: np.ndarray, upper_mask: np.ndarray, hands: dict, hand_unoccluded: dict,
                 camera: dict, visible: tuple | None, image_size: tuple) -> dict:
    """One entry of a frame's `persons` list. `visible` is (box, pixel count) of the person in
    the instance pass (instance_pixels), None when no pixel shows; image_size is (W, H)."""
    width, height = image_size
    uv, z = project_points(camera, vertices)
    front = z > MIN_DEPTH_M
    visible_box, visible_px = visible if visible is not None else (None, 0)
    full_px = silhouette_pixels(uv, z, triangles) if visible_px else 0
    hand_list = []
    for side in ("left", "right"):
        huv, hz = project_points(camera, np.asarray(hands[side], dtype=float)[None, :])
        x, y = float(huv[0, 0]), float(huv[0, 1])
        inside = hz[0] > MIN_DEPTH_M and 0 <= x < width and 0 <= y < height
        hand_list.append({"side": side, "xy": [round(x, 3), round(y, 3)],
                          "visible": bool(inside and hand_unoccluded[side])})
    root = vertices.mean(axis=0)
    return {
        "id": person_id,
        "action": state.action,
        "box_visible": visible_box,
        "box_amodal": point_box(uv[front]),
        "box_upper": point_box(uv[front & upper_mask]),
        "hands": hand_list,
        "visible_fraction": round(min(1.0, visible_px / full_px), 4) if full_px else 0.0,
        "gesture_active": bool(state.gesture_active),
        "gesture_rate_hz": state.gesture_rate_hz,
        "action_rate_hz": state.action_rate_hz,
        "position_world": [round(float(state.position[0]), 4), round(float(state.position[1]), 4), 0.0],
        "heading_deg": round(float(state.heading_deg), 3),
        "speed_mps": state.speed_mps,
        "centroid_world": [round(float(v), 4) for v in root],
    }

"""Where the regions of a frame are: from the instance ids of a rendered clip, from a regions
file for real footage (docs/realism.md), the automatic marker detector, and people's shadows
from the clip's geometry.

Every mask is boolean at the common scale (640 px wide). Regions are exclusive: a pixel
belongs to at most one, by priority (PAINT_ORDER, later wins), and open ground is what is
left, kept at least OPEN_MARGIN px away from everything else.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

REGIONS = ("ground", "people", "shadows", "vegetation", "markers", "paths", "rocks")  # report order
NAMED = ("people", "shadows", "vegetation", "markers", "paths", "rocks", "ignore")   # what a file may name
PAINT_ORDER = ("shadows", "rocks", "paths", "vegetation", "markers", "ignore", "people")  # later wins
OPEN_MARGIN = 8       # open ground: at least 8 px (at 640 px wide) from any other region
PERSON_RADIUS_M = 0.25  # shadows: a person is an upright cylinder of this radius
DEFAULT_HEIGHT_M = 1.75

# The marker detector (at 640 px wide; detect_markers).
MARKER_STEP, MARKER_PEAK, MARKER_MAX_SAT = 40, 60, 80
MARKER_AREA = (4, 400)
MARKER_GROW = 2  # px added around each blob (FAST fires on the disc's rim, half on the grass)


def lawn_mask(ids: np.ndarray, ground_id: int, margin: int = OPEN_MARGIN) -> np.ndarray:
    """Ground pixels whose (2 margin + 1)^2 neighbourhood is ground only (no tree, bush, rock,
    path, person); margin 8 = a 17x17 neighbourhood."""
    return away_from(ids == ground_id, margin)


def away_from(ground: np.ndarray, margin: int = OPEN_MARGIN) -> np.ndarray:
    """Pixels of `ground` at least `margin` px (Chebyshev) from any pixel that is not."""
    size = 2 * margin + 1
    return cv2.erode(ground.astype(np.uint8), np.ones((size, size), np.uint8)).astype(bool)


def read_instance_ids(path: Path, channel: str = "IndexOB.V") -> np.ndarray:
    """The instance-id channel of one clip EXR (docs/dataset-format.md)."""
    import OpenEXR
    with OpenEXR.File(str(path)) as f:
        return np.array(f.channels()[channel].pixels)


@dataclass
class FrameRegions:
    """The regions of one frame at the common scale."""
    masks: dict                       # region name -> bool mask (exclusive); "ground" is open ground
    people: list = field(default_factory=list)  # per person: {"box": (x0, y0, x1, y1), "mask": bool mask or None}
    ground_like: np.ndarray | None = None  # pixels usable as the ring around a person


COLOURS = {"ground": (60, 200, 60), "people": (40, 40, 230), "shadows": (200, 60, 30), "vegetation": (20, 110, 20),
           "markers": (0, 230, 230), "paths": (200, 40, 200), "rocks": (140, 140, 140)}  # BGR


def overlay(bgr: np.ndarray, regions: FrameRegions) -> np.ndarray:
    """The frame and, beside it, the frame tinted by region (COLOURS; untinted: in no region)."""
    tinted = bgr.copy()
    for name, mask in regions.masks.items():
        tinted[mask] = (0.55 * tinted[mask] + 0.45 * np.array(COLOURS[name])).astype(np.uint8)
    for person in regions.people:
        x0, y0, x1, y1 = (int(round(v)) for v in person["box"])
        cv2.rectangle(tinted, (x0, y0), (x1 - 1, y1 - 1), (255, 255, 255), 1)
    return np.hstack([bgr, tinted])


def compose(shape: tuple, named: dict, ground_candidates: np.ndarray, people: list) -> FrameRegions:
    """Exclusive masks from named masks (PAINT_ORDER), open ground = ground candidates not in
    any of them, OPEN_MARGIN px away from them (and from non-candidates)."""
    label = np.full(shape, -1, np.int8)
    for code, name in enumerate(PAINT_ORDER):
        if name in named:
            label[named[name]] = code
    masks = {name: label == code for code, name in enumerate(PAINT_ORDER) if name in named and name != "ignore"}
    free = ground_candidates & (label < 0)
    masks["ground"] = away_from(free)
    return FrameRegions(masks=masks, people=people, ground_like=free)


# --- real frames -------------------------------------------------------------------------------

@dataclass
class Shape:
    kind: str          # "box" or "polygon"
    points: np.ndarray  # box: (x0, y0, x1, y1); polygon: (N, 2)

    def scaled(self, sx: float, sy: float) -> "Shape":
        if self.kind == "box":
            return Shape("box", self.points * np.array([sx, sy, sx, sy]))
        return Shape("polygon", self.points * np.array([sx, sy]))

    def box(self) -> tuple:
        if self.kind == "box":
            return tuple(float(v) for v in self.points)
        (x0, y0), (x1, y1) = self.points.min(axis=0), self.points.max(axis=0)
        return float(x0), float(y0), float(x1), float(y1)

    def mask(self, shape: tuple) -> np.ndarray:
        height, width = shape
        m = np.zeros(shape, np.uint8)
        if self.kind == "box":
            x0, y0, x1, y1 = self.points
            m[max(0, math.floor(y0)):min(height, math.ceil(y1)), max(0, math.floor(x0)):min(width, math.ceil(x1))] = 1
        else:  # pixel centres at (i + 0.5, j + 0.5): shift by half a pixel, 4 fractional bits
            pts = np.round((self.points - 0.5) * 16).astype(np.int32)
            cv2.fillPoly(m, [pts], 1, shift=4)
        return m.astype(bool)


def detect_markers(bgr: np.ndarray) -> np.ndarray:
    """Small bright, low-saturation blobs (white survey discs) at the common scale: connected
    pixels >= MARKER_STEP brighter than their 21x21 median, 4..400 px, aspect <= 4, filling
    >= 30 % of their box, peak >= MARKER_PEAK, mean HSV saturation <= MARKER_MAX_SAT, and
    isolated: at most 20 % of the ring 2-3 px around the blob within MARKER_STEP / 2 of the blob's
    brightest pixel (so the corners of a large bright object, a white shirt or car, are not
    markers)."""
    grey = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)
    saturation = cv2.cvtColor(bgr, cv2.COLOR_BGR2HSV)[..., 1]
    step = grey.astype(np.int16) - cv2.medianBlur(grey, 21)
    count, labels, stats, _ = cv2.connectedComponentsWithStats((step >= MARKER_STEP).astype(np.uint8), connectivity=8)
    keep = np.zeros(count, bool)
    height, width = grey.shape
    for k in range(1, count):
        x, y, w, h, area = stats[k]
        if not MARKER_AREA[0] <= area <= MARKER_AREA[1] or max(w, h) > 4 * min(w, h) or area < 0.3 * w * h:
            continue
        x0, y0, x1, y1 = max(0, x - 4), max(0, y - 4), min(width, x + w + 4), min(height, y + h + 4)
        blob = (labels[y0:y1, x0:x1] == k).astype(np.uint8)
        ring = (cv2.dilate(blob, np.ones((7, 7), np.uint8)) > 0) & (cv2.dilate(blob, np.ones((3, 3), np.uint8)) == 0)
        inside, patch = blob.astype(bool), grey[y0:y1, x0:x1].astype(np.int16)
        if (step[y0:y1, x0:x1][inside].max() >= MARKER_PEAK
                and saturation[y0:y1, x0:x1][inside].mean() <= MARKER_MAX_SAT
                and (patch[ring] >= patch[inside].max() - MARKER_STEP / 2).mean() <= 0.2):
            keep[k] = True
    mask = keep[labels].astype(np.uint8)
    size = 2 * MARKER_GROW + 1
    return cv2.dilate(mask, np.ones((size, size), np.uint8)).astype(bool)


def file_regions(regions: dict, bgr: np.ndarray, scale: tuple) -> tuple[dict, list]:
    """Named masks and people from one frame's entry of a regions file."""
    shape = bgr.shape[:2]
    named, people = {}, []
    for name, shapes in regions.items():
        if name == "markers_auto":
            continue
        scaled = [s.scaled(*scale) for s in shapes]
        if not scaled:
            continue
        named[name] = np.logical_or.reduce([s.mask(shape) for s in scaled])
        if name == "people":
            people += [{"box": s.box(), "mask": None} for s in scaled]
    if regions.get("markers_auto"):
        found = detect_markers(bgr)
        named["markers"] = named["markers"] | found if "markers" in named else found
    return named, people


# --- rendered clips: instance ids and shadows ---------------------------------------------------

ID_REGION = {"paths": "paths", "rocks": "rocks", "trees": "vegetation", "bushes": "vegetation",
             "markers": "markers", "sky": "ignore"}
DEFAULT_BASES = {"sky": 0, "ground": 1000, "paths": 1001, "rocks": 1100, "trees": 2000, "bushes": 3000}


def id_regions(ids: np.ndarray, bases: dict) -> dict:
    """Named masks from an instance-id image (docs/dataset-format.md): each base of
    `world.instance_ids` owns the ids from it up to the next base (the last one: all above);
    ids of a base this report does not know (and sky) are left out of every region."""
    bases = {**DEFAULT_BASES, **bases} if bases else dict(DEFAULT_BASES)
    order = sorted(bases.items(), key=lambda kv: kv[1])
    named = {}
    for k, (name, base) in enumerate(order):
        if name == "sky":
            mask = ids == base
        elif base <= bases["ground"]:
            continue  # the ground itself (and nothing may claim the people's ids 1..999)
        else:
            upper = order[k + 1][1] if k + 1 < len(order) else None
            mask = (ids >= base) & (ids < upper) if upper is not None else ids >= base
        region = ID_REGION.get(name, "ignore")
        named[region] = named[region] | mask if region in named else mask
    return named


def sun_direction(elevation_deg: float, azimuth_deg: float) -> np.ndarray:
    """Unit vector from the ground towards the sun (azimuth counter-clockwise from +x), as
    generator.blender.light.sun_direction."""
    el, az = math.radians(elevation_deg), math.radians(azimuth_deg)
    return np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])


def feet_on_ground(camera: dict, box: tuple) -> np.ndarray | None:
    """The world point on z = 0 seen at the bottom centre of `box` (native pixels)."""
    K, R, t = (np.asarray(camera[k], float) for k in ("K", "R_wc", "t_wc"))
    ray = R.T @ np.linalg.solve(K, [(box[0] + box[2]) / 2, box[3], 1.0])
    centre = -R.T @ t
    if ray[2] >= -1e-9:
        return None
    return centre + (-centre[2] / ray[2]) * ray


def shadow_polygon(camera: dict, feet_xy, height_m: float, sun: np.ndarray, scale: float) -> np.ndarray | None:
    """Image polygon (common-scale pixels) of the shadow an upright cylinder (radius
    PERSON_RADIUS_M, height `height_m`, standing at `feet_xy`) casts on z = 0: the disc at the
    feet swept along the shadow direction, -height * sun_xy / sun_z (at most 30 m long)."""
    if sun[2] <= 0:
        return None
    K, R, t = (np.asarray(camera[k], float) for k in ("K", "R_wc", "t_wc"))
    offset = -height_m * sun[:2] / sun[2]
    length = float(np.hypot(*offset))
    if length > 30.0:
        offset *= 30.0 / length
    angles = np.linspace(0, 2 * math.pi, 24, endpoint=False)
    circle = PERSON_RADIUS_M * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    ground = np.concatenate([circle + feet_xy[:2], circle + feet_xy[:2] + offset])
    hull = cv2.convexHull(ground.astype(np.float32))[:, 0, :].astype(float)
    world = np.column_stack([hull, np.zeros(len(hull))])
    cam = world @ R.T + t
    if (cam[:, 2] <= 0.01).any():
        return None
    pix = cam @ K.T
    return pix[:, :2] / pix[:, 2:3] * scale


def clip_regions(ids: np.ndarray | None, bases: dict, persons: list, persons_meta: dict, camera: dict,
                 sun: np.ndarray | None, scale: float, shape: tuple, extra: dict | None = None,
                 extra_people: list = ()) -> FrameRegions:
    """Regions of one rendered frame: ids (common scale, nearest), people's visible boxes,
    exact masks from the ids, and their geometric shadows intersected with ground pixels.
    Without ids (a clip without exr/) the ground is every pixel outside the people and shadows,
    as for real footage. `extra`: named masks from a regions file, added."""
    ground = ids == bases.get("ground", 1000) if ids is not None else np.ones(shape, bool)
    named = id_regions(ids, bases) if ids is not None else {}
    if "markers" in named:  # grown as the detector's blobs are: FAST fires on the rim, half outside
        size = 2 * MARKER_GROW + 1
        grown = cv2.dilate(named["markers"].astype(np.uint8), np.ones((size, size), np.uint8)).astype(bool)
        named["markers"] = grown & (named["markers"] | ground)
    people, shadow = list(extra_people), np.zeros(shape, bool)
    person_px = np.zeros(shape, bool)
    for p in persons:
        meta = persons_meta.get(p.get("id"), {})
        box = p.get("box_visible")
        if box is not None:
            sbox = tuple(v * scale for v in box)
            exact = ids == meta.get("instance_id", p.get("id")) if ids is not None else None
            people.append({"box": sbox, "mask": exact if exact is not None and exact.any() else None})
            person_px |= Shape("box", np.array(sbox)).mask(shape)
        if sun is None:
            continue
        feet = p.get("position_world")
        feet = np.asarray(feet, float) if feet is not None else (
            feet_on_ground(camera, box) if box is not None else None)
        if feet is None:
            continue
        height = (meta.get("body") or {}).get("height_m") or DEFAULT_HEIGHT_M
        polygon = shadow_polygon(camera, feet, height, sun, scale)
        if polygon is not None:
            shadow |= Shape("polygon", polygon).mask(shape)
    named["people"] = person_px
    if sun is not None:
        named["shadows"] = shadow & ground
    for name, mask in (extra or {}).items():
        named[name] = named[name] | mask if name in named else mask
    regions = compose(shape, named, ground, people)
    regions.ground_like &= ~shadow
    return regions

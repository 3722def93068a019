"""Per-frame measurements per region, and their aggregation over a source's sampled frames."""
from __future__ import annotations

import cv2
import numpy as np

from . import metrics as m
from .regions import REGIONS, FrameRegions, Shape, overlay
from .sources import Source, to_common

AREA_360 = 640 * 360
POG_HEIGHT_2160 = {"p10": 27, "median": 51, "p90": 131}  # PeopleOnGrass person heights at 3840x2160


def measure_frame(bgr_native: np.ndarray, bgr: np.ndarray, regions: FrameRegions, seed: int = 0,
                  next_native: np.ndarray | None = None) -> dict:
    """Raw per-frame numbers: per region area, FAST count, Canny edge pixels, edge widths; noise
    on open ground (with `next_native`, the following frame, also the temporal noise there);
    blockiness of the whole frame; one record per person."""
    grey = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)
    grey_native = cv2.cvtColor(bgr_native, cv2.COLOR_BGR2GRAY)
    points, edges = m.fast_points(grey), m.canny(grey)
    out = {}
    everything = np.ones(grey.shape, bool)
    for name in ("all", *REGIONS):
        mask = everything if name == "all" else regions.masks.get(name)
        if mask is None or not mask.any():
            continue
        rec = {"area": int(mask.sum()), "fast": m.count_in(points, mask), "edges": int((edges & mask).sum()),
               "widths": m.edge_widths(grey, edges, mask, seed)}
        if name == "all":
            rec["blockiness"] = m.blockiness(grey_native)
        if name == "ground":
            rec["noise"] = m.immerkaer_sigma(grey, mask)
            native_mask = cv2.resize(mask.astype(np.uint8), (grey_native.shape[1], grey_native.shape[0]),
                                     interpolation=cv2.INTER_NEAREST).astype(bool)
            rec["noise_native"] = m.immerkaer_sigma(grey_native, native_mask)
            if next_native is not None:
                next_grey = cv2.cvtColor(next_native, cv2.COLOR_BGR2GRAY)
                rec["temporal_noise_native"] = m.temporal_noise(grey_native, next_grey, native_mask)
            rec["grey_mean"] = float(grey[mask].mean())
            rec["grey_std"] = float(grey[mask].std())
        out[name] = rec
    persons = []
    for person in regions.people:
        box = person["box"]
        w, h = box[2] - box[0], box[3] - box[1]
        rec = {"w": w, "h": h, "h_frac": h / grey.shape[0]}
        ring = m.ring_mask(grey.shape, box, regions.ground_like)
        inside = Shape("box", np.array(box)).mask(grey.shape)
        contrast = m.person_contrast(grey, inside, ring)
        if contrast:
            rec.update(contrast)
        if person.get("mask") is not None:
            rec["mask_contrast"] = m.mask_contrast(grey, person["mask"], ring)
        persons.append(rec)
    out["persons"] = persons
    return out


def _median(values):
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def aggregate(frames: list) -> dict:
    """Per-region statistics over the measured frames (docs/realism.md, "Aggregation")."""
    n = len(frames)
    stats = {}
    for name in ("all", *REGIONS):
        recs = [f[name] for f in frames if name in f]
        if not recs:
            continue
        area = sum(r["area"] for r in recs)
        widths = np.concatenate([r["widths"] for r in recs])
        total_px = sum(f["all"]["area"] for f in frames)
        s = {"frames": len(recs),
             "area_pct": 100.0 * area / total_px,
             "fast_per_frame": sum(r["fast"] for r in recs) / len(recs),
             "fast_per_360": sum(r["fast"] for r in recs) * AREA_360 / area,
             "edge_pct": 100.0 * sum(r["edges"] for r in recs) / area,
             "edge_width_px": float(np.median(widths)) if len(widths) >= 10 else None,
             "edge_width_n": int(len(widths))}
        if name == "all":
            s["blockiness"] = _median(r["blockiness"] for r in recs)
        if name == "ground":
            s["noise_sigma"] = _median(r["noise"] for r in recs)
            s["noise_sigma_native"] = _median(r["noise_native"] for r in recs)
            s["temporal_noise_native"] = _median(r.get("temporal_noise_native") for r in recs)
            s["grey_mean"] = float(np.mean([r["grey_mean"] for r in recs]))
            s["grey_std"] = float(np.mean([r["grey_std"] for r in recs]))
        stats[name] = s
    persons = [p for f in frames for p in f["persons"]]
    if persons and "people" in stats:
        s = stats["people"]
        s["count_per_frame"] = len(persons) / n
        s["box_w_px"] = _median(p["w"] for p in persons)
        s["box_h_px"] = _median(p["h"] for p in persons)
        s["h_frac"] = _median(p["h_frac"] for p in persons)
        s["h_at_2160_px"] = s["h_frac"] * 2160
        s["contrast"] = _median(p.get("contrast") for p in persons)
        s["standout_pct"] = None if s["contrast"] is None else 100 * _median(p.get("standout") for p in persons)
        s["mask_contrast"] = _median(p.get("mask_contrast") for p in persons)
    return stats


def measure_source(source: Source, frames: int, overlay_path=None) -> dict:
    """Measure `frames` frames of `source`, spread evenly over its (annotated) frames; with
    `overlay_path`, save the first of them with its regions drawn there (PNG)."""
    picks = source.sample(frames)
    measured, native_shape = [], None
    for index in picks:
        native = source.read(index)
        native_shape = native.shape[:2]
        bgr, _ = to_common(native)
        regions = source.regions(index, bgr, native_shape)
        if overlay_path is not None and not measured:
            overlay_path.parent.mkdir(parents=True, exist_ok=True)
            cv2.imwrite(str(overlay_path), overlay(bgr, regions))
        following = source.read(index + 1) if source.consecutive and index + 1 < source.num_frames else None
        measured.append(measure_frame(native, bgr, regions, seed=index, next_native=following))
    common_h = round(native_shape[0] * 640 / native_shape[1])
    return {"name": source.name, "kind": source.kind, "path": str(source.path),
            "regions_file": source.regions_file.path if source.regions_file else None,
            "native_size": [native_shape[1], native_shape[0]], "common_size": [640, common_h],
            "frames_total": source.num_frames, "frames_sampled": [source.frame_names[i] for i in picks],
            "notes": source.notes, "regions": aggregate(measured)}

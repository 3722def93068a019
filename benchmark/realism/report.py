"""The side-by-side text table and the JSON document of the realism report."""
from __future__ import annotations

import json
from pathlib import Path

from . import metrics as m
from .measure import POG_HEIGHT_2160
from .regions import OPEN_MARGIN

TITLES = {"all": "whole frame", "ground": f"open ground (>= {OPEN_MARGIN} px from any other region)",
          "people": "people (boxes)", "shadows": "people's shadows", "vegetation": "trees / bushes",
          "markers": "markers / discs", "paths": "paths", "rocks": "rocks"}

# (key, label, format); a row is printed when some source has a value
COMMON_ROWS = [
    ("area_pct", "area, % of frame", "{:.1f}"),
    ("fast_per_frame", "FAST-30 corners / frame", "{:.1f}"),
    ("fast_per_360", "FAST-30 per 640x360 of region", "{:.0f}"),
    ("edge_pct", f"Canny {m.CANNY_LOW}/{m.CANNY_HIGH} edge px, %", "{:.2f}"),
    ("edge_width_px", "edge width px (median)", "{:.2f}"),
]
EXTRA_ROWS = {
    "all": [("blockiness", "JPEG blockiness (native, 1 = none)", "{:.3f}")],
    "ground": [("noise_sigma", "noise sigma (Immerkaer), 640 px", "{:.2f}"),
               ("noise_sigma_native", "noise sigma (Immerkaer), native", "{:.2f}"),
               ("temporal_noise_native", "temporal noise (frame to frame), native", "{:.2f}"),
               ("grey_mean", "grey mean", "{:.0f}"),
               ("grey_std", "grey std", "{:.1f}")],
    "people": [("count_per_frame", "people / frame", "{:.2f}"),
               ("box_w_px", "box width px (median)", "{:.1f}"),
               ("box_h_px", "box height px (median)", "{:.1f}"),
               ("h_frac", "height / image height", "{:.4f}"),
               ("h_at_2160_px", "  = height at 2160 rows, px", "{:.0f}"),
               ("contrast", "grey contrast vs ground ring", "{:.1f}"),
               ("standout_pct", "  box px standing out, %", "{:.0f}"),
               ("mask_contrast", "  exact-mask contrast (clips)", "{:.1f}")],
}


def header_lines(results: list, frames: int) -> list:
    return [f"wavebench realism: {len(results)} source(s), up to {frames} frames each, measured at 640 px wide "
            "(cv2.INTER_AREA); FAST threshold 30 with nonmax suppression; densities per 640x360 px of region area",
            f"PeopleOnGrass person height at 2160 rows: median {POG_HEIGHT_2160['median']} px, "
            f"p10 {POG_HEIGHT_2160['p10']}, p90 {POG_HEIGHT_2160['p90']}"]


def format_table(results: list, frames: int) -> str:
    names = _unique([r["name"] for r in results])
    label_w = 2 + max(len(label) + 2 for _, label, _ in COMMON_ROWS + sum(EXTRA_ROWS.values(), []))
    col_w = max(14, *(len(n) + 2 for n in names))
    lines = header_lines(results, frames) + [""]

    def row(label, cells):
        lines.append(f"{label:<{label_w}}" + "".join(f"{c:>{col_w}}" for c in cells))

    row("source", names)
    row("  kind", [r["kind"] for r in results])
    row("  native size", [f"{r['native_size'][0]}x{r['native_size'][1]}" for r in results])
    row("  frames sampled / total", [f"{len(r['frames_sampled'])}/{r['frames_total']}" for r in results])
    for region, title in TITLES.items():
        if not any(region in r["regions"] for r in results):
            continue
        lines.append(title)
        for key, label, fmt in COMMON_ROWS + EXTRA_ROWS.get(region, []):
            cells = [_cell(r["regions"].get(region, {}).get(key), fmt) for r in results]
            if any(c != "-" for c in cells):
                row("  " + label, cells)
    for name, r in zip(names, results):
        for note in r["notes"]:
            lines.append(f"note: {name}: {note}")
    lines.append("-: region absent or not annotated in that source")
    return "\n".join(lines)


def _cell(value, fmt):
    return "-" if value is None else fmt.format(value)


def _unique(names):
    seen, out = {}, []
    for n in names:
        seen[n] = seen.get(n, 0) + 1
        out.append(n if seen[n] == 1 else f"{n}#{seen[n]}")
    return out


def write_json(path: Path, results: list, frames: int) -> None:
    doc = {"format": "wavebench-realism/1",
           "settings": {"common_width": 640, "interpolation": "INTER_AREA", "fast_threshold": m.FAST_THRESHOLD,
                        "fast_nonmax": True, "canny": [m.CANNY_LOW, m.CANNY_HIGH], "open_margin_px": OPEN_MARGIN,
                        "frames_per_source": frames, "density_area_px": 640 * 360,
                        "people_on_grass_height_2160": POG_HEIGHT_2160},
           "sources": results}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1) + "\n")

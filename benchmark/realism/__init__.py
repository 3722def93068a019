"""Calibrated realism (issue 9): the same image statistics, per region, on rendered clips and on
real footage, side by side (docs/realism.md).

- ``sources``: what is read (clip folder, image folder, image, video) and the common scale
  (640 px wide, INTER_AREA);
- ``regions``: open ground, people, shadows, trees/bushes, markers, paths, rocks, from instance
  ids and geometry (clips) or a regions file and the marker detector (real footage);
- ``metrics``: FAST-30 density, Canny edge density, edge width, Immerkaer noise, blockiness,
  person contrast;
- ``measure``: per-frame numbers and their aggregation; ``report``: the table and the JSON.
"""
from __future__ import annotations

from .measure import measure_source
from .regions import REGIONS, lawn_mask, read_instance_ids
from .regions_file import load_regions
from .report import format_table, write_json
from .sources import COMMON_WIDTH, SourceError, open_source

__all__ = ["COMMON_WIDTH", "REGIONS", "SourceError", "format_table", "lawn_mask", "load_regions",
           "measure_source", "open_source", "read_instance_ids", "write_json"]

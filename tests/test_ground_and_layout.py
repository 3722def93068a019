"""Ground types, workspace markers and the layout check, without Blender.

The ground test looks at each kind's albedo the way a nadir camera at the centre's ground
sampling distance would (area-averaged to pixels, exposed like sunlit open ground, sRGB,
8 bits) and counts FAST-30 corners: the kinds must keep the order and range of the real
footage they are calibrated to (mown lawn ~0, stubble hundreds per 640x360)."""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from generator import texture
from generator.presets import GROUND_KINDS
from generator.seeding import rng_for
from generator.sensor import AUTO_EXPOSURE_LUMINANCE, srgb_encode
from generator.spec import resolve_text
from clipformat.yaml_loader import SpecError
from generator.world import ID_MARKERS, marker_ring, world_ground_truth

TEXEL_M, PIXEL_M = 0.02, 0.024          # the default texel; ~12 m altitude, -60 deg, Firefly MV
SUNLIT_GAIN = AUTO_EXPOSURE_LUMINANCE    # auto exposure: albedo 1 in the sun -> this linear level


def corners_per_640x360(kind: str, seed: int = 5) -> float:
    size = 512
    albedo = texture.ground(rng_for(seed, "ground"), kind, TEXEL_M, 1.0, 1.0, size, PIXEL_M)
    pixels = round(size * TEXEL_M / PIXEL_M)
    seen = cv2.resize(albedo, (pixels, pixels), interpolation=cv2.INTER_AREA)
    grey = cv2.cvtColor(np.rint(srgb_encode(seen * SUNLIT_GAIN) * 255).astype(np.uint8), cv2.COLOR_RGB2GRAY)
    count = len(cv2.FastFeatureDetector_create(30).detect(grey))
    return count * 640 * 360 / grey.size


def test_ground_kinds_span_the_real_range_in_order():
    density = {kind: corners_per_640x360(kind) for kind in GROUND_KINDS}
    assert density["mown_lawn"] < 5, density
    assert density["dirt_track"] < 40, density
    assert 15 < density["meadow"] < 150, density
    assert 200 < density["stubble"] < 600, density
    assert density["mown_lawn"] < density["meadow"] < density["stubble"]


def test_detail_scales_the_features_of_a_kind():
    sparse = texture.ground(rng_for(1, "ground"), "stubble", TEXEL_M, 0.2, 1.0, 256, PIXEL_M)
    dense = texture.ground(rng_for(1, "ground"), "stubble", TEXEL_M, 2.0, 1.0, 256, PIXEL_M)
    dark = lambda albedo: float((albedo.mean(axis=2) < 0.12).mean())
    assert dark(dense) > 3 * dark(sparse)


def test_unknown_ground_kind_is_named():
    with pytest.raises(SpecError, match=r"s.yaml:1: key 'world.ground.kind'.*mown_lawn, meadow, stubble, dirt_track"):
        resolve_text("world: {ground: {kind: grass}}\n", "s.yaml")


def test_markers_ring_the_workspace_evenly_and_are_in_the_truth():
    assert marker_ring([-4, -2, 4, 2], 4) == [[-4, -2], [4, -2], [4, 2], [-4, 2]]
    ring = marker_ring([0, 0, 3, 1], 8)
    assert ring[:4] == [[0, 0], [3, 0], [3, 1], [0, 1]]
    assert sorted(map(tuple, ring[4:])) == [(1.0, 0.0), (1.5, 1.0), (2.0, 0.0), (3.0, 0.5)]  # ties: first sides
    spec = resolve_text("world: {markers: {count: 6, area_m: [-3, -1, 3, 1], radius_m: 0.08}}\n", "s.yaml")
    truth = world_ground_truth(spec)
    assert [m["instance_id"] for m in truth["markers"]] == [ID_MARKERS + i for i in range(6)]
    assert truth["markers"][0]["position"] == [-3.0, -1.0, 0.0] and truth["markers"][0]["radius_m"] == 0.08
    assert truth["instance_ids"]["markers"] == ID_MARKERS


def test_markers_outside_the_world_are_named():
    with pytest.raises(SpecError, match=r"key 'world.markers.area_m'.*outside the world"):
        resolve_text("world: {extent_m: [20, 20], markers: {count: 4, area_m: [-12, -1, 3, 1]}}\n", "s.yaml")


WAVER_AND_WALKER = """\
duration: 6.0
layout: {min_separation_m: %s}
actors:
  - {id: 1, position: [0.0, 0.0], heading_deg: -90, action: wave_both}
  - {id: 2, path: [[-4.0, 2.0], [4.0, 2.0]], action: {name: walk, speed_mps: 1.4}}
"""


def test_layout_rejects_a_distractor_that_passes_too_close_to_the_signaller():
    resolve_text(WAVER_AND_WALKER % "1.9", "s.yaml")
    with pytest.raises(SpecError, match=r"s.yaml:2: key 'layout.min_separation_m': person 2 comes within 2.0\d m "
                                        r"of signaller 1 at t = 2.\d s"):
        resolve_text(WAVER_AND_WALKER % "3.0", "s.yaml")

"""Drawing the field's contents from the seed: trees, bushes, rocks, paths and markers.

Plain Python. Each kind gets its own random stream, and each item's missing values are
drawn in a fixed order, so an explicit item list (as in scene.resolved.yaml) resolves to
itself. World frame: metres, z up, the field centred on the origin; "north" is +y.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from generator.seeding import rng_for
from clipformat.yaml_loader import SpecDocument

# Instance ids (object pass indices in the EXR's IndexOB channel); 1..999 are people's.
ID_SKY, ID_GROUND, ID_PATHS, ID_ROCKS, ID_TREES, ID_BUSHES, ID_MARKERS = 0, 1000, 1001, 1100, 2000, 3000, 4000
SIDE_AXES = {"north": (0.0, 1.0), "south": (0.0, -1.0), "east": (1.0, 0.0), "west": (-1.0, 0.0)}


def sway_rate_hz(height_m: float, jitter: float, bush: bool) -> float:
    """Natural sway frequency: trees ~0.3-1.2 Hz (lower for taller), bushes ~1-2.5 Hz.

    `jitter` is a uniform draw in [0, 1) that spreads the rate of otherwise equal items."""
    if bush:
        return 1.0 + 1.5 * jitter
    return float(np.clip(3.0 / height_m, 0.25, 1.2) * (0.85 + 0.3 * jitter))


def _band_position(section: dict, rng: np.random.Generator) -> list:
    along = rng.uniform(-0.5, 0.5) * section["length_m"]
    across = section["distance_m"] + rng.uniform(0.0, 1.0) * section["spread_m"]
    ax, ay = SIDE_AXES[section["side"]]
    return [float(ax * across - ay * along), float(ay * across + ax * along)]


def _resolve_swaying(section: dict, wind: dict, rng: np.random.Generator, bush: bool) -> dict:
    given = section["items"]
    items = given if given is not None else [dict.fromkeys(("position",)) for _ in range(section["count"])]
    out = []
    for item in items:
        item = dict(item)
        draws = {
            "position": _band_position(section, rng),
            "height_m": float(rng.uniform(*section["height_m"])),
            "radius_scale": float(rng.uniform(0.28, 0.4) if not bush else rng.uniform(0.6, 0.9)),
            "sway_rate_jitter": float(rng.uniform()),
            "amplitude_jitter": float(rng.uniform(0.7, 1.3)),
            "sway_phase": float(rng.uniform(0, 2 * math.pi)),
            "gust_phase": float(rng.uniform(0, 2 * math.pi)),
            "shape_seed": int(rng.integers(0, 2**31 - 1)),
        }
        for key in ("position", "height_m", "sway_phase", "gust_phase", "shape_seed"):
            if item.get(key) is None:
                item[key] = draws[key]
        if item.get("radius_m") is None:
            item["radius_m"] = item["height_m"] * draws["radius_scale"]
        if item.get("sway_hz") is None:
            item["sway_hz"] = sway_rate_hz(item["height_m"], draws["sway_rate_jitter"], bush)
        if item.get("sway_amplitude_deg") is None:
            base = 3.0 if bush else 1.5
            item["sway_amplitude_deg"] = base * wind["strength"] * draws["amplitude_jitter"]
        out.append(item)
    return {**section, "count": len(out), "items": out}


def _resolve_rocks(section: dict, rng: np.random.Generator) -> dict:
    given = section["items"]
    items = given if given is not None else [{} for _ in range(section["count"])]
    out = []
    for item in items:
        item = dict(item)
        r = section["radius_m"] * math.sqrt(rng.uniform())
        angle = rng.uniform(0, 2 * math.pi)
        draws = {"position": [float(r * math.cos(angle)), float(r * math.sin(angle))],
                 "size_m": float(rng.uniform(*section["size_m"])),
                 "yaw_deg": float(rng.uniform(-180, 180)),
                 "shape_seed": int(rng.integers(0, 2**31 - 1))}
        for key, value in draws.items():
            if item.get(key) is None:
                item[key] = value
        out.append(item)
    return {**section, "count": len(out), "items": out}


def marker_ring(area: list, count: int) -> list:
    """`count` points on the edge of the rectangle `area` (x0, y0, x1, y1): its corners first
    (anticlockwise from (x0, y0)), then the rest shared among the sides in proportion to their
    lengths (largest remainder) and evenly spaced along each side."""
    x0, y0, x1, y1 = area
    corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    points = [list(map(float, c)) for c in corners[:count]]
    extra = max(0, count - 4)
    sides = list(zip(corners, corners[1:] + corners[:1]))
    lengths = [math.dist(a, b) for a, b in sides]
    quotas = [extra * length / max(sum(lengths), 1e-12) for length in lengths]
    shares = [int(q) for q in quotas]
    for i in sorted(range(4), key=lambda i: shares[i] - quotas[i])[:extra - sum(shares)]:
        shares[i] += 1
    for (a, b), n in zip(sides, shares):
        for k in range(1, n + 1):
            t = k / (n + 1)
            points.append([float(a[0] + t * (b[0] - a[0])), float(a[1] + t * (b[1] - a[1]))])
    return points


def _resolve_markers(section: dict) -> dict:
    x0, y0, x1, y1 = section["area_m"]
    if section["items"] is not None:
        items = [dict(item) for item in section["items"]]
    else:
        items = [{"position": p} for p in marker_ring([min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)],
                                                        section["count"])]
    return {**section, "count": len(items), "items": items}


def _resolve_paths(section: dict, extent: list, rng: np.random.Generator) -> dict:
    given = section["items"]
    items = given if given is not None else [{} for _ in range(section["count"])]
    half = min(extent) / 2
    out = []
    for item in items:
        item = dict(item)
        angle = rng.uniform(0, math.pi)
        offset = rng.uniform(-6, 6)
        nx, ny = -math.sin(angle), math.cos(angle)
        cx, cy = nx * offset, ny * offset
        dx, dy = math.cos(angle) * half, math.sin(angle) * half
        draws = {"start": [float(cx - dx), float(cy - dy)], "end": [float(cx + dx), float(cy + dy)],
                 "width_m": float(section["width_m"] * rng.uniform(0.8, 1.2))}
        for key, value in draws.items():
            if item.get(key) is None:
                item[key] = value
        out.append(item)
    return {**section, "count": len(out), "items": out}


def resolve_world(doc: SpecDocument, world: dict, seed: int) -> dict:
    given = {kind: world[kind]["items"] is not None for kind in ("trees", "bushes", "rocks", "markers")}
    world = dict(world)
    for kind, bush in (("trees", False), ("bushes", True)):
        world[kind] = _resolve_swaying(world[kind], world["wind"], rng_for(seed, kind), bush)
    world["rocks"] = _resolve_rocks(world["rocks"], rng_for(seed, "rocks"))
    world["paths"] = _resolve_paths(world["paths"], world["extent_m"], rng_for(seed, "paths"))
    world["markers"] = _resolve_markers(world["markers"])
    half = [v / 2 for v in world["extent_m"]]
    for kind in ("trees", "bushes", "rocks", "markers"):
        for i, item in enumerate(world[kind]["items"]):
            x, y = item["position"]
            if abs(x) > half[0] or abs(y) > half[1]:
                origin = {"trees": "distance_m", "bushes": "distance_m", "rocks": "radius_m", "markers": "area_m"}[kind]
                raise doc.error(("world", kind, "items", i, "position") if given[kind] else ("world", kind, origin),
                                f"({x:.1f}, {y:.1f}) is outside the world (extent_m {world['extent_m']})")
    return world


def sway_angle_deg(item: dict, wind: dict, time_s: float) -> float:
    """Sway of a tree or bush about its base, in degrees, towards the wind direction.

    a(t) = A (1 + g sin(2 pi t / T_gust + phi_g)) s(t), plus a lean of A/2 g, where s(t) is
    the item's own oscillation with unit amplitude (rms 1/sqrt 2): sin(2 pi f t + phi) when
    `wind.sway_damping` is 0, else the response of a damped oscillator (natural rate f,
    damping ratio zeta) to turbulent wind, a narrow-band random motion (sway_components).
    """
    gust = 1.0 + wind["gust_strength"] * math.sin(2 * math.pi * time_s / wind["gust_period_s"] + item["gust_phase"])
    amplitude = item["sway_amplitude_deg"]
    if wind["sway_damping"] > 0:
        own = sum(w * math.sin(2 * math.pi * hz * time_s + phase)
                  for hz, w, phase in sway_components(item, wind["sway_damping"]))
    else:
        own = math.sin(2 * math.pi * item["sway_hz"] * time_s + item["sway_phase"])
    return amplitude * (gust * own + 0.5 * wind["gust_strength"] * gust)


SWAY_COMPONENTS = 32
SWAY_BAND_HALF_WIDTHS = 4.0     # the components span f (1 +- 4 zeta); for damping up to 0.2 its edges are under 1/4 of the peak


def sway_components(item: dict, damping: float) -> tuple[tuple[float, float, float], ...]:
    """(hz, weight, phase) of the sinusoids whose sum is the item's sway s(t), rms 1/sqrt 2.

    White wind forcing through a damped oscillator: power |H(f)|^2 = 1 / ((1 - r^2)^2 + (2 zeta r)^2),
    r = f / sway_hz. One frequency drawn in each of SWAY_COMPONENTS equal cells of the band (so
    s(t) never repeats), weights sqrt(|H|^2 x cell width), random phases; all from the item's
    own stream (its shape_seed), so items and every other draw of the scene are unchanged."""
    return _sway_components(item["shape_seed"], item["sway_hz"], damping)


@functools.lru_cache(maxsize=256)
def _sway_components(shape_seed: int, f0: float, damping: float) -> tuple[tuple[float, float, float], ...]:
    rng = rng_for(shape_seed, "sway")
    low = max(f0 * (1 - SWAY_BAND_HALF_WIDTHS * damping), 0.02)
    high = f0 * (1 + SWAY_BAND_HALF_WIDTHS * damping)
    cell = (high - low) / SWAY_COMPONENTS
    hz = low + cell * (np.arange(SWAY_COMPONENTS) + rng.uniform(0, 1, SWAY_COMPONENTS))
    r = hz / f0
    power = cell / ((1 - r**2) ** 2 + (2 * damping * r) ** 2)
    weights = np.sqrt(power / power.sum())         # sum w^2 = 1: rms of the sum is 1/sqrt 2
    phases = rng.uniform(0, 2 * math.pi, SWAY_COMPONENTS)
    return tuple((float(f), float(w), float(p)) for f, w, p in zip(hz, weights, phases))


def world_ground_truth(spec: dict) -> dict:
    """annotations.json `world`: the swaying distractors with their rates and instance ids."""
    out = {}
    for kind, first_id in (("trees", ID_TREES), ("bushes", ID_BUSHES)):
        out[kind] = [{"id": f"{kind[:-1] if kind == 'trees' else 'bush'}-{i}", "instance_id": first_id + i,
                      "position": [*item["position"], 0.0], "height_m": item["height_m"],
                      "radius_m": item["radius_m"], "sway_hz": item["sway_hz"],
                      "sway_amplitude_deg": item["sway_amplitude_deg"]}
                     for i, item in enumerate(spec["world"][kind]["items"])]
    out["markers"] = [{"id": f"marker-{i}", "instance_id": ID_MARKERS + i, "position": [*item["position"], 0.0],
                       "radius_m": spec["world"]["markers"]["radius_m"]}
                      for i, item in enumerate(spec["world"]["markers"]["items"])]
    out["instance_ids"] = {"sky": ID_SKY, "ground": ID_GROUND, "paths": ID_PATHS, "rocks": ID_ROCKS,
                           "trees": ID_TREES, "bushes": ID_BUSHES, "markers": ID_MARKERS}
    return out

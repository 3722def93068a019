"""The scene schema, its defaults, and resolution of a scene YAML into a full spec.

Plain Python (no Blender). ``resolve_scene`` loads a scene file, merges overrides,
checks every key against ``SCHEMA`` (the one source of defaults, with the presets in
``generator.presets``), draws every random choice from the scene's seed and returns a
fully resolved spec: a dict with the same keys as a scene file, every value explicit,
which ``scene.resolved.yaml`` stores next to the clip. Loading that file again gives
the same spec (resolution is idempotent), so a clip re-renders exactly.
"""
from __future__ import annotations

import copy
import importlib.util
import math
import re
from pathlib import Path
from typing import Any

from generator import presets, shake, source_version, world
from generator.camera import camera_pose, intrinsics, image_corner_rays
from generator.schema import BOOLEAN, INTEGER, NUMBER, TEXT, VECTOR, Field, ListOf, check, reference_rows
from generator.seeding import rng_for
from clipformat.yaml_loader import SpecDocument, load_yaml, parse_yaml_text

FORMAT = "wavebench-scene/1"
# A clip id names folders and result files: one path component, never "." or ".."
# (the rule of benchmark.results.SAFE_NAME, which the harness checks again).
CLIP_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,127}$")

SWAYING_ITEM = {
    "position": Field(VECTOR, length=2, nullable=True, help="x, y in metres"),
    "height_m": Field(NUMBER, min=0.1, max=40, nullable=True),
    "radius_m": Field(NUMBER, min=0.05, max=15, nullable=True, help="crown (or bush) radius"),
    "sway_hz": Field(NUMBER, min=0.0, max=5, nullable=True),
    "sway_amplitude_deg": Field(NUMBER, min=0.0, max=20, nullable=True),
    "sway_phase": Field(NUMBER, min=-10, max=10, nullable=True),
    "gust_phase": Field(NUMBER, min=-10, max=10, nullable=True),
    "shape_seed": Field(INTEGER, min=0, max=2**31 - 1, nullable=True),
}
ROCK_ITEM = {
    "position": Field(VECTOR, length=2, nullable=True),
    "size_m": Field(NUMBER, min=0.02, max=5, nullable=True),
    "yaw_deg": Field(NUMBER, min=-360, max=360, nullable=True),
    "shape_seed": Field(INTEGER, min=0, max=2**31 - 1, nullable=True),
}
MARKER_ITEM = {
    "position": Field(VECTOR, length=2, nullable=True, help="x, y in metres"),
}
PATH_ITEM = {
    "start": Field(VECTOR, length=2, nullable=True),
    "end": Field(VECTOR, length=2, nullable=True),
    "width_m": Field(NUMBER, min=0.2, max=10, nullable=True),
}
SIDES = ("north", "south", "east", "west")


def _vegetation(count: int, height: list, distance: float, spread: float) -> dict:
    return {
        "count": Field(INTEGER, count, min=0, max=80),
        "side": Field(TEXT, "north", choices=SIDES, help="side of the field (north = +y)"),
        "distance_m": Field(NUMBER, distance, min=0, max=500, help="field centre to the near edge of the band"),
        "spread_m": Field(NUMBER, spread, min=0, max=200, help="depth of the band"),
        "length_m": Field(NUMBER, 36.0, min=1, max=1000, help="length of the band along the side"),
        "height_m": Field(VECTOR, height, length=2, min=0.1, max=40, help="range of heights"),
        "items": ListOf(SWAYING_ITEM, help="explicit list; when given, count is its length"),
    }


SCHEMA: dict = {
    "format": Field(TEXT, FORMAT, choices=(FORMAT,), help="written by the generator"),
    "generator_version": Field(TEXT, nullable=True, help="written by the generator; ignored on input"),
    "clip_id": Field(TEXT, nullable=True, help="defaults to the scene file's name"),
    "seed": Field(INTEGER, 0, min=0, max=2**31 - 1),
    "duration": Field(NUMBER, presets.DURATION_S, min=0.01, max=3600, help="seconds"),
    "frames": Field(VECTOR, length=2, min=0, nullable=True, help="[first, end) timeline frames to render"),
    "world": {
        "extent_m": Field(VECTOR, list(presets.WORLD_EXTENT_M), length=2, min=5, max=2000),
        "ground": {
            "kind": Field(TEXT, "mown_lawn", choices=presets.GROUND_KINDS, help="what the ground is (docs: ground types)"),
            "texel_m": Field(NUMBER, 0.02, min=0.004, max=0.5, help="texture resolution on the ground"),
            "detail": Field(NUMBER, 1.0, min=0, max=5, help="scales the kind's calibrated density of small features"),
            "contrast": Field(NUMBER, 1.0, min=0, max=4),
        },
        "trees": _vegetation(0, [5.0, 9.0], 3.0, 4.0),
        "bushes": _vegetation(0, [0.6, 1.6], 1.5, 2.5),
        "rocks": {
            "count": Field(INTEGER, 0, min=0, max=500),
            "radius_m": Field(NUMBER, 12.0, min=0.5, max=1000, help="scattered within this radius of the centre"),
            "size_m": Field(VECTOR, [0.1, 0.4], length=2, min=0.02, max=5),
            "items": ListOf(ROCK_ITEM),
        },
        "markers": {
            "count": Field(INTEGER, 0, min=0, max=200, help="flat discs evenly spaced round the marked workspace's edge"),
            "area_m": Field(VECTOR, [-4.0, -2.0, 4.0, 2.0], length=4, min=-1000, max=1000,
                            help="the marked workspace: x_min, y_min, x_max, y_max"),
            "radius_m": Field(NUMBER, 0.05, min=0.01, max=2, help="disc radius (0.05: ~1.6 FAST-30 corners per disc from 10 m, like real survey discs)"),
            "albedo": Field(VECTOR, [0.75, 0.75, 0.72], length=3, min=0, max=1),
            "items": ListOf(MARKER_ITEM, help="explicit list; when given, count is its length"),
        },
        "paths": {
            "count": Field(INTEGER, 0, min=0, max=10),
            "width_m": Field(NUMBER, 1.2, min=0.2, max=10),
            "items": ListOf(PATH_ITEM),
        },
        "wind": {
            "strength": Field(NUMBER, 0.5, min=0, max=3, help="0 calm, 1 breezy, 2 strong"),
            "direction_deg": Field(NUMBER, 0.0, min=-360, max=360, help="direction the wind blows towards"),
            "gust_strength": Field(NUMBER, 0.3, min=0, max=1, help="relative modulation of the sway amplitude"),
            "gust_period_s": Field(NUMBER, 8.0, min=0.5, max=600),
            "sway_damping": Field(NUMBER, 0.2, min=0, max=0.5,
                                  help="damping ratio of the sway: 0 a pure sinusoid at sway_hz; trees and bushes "
                                       "in leaf are ~0.1-0.3, which makes the wind-driven sway a narrow-band random "
                                       "motion around sway_hz"),
        },
    },
    "layout": {
        "min_separation_m": Field(NUMBER, 0.0, min=0, max=100,
                                  help="reject the scene when a signaller comes closer than this to anyone else (0: no check)"),
    },
    "light": {
        "preset": Field(TEXT, "sunny", choices=tuple(presets.LIGHT)),
        "sun_elevation_deg": Field(NUMBER, min=1, max=90, nullable=True),
        "sun_azimuth_deg": Field(NUMBER, min=-360, max=360, nullable=True),
        "sun_strength": Field(NUMBER, min=0, max=50, nullable=True),
        "sun_angle_deg": Field(NUMBER, min=0, max=90, nullable=True, help="angular size: shadow softness"),
        "sun_colour": Field(VECTOR, length=3, min=0, max=1, nullable=True),
        "sky_strength": Field(NUMBER, min=0, max=50, nullable=True),
        "sky_colour": Field(VECTOR, length=3, min=0, max=1, nullable=True),
    },
    "camera": {
        "sensor": Field(TEXT, "firefly_mv", choices=(*presets.SENSORS, "custom")),
        "resolution": Field(VECTOR, length=2, min=16, max=8192, nullable=True),
        "fps": Field(NUMBER, 30.0, min=1, max=240),
        "hfov_deg": Field(NUMBER, min=5, max=150, nullable=True, help="horizontal field of view"),
        "gimbal_pitch_deg": Field(NUMBER, -60.0, min=-90, max=-5, help="-90 looks straight down"),
        "exposure_ev": Field(NUMBER, 0.0, min=-6, max=6, help="relative to auto exposure on open ground"),
    },
    "flight": {
        "mode": Field(TEXT, "legs", choices=("legs", "waypoints", "hover")),
        "a": Field(VECTOR, [-5.0, -7.0], length=2, help="legs: first end point (x, y); hover: the spot"),
        "b": Field(VECTOR, [5.0, -7.0], length=2, help="legs: second end point"),
        "waypoints": ListOf({"xy": Field(VECTOR, length=2, nullable=True),
                             "hover_s": Field(NUMBER, 0.0, min=0, max=3600)}),
        "altitude_m": Field(NUMBER, 12.0, min=1, max=200),
        "speed_mps": Field(NUMBER, 1.5, min=0.05, max=30),
        "accel_mps2": Field(NUMBER, 1.0, min=0.05, max=20),
        "heading_deg": Field(NUMBER, 90.0, min=-360, max=360, help="camera yaw, counter-clockwise from +x"),
        "hover_s": Field(NUMBER, 1.0, min=0, max=3600, help="legs: hover at each end"),
        "start_s": Field(NUMBER, 0.0, min=0, max=36000, help="flight time at clip frame 0"),
    },
    "shake": {
        "level": Field(TEXT, "low", choices=tuple(presets.SHAKE)),
        "gimbal_deg": Field(NUMBER, min=0, max=10, nullable=True),
        "gimbal_band_hz": Field(VECTOR, length=2, min=0.01, max=120, nullable=True),
        "vibration_deg": Field(NUMBER, min=0, max=5, nullable=True),
        "vibration_band_hz": Field(VECTOR, length=2, min=0.01, max=120, nullable=True),
        "drift_m": Field(NUMBER, min=0, max=5, nullable=True),
        "drift_band_hz": Field(VECTOR, length=2, min=0.01, max=120, nullable=True),
        "components": ListOf(shake.COMPONENT, help="explicit sinusoids; when given, the rest is ignored"),
    },
    "sensor": {
        "noise_sigma": Field(NUMBER, 1.5, min=0, max=50, help="Gaussian read noise, 8-bit levels"),
        "blur_sigma_px": Field(NUMBER, 0.5, min=0, max=10,
                               help="Gaussian optical blur (0.5: edge widths like real drone frames, docs/realism.md)"),
        "bayer_mosaic": Field(BOOLEAN, False, help="one colour per pixel through an RGGB filter, demosaiced bilinearly "
                              "(a single-chip colour camera such as the Firefly MV)"),
        "jpeg_quality": Field(INTEGER, min=1, max=100, nullable=True, help="compression artefacts; null: none"),
    },
    "render": {
        "preset": Field(TEXT, "draft", choices=tuple(presets.RENDER)),
        "engine": Field(TEXT, choices=("workbench", "cycles"), nullable=True, help="follows from the preset"),
        "antialiasing": Field(TEXT, choices=(*presets.WORKBENCH_AA, "filter"), nullable=True,
                              help="draft: Workbench's (off, fxaa, 5..32 samples); final: filter"),
        "samples": Field(INTEGER, min=1, max=4096, nullable=True, help="final: Cycles samples per pixel"),
        "denoise": Field(BOOLEAN, nullable=True),
        "max_bounces": Field(INTEGER, min=0, max=32, nullable=True),
        "noise_per_frame": Field(BOOLEAN, True, help="final: Cycles' sampling noise drawn anew every frame; false: "
                                 "the same pattern every frame, so a static camera's frames differ by the sensor's "
                                 "noise only (docs/realism.md, \"KTH's people and noise\")"),
        "preview": Field(BOOLEAN, True, help="write preview.mp4"),
    },
}
PLUGIN_KEYS = ("actors",)


def reference_table() -> str:
    """The key reference of docs/scene-format.md, generated from SCHEMA (the one source)."""
    return "\n".join(["| key | type | default | meaning |", "|---|---|---|---|", *reference_rows(SCHEMA)])


def merge(base: Any, extra: Any) -> Any:
    """Deep-merge `extra` into a copy of `base` (dicts merge, anything else replaces)."""
    if isinstance(base, dict) and isinstance(extra, dict):
        out = dict(base)
        for key, value in extra.items():
            out[key] = merge(base.get(key), value) if key in base else copy.deepcopy(value)
        return out
    return copy.deepcopy(extra)


def apply_overrides(doc: SpecDocument, overrides: dict | None) -> None:
    """Merge `overrides` into the document; their keys have no line in the file (errors about
    them name the file and the key only)."""
    if not overrides:
        return
    if not isinstance(doc.data, dict):
        raise doc.error((), "a scene must be a section of keys (world, light, camera, ...)")
    doc.data = merge(doc.data, overrides)

    def mark(value: Any, path: tuple) -> None:
        doc.lines[path] = None
        if isinstance(value, dict):
            for key, sub in value.items():
                mark(sub, path + (key,))

    for key, value in overrides.items():
        mark(value, (key,))


def load_scene(scene_path: str | Path, overrides: dict | None = None) -> SpecDocument:
    doc = load_yaml(scene_path)
    if not isinstance(doc.data, dict):
        raise doc.error((), "a scene must be a section of keys (world, light, camera, ...)")
    apply_overrides(doc, overrides)
    return doc


def resolve_scene(scene_path: str | Path, overrides: dict | None = None) -> dict:
    """The fully resolved spec of a scene file (no Blender); raises SpecError on bad input."""
    return resolve_document(load_scene(scene_path, overrides))


def resolve_text(text: str, file: str = "<text>", overrides: dict | None = None) -> dict:
    doc = parse_yaml_text(text, file)
    apply_overrides(doc, overrides)
    return resolve_document(doc)


def resolve_document(doc: SpecDocument) -> dict:
    own = {k: v for k, v in doc.data.items() if k not in PLUGIN_KEYS}
    spec = check(doc, (), SCHEMA, own)
    if spec["clip_id"] is None:
        spec["clip_id"] = Path(doc.file).stem
    elif not CLIP_ID.match(spec["clip_id"]):
        raise doc.error(("clip_id",), f"must be letters, digits, '.', '_' or '-' (a folder name, no '/'), "
                        f"got {spec['clip_id']!r}")
    _resolve_camera(doc, spec)
    _resolve_presets(doc, spec)
    _resolve_frames(doc, spec)
    _resolve_render(doc, spec)
    _check_flight(doc, spec)
    spec["world"] = world.resolve_world(doc, spec["world"], spec["seed"])
    spec["shake"]["components"] = shake.resolve_components(spec["shake"], spec["seed"])
    _check_view_inside_world(doc, spec)
    spec["actors"] = _resolve_actors(doc, spec)
    spec["generator_version"] = source_version()
    return rounded_floats(spec)


SPEC_SIGNIFICANT_DIGITS = 10


def rounded_floats(value):
    """Every float to SPEC_SIGNIFICANT_DIGITS significant digits. Values drawn from the seed
    pass through numpy's vectorised exp and the like, whose last bit depends on the CPU's
    instruction set (AVX-512 or not): unrounded, the same scene resolved to another spec, and
    so another cache key and suite hash, on another machine."""
    if isinstance(value, float):
        return float(f"{value:.{SPEC_SIGNIFICANT_DIGITS}g}")
    if isinstance(value, dict):
        return {key: rounded_floats(item) for key, item in value.items()}
    if isinstance(value, list):
        return [rounded_floats(item) for item in value]
    if isinstance(value, tuple):
        return tuple(rounded_floats(item) for item in value)
    return value


def _resolve_camera(doc: SpecDocument, spec: dict) -> None:
    cam = spec["camera"]
    sensor = presets.SENSORS.get(cam["sensor"])
    if sensor is None and (cam["resolution"] is None or cam["hfov_deg"] is None):
        raise doc.error(("camera", "sensor"), "a custom sensor needs camera.resolution and camera.hfov_deg")
    if cam["resolution"] is None:
        cam["resolution"] = list(sensor["resolution"])
    if not all(float(v).is_integer() for v in cam["resolution"]):
        raise doc.error(("camera", "resolution"), f"must be whole pixel counts, got {cam['resolution']}")
    cam["resolution"] = [int(v) for v in cam["resolution"]]
    if cam["hfov_deg"] is None:
        half_width_mm = sensor["resolution"][0] * sensor["pixel_um"] * 1e-3 / 2
        cam["hfov_deg"] = math.degrees(2 * math.atan(half_width_mm / sensor["focal_mm"]))
    if sensor is not None and cam["fps"] > sensor["max_fps"]:
        raise doc.error(("camera", "fps"), f"the {cam['sensor']} sensor runs at most {sensor['max_fps']:g} fps")


def _fill(section: dict, preset: dict) -> None:
    for key, value in preset.items():
        if section.get(key) is None:
            section[key] = copy.deepcopy(value)


def _resolve_presets(doc: SpecDocument, spec: dict) -> None:
    _fill(spec["light"], presets.LIGHT[spec["light"]["preset"]])
    _fill(spec["shake"], presets.SHAKE[spec["shake"]["level"]])
    render = spec["render"]
    engine = presets.RENDER[render["preset"]]["engine"]
    if render["engine"] not in (None, engine):
        raise doc.error(("render", "engine"), f"the {render['preset']} preset renders with {engine}")
    _fill(render, presets.RENDER[render["preset"]])


def num_frames(spec: dict) -> int:
    """Frames on the clip's timeline: duration times fps, rounded (at least 1)."""
    return max(1, round(spec["duration"] * spec["camera"]["fps"]))


def _resolve_frames(doc: SpecDocument, spec: dict) -> None:
    total = num_frames(spec)
    frames = spec["frames"] or [0, total]
    if not all(float(v).is_integer() for v in frames):
        raise doc.error(("frames",), f"must be whole frame numbers, got {frames}")
    first, end = int(frames[0]), int(frames[1])
    if not 0 <= first < end <= total:
        raise doc.error(("frames",), f"must satisfy 0 <= first < end <= {total} (duration x fps), got [{first}, {end}]")
    spec["frames"] = [first, end]


def _resolve_render(doc: SpecDocument, spec: dict) -> None:
    render = spec["render"]
    workbench = render["engine"] == "workbench"
    if workbench != (render["antialiasing"] in presets.WORKBENCH_AA):
        allowed = ", ".join(presets.WORKBENCH_AA) if workbench else "filter"
        raise doc.error(("render", "antialiasing"), f"the {render['preset']} preset takes {allowed}, "
                        f"got {render['antialiasing']}")


def _check_flight(doc: SpecDocument, spec: dict) -> None:
    flight = spec["flight"]
    if flight["mode"] == "waypoints":
        points = flight["waypoints"] or []
        if len(points) < 2:
            raise doc.error(("flight", "waypoints"), "waypoints mode needs at least 2 waypoints")
        for i, point in enumerate(points):
            if point["xy"] is None:
                raise doc.error(("flight", "waypoints", i, "xy"), "every waypoint needs xy: [x, y]")
    elif flight["mode"] == "legs" and flight["a"] == flight["b"]:
        raise doc.error(("flight", "b"), "legs need two different end points a and b")


def _check_view_inside_world(doc: SpecDocument, spec: dict) -> None:
    """Every image corner must see the ground inside the world, at every frame's pose."""
    cam = spec["camera"]
    width, height = cam["resolution"]
    K = intrinsics(width, height, cam["hfov_deg"])
    half = [v / 2 for v in spec["world"]["extent_m"]]
    first, end = spec["frames"]
    step = max(1, (end - first) // 50)
    for frame in list(range(first, end, step)) + [end - 1]:
        R_wc, t_wc = camera_pose(spec, frame)
        centre, rays = image_corner_rays(K, R_wc, t_wc, width, height)
        for ray in rays:
            if ray[2] > -0.02:
                raise doc.error(("camera", "gimbal_pitch_deg"),
                                "the camera sees the horizon; pitch the gimbal further down")
            hit = centre - ray * centre[2] / ray[2]
            if abs(hit[0]) > half[0] or abs(hit[1]) > half[1]:
                raise doc.error(("world", "extent_m"), f"the camera sees past the edge of the world at "
                                f"frame {frame} (ground point {hit[0]:.1f}, {hit[1]:.1f}); enlarge it")


def _resolve_actors(doc: SpecDocument, spec: dict) -> list:
    """Hand `actors:` to the people plug-in (generator.humans.spec) when it is installed."""
    if "actors" not in doc.data or doc.data["actors"] in (None, []):
        return []
    if importlib.util.find_spec("generator.humans") is None or \
            importlib.util.find_spec("generator.humans.spec") is None:
        raise doc.error(("actors",), "this installation has no people plug-in (generator.humans.spec)")
    from generator.humans import spec as humans_spec
    scene = {**spec, "num_frames": num_frames(spec)}
    actors = humans_spec.resolve_actors(doc, ("actors",), scene, rng_for(spec["seed"], "actors"))
    humans_spec.check_separation(doc, ("layout", "min_separation_m"), actors, spec["duration"],
                                 spec["layout"]["min_separation_m"])
    return actors


def distractor_actions(actors: list) -> list[str]:
    """Sorted actions of the people who never give the signal: the distractors."""
    from generator.humans.actions import SIGNAL_ACTIONS       # actors exist only with the people plug-in
    actions = set()
    for actor in actors:
        performed = {segment["action"] for segment in actor.get("timeline", [])}
        if not performed & SIGNAL_ACTIONS:
            actions |= performed
    return sorted(actions)


def scene_conditions(spec: dict) -> dict:
    """The conditions a scene is rendered under, the keys its results break down by
    (annotations.json `conditions`): the flight's altitude, the light, the camera shake,
    the distractors, the sun's elevation, the wind and the render preset."""
    return {"altitude_m": spec["flight"]["altitude_m"], "light": spec["light"]["preset"],
            "shake": spec["shake"]["level"], "distractors": ",".join(distractors(spec)) or "none",
            "sun_elevation_deg": spec["light"]["sun_elevation_deg"],
            "wind_strength": spec["world"]["wind"]["strength"], "render_preset": spec["render"]["preset"]}


def distractors(spec: dict) -> list[str]:
    """What may move like a signal and is not one: swaying trees and bushes, then the
    actions of the people who never give it."""
    world_ = spec["world"]
    return [*(["trees"] if world_["trees"]["count"] else []),
            *(["bushes"] if world_["bushes"]["count"] else []),
            *distractor_actions(spec.get("actors", []))]


if __name__ == "__main__":
    print(reference_table())

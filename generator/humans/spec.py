"""The `actors:` section of a scene: validation and resolution of every random choice.

Plain Python. The generator's validator calls

    resolve_actors(doc, ("actors",), scene, rng) -> list[dict]

with the SpecDocument (so errors name file, line and key), the scene resolved so far and a
numpy Generator reserved for actors. The returned list is JSON-serialisable, goes to
resolved["actors"], and re-renders the same people exactly. Format: docs/actors.md.

Keys of `scene` read: duration (seconds) and world.extent_m, the side lengths [x, y] of a
field centred on the origin. The generator passes the scene with the schema's defaults
filled in; a scene without them (a caller of its own) gets the same defaults, from
generator.presets.

Resolution is idempotent: the resolved list is itself a valid `actors:` section that resolves
to the same list (scene.resolved.yaml is resolved again when a clip is re-rendered).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from generator.humans.actions import ACTIONS, gait_rate_hz
from generator.humans.body import (AGE_RANGE, BODY_KEYS, GARMENT_KEYS, HAIR_STYLES, HEADWEAR, HEIGHT_RANGE,
                                   LENGTHS, PATTERNS, SEXES, THICKNESS_RANGE_CM, resolve_body)
from generator.presets import DURATION_S, WORLD_EXTENT_M
from clipformat.yaml_loader import SpecDocument

ACTOR_KEYS = {"id", "instance_id", "body", "position", "heading_deg", "path", "action", "timeline"}
SEGMENT_KEYS = {"action", "style", "start_s", "end_s", "rate_hz", "amplitude_deg", "phase_deg", "handedness",
                "speed_mps", "variation"}
HANDEDNESS = ("right", "left")
DEFAULT_VARIATION = 0.05
EDGE_MARGIN_M = 0.5
MAX_PERSON_ID = 999
MAX_TIME_S = 36000.0


def scene_duration(scene: dict) -> float:
    value = scene.get("duration")
    if isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0:
        return float(value)
    return DURATION_S


def world_bounds(scene: dict) -> tuple[float, float, float, float]:
    """(x_min, y_min, x_max, y_max) of the ground people may stand on."""
    world = scene.get("world") if isinstance(scene.get("world"), dict) else {}
    size = world.get("extent_m")
    if not (isinstance(size, list) and len(size) == 2 and all(isinstance(v, (int, float)) for v in size)):
        size = WORLD_EXTENT_M
    return -size[0] / 2, -size[1] / 2, size[0] / 2, size[1] / 2


class _Checker:
    def __init__(self, doc: SpecDocument):
        self.doc = doc

    def fail(self, path, msg):
        raise self.doc.error(path, msg)

    def mapping(self, value, path, allowed):
        """`value` when it is a mapping of `allowed` keys (the one key check of every file)."""
        return self.doc.check_keys(path, value, allowed)

    def number(self, value, path, lo=-math.inf, hi=math.inf, what="a number"):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(path, f"must be {what}, got {value!r}")
        if not lo <= value <= hi:
            self.fail(path, f"must be {what} between {lo:g} and {hi:g}, got {value!r}")
        return float(value)

    def choice(self, value, path, options):
        if value not in options:
            self.fail(path, f"must be one of {', '.join(options)}, got {value!r}")
        return value

    def colour(self, value, path):
        if not (isinstance(value, list) and len(value) == 3):
            self.fail(path, f"must be a colour [r, g, b] with values in 0..1, got {value!r}")
        return [self.number(c, path + (i,), 0.0, 1.0, "a colour value") for i, c in enumerate(value)]

    def point(self, value, path, bounds):
        if not (isinstance(value, list) and len(value) == 2):
            self.fail(path, f"must be a ground point [x, y] in metres, got {value!r}")
        x, y = (self.number(c, path + (i,)) for i, c in enumerate(value))
        x0, y0, x1, y1 = bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            self.fail(path, f"[{x:g}, {y:g}] is outside the world (x {x0:g}..{x1:g}, y {y0:g}..{y1:g} m)")
        return [x, y]


def _check_body(c: _Checker, body, path) -> dict:
    if body is None:
        return {}
    c.mapping(body, path, BODY_KEYS)
    out = dict(body)
    if "sex" in body:
        c.choice(body["sex"], path + ("sex",), SEXES)
    if "height_m" in body:
        c.number(body["height_m"], path + ("height_m",), *HEIGHT_RANGE, what="a height in metres")
    if "age_years" in body:
        c.number(body["age_years"], path + ("age_years",), *AGE_RANGE, what="an age in years")
    for key in ("muscle", "weight", "skin_tone"):
        if key in body:
            c.number(body[key], path + (key,), 0.0, 1.0)
    for key in ("upper", "lower"):
        if key in body:
            _check_garment(c, body[key], path + (key,))
    for key, kind, options in (("hair", "style", HAIR_STYLES), ("headwear", "kind", HEADWEAR)):
        if key in body:
            _check_kind_and_colour(c, body[key], path + (key,), kind, options)
    return out


def _check_garment(c: _Checker, garment, path) -> None:
    c.mapping(garment, path, GARMENT_KEYS)
    for key in ("colour", "colour2"):
        if key in garment:
            c.colour(garment[key], path + (key,))
    if "pattern" in garment:
        c.choice(garment["pattern"], path + ("pattern",), PATTERNS)
    if "length" in garment:
        c.choice(garment["length"], path + ("length",), LENGTHS)
    if "thickness_cm" in garment:
        c.number(garment["thickness_cm"], path + ("thickness_cm",), *THICKNESS_RANGE_CM,
                 what="a thickness in centimetres")


def _check_kind_and_colour(c: _Checker, value, path, kind: str, options) -> None:
    """Hair or headwear: {`kind`: one of `options`, colour: [r, g, b]}, both optional."""
    c.mapping(value, path, {kind, "colour"})
    if kind in value:
        c.choice(value[kind], path + (kind,), options)
    if "colour" in value:
        c.colour(value["colour"], path + ("colour",))


def _raw_segments(c: _Checker, actor: dict, path) -> list[tuple[dict, tuple]]:
    if "timeline" in actor and "action" in actor:
        c.fail(path + ("action",), "give either 'action' or 'timeline', not both")
    if "timeline" in actor:
        tl = actor["timeline"]
        if not isinstance(tl, list) or not tl:
            c.fail(path + ("timeline",), "must be a non-empty list of action segments")
        return [(c.mapping(s, path + ("timeline", i), SEGMENT_KEYS), path + ("timeline", i))
                for i, s in enumerate(tl)]
    action = actor.get("action", "stand")
    if isinstance(action, str):
        return [({"action": action}, path + ("action",))]
    seg = c.mapping(action, path + ("action",), SEGMENT_KEYS | {"name"})
    seg = {("action" if k == "name" else k): v for k, v in seg.items()}
    return [(seg, path + ("action",))]


def _check_segment(c: _Checker, seg: dict, spath, duration: float) -> dict:
    key_path = spath if spath[-1] == "action" else spath + ("action",)
    name = seg.get("action")
    if name not in ACTIONS:
        c.fail(key_path, f"unknown action {name!r}; known actions: {', '.join(ACTIONS)}")
    action = ACTIONS[name]
    out: dict[str, Any] = {"action": name}
    if "style" in seg:
        if not action.styles:
            c.fail(spath + ("style",), f"{name} has one form only; styles are for "
                                       f"{', '.join(a for a in ACTIONS if ACTIONS[a].styles)}")
        out["style"] = c.choice(seg["style"], spath + ("style",), action.style_names())
        action = action.styled(out["style"])
    for key in ("start_s", "end_s"):
        if key in seg:
            out[key] = c.number(seg[key], spath + (key,), 0.0, MAX_TIME_S, "a time in seconds")
    if "rate_hz" in seg:
        rate = seg["rate_hz"]
        if not isinstance(rate, bool) and isinstance(rate, (int, float)) and rate <= 0:
            c.fail(spath + ("rate_hz",), f"must be a positive rate in Hz, got {rate!r}")
        out["rate_hz"] = c.number(rate, spath + ("rate_hz",), *action.rate_range, f"a rate in Hz for {name}")
    if seg.get("amplitude_deg") is None and action.moves:
        pass
    elif "amplitude_deg" in seg:
        out["amplitude_deg"] = c.number(seg["amplitude_deg"], spath + ("amplitude_deg",),
                                        *action.amplitude_range, f"an amplitude for {name}")
    if "phase_deg" in seg:
        out["phase_deg"] = c.number(seg["phase_deg"], spath + ("phase_deg",), -360.0, 360.0)
    if "handedness" in seg:
        out["handedness"] = c.choice(seg["handedness"], spath + ("handedness",), HANDEDNESS)
    if "speed_mps" in seg:
        if not action.moves:
            c.fail(spath + ("speed_mps",), f"only walk and run take a speed, not {name}")
        out["speed_mps"] = c.number(seg["speed_mps"], spath + ("speed_mps",), *action.speed_range,
                                    f"a {name}ing speed in m/s")
    if "variation" in seg:
        out["variation"] = _check_variation(c, seg["variation"], spath + ("variation",))
    return out


def _check_variation(c: _Checker, value, path):
    """A level in 0..0.2, or (in a resolved spec) {level, amplitude: [...], timing: [...]}."""
    if not isinstance(value, dict):
        return c.number(value, path, 0.0, 0.2)
    c.mapping(value, path, {"level", "amplitude", "timing"})
    level = c.number(value.get("level"), path + ("level",), 0.0, 0.2)
    out = {"level": level}
    for key in ("amplitude", "timing"):
        table = value.get(key)
        if not isinstance(table, list):
            c.fail(path + (key,), "must be a list of per-cycle offsets")
        out[key] = [c.number(x, path + (key, i), -level, level) for i, x in enumerate(table)]
    return out


def _timeline(c: _Checker, actor: dict, path, duration: float, rng) -> list[dict]:
    raw = _raw_segments(c, actor, path)
    segs = [(_check_segment(c, s, p, duration), p) for s, p in raw]
    for i, (seg, p) in enumerate(segs):
        seg.setdefault("start_s", segs[i - 1][0]["end_s"] if i else 0.0)
        if "end_s" not in seg:
            nxt = segs[i + 1][0].get("start_s") if i + 1 < len(segs) else None
            seg["end_s"] = nxt if nxt is not None else max(duration, seg["start_s"] + 1.0)
        if seg["end_s"] <= seg["start_s"]:
            c.fail(p + ("end_s",), f"must be after start_s ({seg['start_s']:g} s), got {seg['end_s']:g} s")
        if i and seg["start_s"] < segs[i - 1][0]["end_s"]:
            c.fail(p + ("start_s",), f"{seg['start_s']:g} s overlaps the previous segment, "
                                     f"which ends at {segs[i - 1][0]['end_s']:g} s")
    filled: list[dict] = []
    cursor = 0.0
    segs = [({**seg, "end_s": min(seg["end_s"], duration)}, p) for seg, p in segs if seg["start_s"] < duration]
    for seg, _ in segs:
        if seg["start_s"] > cursor + 1e-9:
            filled.append({"action": "stand", "start_s": cursor, "end_s": seg["start_s"]})
        filled.append(seg)
        cursor = seg["end_s"]
    if cursor < duration - 1e-9:
        filled.append({"action": "stand", "start_s": cursor, "end_s": duration})
    return [_complete_segment(s, rng) for s in filled]


def _complete_segment(seg: dict, rng: np.random.Generator) -> dict:
    """Fill defaults and draw the per-cycle variation (always the same number of draws)."""
    action = ACTIONS[seg["action"]].styled(seg.get("style"))
    out = dict(seg)
    if action.moves:
        out.setdefault("speed_mps", action.speed_mps)
        out.setdefault("rate_hz", round(gait_rate_hz(action.name, out["speed_mps"]), 4))
    out.setdefault("rate_hz", action.rate_hz)
    out.setdefault("amplitude_deg", None if action.moves else action.amplitude_deg)
    phase_draw = float(rng.uniform(-180.0, 180.0))
    hand_draw = HANDEDNESS[int(rng.random() < 0.12)]
    out.setdefault("phase_deg", round(phase_draw, 2))
    out.setdefault("handedness", hand_draw)
    v = out.setdefault("variation", DEFAULT_VARIATION)
    n = int(math.ceil(out["rate_hz"] * (out["end_s"] - out["start_s"]))) + 2
    if isinstance(v, dict):
        rng.uniform(size=2 * n)
        return out
    out["variation"] = {
        "level": v,
        "amplitude": [round(float(x), 4) for x in rng.uniform(-v, v, n)],
        "timing": [round(float(x), 4) for x in rng.uniform(-0.4 * v, 0.4 * v, n)],
    }
    return out


def _default_path(position, heading_deg, distance, bounds) -> list:
    """A straight path from `position` along the heading, shortened to stay in the world
    (the walker then goes back and forth along it)."""
    d = np.array([math.cos(math.radians(heading_deg)), math.sin(math.radians(heading_deg))])
    x0, y0, x1, y1 = (bounds[0] + EDGE_MARGIN_M, bounds[1] + EDGE_MARGIN_M,
                      bounds[2] - EDGE_MARGIN_M, bounds[3] - EDGE_MARGIN_M)
    room = math.inf
    for k, (lo, hi) in enumerate(((x0, x1), (y0, y1))):
        if d[k] > 1e-9:
            room = min(room, (hi - position[k]) / d[k])
        elif d[k] < -1e-9:
            room = min(room, (lo - position[k]) / d[k])
    length = max(0.0, min(distance, room))
    end = np.asarray(position) + d * length
    return [list(map(float, position)), [round(float(end[0]), 4), round(float(end[1]), 4)]]


def _resolve_actor(c: _Checker, actor, path, index, used_ids, scene, rng) -> dict:
    c.mapping(actor, path, ACTOR_KEYS)
    duration = scene_duration(scene)
    bounds = world_bounds(scene)
    pid = actor.get("id", index + 1)
    if isinstance(pid, bool) or not isinstance(pid, int) or not 1 <= pid <= MAX_PERSON_ID:
        c.fail(path + ("id",), f"must be a whole number from 1 to {MAX_PERSON_ID}, got {pid!r}")
    if pid in used_ids:
        c.fail(path + ("id",), f"id {pid} is used by another actor")
    used_ids.add(pid)
    if actor.get("instance_id", pid) != pid:
        c.fail(path + ("instance_id",), f"must equal the id ({pid}); people's instance ids are their ids")
    given_body = _check_body(c, actor.get("body"), path + ("body",))
    body_rng, place_rng, motion_rng = rng.spawn(3)
    body = resolve_body(given_body, body_rng)
    pos_draw = [float(place_rng.uniform(bounds[0] * 0.8, bounds[2] * 0.8)),
                float(place_rng.uniform(bounds[1] * 0.8, bounds[3] * 0.8))]
    heading_draw = float(place_rng.uniform(-180.0, 180.0))
    timeline = _timeline(c, actor, path, duration, motion_rng)
    moving = [s for s in timeline if ACTIONS[s["action"]].moves]
    if actor.get("path") is not None:
        pts = actor["path"]
        if not moving:
            c.fail(path + ("path",), "only an actor that walks or runs follows a path")
        if not isinstance(pts, list) or len(pts) < 2:
            c.fail(path + ("path",), "must be a list of at least two ground points [x, y]")
        pts = [c.point(p, path + ("path", i), bounds) for i, p in enumerate(pts)]
        if "position" in actor and actor["position"] != pts[0]:
            c.fail(path + ("position",), "an actor with a path starts at its first point; drop 'position'")
        position = pts[0]
        d = np.subtract(pts[1], pts[0])
        heading = round(math.degrees(math.atan2(d[1], d[0])), 3)
        if "heading_deg" in actor:
            heading = c.number(actor["heading_deg"], path + ("heading_deg",), -360.0, 360.0)
    else:
        position = (c.point(actor["position"], path + ("position",), bounds) if "position" in actor
                    else [round(v, 3) for v in pos_draw])
        heading = (c.number(actor["heading_deg"], path + ("heading_deg",), -360.0, 360.0)
                   if "heading_deg" in actor else round(heading_draw, 2))
        pts = None
        if moving:
            distance = sum(s["speed_mps"] * (s["end_s"] - s["start_s"]) for s in moving)
            pts = _default_path(position, heading, distance, bounds)
    return {"id": pid, "instance_id": pid, "body": body, "position": position,
            "heading_deg": heading, "path": pts, "timeline": timeline}


def resolve_actors(doc: SpecDocument, path: tuple, scene: dict, rng: np.random.Generator) -> list[dict]:
    """Validate doc.data at `path` (the actors list) and resolve every random choice."""
    c = _Checker(doc)
    actors = doc.data
    for key in path:
        actors = actors.get(key) if isinstance(actors, dict) else None
    if actors is None:
        return []
    if not isinstance(actors, list):
        c.fail(path, f"must be a list of actors, got {actors!r}")
    used: set[int] = set()
    rngs = rng.spawn(len(actors))
    return [_resolve_actor(c, a, path + (i,), i, used, scene, rngs[i]) for i, a in enumerate(actors)]


def closest_approach(actors: list, duration_s: float, step_s: float = 0.1) -> tuple[float, int, int, float] | None:
    """The smallest ground distance (m) between a person who gives the signal (a gesture
    action anywhere in the timeline) and any other person, sampled every `step_s`:
    (distance, signaller id, other id, time) or None when there is no such pair."""
    from generator.humans.motion import actor_state
    signallers = [a for a in actors if any(ACTIONS[s["action"]].gesture for s in a["timeline"])]
    closest = None
    for t in np.arange(0.0, duration_s + 1e-9, step_s):
        states = {a["id"]: actor_state(a, float(t)).position for a in actors}
        for s in signallers:
            for other in actors:
                if other["id"] == s["id"]:
                    continue
                d = float(np.linalg.norm(states[s["id"]] - states[other["id"]]))
                if closest is None or d < closest[0]:
                    closest = (d, s["id"], other["id"], float(t))
    return closest


def check_separation(doc: SpecDocument, path: tuple, actors: list, duration_s: float, min_m: float) -> None:
    """Reject a layout in which a signaller comes closer than `min_m` to anyone else (the
    paper's people acted metres apart, each in a marked workspace)."""
    closest = closest_approach(actors, duration_s) if min_m > 0 else None
    if closest is not None and closest[0] < min_m:
        d, s, other, t = closest
        raise doc.error(path, f"person {other} comes within {d:.2f} m of signaller {s} at t = {t:.1f} s; "
                        f"the layout asks for at least {min_m:g} m")

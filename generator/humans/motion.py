"""Where a resolved actor is and what it does at time t: position, heading, pose, label.

Plain Python. Input is one entry of resolved["actors"] (generator/humans/spec.py). World frame:
metres, z up; headings are degrees counter-clockwise from +x (the direction the person faces).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from generator.humans.actions import ACTIONS, leg_swing_for_stride
from generator.humans.pose import PoseParams

BLEND_S = 0.4          # cross-fade from one action to the next
D = np.pi / 180.0


@dataclass
class ActorState:
    position: np.ndarray       # (x, y) on the ground, world frame
    heading_deg: float
    params: PoseParams
    action: str
    gesture_active: bool
    gesture_rate_hz: float | None
    action_rate_hz: float | None
    speed_mps: float


def segment_at(actor: dict, t: float) -> int:
    segs = actor["timeline"]
    for i, seg in enumerate(segs):
        if seg["start_s"] <= t < seg["end_s"]:
            return i
    return len(segs) - 1 if t >= segs[-1]["end_s"] else 0


def _smooth_table(values: list[float], x: float) -> float:
    """Cosine interpolation of a per-cycle table at fractional cycle x (clamped at the ends)."""
    if not values:
        return 0.0
    k = int(np.floor(x))
    a = values[min(max(k, 0), len(values) - 1)]
    b = values[min(max(k + 1, 0), len(values) - 1)]
    w = 0.5 - 0.5 * np.cos(np.pi * (x - k))
    return float(a * (1 - w) + b * w)


def cycle_phase(seg: dict, t: float) -> tuple[float, float]:
    """(phase in rad, amplitude multiplier) of a segment at time t. The per-cycle timing jitter
    is a bounded offset in cycles, so the mean rate over the segment is exactly rate_hz."""
    cycles = seg["rate_hz"] * (t - seg["start_s"])
    var = seg.get("variation") or {}
    jitter = _smooth_table(var.get("timing", []), cycles)
    amp_mult = 1.0 + _smooth_table(var.get("amplitude", []), cycles)
    return 2 * np.pi * (cycles + jitter) + seg.get("phase_deg", 0.0) * D, amp_mult


def leg_length(actor: dict) -> float:
    return 0.53 * actor["body"]["height_m"]


def segment_pose(actor: dict, seg: dict, t: float) -> PoseParams:
    action = ACTIONS[seg["action"]].styled(seg.get("style"))
    phase, amp_mult = cycle_phase(seg, t)
    amplitude = action.amplitude_deg if seg.get("amplitude_deg") is None else seg["amplitude_deg"]
    amp = amplitude * D
    stride_swing = 0.0
    if action.moves:
        stride_len = seg["speed_mps"] / seg["rate_hz"]
        stride_swing = leg_swing_for_stride(stride_len, leg_length(actor))
        amp = amplitude / action.amplitude_deg          # a gait's amplitude scales the stride's own swing
    return action.pose(phase, amp * amp_mult, seg.get("handedness", "right")[0], stride_swing)


def distance_walked(actor: dict, t: float) -> float:
    total = 0.0
    for seg in actor["timeline"]:
        if ACTIONS[seg["action"]].moves:
            total += seg["speed_mps"] * max(0.0, min(t, seg["end_s"]) - seg["start_s"])
    return total


def point_on_path(path: list, s: float) -> tuple[np.ndarray, np.ndarray]:
    """Point and unit direction at arc length s along `path`, walking it back and forth."""
    pts = np.asarray(path, dtype=float)
    legs = np.diff(pts, axis=0)
    lengths = np.linalg.norm(legs, axis=1)
    total = float(lengths.sum())
    if total < 1e-9:
        return pts[0], np.array([1.0, 0.0])
    s_mod = s % (2 * total)
    backwards = s_mod > total
    s_on = 2 * total - s_mod if backwards else s_mod
    i = int(np.searchsorted(np.cumsum(lengths), s_on, side="left"))
    i = min(i, len(legs) - 1)
    start = float(np.cumsum(lengths)[i] - lengths[i])
    d = legs[i] / lengths[i]
    point = pts[i] + d * (s_on - start)
    return point, (-d if backwards else d)


def actor_state(actor: dict, t: float) -> ActorState:
    """The actor's ground position, heading, pose and labels at time t (seconds)."""
    i = segment_at(actor, t)
    seg = actor["timeline"][i]
    params = segment_pose(actor, seg, t)
    if i > 0 and t - seg["start_s"] < BLEND_S:
        w = (t - seg["start_s"]) / BLEND_S
        w = w * w * (3 - 2 * w)
        params = segment_pose(actor, actor["timeline"][i - 1], t).blend(params, w)
    action = ACTIONS[seg["action"]]
    heading = actor["heading_deg"]
    position = np.asarray(actor["position"], dtype=float)
    if actor.get("path"):
        walked = distance_walked(actor, t)
        position, direction = point_on_path(actor["path"], walked)
        if walked > 0:
            heading = float(np.degrees(np.arctan2(direction[1], direction[0])))
    moving = action.moves
    return ActorState(position=position, heading_deg=heading, params=params, action=seg["action"],
                      gesture_active=action.gesture, gesture_rate_hz=seg["rate_hz"] if action.gesture else None,
                      action_rate_hz=seg["rate_hz"], speed_mps=seg["speed_mps"] if moving else 0.0)

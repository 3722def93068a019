"""From a few joint angles and limb directions to a rotation per bone, and forward kinematics.

Plain Python. All vectors are in the **body frame** of generator/humans/mesh.py (metres, z up,
the person faces -y, their left is +x, rest pose = the MakeHuman A-pose). A bone's *global
rotation* G maps a direction of the bone at rest to the same direction in the posed body:
posed = G @ rest, rotating about the bone's (posed) head.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SIDES = ("l", "r")
SPINE = ("spine_01", "spine_02", "spine_03")
# The bones global_rotations drives; every other bone keeps its parent's rotation (local = I).
DRIVEN_BONES = (*SPINE, "neck_01", *(f"{b}_{s}" for s in ("l", "r")
                                      for b in ("upperarm", "lowerarm", "thigh", "calf", "foot")))


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rot_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation taking direction a onto direction b."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    v, c = np.cross(a, b), float(np.dot(a, b))
    if c < -1 + 1e-9:
        axis = np.cross(a, [1.0, 0, 0]) if abs(a[0]) < 0.9 else np.cross(a, [0, 1.0, 0])
        axis /= np.linalg.norm(axis)
        return 2 * np.outer(axis, axis) - np.eye(3)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1 + c)


def frontal_dir(side: str, elevation: float, forward: float = 0.0) -> np.ndarray:
    """Unit limb direction in the torso frame: `elevation` (rad) from hanging down (0) through
    out to the side (pi/2) to straight up (pi), in the frontal plane, then tipped `forward` (rad)
    about the lateral axis (towards the face for a raised arm, -y)."""
    sign = 1.0 if side == "l" else -1.0
    d = np.array([sign * np.sin(elevation), 0.0, -np.cos(elevation)])
    tip = rot_x(forward) if d[2] >= 0 else rot_x(-forward)
    return tip @ d


@dataclass
class PoseParams:
    """A pose as blendable numbers: angles in radians, directions in the torso frame."""
    lean: float = 0.0                      # torso pitch forward
    roll: float = 0.0                      # torso roll towards the person's left
    twist: float = 0.0                     # torso yaw
    upper_arm: dict = field(default_factory=lambda: {s: frontal_dir(s, 0.12) for s in SIDES})
    fore_arm: dict = field(default_factory=lambda: {s: frontal_dir(s, 0.18, 0.15) for s in SIDES})
    hip_flex: dict = field(default_factory=lambda: {s: 0.0 for s in SIDES})   # leg forward
    hip_abduct: dict = field(default_factory=lambda: {s: 0.0 for s in SIDES})  # leg outwards
    knee: dict = field(default_factory=lambda: {s: 0.0 for s in SIDES})       # shank back
    root_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))      # body frame, m
    keep_feet_down: bool = True            # lift the root so the lowest foot touches z = 0

    def blend(self, other: "PoseParams", w: float) -> "PoseParams":
        """(1 - w) * self + w * other, directions renormalised."""
        def mix(a, b):
            return (1 - w) * a + w * b

        def mix_dir(a, b):
            d = mix(a, b)
            n = np.linalg.norm(d)
            return d / n if n > 1e-9 else b
        return PoseParams(
            lean=mix(self.lean, other.lean), roll=mix(self.roll, other.roll),
            twist=mix(self.twist, other.twist),
            upper_arm={s: mix_dir(self.upper_arm[s], other.upper_arm[s]) for s in SIDES},
            fore_arm={s: mix_dir(self.fore_arm[s], other.fore_arm[s]) for s in SIDES},
            hip_flex={s: mix(self.hip_flex[s], other.hip_flex[s]) for s in SIDES},
            hip_abduct={s: mix(self.hip_abduct[s], other.hip_abduct[s]) for s in SIDES},
            knee={s: mix(self.knee[s], other.knee[s]) for s in SIDES},
            root_offset=mix(self.root_offset, other.root_offset),
            keep_feet_down=self.keep_feet_down if w < 0.5 else other.keep_feet_down)


def _rest_dir(bones: dict, name: str) -> np.ndarray:
    d = np.asarray(bones[name]["tail"]) - np.asarray(bones[name]["head"])
    return d / np.linalg.norm(d)


def global_rotations(bones: dict, p: PoseParams) -> dict[str, np.ndarray]:
    """Global rotation of every bone for pose `p` (bones not driven inherit their parent's)."""
    g: dict[str, np.ndarray] = {}
    torso = rot_z(p.twist) @ rot_y(-p.roll) @ rot_x(p.lean)
    for k, name in enumerate(SPINE, start=1):
        frac = k / len(SPINE)
        g[name] = rot_z(p.twist * frac) @ rot_y(-p.roll * frac) @ rot_x(p.lean * frac)
    g["neck_01"] = rot_x(-0.35 * p.lean) @ torso    # keep looking ahead when bent over
    for s in SIDES:
        upper = rot_between(_rest_dir(bones, f"upperarm_{s}"), torso @ p.upper_arm[s])
        g[f"upperarm_{s}"] = upper
        fore_rest = upper @ _rest_dir(bones, f"lowerarm_{s}")
        g[f"lowerarm_{s}"] = rot_between(fore_rest, torso @ p.fore_arm[s]) @ upper
        sign = 1.0 if s == "l" else -1.0
        thigh = rot_y(sign * p.hip_abduct[s]) @ rot_x(-p.hip_flex[s])
        g[f"thigh_{s}"] = thigh
        g[f"calf_{s}"] = thigh @ rot_x(p.knee[s])
        ankle = p.knee[s] - p.hip_flex[s]       # keep the sole roughly level
        g[f"foot_{s}"] = g[f"calf_{s}"] @ rot_x(-0.8 * ankle)
    out: dict[str, np.ndarray] = {}
    for name in _topological(bones):
        parent = bones[name]["parent"]
        out[name] = g.get(name, out[parent] if parent else np.eye(3))
    return out


def _topological(bones: dict) -> list[str]:
    key = id(bones)
    cached = _ORDER_CACHE.get(key)
    if cached is not None and cached[0] is bones:
        return cached[1]
    order = _parents_first(bones)
    _ORDER_CACHE[key] = (bones, order)
    return order


_ORDER_CACHE: dict[int, tuple] = {}


def _parents_first(bones: dict) -> list[str]:
    order, seen = [], set()

    def visit(n):
        if n in seen:
            return
        parent = bones[n]["parent"]
        if parent:
            visit(parent)
        seen.add(n)
        order.append(n)
    for n in bones:
        visit(n)
    return order


def forward_kinematics(bones: dict, g: dict[str, np.ndarray], root_offset=np.zeros(3)) -> dict:
    """Posed head and tail of every bone (body frame, before the root lift)."""
    heads, tails = {}, {}
    for name in _topological(bones):
        b = bones[name]
        head_rest, tail_rest = np.asarray(b["head"]), np.asarray(b["tail"])
        parent = b["parent"]
        if parent:
            ph = np.asarray(bones[parent]["head"])
            heads[name] = heads[parent] + g[parent] @ (head_rest - ph)
        else:
            heads[name] = head_rest + root_offset
        tails[name] = heads[name] + g[name] @ (tail_rest - head_rest)
    return {"head": heads, "tail": tails}


FOOT_POINTS = (("head", "foot_l"), ("head", "foot_r"), ("head", "ball_l"), ("head", "ball_r"),
               ("tail", "ball_l"), ("tail", "ball_r"))


def solve_pose(bones: dict, p: PoseParams) -> tuple[dict, np.ndarray, dict]:
    """Global rotations, the root translation (body frame) and the posed joints for pose p."""
    g = global_rotations(bones, p)
    offset = np.asarray(p.root_offset, dtype=float).copy()
    fk = forward_kinematics(bones, g)
    if p.keep_feet_down:
        rest_low = min(np.asarray(bones[n][k])[2] for k, n in FOOT_POINTS)
        posed_low = min(fk[k][n][2] for k, n in FOOT_POINTS)
        offset[2] += rest_low - posed_low
    fk = {end: {n: v + offset for n, v in pts.items()} for end, pts in fk.items()}
    return g, offset, fk

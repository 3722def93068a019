"""Actions as motion curves: each turns (time into the action, cycle phase) into a PoseParams.

Plain Python. One table, ACTIONS, holds every action's defaults and limits (the one source of
defaults for actor specs). Angles in the scene format are degrees; here radians. `phase` is the
cycle phase in radians: one cycle = one full period of the action (for wave_both one full
left-right-left of the arms; for walk and run one stride = two steps).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from generator.humans.pose import SIDES, PoseParams, frontal_dir

D = np.pi / 180.0


@dataclass(frozen=True)
class Style:
    """Another form of an action: its own motion curve and defaults, the same label in the truth."""
    name: str
    rate_hz: float
    rate_range: tuple
    amplitude_deg: float
    amplitude_range: tuple
    pose: Callable


@dataclass(frozen=True)
class Action:
    name: str
    rate_hz: float                 # default cycle rate
    rate_range: tuple              # allowed rates (Hz)
    amplitude_deg: float           # default main swing amplitude
    amplitude_range: tuple
    pose: Callable                 # (phase, amplitude_rad, handedness, stride) -> PoseParams
    moves: bool = False            # walks along the actor's path
    gesture: bool = False          # the signal: gesture_active in the ground truth
    speed_mps: float | None = None
    speed_range: tuple | None = None
    default_style: str = ""        # the name of the form above, when the action has others
    styles: tuple = ()             # the other forms (Style), chosen by a segment's `style`

    def style_names(self) -> tuple:
        return (self.default_style, *(s.name for s in self.styles)) if self.styles else ()

    def styled(self, style: str | None) -> "Action":
        """This action with the named style's curve and defaults (itself for None or the default)."""
        for s in self.styles:
            if s.name == style:
                return replace(self, rate_hz=s.rate_hz, rate_range=s.rate_range, amplitude_deg=s.amplitude_deg,
                               amplitude_range=s.amplitude_range, pose=s.pose)
        return self


def _other(side: str) -> str:
    return "r" if side == "l" else "l"


def _hanging(p: PoseParams, side: str, swing: float = 0.0) -> None:
    p.upper_arm[side] = frontal_dir(side, 0.12, swing)
    p.fore_arm[side] = frontal_dir(side, 0.15, swing + 0.25)


def pose_stand(phase, amp, hand, stride):
    p = PoseParams()
    p.root_offset = np.array([0.02 * np.sin(phase), 0.0, 0.0])
    p.roll = -amp * np.sin(phase)
    p.lean = 0.02 + 0.01 * np.sin(2 * phase)
    for s in SIDES:
        _hanging(p, s, 0.03 * np.sin(phase + (0 if s == "l" else 1.0)))
    p.knee = {"l": 0.04 + 0.03 * (1 + np.sin(phase)), "r": 0.04 + 0.03 * (1 - np.sin(phase))}
    p.hip_flex = {s: 0.5 * p.knee[s] for s in SIDES}
    return p


def pose_wave_both(phase, amp, hand, stride):
    """Both arms overhead, swinging side to side mirror-wise (hands cross above the head)."""
    p = PoseParams(lean=0.0)
    for s in SIDES:
        p.upper_arm[s] = frontal_dir(s, 135 * D + amp * np.sin(phase), 0.15)
        p.fore_arm[s] = frontal_dir(s, 152 * D + 1.3 * amp * np.sin(phase - 0.3), 0.15)
    return p


# raise_lower's cycle, as shares of one period (the rest is at the sides). Real KTH
# person15_handwaving (25 fps, a 51-frame cycle) moves almost all the time: its dense-flow
# motion mask is empty in 9 of 238 frames, in runs of 1-2 at the top and the bottom of each
# cycle (docs/realism.md, "KTH's people and noise"); a strip of every 3rd frame had read the
# slow ends as a 9-frame hold and a 15-frame rest (session 17's 24 / 18 / 29 %, which left
# the arms still for 47 % of the cycle). So up in half a cycle and down in the other half,
# eased: still only at the turns.
RAISE, HOLD, LOWER = 0.5, 0.0, 0.5


def _ease(x):
    return 0.5 - 0.5 * np.cos(np.pi * x)


def arm_lift(phase, amp):
    """raise_lower's upper-arm elevation above hanging (rad) at a cycle phase (rad)."""
    u = (phase / (2 * np.pi)) % 1.0
    if u < RAISE:
        return amp * _ease(u / RAISE)
    if u < RAISE + HOLD:
        return amp
    if u < RAISE + HOLD + LOWER:
        return amp * (1.0 - _ease((u - RAISE - HOLD) / LOWER))
    return 0.0


def pose_wave_raise_lower(phase, amp, hand, stride):
    """Both arms raised sideways, straight, from the sides over the head, where the elbows bend
    so that the hands meet above it; then lowered again (KTH's handwaving)."""
    p = PoseParams(lean=0.0)
    lift = arm_lift(phase, amp)
    bend = 1.13 * (lift / amp) ** 4 if amp > 0 else 0.0  # 65 degrees at the top: hands ~6 cm over the head
    for s in SIDES:
        p.upper_arm[s] = frontal_dir(s, 0.12 + lift, 0.1)
        p.fore_arm[s] = frontal_dir(s, 0.15 + lift + bend, 0.15)
    return p


def pose_wave_one(phase, amp, hand, stride):
    p = PoseParams()
    p.upper_arm[hand] = frontal_dir(hand, 145 * D + 0.3 * amp * np.sin(phase), 0.2)
    p.fore_arm[hand] = frontal_dir(hand, 165 * D + amp * np.sin(phase - 0.2), 0.2)
    _hanging(p, _other(hand))
    return p


def _gait(phase, hip_amp, knee_amp, arm_amp, elbow, lean, bob, flight):
    p = PoseParams(lean=lean)
    for s, off in (("l", 0.0), ("r", np.pi)):
        ph = phase + off
        p.hip_flex[s] = hip_amp * np.sin(ph)
        p.knee[s] = 0.08 + knee_amp * max(0.0, np.sin(ph + 0.6 * np.pi)) ** 1.5
        swing = -arm_amp * np.sin(ph)
        p.upper_arm[s] = frontal_dir(s, 0.1, swing)
        p.fore_arm[s] = frontal_dir(s, 0.1, swing + elbow)
    p.root_offset = np.array([0.0, 0.0, bob * np.cos(2 * phase) + flight * max(0.0, np.sin(2 * phase))])
    return p


def pose_walk(phase, amp, hand, stride):
    return _gait(phase, amp * stride, 55 * D, 0.6 * amp * stride, 0.35, 0.05, 0.012, 0.0)


def pose_run(phase, amp, hand, stride):
    p = _gait(phase, amp * stride, 95 * D, 0.9 * amp * stride, 1.4, 0.18, 0.02, 0.06)
    return p


def pose_dig(phase, amp, hand, stride):
    """Bent over, both hands on an (imagined) spade handle, pushing down and lifting."""
    s_ = np.sin(phase)
    p = PoseParams(lean=35 * D + amp * s_, twist=0.15 * s_ * (1 if hand == "r" else -1))
    bend = 0.35 + 0.2 * s_
    p.knee = {s: bend for s in SIDES}
    p.hip_flex = {s: 0.5 * bend for s in SIDES}
    low, high = hand, _other(hand)
    p.upper_arm[low] = frontal_dir(low, 0.35, 0.7 + 0.4 * s_)
    p.fore_arm[low] = frontal_dir(low, 0.1, 0.9 + 0.5 * s_)
    p.upper_arm[high] = frontal_dir(high, 0.2, 0.4 + 0.3 * s_)
    p.fore_arm[high] = frontal_dir(high, 0.05, 1.2 + 0.3 * s_)
    return p


def pose_jumping_jacks(phase, amp, hand, stride):
    open_ = 0.5 * (1 - np.cos(phase))
    p = PoseParams()
    for s in SIDES:
        p.upper_arm[s] = frontal_dir(s, 0.15 + (amp / (160 * D)) * 2.6 * open_, 0.05)
        p.fore_arm[s] = frontal_dir(s, 0.2 + (amp / (160 * D)) * 2.75 * open_, 0.05)
        p.hip_abduct[s] = 0.05 + 0.2 * open_
        p.knee[s] = 0.1 + 0.1 * abs(np.sin(phase))
    p.root_offset = np.array([0.0, 0.0, 0.07 * abs(np.sin(phase))])
    return p


def pose_arm_circles(phase, amp, hand, stride):
    p = PoseParams()
    for s in SIDES:
        sign = 1.0 if s == "l" else -1.0
        d = np.array([sign * np.cos(amp), np.sin(amp) * np.cos(phase), np.sin(amp) * np.sin(phase)])
        p.upper_arm[s] = d / np.linalg.norm(d)
        p.fore_arm[s] = p.upper_arm[s]
    return p


def pose_clap(phase, amp, hand, stride):
    """Arms forward at chest height; the hands meet once per cycle."""
    open_ = 0.5 * (1 + np.cos(phase))
    p = PoseParams()
    for s in SIDES:
        sign = 1.0 if s == "l" else -1.0
        h = 0.12 + amp * open_
        p.upper_arm[s] = np.array([sign * (0.25 + 0.5 * np.sin(h)), -0.8, -0.45])
        p.upper_arm[s] /= np.linalg.norm(p.upper_arm[s])
        f = np.array([sign * np.sin(h - 0.1), -np.cos(h), 0.05])
        p.fore_arm[s] = f / np.linalg.norm(f)
    return p


ACTIONS: dict[str, Action] = {a.name: a for a in (
    Action("stand", 0.25, (0.05, 1.0), 1.5, (0.0, 5.0), pose_stand),
    Action("wave_both", 1.2, (0.3, 4.0), 30.0, (5.0, 50.0), pose_wave_both, gesture=True,
           default_style="overhead",
           styles=(Style("raise_lower", 0.5, (0.2, 1.5), 153.0, (60.0, 165.0), pose_wave_raise_lower),)),
    Action("wave_one", 1.5, (0.3, 4.0), 25.0, (5.0, 50.0), pose_wave_one),
    Action("walk", 0.95, (0.6, 1.3), 1.0, (0.5, 1.5), pose_walk, moves=True,
           speed_mps=1.35, speed_range=(0.5, 2.2)),
    Action("run", 1.45, (1.1, 2.0), 1.0, (0.5, 1.5), pose_run, moves=True,
           speed_mps=3.2, speed_range=(2.0, 6.5)),
    Action("dig", 0.5, (0.2, 1.5), 15.0, (0.0, 30.0), pose_dig),
    Action("jumping_jacks", 1.0, (0.4, 2.5), 160.0, (60.0, 170.0), pose_jumping_jacks),
    Action("arm_circles", 1.0, (0.3, 3.0), 25.0, (5.0, 45.0), pose_arm_circles),
    Action("clap", 2.0, (0.5, 4.0), 35.0, (10.0, 60.0), pose_clap),
)}
# The actions that are the signal (Action.gesture); adapters know it as SIGNAL_ACTION
# (detector_adapters/signalling.py), and tests/test_signal_vocabulary.py ties the two.
SIGNAL_ACTIONS = frozenset(name for name, action in ACTIONS.items() if action.gesture)


def gait_rate_hz(action: str, speed_mps: float) -> float:
    """Stride rate matching a walking or running speed (one stride = two steps).
    Walking: cadence ~ 95-120 steps/min for 1-1.8 m/s; running: ~150-180 steps/min."""
    if action == "walk":
        return float(np.clip(0.62 + 0.25 * speed_mps, 0.7, 1.2))
    return float(np.clip(1.2 + 0.08 * speed_mps, 1.2, 1.9))


def leg_swing_for_stride(stride_length_m: float, leg_length_m: float) -> float:
    """Hip swing amplitude (rad) so that a stride covers `stride_length_m` (one step is
    about 2 * leg * sin(amplitude) with straight legs at heel strike)."""
    return float(np.arcsin(np.clip(stride_length_m / (4.0 * leg_length_m), 0.05, 0.8)))

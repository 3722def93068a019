"""Scoring one clip's detections against its ground truth (definitions: docs/metrics.md).

A *signal box* is the box of a track that is both periodic and stationary. In a frame,
a signal box is
- **correct** when it overlaps (positive intersection area) the upper-body box of a
  person who is signalling in that frame and contains one of that person's hands: a hand
  point inside the box grown by HAND_MARGIN x the person's upper-body height (a hand is a
  region about that size, not a point);
- **on the signaller** when it is not correct but overlaps the body of a signalling person;
- **false** otherwise: off the body of everyone who is signalling (on the ground, a tree,
  a walker, a person standing still).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .detections import Detections
from .trials import score_trial
from .clip_truth import ClipTruth

CORRECT, ON_SIGNALLER, FALSE = "correct", "on_signaller", "false"
FRAME_IOU = 0.3  # frame-level matching threshold against upper-body boxes
HAND_MARGIN = 0.1  # of the upper-body box height: how far outside a box a hand point may lie


def overlaps(a, b) -> bool:
    return min(a[2], b[2]) > max(a[0], b[0]) and min(a[3], b[3]) > max(a[1], b[1])


def contains(box, point, margin: float = 0.0) -> bool:
    return (box[0] - margin <= point[0] <= box[2] + margin) and (box[1] - margin <= point[1] <= box[3] + margin)


def iou(a, b) -> float:
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    if w <= 0 or h <= 0:
        return 0.0
    inter = w * h
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


def classify(box, signallers) -> str:
    """The class of one signal box given the frame's signalling persons."""
    on_body = False
    for person in signallers:
        if overlaps(box, person.upper):
            margin = HAND_MARGIN * (person.upper[3] - person.upper[1])
            if any(contains(box, hand, margin) for hand in person.hands):
                return CORRECT
        on_body = on_body or overlaps(box, person.body)
    return ON_SIGNALLER if on_body else FALSE


def match_count(predicted: list, truth: list, threshold: float = FRAME_IOU) -> int:
    """One-to-one greedy matching by descending IoU; the number of matched pairs."""
    pairs = sorted(((iou(p, t), i, j) for i, p in enumerate(predicted) for j, t in enumerate(truth)), reverse=True)
    used_p, used_t, matched = set(), set(), 0
    for value, i, j in pairs:
        if value < threshold:
            break
        if i not in used_p and j not in used_t:
            used_p.add(i)
            used_t.add(j)
            matched += 1
    return matched


def table3_group(actions) -> str | None:
    """Walking/running clips of Table III, by the actions present."""
    walk, run = "walk" in actions, "run" in actions
    return "walk_run" if walk and run else "walk" if walk else "run" if run else None


@dataclass
class FrameTally:
    """What the frames of one clip add up to (the paper's per-clip outcome is decided from it)."""

    first_correct: int | None = None
    first_signal_box: int | None = None
    any_false: bool = False
    false_alarms: int = 0  # onsets of runs of frames with a false box
    tp: int = 0
    fp: int = 0
    fn: int = 0
    classes_per_frame: list = field(default_factory=list)


def tally_frames(truth: ClipTruth, detections: Detections) -> FrameTally:
    tally, previous_false = FrameTally(), False
    for t, (persons, tracks) in enumerate(zip(truth.frames, detections.frames)):
        if truth.labelled is not None and not truth.labelled[t]:
            tally.classes_per_frame.append([])  # real footage: a frame without boxes is not judged
            previous_false = False
            continue
        signallers = [p for p in persons if p.signalling]
        boxes = [tr.box for tr in tracks if tr.is_signal]
        classes = [classify(box, signallers) for box in boxes]
        tally.classes_per_frame.append(classes)
        if boxes and tally.first_signal_box is None:
            tally.first_signal_box = t
        if CORRECT in classes and tally.first_correct is None:
            tally.first_correct = t
        has_false = FALSE in classes
        tally.any_false = tally.any_false or has_false
        tally.false_alarms += has_false and not previous_false
        previous_false = has_false
        truth_boxes = [p.upper for p in signallers]
        matched = match_count(boxes, truth_boxes) if boxes and truth_boxes else 0
        tally.tp += matched
        tally.fp += len(boxes) - matched
        tally.fn += len(truth_boxes) - matched
    return tally


def score_clip(truth: ClipTruth, detections: Detections) -> dict:
    """Every per-clip quantity the leaderboard aggregates (JSON-ready)."""
    if truth.box_labels == "none":
        return score_clip_level(truth, detections)
    tally = tally_frames(truth, detections)
    signal_frames = truth.signal_frames()
    gesture_start = signal_frames[0] if signal_frames else None
    if gesture_start is not None:
        kind = "signal"
        outcome = "correct" if tally.first_correct is not None else "false_positive" if tally.any_false else "miss"
    else:
        kind = "no_signal"
        outcome = "false_detection" if tally.first_signal_box is not None else "clean"
    first = tally.first_correct
    return {
        "kind": kind,
        "outcome": outcome,
        "table3_group": table3_group(truth.actions) if kind == "no_signal" else None,
        "gesture_start_frame": gesture_start,
        "first_correct_frame": first,
        "time_to_detection_s": (first - gesture_start) / truth.fps if first is not None else None,
        "false_alarms": tally.false_alarms,
        "duration_s": truth.duration_s,
        "frame_tp": tally.tp, "frame_fp": tally.fp, "frame_fn": tally.fn,
        "trial": score_trial(truth, tally.classes_per_frame),
    }


def score_clip_level(truth: ClipTruth, detections: Detections) -> dict:
    """A real clip labelled without boxes (docs/real-footage.md): judged only in time.

    A signal clip is *detected* when any signal box appears inside its gesture window; a
    signal box outside the window is a false alarm; a clip that does not signal is a false
    detection when any signal box appears. Box-dependent numbers are n/a (`box_metrics`).
    """
    window = truth.clip_gesture
    first_inside, any_box, onsets, previous = None, False, 0, False
    for t, tracks in enumerate(detections.frames):
        signal = any(track.is_signal for track in tracks)
        inside = window is not None and window[0] <= t < window[1]
        if signal and inside and first_inside is None:
            first_inside = t
        false = signal and not inside
        onsets += false and not previous
        previous, any_box = false, any_box or signal
    if window is not None:
        kind, outcome = "signal", "detected" if first_inside is not None else "miss"
    else:
        kind, outcome = "no_signal", "false_detection" if any_box else "clean"
    return {
        "kind": kind, "outcome": outcome, "box_metrics": False,
        "table3_group": table3_group(truth.actions) if kind == "no_signal" else None,
        "gesture_start_frame": window[0] if window else None, "first_correct_frame": None,
        "time_to_detection_s": None, "false_alarms": onsets, "duration_s": truth.duration_s,
        "frame_tp": 0, "frame_fp": 0, "frame_fn": 0, "trial": None,
    }


def error_score(truth: ClipTruth) -> dict:
    """The score of a clip whose adapter run failed: it detected nothing, and says why elsewhere."""
    signal = bool(truth.signal_frames())
    missed = sum(1 for persons in truth.frames for p in persons if p.signalling)
    return {
        "kind": "signal" if signal else "no_signal", "outcome": "error",
        "table3_group": None if signal else table3_group(truth.actions),
        "gesture_start_frame": truth.signal_frames()[0] if signal else None,
        "first_correct_frame": None, "time_to_detection_s": None, "false_alarms": 0,
        "duration_s": truth.duration_s, "frame_tp": 0, "frame_fp": 0, "frame_fn": missed,
        "trial": score_trial(truth, None),
    }

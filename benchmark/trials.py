"""The closed-loop trial of the paper's Table IV, scored from a clip's flight timeline.

The flight is cut into legs (A->B, B->A, ...). The first waving leg is the leg in which
the subject's signal starts (after the still leg). The drone would act on the first frame
in which the detector reports any signal box: that frame is the *attraction*.
- With a subject: success when the attraction lands on the signalling subject (a correct
  box or one on the subject's body) within the first waving leg or one retry
  (tries <= MAX_TRIES); failure when it never comes, comes later, or lands on anything
  else (including the subject before the signal starts).
- Without a subject (the paper's "0, n" rows): success when there is no attraction.
Definitions in docs/metrics.md.
"""
from __future__ import annotations

from bisect import bisect_right

import numpy as np

MAX_TRIES = 2  # the first waving leg and one retry
MIN_LEG_S = 1.0  # direction changes shorter than this are camera jitter, not a new leg
ARRIVAL_TOLERANCE = 0.005  # of the path's extent: how close to the waypoint counts as arrived
HOVER_SPEED_M_S = 0.1  # slower than this along the leg axis is a hover (belongs to the current leg)


def _smooth(values: np.ndarray, width: int) -> np.ndarray:
    if width <= 1 or len(values) < width:
        return values
    kernel = np.ones(width) / width
    padded = np.pad(values, (width // 2, width - 1 - width // 2), mode="edge")
    return np.convolve(padded, kernel, mode="valid")


def leg_starts(truth) -> list[int]:
    """First frame of every leg: as the clip states it (per-frame `flight.leg`, docs/dataset-format.md),
    else from the camera path.

    From the camera path: camera centres projected on the path's main horizontal axis,
    smoothed over 0.5 s; a new leg starts where the direction of travel reverses and holds
    for at least MIN_LEG_S, at the first frame of arrival at the turning point (the farthest
    point of the raw path near the turn), so a hover at a waypoint belongs to the next leg.
    """
    if truth.legs is not None:
        return sorted(set([0, *truth.legs]))
    centres = truth.camera_centres
    if centres is None or len(centres) < 3 or np.isnan(centres).any():
        return [0]
    xy = centres[:, :2] - centres[:, :2].mean(axis=0)
    _, _, axes = np.linalg.svd(xy, full_matrices=False)
    raw = xy @ axes[0]
    width = max(1, round(truth.fps * 0.5))
    step = np.diff(_smooth(raw, width))
    sign = np.where(np.abs(step) * truth.fps < HOVER_SPEED_M_S, 0, np.sign(step)).astype(int)
    runs = []  # [sign, first frame, last frame] of travel in one direction, hovers skipped
    for frame, value in enumerate(sign, start=1):
        if value == 0:
            continue
        if runs and runs[-1][0] == value:
            runs[-1][2] = frame
        else:
            runs.append([value, frame, frame])
    min_len = truth.fps * MIN_LEG_S
    starts, previous = [0], None
    for run in runs:
        if run[2] - run[1] + 1 < min_len:
            continue
        if previous is not None and run[0] != previous[0]:
            starts.append(_turning_frame(raw, previous, run, width))
        previous = run
    return starts


def _turning_frame(raw: np.ndarray, before: list, after: list, width: int) -> int:
    """The first frame at the far end of the turn (arrival at the waypoint), on the raw path.

    Arrival: the first frame within ARRIVAL_TOLERANCE x the path's extent of the farthest
    point, so that jitter during a hover at the waypoint does not move the boundary.
    """
    lo, hi = max(0, before[2] - width), min(len(raw), after[1] + width + 1)
    window = raw[lo:hi] * before[0]
    tolerance = ARRIVAL_TOLERANCE * float(raw.max() - raw.min())
    return lo + int(np.argmax(window >= window.max() - tolerance))


def score_trial(truth, classes_per_frame) -> dict | None:
    """Table IV outcome, or None when the flight has fewer than two legs (not a trial).

    `classes_per_frame[t]` lists the classes (scoring.CORRECT / ON_SIGNALLER / FALSE) of
    the signal boxes in frame t; None means the adapter run failed on this clip.
    """
    starts = leg_starts(truth)
    if len(starts) < 2:
        return None
    subject = truth.has_subject()
    result = {"legs": len(starts), "subject": subject, "gesture_leg": None, "tries": None,
              "attraction_frame": None}
    if classes_per_frame is None:
        return {**result, "outcome": "failure", "reason": "the adapter failed on this clip"}
    attraction = next((t for t, classes in enumerate(classes_per_frame) if classes), None)
    result["attraction_frame"] = attraction
    if not subject:
        if attraction is None:
            return {**result, "outcome": "success", "reason": "never drawn to a false positive"}
        return {**result, "outcome": "failure",
                "reason": f"drawn to a false positive at {attraction / truth.fps:.2f} s"}
    signal_frames = truth.signal_frames()
    if not signal_frames:
        return {**result, "outcome": "failure", "reason": "the subject is never seen signalling"}
    gesture_leg = bisect_right(starts, signal_frames[0]) - 1
    result["gesture_leg"] = gesture_leg + 1
    if attraction is None:
        return {**result, "tries": len(starts) - gesture_leg, "outcome": "failure",
                "reason": "never detected the subject"}
    if not any(c in ("correct", "on_signaller") for c in classes_per_frame[attraction]):
        when = "during the still leg" if attraction < signal_frames[0] else f"at {attraction / truth.fps:.2f} s"
        return {**result, "outcome": "failure", "reason": f"drawn to a false positive {when}"}
    tries = bisect_right(starts, attraction) - 1 - gesture_leg + 1
    result["tries"] = tries
    if tries <= MAX_TRIES:
        return {**result, "outcome": "success", "reason": f"found the subject in try {tries}"}
    return {**result, "outcome": "failure", "reason": f"found the subject only in try {tries}"}

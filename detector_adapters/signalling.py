"""Who is signalling in one frame of a clip's annotations.json (docs/dataset-format.md).

The one definition, read by the oracle (which reports exactly these people) and by the
scorer (benchmark/clip_truth.py, which judges boxes against them). It lives on the adapter side
because adapters must not import benchmark/; benchmark/ may import detector_adapters/.
"""
from __future__ import annotations

SIGNAL_ACTION = "wave_both"


def is_signalling(person: dict) -> bool:
    """A person counts as signalling in a frame when waving both arms with some pixel visible."""
    return (person.get("action") == SIGNAL_ACTION and bool(person.get("gesture_active"))
            and person.get("box_visible") is not None and person.get("box_upper") is not None)

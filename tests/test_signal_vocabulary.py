"""The signal's name, written once on each side of the adapter boundary, agrees with the
generator's action vocabulary (generator/humans/actions.ACTIONS and its gesture flag)."""
from detector_adapters.signalling import SIGNAL_ACTION, is_signalling
from generator.humans.actions import ACTIONS, SIGNAL_ACTIONS


def test_the_adapters_signal_is_the_one_action_the_generator_flags_as_the_gesture():
    assert [name for name, action in ACTIONS.items() if action.gesture] == [SIGNAL_ACTION]
    assert SIGNAL_ACTIONS == {SIGNAL_ACTION}


def test_only_the_gesture_action_with_its_gesture_active_counts_as_signalling():
    seen = {"box_visible": [0, 0, 4, 8], "box_upper": [0, 0, 4, 4]}
    for name in ACTIONS:
        assert is_signalling({**seen, "action": name, "gesture_active": True}) == ACTIONS[name].gesture
        assert not is_signalling({**seen, "action": name, "gesture_active": False})

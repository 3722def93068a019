"""The scorer on hand-made detections: the paper's protocol (Tables II-IV) and the modern metrics."""
import json
from pathlib import Path

import pytest

from benchmark.detections import MalformedOutput, parse_lines
from benchmark.leaderboard import summarize
from benchmark.scoring import HAND_MARGIN, score_clip
from benchmark.trials import leg_starts
from benchmark.clip_truth import ClipError, load_clip, truth_from_annotations
from handmade_clips import Figure, back_and_forth, write_clip

FPS, FRAMES = 15.0, 30


@pytest.fixture(scope="module")
def clips(tmp_path_factory):
    root = tmp_path_factory.mktemp("clips")
    return {
        "wave": load_clip(write_clip(root, "wave", [Figure(1, "wave_both", 80, 90)], num_frames=FRAMES, fps=FPS)),
        "walk": load_clip(write_clip(root, "walk", [Figure(2, "walk", 20, 90, vx=2.0)], num_frames=FRAMES, fps=FPS)),
        "wave_walk": load_clip(write_clip(root, "wave_walk", [Figure(1, "wave_both", 60, 90), Figure(2, "walk", 150, 100, vx=-1.0)],
                                          num_frames=FRAMES, fps=FPS)),
    }


def line(frame, *boxes, periodic=True, stationary=True, **extra):
    tracks = [{"id": i, "box": list(b), "periodic": periodic, "stationary": stationary} for i, b in enumerate(boxes)]
    return json.dumps({"frame": frame, "tracks": tracks, **extra})


def upper(truth, frame, person=0):
    return truth.frames[frame][person].upper


def score(truth, lines):
    return score_clip(truth, parse_lines(lines, truth.num_frames))


OFF_BODY = (2.0, 2.0, 20.0, 20.0)  # top-left corner; the figures stand near the middle


def test_box_on_upper_body_with_hand_is_correct_from_its_first_frame(clips):
    truth = clips["wave"]
    lines = [line(t, upper(truth, t)) if t >= 10 else line(t) for t in range(FRAMES)]
    s = score(truth, lines)
    assert s["outcome"] == "correct"
    assert s["first_correct_frame"] == 10
    assert s["time_to_detection_s"] == pytest.approx(10 / FPS)
    assert (s["frame_tp"], s["frame_fp"], s["frame_fn"]) == (20, 0, 10)
    assert s["false_alarms"] == 0


def test_stationary_box_off_the_body_is_a_false_positive(clips):
    truth = clips["wave"]
    s = score(truth, [line(t, OFF_BODY) for t in range(FRAMES)])
    assert s["outcome"] == "false_positive"
    assert s["false_alarms"] == 1  # one unbroken run of false frames is one alarm
    assert (s["frame_tp"], s["frame_fp"], s["frame_fn"]) == (0, FRAMES, FRAMES)


def test_false_alarms_count_onsets(clips):
    truth = clips["wave"]
    lines = [line(t, OFF_BODY) if (t // 5) % 2 == 0 else line(t) for t in range(FRAMES)]  # on 0-4, 10-14, 20-24
    assert score(truth, lines)["false_alarms"] == 3


def test_moving_boxes_on_the_body_are_misses(clips):
    truth = clips["wave"]
    s = score(truth, [line(t, upper(truth, t), stationary=False) for t in range(FRAMES)])
    assert s["outcome"] == "miss" and s["frame_fp"] == 0 and s["false_alarms"] == 0
    s = score(truth, [line(t, upper(truth, t), periodic=False) for t in range(FRAMES)])
    assert s["outcome"] == "miss"


def test_box_on_the_body_without_a_hand_is_a_miss_not_a_false_positive(clips):
    truth = clips["wave"]
    person = truth.frames[0][0]
    legs = (person.body[0], person.upper[3] + 1.0, person.body[2], person.body[3])  # below the upper body
    s = score(truth, [line(t, legs) for t in range(FRAMES)])
    assert s["outcome"] == "miss" and s["false_alarms"] == 0


def test_a_hand_counts_within_a_margin_of_the_box(clips):
    truth = clips["wave"]
    x0, y0, x1, y1 = upper(truth, 0)  # at frame 0 the arms are symmetric: the hands are its top corners
    margin = HAND_MARGIN * (y1 - y0)
    for shrink, outcome in ((0.5 * margin, "correct"), (1.5 * margin, "miss")):
        box = (x0 + shrink, y0 + shrink, x1 - shrink, y1 - shrink)
        assert score(truth, [line(0, box)] + [line(t) for t in range(1, FRAMES)])["outcome"] == outcome


def test_a_hand_out_of_view_counts_at_the_image_border(tmp_path):
    truth = load_clip(write_clip(tmp_path, "cut", [Figure(1, "wave_both", 80, 30, height=40)], num_frames=5, fps=FPS))
    person = truth.frames[0][0]
    assert person.upper[1] < -5 and all(y == 0.0 for _, y in person.hands)  # the arms leave the image at the top
    arms = (person.upper[0], 0.0, person.upper[2], 4.0)
    assert score(truth, [line(t, arms) for t in range(5)])["outcome"] == "correct"


def test_correct_beats_false_in_the_clip_outcome_but_false_alarms_still_count(clips):
    truth = clips["wave"]
    lines = [line(t, OFF_BODY) if t < 5 else line(t, upper(truth, t)) for t in range(FRAMES)]
    s = score(truth, lines)
    assert s["outcome"] == "correct" and s["false_alarms"] == 1


def test_box_on_a_walking_distractor_is_a_false_positive(clips):
    truth = clips["wave_walk"]
    s = score(truth, [line(t, truth.frames[t][1].body) for t in range(FRAMES)])
    assert s["outcome"] == "false_positive"


def test_walking_clip_any_signal_box_is_a_false_detection(clips):
    truth = clips["walk"]
    assert score(truth, [line(t) for t in range(FRAMES)])["outcome"] == "clean"
    s = score(truth, [line(t, truth.frames[t][0].body) if t == 20 else line(t) for t in range(FRAMES)])
    assert s["kind"] == "no_signal" and s["outcome"] == "false_detection" and s["table3_group"] == "walk"


def test_nan_inverted_and_offscreen_boxes(clips):
    truth = clips["wave"]
    nan_line = '{"frame": 0, "tracks": [{"box": [NaN, 1, 2, 3], "periodic": true, "stationary": true}]}'
    lines = [nan_line,
             line(1, (50.0, 50.0, 40.0, 60.0)),  # inverted x: dropped
             line(2, (None, 1.0, 2.0, 3.0)),  # null coordinate: dropped
             line(3, (10.0, 10.0, 10.0, 30.0)),  # zero width: dropped
             '{"frame": 4, "tracks": [{"box": [-Infinity, 0, 5, 5], "periodic": true, "stationary": true}]}']
    lines += [line(t) for t in range(5, FRAMES)]
    det = parse_lines(lines, FRAMES)
    assert det.warnings == {"non_finite_boxes": 3, "empty_or_inverted_boxes": 2}
    assert score_clip(truth, det)["outcome"] == "miss"
    # negative coordinates are legal; a box wholly off the image is off every body
    s = score(truth, [line(t, (-40.0, -30.0, -5.0, -2.0)) for t in range(FRAMES)])
    assert s["outcome"] == "false_positive"


def test_duplicates_first_wins_out_of_order_kept_missing_frames_empty(clips):
    truth = clips["wave"]
    lines = []
    for t in reversed(range(FRAMES - 2)):  # frames 27..0 backwards; 28 and 29 never written
        lines.append(line(t))  # the first line for a frame wins...
        lines.append(line(t, upper(truth, t)))  # ...so this correct duplicate is ignored
    det = parse_lines(lines, FRAMES)
    assert det.warnings == {"duplicate_frames": FRAMES - 2, "out_of_order_frames": FRAMES - 3, "missing_frames": 2}
    assert score_clip(truth, det)["outcome"] == "miss"
    lines = [line(t, upper(truth, t)) for t in reversed(range(FRAMES))] + [line(FRAMES + 3, OFF_BODY), line(-1, OFF_BODY)]
    det = parse_lines(lines, FRAMES)
    assert det.warnings == {"out_of_order_frames": FRAMES - 1, "frames_out_of_range": 2}
    assert score_clip(truth, det)["outcome"] == "correct"


@pytest.mark.parametrize("bad, where", [
    ("not json at all", "not valid JSON"),
    ("[1, 2, 3]", "must be a JSON object"),
    ('{"frame": "3", "tracks": []}', "key 'frame'"),
    ('{"frame": 3.0, "tracks": []}', "key 'frame'"),
    ('{"frame": 3}', "key 'tracks'"),
    ('{"frame": 3, "tracks": [7]}', "a track must be an object"),
    ('{"frame": 3, "tracks": [{"box": [1, 2, 3]}]}', "key 'box'"),
    ('{"frame": 3, "tracks": [{"box": "1 2 3 4"}]}', "key 'box'"),
    ('{"frame": 3, "tracks": [{"box": [1, 2, 3, 4], "periodic": "yes"}]}', "key 'periodic'"),
])
def test_malformed_lines_name_the_line_and_key(bad, where):
    with pytest.raises(MalformedOutput) as info:
        parse_lines([line(0), line(1), bad], 5)
    assert "stdout line 3" in str(info.value) and where in str(info.value)


def test_summary_rates_and_table_columns(clips):
    wave, walk = clips["wave"], clips["walk"]
    results = []
    for truth, lines in [(wave, [line(t, upper(wave, t)) for t in range(FRAMES)]),
                         (wave, [line(t, OFF_BODY) for t in range(FRAMES)]),
                         (wave, [line(t) for t in range(FRAMES)]),
                         (wave, [line(t) for t in range(FRAMES)]),
                         (walk, [line(t, OFF_BODY) for t in range(FRAMES)])]:
        results.append({"status": "ok", "num_frames": FRAMES, "score": score(truth, lines),
                        "runtime": {"wall_s": 1.0, "ms_total_reported": 60.0, "frames_reported": FRAMES}})
    m = summarize(results)
    assert (m["dr"], m["fdr"], m["mr"]) == (0.25, 0.25, 0.5)
    assert m["table3"] == {"walk": {"n": 1, "fdr": 1.0}}
    assert m["false_alarms_per_min"] == pytest.approx(2 / (5 * FRAMES / FPS / 60))
    assert m["precision"] == pytest.approx(FRAMES / (3 * FRAMES))
    assert m["recall"] == pytest.approx(FRAMES / (4 * FRAMES))
    assert m["ms_per_frame"] == pytest.approx(2.0) and m["wall_ms_per_frame"] == pytest.approx(1000 / FRAMES)


def trial_clip(root, name, figures, **kw):
    return load_clip(write_clip(root, name, figures, num_frames=120, fps=FPS, camera_x=back_and_forth(3.0), **kw))


def test_trial_legs_from_the_camera_path_and_outcomes(tmp_path):
    subject = Figure(1, "wave_both", 80, 90, active_from=45)  # waves from the start of the return leg
    truth = trial_clip(tmp_path, "trial", [subject, Figure(2, "walk", 10, 60, vx=0.5)])
    assert leg_starts(truth) == [0, 45, 90]

    def trial(frames_with_box):
        lines = [line(t, box) if (box := frames_with_box(t)) else line(t) for t in range(120)]
        return score(truth, lines)["trial"]

    assert trial(lambda t: upper(truth, t) if t >= 50 else None)["outcome"] == "success"
    assert trial(lambda t: upper(truth, t) if t >= 50 else None)["tries"] == 1
    retry = trial(lambda t: upper(truth, t) if t >= 95 else None)
    assert (retry["outcome"], retry["tries"]) == ("success", 2)
    never = trial(lambda t: None)
    assert (never["outcome"], never["tries"]) == ("failure", 2)
    still = trial(lambda t: truth.frames[t][0].body if t >= 10 else None)  # drawn to the subject before it waves
    assert still["outcome"] == "failure" and "still leg" in still["reason"]
    walker = trial(lambda t: truth.frames[t][1].body if t >= 60 else None)
    assert walker["outcome"] == "failure" and "false positive" in walker["reason"]


def test_a_hover_at_the_waypoint_belongs_to_the_next_leg(tmp_path):
    def with_hover(t):  # A -> B in 3 s, hover 1 s at B, back to A in 3 s
        return 10.0 * min(t, 3.0) / 3.0 - 10.0 * max(0.0, min(t - 4.0, 3.0)) / 3.0
    truth = load_clip(write_clip(tmp_path, "hover-at-b", [Figure(1, "wave_both", 80, 90, active_from=60)],
                                 num_frames=105, fps=FPS, camera_x=with_hover))
    assert leg_starts(truth) == [0, 45]
    trial = score(truth, [line(t, upper(truth, t)) if t >= 62 else line(t) for t in range(105)])["trial"]
    assert (trial["gesture_leg"], trial["tries"], trial["outcome"]) == (2, 1, "success")


def test_the_clips_own_flight_legs_win_over_the_camera_path(tmp_path):
    def with_hover(t):  # A -> B in 3 s, hover 1 s at B, back to A in 3 s
        return 10.0 * min(t, 3.0) / 3.0 - 10.0 * max(0.0, min(t - 4.0, 3.0)) / 3.0
    truth = load_clip(write_clip(tmp_path, "legs", [Figure(1, "wave_both", 80, 90, active_from=60)], num_frames=105,
                                 fps=FPS, camera_x=with_hover, frame_leg=lambda i: 0 if i < 60 else 1))
    assert leg_starts(truth) == [0, 60]  # the generator counts the hover at B in the first leg


def test_trial_without_subject_and_explicit_legs(tmp_path):
    truth = trial_clip(tmp_path, "empty", [Figure(2, "walk", 10, 60, vx=0.5)])
    assert score(truth, [line(t) for t in range(120)])["trial"]["outcome"] == "success"
    assert score(truth, [line(t, OFF_BODY) if t == 100 else line(t) for t in range(120)])["trial"]["outcome"] == "failure"
    # legs written in annotations win over the camera path; the third try fails
    truth = load_clip(write_clip(tmp_path, "legs", [Figure(1, "wave_both", 80, 90, active_from=20)], num_frames=120,
                                 fps=FPS, flight_legs=[0, 20, 50, 80]))
    s = score(truth, [line(t, upper(truth, t)) if t >= 85 else line(t) for t in range(120)])
    assert (s["trial"]["outcome"], s["trial"]["tries"]) == ("failure", 3)
    hover = load_clip(write_clip(tmp_path, "hover", [Figure(1, "wave_both", 80, 90)], num_frames=60, fps=FPS))
    assert score(hover, [line(t) for t in range(60)])["trial"] is None


def test_incomplete_or_tampered_clips_are_refused(tmp_path):
    clip = write_clip(tmp_path, "c", [Figure(1, "wave_both", 80, 90)], num_frames=3, fps=FPS)
    (clip / "annotations.json").write_text((clip / "annotations.json").read_text().replace('"fps": 15.0', '"fps": 30.0'))
    with pytest.raises(ClipError, match="does not match the sha256"):
        load_clip(clip)
    (clip / "COMPLETE").unlink()
    with pytest.raises(ClipError, match="no COMPLETE marker"):
        load_clip(clip)


def real_truth(action, boxes="none", gesture=None, persons=None, frames=30):
    """Annotations as benchmark/real_footage.py writes them for real video."""
    ann = {"format": "wavebench-clip/1", "clip_id": f"real-{action}", "fps": FPS, "width": 160, "height": 120,
           "num_frames": frames, "conditions": {"light": "sunny"},
           "labels": {"clip_action": action, "boxes": boxes, "gesture": gesture},
           "frames": [{"index": t, "camera": None, "H_to_prev": None, "persons": (persons or {}).get(t, [])}
                      for t in range(frames)]}
    return truth_from_annotations(ann, Path("real"))


def test_real_clip_without_boxes_is_judged_in_time_only():
    truth = real_truth("wave_both", gesture={"start_s": 1.0, "end_s": 2.0})  # frames 15..29
    inside = score(truth, [line(t, OFF_BODY) if t == 20 else line(t) for t in range(FRAMES)])
    assert (inside["kind"], inside["outcome"], inside["false_alarms"]) == ("signal", "detected", 0)
    before = score(truth, [line(t, OFF_BODY) if t == 5 else line(t) for t in range(FRAMES)])
    assert (before["outcome"], before["false_alarms"]) == ("miss", 1)
    m = summarize([{"status": "ok", "num_frames": FRAMES, "score": s,
                    "runtime": {"wall_s": 1.0, "ms_total_reported": 0.0, "frames_reported": 0}} for s in (inside, before)])
    assert (m["dr"], m["mr"], m["signal_clips_without_boxes"]) == (0.5, 0.5, 2)
    assert m["precision"] is None and m["recall"] is None and m["ttd_median_s"] is None
    walk = real_truth("walk")
    s = score(walk, [line(t, OFF_BODY) if t == 3 else line(t) for t in range(FRAMES)])
    assert (s["kind"], s["outcome"], s["table3_group"]) == ("no_signal", "false_detection", "walk")


def test_real_clip_with_partial_boxes_judges_only_labelled_frames(clips):
    drawn = {t: clips["wave"].frames[t][0] for t in range(10, 20)}  # boxes only on frames 10..19
    persons = {t: [{"id": 1, "action": "wave_both", "gesture_active": True, "box_visible": list(p.body),
                    "box_upper": list(p.upper), "hands": [{"xy": list(h)} for h in p.hands]}]
               for t, p in drawn.items()}
    truth = real_truth("wave_both", boxes="partial", persons=persons)
    s = score(truth, [line(t, OFF_BODY) if t < 10 else line(t, upper(clips["wave"], t)) for t in range(FRAMES)])
    assert (s["outcome"], s["false_alarms"], s["frame_tp"], s["frame_fp"]) == ("correct", 0, 10, 0)


def test_reported_timings_per_stage_and_total():
    lines = [line(0, timings_ms={"features": 1.5, "homography": 0.5, "total": 2.5}),
             line(1, timings_ms={"features": 2.5, "total": "fast", "note": None}),
             line(2)]
    det = parse_lines(lines, 3)
    assert det.total_ms == [2.5, None, None]
    assert det.stage_ms == {"features": [4.0, 2], "homography": [0.5, 1]}

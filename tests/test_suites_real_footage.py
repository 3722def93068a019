"""Real footage as a suite: videos written here with OpenCV, a labels file, the conversion
into clip folders through ensure_rendered, the cache, and errors that name file and line."""
from __future__ import annotations

import json
import textwrap

import cv2
import numpy as np
import pytest

from suites.cache import ensure_rendered
from suites.real_footage import box_metrics_available
from suites.loader import load_suite
from clipformat.yaml_loader import SpecError


def write_video(path, frames, fps=15.0, size=(64, 48)):
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, size)
    assert writer.isOpened()
    for i in range(frames):
        image = np.zeros((size[1], size[0], 3), np.uint8)
        cv2.rectangle(image, (10 + i, 10), (20 + i, 30), (255, 255, 255), -1)
        writer.write(image)
    writer.release()


LABELS = """\
    format: wavebench-real/1
    name: field-day
    clips:
      - id: wave-1
        video: wave.avi
        action: wave_both
        conditions: {altitude_m: 12, light: overcast}
        gesture: {start_s: 0.2}
        boxes: wave_boxes.csv
      - id: walk-1
        video: walk.avi
        action: walk
        fps: 10
"""


@pytest.fixture
def footage(tmp_path):
    write_video(tmp_path / "wave.avi", 6)
    write_video(tmp_path / "walk.avi", 4)
    (tmp_path / "wave_boxes.csv").write_text(
        "frame,person,action,x_min,y_min,x_max,y_max,upper_x_min,upper_y_min,upper_x_max,upper_y_max,"
        "left_hand_x,left_hand_y,right_hand_x,right_hand_y\n"
        "0,1,stand,10,10,21,31,,,,,,,,\n"
        "4,1,wave_both,14,10,25,31,14,10,25,20,14,11,24,11\n")
    labels = tmp_path / "labels.yaml"
    labels.write_text(textwrap.dedent(LABELS))
    return labels


def test_videos_become_clip_folders_with_boxes_where_labelled(footage, tmp_path):
    suite = load_suite(footage)
    assert suite.kind == "real" and suite.name == "field-day" and [c.id for c in suite.clips] == ["wave-1", "walk-1"]
    wave, walk = ensure_rendered(suite, cache_dir=tmp_path / "cache")
    assert (wave / "COMPLETE").is_file() and len(list((wave / "frames").iterdir())) == 6
    ann = json.loads((wave / "annotations.json").read_text())
    assert (ann["width"], ann["height"], ann["fps"], ann["num_frames"]) == (64, 48, 15.0, 6)
    assert ann["labels"] == {"clip_action": "wave_both", "boxes": "partial", "gesture": {"start_s": 0.2, "end_s": None}}
    assert ann["conditions"] == {"altitude_m": 12, "light": "overcast"}
    first, fifth = ann["frames"][0]["persons"][0], ann["frames"][4]["persons"][0]
    assert first["box_visible"] == [10.0, 10.0, 21.0, 31.0] and first["box_upper"] is None
    assert not first["gesture_active"] and fifth["gesture_active"]
    assert fifth["hands"][1] == {"side": "right", "xy": [24.0, 11.0], "visible": True}
    assert ann["frames"][1]["persons"] == []
    walk_ann = json.loads((walk / "annotations.json").read_text())
    assert walk_ann["fps"] == 10.0 and walk_ann["labels"]["boxes"] == "none"
    assert box_metrics_available(ann) and not box_metrics_available(walk_ann)
    frame = cv2.imread(str(wave / "frames" / "000003.png"))
    assert frame.shape == (48, 64, 3) and frame[20, 15:20].mean() > 200  # the square has moved 3 px


def test_a_suite_file_can_name_the_labels_and_conversion_is_cached(footage, tmp_path):
    suite_file = tmp_path / "suites" / "real-trials.yaml"
    suite_file.parent.mkdir()
    suite_file.write_text("name: real-trials\nreal_footage: ../labels.yaml\n")
    suite = load_suite(suite_file)
    assert suite.name == "real-trials"
    first = ensure_rendered(suite, cache_dir=tmp_path / "cache")
    stamp = (first[0] / "COMPLETE").stat().st_mtime_ns
    assert ensure_rendered(load_suite(suite_file), cache_dir=tmp_path / "cache") == first
    assert (first[0] / "COMPLETE").stat().st_mtime_ns == stamp
    write_video(tmp_path / "walk.avi", 5)
    changed = ensure_rendered(load_suite(suite_file), cache_dir=tmp_path / "cache")
    assert changed[0] == first[0] and changed[1] != first[1]


@pytest.mark.parametrize("edit, file, line, key", [
    (("action: walk", "action: wlak"), "labels.yaml", 12, "clips[1].action"),
    (("video: walk.avi", "video: missing.avi"), "labels.yaml", 11, "clips[1].video"),
    (("fps: 10", "fps: -1"), "labels.yaml", 13, "clips[1].fps"),
    (("format: wavebench-real/1", "format: other"), "labels.yaml", 1, "format"),
])
def test_label_errors_name_file_line_and_key(footage, edit, file, line, key):
    footage.write_text(footage.read_text().replace(*edit))
    with pytest.raises(SpecError) as info:
        load_suite(footage)
    assert (info.value.file.endswith(file), info.value.line, info.value.key) == (True, line, key)


def test_a_bad_box_row_names_the_csv_line_and_column(footage, tmp_path):
    csv_path = tmp_path / "wave_boxes.csv"
    csv_path.write_text(csv_path.read_text().replace("4,1,wave_both,14", "4,1,wave_both,x14"))
    with pytest.raises(SpecError) as info:
        load_suite(footage)
    assert (info.value.file, info.value.line, info.value.key) == (str(csv_path), 3, "x_min")

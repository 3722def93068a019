"""Exports of clip folders, checked by loading them with pycocotools, motmetrics and pandas.

The clips are written here in the dataset format with known boxes, so every expected
number follows from the fixture (two clips at 10 fps, two people, one hidden at times).
"""
from __future__ import annotations

import contextlib
import hashlib
import io
import json
import re

import motmetrics as mm
import numpy as np
import pandas as pd
import pytest
from pycocotools.coco import COCO
from pycocotools.cocoeval import COCOeval

from generator.humans.actions import ACTIONS
from suites.export import export_suite
from suites.export.clips import ExportError

FPS, WIDTH, HEIGHT, FRAMES = 10.0, 160, 120, 25


def person(pid, action, box, hidden=False):
    x0, y0, x1, y1 = box
    return {"id": pid, "action": action, "box_visible": None if hidden else box,
            "box_amodal": box, "box_upper": [x0, y0, x1, (y0 + y1) / 2],
            "hands": [{"side": "left", "xy": [x0, y0], "visible": True},
                      {"side": "right", "xy": [x1, y0], "visible": False}],
            "visible_fraction": 0.0 if hidden else 0.9, "gesture_active": action == "wave_both",
            "gesture_rate_hz": 1.2 if action == "wave_both" else None}


def make_clip(folder, shift):
    """Person 1 waves in place after 1 s of standing; person 2 walks right, hidden in frames 10-14."""
    frames = []
    for i in range(FRAMES):
        first = person(1, "stand" if i < 10 else "wave_both", [20.0 + shift, 30.0, 30.0 + shift, 60.0])
        second = person(2, "walk", [60.0 + 2 * i, 40.0, 72.0 + 2 * i, 70.0], hidden=10 <= i < 15)
        frames.append({"index": i, "time_s": i / FPS, "persons": [first, second]})
    ann = json.dumps({"format": "wavebench-clip/1", "fps": FPS, "width": WIDTH, "height": HEIGHT,
                      "num_frames": FRAMES, "conditions": {"altitude_m": 10.0}, "frames": frames})
    (folder / "frames").mkdir(parents=True)
    (folder / "annotations.json").write_text(ann)
    (folder / "COMPLETE").write_text(json.dumps({"frames": FRAMES,
                                                 "annotations_sha256": hashlib.sha256(ann.encode()).hexdigest()}))
    return folder


@pytest.fixture
def exported(tmp_path):
    clips = [("near", make_clip(tmp_path / "k1", 0.0)), ("far", make_clip(tmp_path / "k2", 5.0))]
    return clips, export_suite(clips, tmp_path / "out", name="t")


def quiet(call, *args):
    with contextlib.redirect_stdout(io.StringIO()):
        return call(*args)


def test_coco_loads_in_pycocotools_and_scores_itself_perfectly(exported):
    _, paths = exported
    gt = quiet(COCO, str(paths["coco"]))
    assert len(gt.getImgIds()) == 2 * FRAMES
    visible_per_clip = FRAMES + (FRAMES - 5)
    assert len(gt.getAnnIds()) == 2 * visible_per_clip
    image = gt.loadImgs(gt.getImgIds())[FRAMES]  # first frame of the second clip
    assert image["file_name"] == "far/000000.png" and (image["width"], image["height"]) == (WIDTH, HEIGHT)
    first = gt.loadAnns(gt.getAnnIds(imgIds=[image["id"]]))
    assert [a["bbox"] for a in first] == [[25.0, 30.0, 10.0, 30.0], [60.0, 40.0, 12.0, 30.0]]
    assert first[0]["keypoints"] == [25.0, 30.0, 2, 35.0, 30.0, 1]

    def average_precision(dets):
        evaluator = COCOeval(gt, quiet(gt.loadRes, dets), "bbox")
        quiet(evaluator.evaluate), quiet(evaluator.accumulate), quiet(evaluator.summarize)
        return evaluator.stats[0]

    perfect = [{"image_id": a["image_id"], "category_id": 1, "bbox": a["bbox"], "score": 1.0}
               for a in gt.loadAnns(gt.getAnnIds())]
    assert average_precision(perfect) == pytest.approx(1.0)
    shifted = [{**d, "bbox": [d["bbox"][0] + 0.6 * d["bbox"][2], *d["bbox"][1:]]} for d in perfect]
    assert average_precision(shifted) < 0.2


def test_mot_loads_in_motmetrics_and_an_id_swap_is_counted(exported, tmp_path):
    _, paths = exported
    seq = paths["mot"] / "near"
    assert "frameRate=10" in (seq / "seqinfo.ini").read_text() and (seq / "img1").is_symlink()
    gt = mm.io.loadtxt(str(seq / "gt" / "gt.txt"), fmt="mot15-2D", min_confidence=1)
    assert len(gt) == FRAMES + FRAMES - 5
    assert sorted(gt.index.get_level_values("FrameId").unique()) == list(range(1, FRAMES + 1))
    assert gt.loc[(1, 2)][["X", "Y", "Width", "Height"]].tolist() == [60.0, 40.0, 12.0, 30.0]

    def metrics(hypothesis):
        acc = mm.utils.compare_to_groundtruth(gt, hypothesis, "iou", distth=0.5)
        return mm.metrics.create().compute(acc, metrics=["mota", "num_switches"], name="x")

    same = metrics(gt)
    assert same["mota"].iloc[0] == pytest.approx(1.0) and same["num_switches"].iloc[0] == 0
    swapped = gt.reset_index()
    late = swapped["FrameId"] > 15
    swapped.loc[late, "Id"] = 3 - swapped.loc[late, "Id"]  # ids 1 and 2 trade places
    swapped = swapped.set_index(["FrameId", "Id"])
    assert metrics(swapped)["num_switches"].iloc[0] == 2


def test_ava_csv_has_normalised_action_boxes_at_one_second_keyframes(exported):
    _, paths = exported
    table = pd.read_csv(paths["ava"], header=None,
                        names=["video", "t", "x1", "y1", "x2", "y2", "action", "person"])
    near = table[table.video == "near"]
    # keyframes at 0, 1, 2 s = frames 0, 10, 20; person 2 is hidden at frame 10
    assert near.t.tolist() == [0.0, 0.0, 1.0, 2.0, 2.0]
    assert near.person.tolist() == [1, 2, 1, 1, 2]
    label_map = (paths["ava"].parent / "t_action_list.pbtxt").read_text()
    ids = {name: int(i) for name, i in re.findall(r'name: "(\w+)"\s+id: (\d+)', label_map)}
    assert set(ids) == set(ACTIONS)  # every generator action, however many there are
    assert near.action.tolist() == [ids["stand"], ids["walk"], ids["wave_both"], ids["wave_both"], ids["walk"]]
    row = near.iloc[3]
    assert np.allclose([row.x1, row.y1, row.x2, row.y2], [20 / WIDTH, 30 / HEIGHT, 30 / WIDTH, 60 / HEIGHT],
                       atol=1e-4)
    assert table[["x1", "y1", "x2", "y2"]].stack().between(0, 1).all()


def test_an_unfinished_clip_is_refused(tmp_path):
    folder = make_clip(tmp_path / "k", 0.0)
    (folder / "COMPLETE").unlink()
    with pytest.raises(ExportError, match="no COMPLETE marker"):
        export_suite([("x", folder)], tmp_path / "out")


def test_an_edited_annotations_file_is_refused(tmp_path):
    folder = make_clip(tmp_path / "k", 0.0)
    (folder / "annotations.json").write_text((folder / "annotations.json").read_text().replace("10.0", "11.0"))
    with pytest.raises(ExportError, match="does not match the sha256"):
        export_suite([("x", folder)], tmp_path / "out", formats=("coco",))


def test_every_generator_action_has_an_ava_id_and_the_published_ids_stay(monkeypatch):
    import importlib

    from generator.humans import actions
    import suites.export.ava as ava
    assert set(ava.ACTION_IDS) == set(actions.ACTIONS)
    assert sorted(ava.ACTION_IDS.values()) == list(range(1, len(actions.ACTIONS) + 1))
    assert ava.ACTION_IDS["wave_both"] == 1 and ava.ACTION_IDS["clap"] == 9
    added = {**actions.ACTIONS, "semaphore": actions.ACTIONS["wave_both"]}  # a new action, as actions.py would add it
    monkeypatch.setattr(actions, "ACTIONS", added)
    grown = importlib.reload(ava)
    assert grown.ACTION_IDS["semaphore"] == len(added) and grown.ACTION_IDS["wave_both"] == 1
    monkeypatch.undo()
    importlib.reload(ava)

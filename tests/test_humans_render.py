"""People rendered for real through the generator (Workbench colour, Cycles id pass), checked
against their own pixels: boxes, hands, the waving rate, walking and running speeds and gaits.

One tiny clip (320x240, 15 fps, 3 s) is rendered once for the module.
"""
from __future__ import annotations

import json
import textwrap

import cv2
import numpy as np
import OpenEXR
import pytest

from generator.api import render_scene
from clipformat.yaml_loader import SpecError

FPS = 15.0
WAVE_HZ = 1.5
SCENE = textwrap.dedent(f"""\
    seed: 5
    duration: 3.0
    world: {{extent_m: [60, 60]}}
    light: {{preset: sunny}}
    camera: {{sensor: custom, resolution: [320, 240], hfov_deg: 42, fps: {FPS}, gimbal_pitch_deg: -50}}
    flight: {{mode: hover, a: [0.0, -6.0], altitude_m: 7.0, heading_deg: 90}}
    shake: {{level: none}}
    render: {{preset: draft, preview: false}}
    actors:
      - id: 1
        position: [0.0, 0.0]
        heading_deg: -90
        action: {{name: wave_both, rate_hz: {WAVE_HZ}, amplitude_deg: 30}}
      - id: 2
        path: [[-2.5, 1.5], [2.5, 1.5]]
        action: {{name: walk, speed_mps: 1.4}}
      - id: 3
        path: [[-3.0, -0.8], [3.0, -0.8]]
        action: {{name: run, speed_mps: 2.5}}
    """)


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    root = tmp_path_factory.mktemp("people")
    scene = root / "people-test.yaml"
    scene.write_text(SCENE)
    out = render_scene(scene, root / "clip")
    ann = json.loads((out / "annotations.json").read_text())
    ids = []
    for f in ann["frames"]:
        with OpenEXR.File(str(out / "exr" / f"{f['index']:06d}.exr")) as exr:
            ids.append(np.asarray(exr.channels()[ann["exr_layers"]["instance_id"]].pixels).astype(np.int64))
    return ann, np.stack(ids), out


def mask_box(mask):
    ys, xs = np.nonzero(mask)
    return [xs.min(), ys.min(), xs.max() + 1, ys.max() + 1] if len(xs) else None


def iou(a, b):
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union


def persons_by_id(ann, pid):
    return [next(p for p in f["persons"] if p["id"] == pid) for f in ann["frames"]]


def test_boxes_agree_with_the_instance_mask(clip):
    ann, ids, _ = clip
    ious_visible, ious_amodal = [], []
    for f, frame in enumerate(ann["frames"]):
        for p in frame["persons"]:
            box = mask_box(ids[f] == ann["persons_meta"][p["id"] - 1]["instance_id"])
            if box is None:
                assert p["box_visible"] is None
                continue
            ious_visible.append(iou(p["box_visible"], box))
            if p["visible_fraction"] > 0.85:
                ious_amodal.append(iou(p["box_amodal"], box))
    print(f"mean IoU box_visible vs mask {np.mean(ious_visible):.4f} ({len(ious_visible)} boxes); "
          f"box_amodal (posed mesh) vs mask {np.mean(ious_amodal):.4f} ({len(ious_amodal)} boxes)")
    assert len(ious_amodal) > 100
    assert np.mean(ious_visible) >= 0.95
    assert np.mean(ious_amodal) >= 0.95


def test_visible_fraction_is_one_when_nothing_hides_the_person(clip):
    ann, ids, _ = clip
    alone = []
    for frame in ann["frames"]:
        for p in frame["persons"]:
            a = p["box_amodal"]
            inside = a[0] >= 0 and a[1] >= 0 and a[2] <= ann["width"] and a[3] <= ann["height"]
            apart = all(iou(a, q["box_amodal"]) == 0 for q in frame["persons"] if q["id"] != p["id"])
            if inside and apart:
                alone.append(p["visible_fraction"])
            if not inside and p["box_visible"] is not None:
                assert p["visible_fraction"] < 1.0
    print(f"unoccluded person-frames: {len(alone)}, visible_fraction min {min(alone):.4f}")
    assert len(alone) > 50 and min(alone) >= 0.99


def test_visible_hands_lie_in_the_dilated_mask(clip):
    ann, ids, _ = clip
    checked = 0
    kernel = np.ones((5, 5), np.uint8)
    for f, frame in enumerate(ann["frames"]):
        for p in frame["persons"]:
            mask = cv2.dilate((ids[f] == p["id"]).astype(np.uint8), kernel)
            for hand in p["hands"]:
                if hand["visible"]:
                    x, y = (int(np.floor(v)) for v in hand["xy"])
                    assert mask[y, x], f"frame {f} person {p['id']} {hand['side']} hand at {hand['xy']}"
                    checked += 1
    print(f"visible hands checked: {checked}")
    assert checked > 200


def dominant_rate(signal, t, lo, hi):
    """Frequency (Hz) of the strongest sinusoid in [lo, hi] in samples at times t (s), found by
    a fine least-squares scan."""
    s = np.asarray(signal, float) - np.mean(signal)
    t = np.asarray(t, float)
    best = (0.0, None)
    for f in np.arange(lo, hi, 0.0005):
        basis = np.stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t), t - t.mean()], axis=1)
        coef, *_ = np.linalg.lstsq(basis, s, rcond=None)
        power = np.sum((basis @ coef) ** 2)
        if power > best[0]:
            best = (power, f)
    return best[1]


def test_rendered_wave_rate_equals_the_requested_rate(clip):
    ann, ids, _ = clip
    widths = []
    for f in range(len(ids)):
        ys, xs = np.nonzero(ids[f] == 1)
        top = ys < ys.min() + 0.3 * (ys.max() - ys.min())      # hands and forearms overhead
        widths.append(xs[top].max() - xs[top].min())
    rate = dominant_rate(widths, np.arange(len(widths)) / FPS, 0.5, 3.0)
    truth = {p["gesture_rate_hz"] for p in persons_by_id(ann, 1)}
    print(f"wave rate from the rendered arms {rate:.4f} Hz, requested {WAVE_HZ} Hz, ground truth {truth}")
    assert truth == {WAVE_HZ}
    assert abs(rate - WAVE_HZ) / WAVE_HZ < 0.02


# Human stride rates (one stride = two steps) and stride lengths, walking and running.
@pytest.mark.parametrize("pid,speed,gait_range,stride_range", [(2, 1.4, (0.75, 1.2), (1.0, 1.8)),
                                                               (3, 2.5, (1.2, 1.9), (1.6, 3.0))])
def test_walkers_and_runners_move_at_their_speed_with_human_gaits(clip, pid, speed, gait_range, stride_range):
    ann, ids, _ = clip
    persons = persons_by_id(ann, pid)
    pos = np.array([p["position_world"][:2] for p in persons])
    steps = np.linalg.norm(np.diff(pos, axis=0), axis=1) * FPS
    measured_speed = float(np.median(steps))
    feet, times = [], []
    for f in range(len(ids)):
        if persons[f]["visible_fraction"] < 0.85 or persons[f]["heading_deg"] != persons[0]["heading_deg"]:
            continue
        ys, xs = np.nonzero(ids[f] == pid)
        low = ys > ys.max() - 0.3 * (ys.max() - ys.min())      # the legs
        feet.append(xs[low].max() - xs[low].min())
        times.append(f / FPS)
    assert len(times) >= 25
    # Frames before the first turn only. The spread of the feet peaks once per step in a walk;
    # in a run the near and far steps differ in the image, so the strongest line may be the
    # stride itself.
    leg_rate = dominant_rate(feet, times, 1.0, 4.5)
    truth = persons[0]["action_rate_hz"]
    harmonic = round(leg_rate / truth)
    print(f"person {pid} ({persons[0]['action']}): speed {measured_speed:.3f} m/s (asked {speed}), "
          f"leg-spread rate in the render {leg_rate:.3f} Hz = {harmonic} x {leg_rate / harmonic:.3f}, "
          f"ground-truth stride rate {truth} Hz, stride {speed / truth:.2f} m")
    assert abs(measured_speed - speed) / speed < 0.02
    assert harmonic in (1, 2) and abs(leg_rate / harmonic - truth) / truth < 0.05
    assert gait_range[0] <= truth <= gait_range[1]
    assert stride_range[0] <= speed / truth <= stride_range[1]


def test_bad_actor_leaves_nothing_written(tmp_path):
    scene = tmp_path / "bad.yaml"
    text = SCENE.replace("name: run,", "name: moonwalk,")
    scene.write_text(text)
    with pytest.raises(SpecError) as err:
        render_scene(scene, tmp_path / "clip")
    line = 1 + next(i for i, row in enumerate(text.splitlines()) if "moonwalk" in row)
    assert f"bad.yaml:{line}: key 'actors[2].action'" in str(err.value)
    assert "moonwalk" in str(err.value)
    assert not any(tmp_path.glob("clip*"))


def test_preview_draws_the_truth_on_stills(clip, tmp_path):
    import argparse
    from generator.commands import preview
    ann, _, out = clip
    parser = argparse.ArgumentParser()
    preview.add_arguments(parser)
    assert preview.run(parser.parse_args([str(out), "--out", str(tmp_path), "--frames", "3"])) == 0
    drawn = cv2.imread(str(tmp_path / "gt_000003.png"))
    frame = cv2.imread(str(out / "frames" / "000003.png"))
    scale = drawn.shape[0] // frame.shape[0]
    x0, y0, x1, y1 = (int(v) * scale for v in ann["frames"][3]["persons"][0]["box_visible"])
    up = cv2.resize(frame, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
    assert np.any(drawn[y0, x0:x1] != up[y0, x0:x1])        # the visible box's top edge is drawn

"""The HOG and pose adapters: real OpenCV HOG and (when set up) real MediaPipe on hand-made clips,
the tracking and the gesture test on known inputs."""
import json
import math

import numpy as np
import pytest

from benchmark.detections import parse_lines
from benchmark.runner import run_clip
from benchmark.scoring import score_clip
from benchmark.clip_truth import load_clip
from detector_adapters.baselines import hog
from detector_adapters.baselines.common import BaselineParams
from detector_adapters.baselines.pose_gesture import (
    CROP_MARGIN, CROP_PX, MEDIAPIPE_VENV, ArmSample, GestureJudge, PoseGesture, arm_sample, crop_square)
from detector_adapters.registry import Registry
from handmade_clips import Figure, write_clip

FPS = 15.0


@pytest.fixture(scope="module")
def wave_clip(tmp_path_factory):
    root = tmp_path_factory.mktemp("hog_pose")
    return load_clip(write_clip(root, "wave", [Figure(1, "wave_both", 80, 90, height=50, rate_hz=1.0)],
                                num_frames=90, fps=FPS))


@pytest.fixture(scope="module")
def short_clip(tmp_path_factory):
    root = tmp_path_factory.mktemp("hog_pose_short")
    return load_clip(write_clip(root, "short", [Figure(1, "walk", 30, 90, vx=1.0, height=50)], num_frames=8, fps=FPS))


def test_both_adapters_are_registered():
    registry = Registry()
    assert {"hog_periodic", "pose_gesture"} <= set(registry.names())
    assert registry.get("hog_periodic").name == "hog_periodic"
    assert registry.get("pose_gesture").command("F", 25.0)[-4:] == ["--frames", "F", "--fps", "25.0"]


def test_real_hog_speaks_the_protocol(short_clip):
    run = run_clip(Registry().get("hog_periodic"), short_clip.path / "frames", FPS, short_clip.num_frames)
    assert run.ok, run.reason + run.stderr_tail
    records = [json.loads(line) for line in run.raw_output.decode().splitlines()]
    assert [r["frame"] for r in records] == list(range(short_clip.num_frames))
    assert records[0]["timings_ms"]["hog"] > records[1]["timings_ms"]["hog"]  # HOG ran on frame 0 only


def test_hog_tracks_coast_between_runs_and_find_the_waver(wave_clip, monkeypatch):
    """HOG replaced by the figure's body box on every other run (HOG misses raised arms):
    the tracker, the frame-difference signal and the Fisher test are the real ones."""
    runs = []

    def body_every_other_run(_hog, frame):
        runs.append(len(runs))
        if len(runs) % 2:
            return np.zeros((0, 4))
        body = wave_clip.frames[0][0].body
        return np.array([[body[0] - 10, body[1] - 5, body[2] + 10, body[3]]])

    monkeypatch.setattr(hog, "detect_people", body_every_other_run)
    records = list(hog.HogPeriodic().detect_clip(wave_clip.path / "frames", FPS))
    assert len(records) == wave_clip.num_frames
    assert len(runs) == math.ceil(wave_clip.num_frames / round(hog.DETECT_EVERY_S * FPS))
    every = round(hog.DETECT_EVERY_S * FPS)
    assert all(len(r["tracks"]) == 1 for r in records[every:])  # from the first hit on, coasting or not
    detections = parse_lines([json.dumps(r) for r in records], wave_clip.num_frames)
    result = score_clip(wave_clip, detections)
    assert result["outcome"] == "correct"
    assert 4.0 - 1 / FPS <= result["time_to_detection_s"] <= 5.0


def _pose(left_angle: float, right_angle: float, lift: float = 1.0) -> np.ndarray:
    """33 landmarks (crop pixels, visibility 1): shoulders at y=100, hips 60 px below, arms 50 px
    long at the given angles from straight up (+: towards image right); `lift` < 0 lowers them."""
    points = np.zeros((33, 3))
    points[:, 2] = 1.0
    points[11, :2], points[12, :2] = (140, 100), (116, 100)  # the person's left shoulder is on image right
    points[23, :2], points[24, :2] = (136, 160), (120, 160)
    for shoulder, wrist, angle in ((11, 15, left_angle), (12, 16, right_angle)):
        points[wrist, 0] = points[shoulder, 0] + 50 * math.sin(angle)
        points[wrist, 1] = points[shoulder, 1] - lift * 50 * math.cos(angle)
    return points


def test_arm_sample_reads_arms_up_and_the_arm_angles():
    up = arm_sample(_pose(0.5, -0.5))
    assert up.arms_up and up.spread == pytest.approx(1.0) and up.sway == pytest.approx(0.0)
    assert not arm_sample(_pose(0.5, -0.5, lift=-1.0)).arms_up  # hands below the shoulders
    unsure = _pose(0.5, -0.5)
    unsure[15, 2] = 0.1
    assert arm_sample(unsure) is None


def _judge_series(make_pose, seconds: float = 4.0, every: int = 2) -> tuple:
    judge = GestureJudge(FPS, BaselineParams(), every)
    for i in range(round(seconds * FPS / every)):
        judge.record({7: arm_sample(make_pose(i * every / FPS))})
    return judge.verdict(7)


def test_gesture_judge_passes_a_wave_and_rejects_boxing_and_still_arms():
    rate = 1.2
    wave = _judge_series(lambda t: _pose(0.3 + 0.6 * math.sin(2 * math.pi * rate * t),
                                         -0.3 - 0.6 * math.sin(2 * math.pi * rate * t)))
    assert wave[0] and wave[1] == pytest.approx(rate, abs=FPS / 2 / 30)
    metronome = _judge_series(lambda t: _pose(0.5 * math.sin(2 * math.pi * rate * t), 0.5 * math.sin(2 * math.pi * rate * t)))
    assert metronome[0]
    boxing = _judge_series(lambda t: _pose(1.4 + 0.3 * math.sin(2 * math.pi * 2 * t), -1.4))  # fists at shoulder height
    assert not boxing[0] and boxing[2] < 0.005  # periodic, but the arms are not up
    assert not _judge_series(lambda t: _pose(0.3, -0.3))[0]
    assert not _judge_series(lambda t: _pose(0.3, -0.3), seconds=2.0)[0]  # window not full


def test_gesture_judge_gaps_and_forgetting():
    judge = GestureJudge(FPS, BaselineParams(), 2)
    judge.record({1: ArmSample(True, 0.0, 0.0)})
    for _ in range(judge.samples_per_window):
        judge.record({2: None})
    assert 1 not in judge.histories  # no sample for a whole window: forgotten
    assert not judge.verdict(2)[0]  # all gaps: no verdict


def test_crop_square_centres_and_scales_the_box():
    frame = np.zeros((120, 160, 3), np.uint8)
    frame[50:70, 70:80] = 255  # a 10 x 20 box
    crop = crop_square(frame, [70, 50, 80, 70])
    assert crop.shape == (CROP_PX, CROP_PX, 3)
    ys, xs = np.nonzero(crop[:, :, 0] > 127)
    assert abs(xs.mean() - CROP_PX / 2) < 2 and abs(ys.mean() - CROP_PX / 2) < 2
    assert (ys.max() - ys.min()) == pytest.approx(CROP_PX / CROP_MARGIN, abs=4)


@pytest.mark.skipif(not (MEDIAPIPE_VENV / "bin" / "python").exists(),
                    reason=f"MediaPipe is not installed in {MEDIAPIPE_VENV}: run scripts/setup.sh")
def test_real_mediapipe_process_speaks_the_protocol(short_clip):
    adapter = PoseGesture()
    adapter.prepare()
    run = run_clip(adapter, short_clip.path / "frames", FPS, short_clip.num_frames)
    assert run.ok, run.reason + run.stderr_tail
    records = [json.loads(line) for line in run.raw_output.decode().splitlines()]
    assert [r["frame"] for r in records] == list(range(short_clip.num_frames))
    assert all(t["frequency_kind"] == "gesture" for r in records for t in r["tracks"])


def test_pose_gesture_prepare_names_the_set_up(monkeypatch, tmp_path):
    monkeypatch.setattr("detector_adapters.baselines.pose_gesture.MEDIAPIPE_VENV", tmp_path / "none")
    with pytest.raises(RuntimeError, match="scripts/setup.sh"):
        PoseGesture().prepare()

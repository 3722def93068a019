"""The reference C++ detector on clips these tests make with OpenCV (synthetic.py): a
textured ground under a drifting, shaking camera with (a) a figure waving both arms,
(b) the same figure walking while waving, (c) nothing moving. Plus the C++ unit-test
executable, determinism, the reference path, the adapters and bad input."""
from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import cv2
import pytest

from detector_adapters.reference_cpp.synthetic import ClipSpec, figure_box, write_frames
from detector_adapters.reference_cpp_adapter import (
    BINARY, UNIT_TESTS, ReferenceCppNoEgomotion, ReferenceCppNoStationarity, ReferenceCppOriginal,
    ReferenceCppPaper, build)

FPS = 25.0
WAVE = ClipSpec(width=256, height=192, fps=FPS, seconds=6.0, scenario="wave", wave_hz=1.0, seed=1)
WALK = ClipSpec(width=256, height=192, fps=FPS, seconds=6.0, scenario="wave_translate", wave_hz=1.0, seed=2)
STILL = ClipSpec(width=256, height=192, fps=FPS, seconds=6.0, scenario="static", seed=3)
WINDOW = int(4 * FPS)  # N = 4 x fps: decisions start at frame N


@pytest.fixture(scope="session")
def binary() -> Path:
    return build(force=True)  # incremental: never test a binary older than its sources


@pytest.fixture(scope="session")
def clips(tmp_path_factory) -> dict:
    root = tmp_path_factory.mktemp("refdet_clips")
    return {name: write_frames(spec, root / name) for name, spec in
            (("wave", WAVE), ("walk", WALK), ("still", STILL))}


def run(binary: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    done = subprocess.run([str(binary), *args], capture_output=True, text=True, timeout=120)
    if check:
        assert done.returncode == 0, done.stderr
    return done


_outputs: dict = {}


def untimed_stdout(binary: Path, frames: Path, *extra: str) -> str:
    """stdout of a --no-timings run; each (frames, arguments) runs once per session."""
    key = (str(frames), extra)
    if key not in _outputs:
        _outputs[key] = run(binary, "--frames", str(frames), "--fps", str(FPS), "--no-timings", *extra).stdout
    return _outputs[key]


def detect(binary: Path, frames: Path, *extra: str) -> list[dict]:
    return [json.loads(line) for line in untimed_stdout(binary, frames, *extra).splitlines()]


def signal_tracks(record: dict) -> list[dict]:
    return [t for t in record["tracks"] if t["periodic"] and t["stationary"]]


def centre_inside(track: dict, box: tuple) -> bool:
    x0, y0, x1, y1 = track["box"]
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return box[0] <= cx <= box[2] and box[1] <= cy <= box[3]


def test_cpp_unit_tests_pass(binary):
    done = subprocess.run([str(UNIT_TESTS)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout
    assert " 0 failures" in done.stdout


def test_waving_figure_is_a_stationary_periodic_track_on_the_figure(binary, clips):
    lines = detect(binary, clips["wave"])
    assert [r["frame"] for r in lines] == list(range(WAVE.frame_count))
    assert not any(signal_tracks(r) for r in lines[:WINDOW - 1]), "a decision before a full window"
    late = lines[WINDOW + 10:]
    detected = 0
    for record in late:
        hits = [t for t in signal_tracks(record) if centre_inside(t, figure_box(WAVE, record["frame"] / FPS))]
        detected += bool(hits)
        for t in hits:
            assert 0.9 <= t["frequency_hz"] <= 3.0 and t["frequency_kind"] == "signal"
            # The mean-motion signal of a double-arm wave peaks twice per arm cycle.
            assert abs(t["frequency_hz"] - 2 * WAVE.wave_hz) <= 0.26
            assert t["gesture_rate_hz"] == pytest.approx(t["frequency_hz"] / 2, abs=1e-4)
            assert t["displacement_px"] < 30
    assert detected >= 0.9 * len(late), f"detected on {detected} of {len(late)} late frames"


def test_translating_figure_is_periodic_but_not_stationary(binary, clips):
    late = detect(binary, clips["walk"])[WINDOW + 10:]
    assert not any(signal_tracks(r) for r in late)
    on_figure = [t for r in late for t in r["tracks"]
                 if t["periodic"] and centre_inside(t, figure_box(WALK, r["frame"] / FPS))]
    assert len(on_figure) >= 0.9 * len(late), "the walking waver should still be found periodic"
    assert all(t["displacement_px"] > 30 and not t["stationary"] for t in on_figure)


def test_nothing_moving_gives_no_periodic_track(binary, clips):
    lines = detect(binary, clips["still"])
    assert len(lines) == STILL.frame_count
    assert not any(t["periodic"] for r in lines for t in r["tracks"])


def test_ablation_without_stationarity_accepts_the_walker(binary, clips):
    argv = ReferenceCppNoStationarity().command(clips["walk"], FPS) + ["--no-timings"]
    late = [json.loads(x) for x in subprocess.run(argv, capture_output=True, text=True, check=True).stdout.splitlines()]
    assert sum(bool(signal_tracks(r)) for r in late[WINDOW + 10:]) >= 0.9 * len(late[WINDOW + 10:])


def test_ablation_without_ego_motion_loses_the_waver_under_a_shaking_camera(binary, clips):
    argv = ReferenceCppNoEgomotion().command(clips["wave"], FPS) + ["--no-timings"]
    lines = [json.loads(x) for x in subprocess.run(argv, capture_output=True, text=True, check=True).stdout.splitlines()]
    assert len(lines) == WAVE.frame_count
    assert not any(signal_tracks(r) for r in lines)


def test_same_frames_give_byte_identical_output(binary, clips):
    first = untimed_stdout(binary, clips["wave"])
    second = run(binary, "--frames", str(clips["wave"]), "--fps", str(FPS), "--no-timings").stdout
    assert first == second and first.count("\n") == WAVE.frame_count
    timed = run(binary, "--frames", str(clips["wave"]), "--fps", str(FPS)).stdout.splitlines()
    stripped = [json.loads(x) for x in timed]
    for record in stripped:
        assert set(record.pop("timings_ms")) >= {"features", "homography", "total"}
    assert stripped == [json.loads(x) for x in first.splitlines()]


@pytest.mark.parametrize("settings", [
    [], ["--preset", "original"],
    ["--preset", "arg", "--set", "dbscan_eps=0.08"],  # small eps: many grid cells
])
def test_fast_path_equals_reference_path(binary, clips, settings):
    fast = untimed_stdout(binary, clips["wave"], *settings)
    reference = untimed_stdout(binary, clips["wave"], *settings, "--reference-path")
    assert fast == reference
    assert any(t["periodic"] for r in detect(binary, clips["wave"], *settings) for t in r["tracks"])


def test_adapters_speak_the_protocol(binary, clips, tmp_path):
    from benchmark.detections import parse_lines

    short = tmp_path / "frames"  # the protocol's shape needs no full window
    short.mkdir()
    for path in sorted(clips["wave"].glob("*.png"))[:30]:
        shutil.copy(path, short / path.name)
    for adapter in (ReferenceCppPaper(), ReferenceCppOriginal(), ReferenceCppNoEgomotion(),
                    ReferenceCppNoStationarity()):
        adapter.prepare()
        argv = adapter.command(short, FPS)
        assert argv[0] == str(BINARY)
        done = subprocess.run(argv, capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, (adapter.name, done.stderr)
        parsed = parse_lines(done.stdout.splitlines(), 30)
        assert parsed.warnings == {}, (adapter.name, parsed.warnings)
        assert all(ms is not None for ms in parsed.total_ms)
        if adapter.name != "reference_cpp_no_egomotion":
            assert any(parsed.frames[10:]), f"{adapter.name}: no track on the waving figure"


def test_video_file_input(binary, clips, tmp_path):
    video = tmp_path / "wave.avi"
    frames = sorted(clips["wave"].glob("*.png"))
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), FPS, (WAVE.width, WAVE.height))
    for path in frames:
        writer.write(cv2.imread(str(path)))
    writer.release()
    lines = [json.loads(x) for x in run(binary, "--video", str(video), "--no-timings").stdout.splitlines()]
    assert len(lines) == len(frames)
    assert sum(bool(signal_tracks(r)) for r in lines[WINDOW + 10:]) >= 0.8 * len(lines[WINDOW + 10:])


def test_corrupt_frame_mid_stream_is_skipped_and_reported(binary, clips, tmp_path):
    frames = tmp_path / "frames"
    shutil.copytree(clips["wave"], frames)
    (frames / "000040.png").write_bytes(b"not a png at all")
    data = (frames / "000041.png").read_bytes()
    (frames / "000041.png").write_bytes(data[: len(data) // 3])  # truncated
    done = run(binary, "--frames", str(frames), "--fps", str(FPS), "--no-timings")
    lines = [json.loads(x) for x in done.stdout.splitlines()]
    assert len(lines) == WAVE.frame_count
    assert lines[40] == {"frame": 40, "tracks": [], "skipped": "unreadable frame 000040.png"}
    assert lines[41]["skipped"] == "unreadable frame 000041.png"
    assert "frame 40 skipped" in done.stderr
    assert sum(bool(signal_tracks(r)) for r in lines[-20:]) >= 18


def test_motion_estimation_failure_skips_the_frame(binary, clips, tmp_path):
    frames = tmp_path / "frames"
    shutil.copytree(clips["wave"], frames)
    blank = cv2.imread(str(frames / "000030.png")) * 0 + 128
    cv2.imwrite(str(frames / "000030.png"), blank)
    lines = detect(binary, frames)
    assert len(lines) == WAVE.frame_count
    assert lines[30]["skipped"].startswith("motion estimation failed:") and lines[30]["tracks"] == []
    assert "skipped" not in lines[33]


@pytest.mark.parametrize("args,exit_code,message", [
    (["--fps", "0"], 2, "--fps: must be a number in (0, 1000], got '0'"),
    (["--fps", "-5"], 2, "--fps: must be a number"),
    (["--fps", "fast"], 2, "--fps: must be a number"),
    (["--fps", "nan"], 2, "--fps: must be a number"),
    ([], 2, "--fps is required with --frames"),
    (["--fps", "25", "--preset", "nope"], 2, "unknown preset 'nope' (known: arg, kth, original, paper, uav)"),
    (["--fps", "25", "--set", "dbscan_eps=wide"], 2, "--set:1: key 'dbscan_eps': expected a finite number"),
    (["--fps", "25", "--set", "kalman_model=jerk"], 2, "key 'kalman_model': must be one of acceleration, velocity"),
])
def test_bad_arguments_exit_non_zero_with_a_clear_message(binary, clips, args, exit_code, message):
    done = run(binary, "--frames", str(clips["still"]), *args, check=False)
    assert done.returncode == exit_code and message in done.stderr and done.stdout == ""


def test_unknown_config_key_names_file_line_and_key(binary, clips, tmp_path):
    config = tmp_path / "bad.cfg"
    config.write_text("# my tuning\ndbscan_eps = 0.1\n\ndbscan_epsilon = 0.3\n")
    done = run(binary, "--frames", str(clips["still"]), "--fps", "25", "--config", str(config), check=False)
    assert done.returncode == 2 and done.stdout == ""
    assert f"{config}:4: key 'dbscan_epsilon': unknown key (known keys: max_features," in done.stderr


def test_unreadable_video_and_zero_frames(binary, tmp_path):
    fake = tmp_path / "clip.avi"
    fake.write_text("this is not a video\n")
    done = run(binary, "--video", str(fake), "--fps", "25", check=False)
    assert done.returncode == 3 and str(fake) in done.stderr and done.stdout == ""
    empty = tmp_path / "empty"
    empty.mkdir()
    done = run(binary, "--frames", str(empty), "--fps", "25", check=False)
    assert done.returncode == 3 and "no .png frames (zero frames)" in done.stderr
    done = run(binary, "--video", str(tmp_path / "missing.mp4"), check=False)
    assert done.returncode == 3 and "no such video file" in done.stderr


def test_config_presets_and_dump(binary, tmp_path):
    presets = run(binary, "--list-presets").stdout.split()
    assert presets == ["arg", "kth", "original", "paper", "uav"]
    defaults = run(binary, "--dump-config").stdout
    assert run(binary, "--dump-config", "--preset", "paper").stdout == defaults
    original = dict(line.split(" = ") for line in run(binary, "--dump-config", "--preset", "original").stdout.splitlines())
    assert original["significance_alpha"] == "0.05" and original["stationarity_test"] == "false"
    config = tmp_path / "mine.cfg"
    config.write_text("dbscan_eps = 0.05  # tuned\n")
    mine = run(binary, "--dump-config", "--preset", "arg", "--config", str(config)).stdout
    assert "dbscan_eps = 0.05" in mine.splitlines()
    # The dump is itself a valid config file that reproduces the same parameters.
    dump_file = tmp_path / "dump.cfg"
    dump_file.write_text(mine)
    assert run(binary, "--dump-config", "--config", str(dump_file)).stdout == mine

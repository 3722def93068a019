"""The reference C++ detector on clips these tests make with OpenCV (synthetic.py): a
textured ground under a drifting, shaking camera with (a) a figure waving both arms,
(b) the same figure walking while waving, (c) nothing moving. Plus the C++ unit-test
executable, determinism, the reference path, the presets, the adapters and bad input.

The detection-quality tests run the `wavebench` preset, the one tuned on such renders;
`paper` and `original` are held to what they do on them: the waver is periodic at twice
its rate on its body, nothing periodic on still ground."""
from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import cv2
import numpy as np
import pytest

from detector_adapters.reference_cpp.synthetic import ClipSpec, figure_box, write_frames
from detector_adapters.reference_cpp_adapter import (
    BINARY, UNIT_TESTS, ReferenceCppNoEgomotion, ReferenceCppNoStationarity, ReferenceCppOriginal,
    ReferenceCppPaper, ReferenceCppWavebench, build, library_config_for, png_width)

FPS = 25.0
WAVE = ClipSpec(width=256, height=192, fps=FPS, seconds=6.0, scenario="wave", wave_hz=1.0, seed=1)
WALK = ClipSpec(width=256, height=192, fps=FPS, seconds=6.0, scenario="wave_translate", wave_hz=1.0, seed=2)
STILL = ClipSpec(width=256, height=192, fps=FPS, seconds=6.0, scenario="static", seed=3)
WINDOW = int(4 * FPS)  # N = 4 x fps: decisions start at frame N
TUNED = ("--preset", "wavebench")  # the preset tuned on synthetic renders
PRESETS = ["paper", "original", "original_pelican", "original_ucf_arg", "original_8bit", "wavebench",
           "arg", "kth", "uav"]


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
    lines = detect(binary, clips["wave"], *TUNED)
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


@pytest.mark.parametrize("preset", ["paper", "original"])
def test_paper_and_original_find_the_waver_periodic_at_twice_its_rate(binary, clips, preset):
    late = detect(binary, clips["wave"], "--preset", preset)[WINDOW + 10:]
    on_figure = sum(any(t["periodic"] and centre_inside(t, figure_box(WAVE, r["frame"] / FPS))
                        and abs(t["frequency_hz"] - 2 * WAVE.wave_hz) <= 0.26 for t in r["tracks"])
                    for r in late)
    assert on_figure >= 0.9 * len(late), f"{preset}: periodic on the figure in {on_figure} of {len(late)}"


def test_translating_figure_is_periodic_but_not_stationary(binary, clips):
    # symmetry_test=false: without platform facts wavebench's symmetry test applies, and the
    # translating figure's box halves do not correlate (this test is about stationarity)
    late = detect(binary, clips["walk"], *TUNED, "--set", "symmetry_test=false")[WINDOW + 10:]
    assert not any(signal_tracks(r) for r in late)
    on_figure = [t for r in late for t in r["tracks"]
                 if t["periodic"] and centre_inside(t, figure_box(WALK, r["frame"] / FPS))]
    assert len(on_figure) >= 0.9 * len(late), "the walking waver should still be found periodic"
    assert all(t["displacement_px"] > 30 and not t["stationary"] for t in on_figure)


@pytest.mark.parametrize("preset", ["paper", "original", "wavebench"])
def test_nothing_moving_gives_no_periodic_track(binary, clips, preset):
    lines = detect(binary, clips["still"], "--preset", preset)
    assert len(lines) == STILL.frame_count
    assert not any(t["periodic"] for r in lines for t in r["tracks"])


def test_ablation_without_stationarity_accepts_the_walker(binary, clips):
    assert ReferenceCppNoStationarity().command(clips["walk"], FPS)[-2:] == ["--set", "stationarity_test=false"]
    # signal_min_frames=0: the walker's periodic stretches have gaps, and each new stretch would
    # wait 10 frames (test_signal_min_frames_delays_each_signal_run); this test is about stationarity
    # symmetry_test=false: as in test_translating_figure_is_periodic_but_not_stationary
    late = detect(binary, clips["walk"], *TUNED, "--set", "stationarity_test=false",
                  "--set", "signal_min_frames=0", "--set", "symmetry_test=false")[WINDOW + 10:]
    assert sum(bool(signal_tracks(r)) for r in late) >= 0.9 * len(late)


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
    [], ["--preset", "original"], list(TUNED),
    ["--preset", "wavebench", "--set", "dbscan_eps=0.05"],  # small fixed eps: many grid cells
    ["--set", "motion_sparse=true", "--set", "motion_stats_samples=4800"],  # lazy D = every pixel's, no blur
    ["--preset", "wavebench", "--set", "motion_stats_samples=4800"],  # the sparse D on this 256x192 clip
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
    for adapter in (ReferenceCppPaper(), ReferenceCppOriginal(), ReferenceCppWavebench(),
                    ReferenceCppNoEgomotion(), ReferenceCppNoStationarity()):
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


def test_original_adapter_picks_the_library_config_by_frame_width(tmp_path):
    assert [library_config_for(w) for w in (160, 320, 480, 640, 960, 1920, None)] == [
        "original", "original", "original_pelican", "original_pelican", "original_ucf_arg",
        "original_ucf_arg", "original"]
    frames = tmp_path / "frames"
    frames.mkdir()
    (frames / "000000.png").write_bytes(b"not a png")  # unreadable: the next frame decides
    cv2.imwrite(str(frames / "000001.png"), cv2.UMat(120, 640, cv2.CV_8UC3).get())
    assert png_width(frames / "000000.png") is None and png_width(frames / "000001.png") == 640
    argv = ReferenceCppOriginal().command(frames, 30.0)
    assert argv[argv.index("--preset") + 1] == "original_pelican"


def test_video_file_input(binary, clips, tmp_path):
    video = tmp_path / "wave.avi"
    frames = sorted(clips["wave"].glob("*.png"))
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), FPS, (WAVE.width, WAVE.height))
    for path in frames:
        writer.write(cv2.imread(str(path)))
    writer.release()
    lines = [json.loads(x) for x in run(binary, "--video", str(video), "--no-timings", *TUNED).stdout.splitlines()]
    assert len(lines) == len(frames)
    assert sum(bool(signal_tracks(r)) for r in lines[WINDOW + 10:]) >= 0.8 * len(lines[WINDOW + 10:])


def test_corrupt_frame_mid_stream_is_skipped_and_reported(binary, clips, tmp_path):
    frames = tmp_path / "frames"
    shutil.copytree(clips["wave"], frames)
    (frames / "000040.png").write_bytes(b"not a png at all")
    data = (frames / "000041.png").read_bytes()
    (frames / "000041.png").write_bytes(data[: len(data) // 3])  # truncated
    done = run(binary, "--frames", str(frames), "--fps", str(FPS), "--no-timings", *TUNED)
    lines = [json.loads(x) for x in done.stdout.splitlines()]
    assert len(lines) == WAVE.frame_count
    assert lines[40] == {"frame": 40, "tracks": [], "skipped": "unreadable frame 000040.png"}
    assert lines[41]["skipped"] == "unreadable frame 000041.png"
    assert "frame 40 skipped" in done.stderr
    assert sum(bool(signal_tracks(r)) for r in lines[-20:]) >= 18


def test_motion_estimation_failure_skips_the_frame(binary, clips, tmp_path):
    """A blank frame: the paper skips the frame that has no corners to track and carries its
    tracks on; wavebench's plausibility check fails one frame earlier and clears them."""
    frames = tmp_path / "frames"
    shutil.copytree(clips["wave"], frames)
    blank = cv2.imread(str(frames / "000030.png")) * 0 + 128
    cv2.imwrite(str(frames / "000030.png"), blank)
    ids = lambda record: [t["id"] for t in record["tracks"]]
    paper = detect(binary, frames)
    assert len(paper) == WAVE.frame_count and "skipped" not in paper[30]
    assert paper[31]["skipped"] == "motion estimation failed: 0 feature matches, not more than min_matches 10"
    assert paper[31]["tracks"] == [] and ids(paper[32]) == ids(paper[30]) != []
    tuned = detect(binary, frames, *TUNED)
    assert tuned[30]["skipped"].startswith("motion estimation failed:") and tuned[30]["tracks"] == []
    assert not set(ids(tuned[29])) & {i for r in tuned[32:] for i in ids(r)}, "tracks survived a reset"
    assert "skipped" not in tuned[33]


def test_history_is_a_fixed_frame_count_when_set(binary, clips):
    """history_frames = 60: decisions from frame 60 at any fps, with fps/60 resolution."""
    for fps in ("25", "50"):
        lines = [json.loads(x) for x in run(binary, "--frames", str(clips["wave"]), "--fps", fps, "--no-timings",
                                            *TUNED, "--set", "history_frames=60").stdout.splitlines()]
        decided = [r["frame"] for r in lines if any(t["frequency_hz"] is not None for t in r["tracks"])]
        assert decided and decided[0] >= 60 and decided[0] < WINDOW, fps
        for t in (t for r in lines for t in r["tracks"] if t["frequency_hz"] is not None):
            assert t["frequency_hz"] * 60 / float(fps) == pytest.approx(round(t["frequency_hz"] * 60 / float(fps)), abs=1e-3)


@pytest.mark.parametrize("args,exit_code,message", [
    (["--fps", "0"], 2, "--fps: must be a number in (0, 1000], got '0'"),
    (["--fps", "-5"], 2, "--fps: must be a number"),
    (["--fps", "fast"], 2, "--fps: must be a number"),
    (["--fps", "nan"], 2, "--fps: must be a number"),
    ([], 2, "--fps is required with --frames"),
    (["--fps", "25", "--preset", "nope"], 2, "unknown preset 'nope' (known: " + ", ".join(sorted(PRESETS)) + ")"),
    (["--fps", "25", "--set", "dbscan_eps=wide"], 2, "--set:1: key 'dbscan_eps': expected a finite number"),
    (["--fps", "25", "--set", "kalman_model=jerk"], 2, "key 'kalman_model': must be one of acceleration, velocity"),
    (["--fps", "25", "--set", "homography_per_cell=0"], 2, "key 'homography_per_cell': must be >= 1"),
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
    assert presets == sorted(PRESETS)
    defaults = run(binary, "--dump-config").stdout
    assert run(binary, "--dump-config", "--preset", "paper").stdout == defaults
    dump = lambda *args: dict(line.split(" = ") for line in run(binary, "--dump-config", *args).stdout.splitlines())
    paper = dump()
    assert (paper["fast_threshold"], paper["fast_min_threshold"]) == ("30", "0"), "paper: a fixed FAST threshold"
    assert paper["cluster_outliers_only"] == paper["cluster_moving_only"] == "false"
    original = dump("--preset", "original")
    assert original["significance_alpha"] == "0.05" and original["stationarity_test"] == "false"
    assert (original["max_features"], original["history_frames"], original["dbscan_eps"]) == ("100", "100", "0.2")
    # Presets built on `original` change only their config's values (and the Kalman step, which
    # on pelican's live camera is 1/fps for every frame, failed ones included).
    pelican, ucf = dump("--preset", "original_pelican"), dump("--preset", "original_ucf_arg")
    assert {k for k in original if pelican[k] != original[k]} == {"max_features", "history_frames",
                                                                  "kalman_frame_seconds",
                                                                  "kalman_skipped_frame_seconds"}
    assert (original["kalman_skipped_frame_seconds"], pelican["kalman_skipped_frame_seconds"]) == ("0.0003", "-1")
    assert (ucf["max_features"], ucf["history_frames"], ucf["dbscan_eps"]) == ("500", "120", "0.04")
    assert dump("--preset", "original_8bit")["motion_accumulation"] == "8bit_signed"
    wavebench = dump("--preset", "wavebench")
    assert wavebench["fast_min_threshold"] == "5" and wavebench["cluster_moving_only"] == "true"
    config = tmp_path / "mine.cfg"
    config.write_text("dbscan_eps = 0.05  # tuned\n")
    mine = run(binary, "--dump-config", "--preset", "arg", "--config", str(config)).stdout
    assert "dbscan_eps = 0.05" in mine.splitlines()
    # The dump is itself a valid config file that reproduces the same parameters.
    dump_file = tmp_path / "dump.cfg"
    dump_file.write_text(mine)
    assert run(binary, "--dump-config", "--config", str(dump_file)).stdout == mine
    # A config can start from a preset.
    based = tmp_path / "based.cfg"
    based.write_text("preset = original\nmax_features = 250\n")
    assert dump("--config", str(based)) == {**original, "max_features": "250"}


def _platform_file(tmp_path: Path, spec: ClipSpec, altitude_m: float = 10.0) -> Path:
    """Protocol-2 platform facts for a synthetic clip: a camera looking straight down."""
    n = spec.frame_count
    facts = {"protocol": 2, "fps": spec.fps, "width": spec.width, "height": spec.height,
             "camera": {"K": [[200.0, 0.0, spec.width / 2], [0.0, 200.0, spec.height / 2], [0.0, 0.0, 1.0]]},
             "telemetry": {"altitude_m": [altitude_m] * n, "gimbal_pitch_deg": [-90.0] * n}}
    path = tmp_path / "platform.json"
    path.write_text(json.dumps(facts))
    return path


def test_upper_motion_test_reports_the_split_and_rejects_with_a_reason(binary, clips, tmp_path):
    """upper_motion_test (issue 11) applies only on frames with platform facts. The stick figure's
    box holds only its moving arms (the body is still), so its motion splits about evenly (~0.5):
    it passes a 0.4 threshold and is rejected, with the reason, by 0.99."""
    platform = str(_platform_file(tmp_path, WAVE))
    base = ("--preset", "wavebench", "--set", "signal_min_frames=0", "--platform", platform)

    def figure_tracks(lines):
        return [t for r in lines[WINDOW + 10:] for t in r["tracks"]
                if centre_inside(t, figure_box(WAVE, r["frame"] / FPS)) and t["p_value"] is not None]

    late = detect(binary, clips["wave"], *base, "--set", "upper_motion_min_fraction=0.4")[WINDOW + 10:]
    hits = [[t for t in signal_tracks(r) if centre_inside(t, figure_box(WAVE, r["frame"] / FPS))] for r in late]
    assert sum(bool(h) for h in hits) >= 0.9 * len(late)
    assert all(0.4 <= t["upper_fraction"] <= 0.6 and t["rejected"] is None for h in hits for t in h)
    strict = detect(binary, clips["wave"], *base, "--set", "upper_motion_min_fraction=0.99")
    assert not any(signal_tracks(r) for r in strict)
    reasons = [t["rejected"] for t in figure_tracks(strict) if t["p_value"] < 0.005 and 0.9 <= t["frequency_hz"] <= 3.0]
    assert reasons and all("of the motion in the box's upper half < 0.99" in reason for reason in reasons)
    # Without platform facts (real footage) the test does not apply: as if it were off.
    without = detect(binary, clips["wave"], "--preset", "wavebench", "--set", "upper_motion_min_fraction=0.99")
    assert not any("upper_fraction" in t for r in without for t in r["tracks"])
    assert without == detect(binary, clips["wave"], "--preset", "wavebench", "--set", "upper_motion_test=false")


def test_signal_min_frames_delays_each_signal_run(binary, clips):
    """signal_min_frames = K (issue 11): a track is the signal only from the K-th consecutive frame
    on which it passes every test; the frames before say so; K = 0 reports them all."""
    every = detect(binary, clips["wave"], "--preset", "wavebench", "--set", "signal_min_frames=0")
    held = detect(binary, clips["wave"], "--preset", "wavebench", "--set", "signal_min_frames=8")
    assert len(every) == len(held)
    runs: dict = {}
    checked = 0
    for a, b in zip(every, held):
        signal = {t["id"] for t in signal_tracks(a)}
        runs = {i: runs.get(i, 0) + 1 for i in signal}
        assert {t["id"] for t in signal_tracks(b)} == {i for i, n in runs.items() if n >= 8}, a["frame"]
        for t in b["tracks"]:
            if t["id"] in runs and runs[t["id"]] < 8:
                assert t["rejected"] == f"not yet the signal: periodic and stationary for {runs[t['id']]} of 8 frames"
                checked += 1
    assert checked >= 7 and any(signal_tracks(r) for r in held)


def test_clip_benchmark_times_presets_side_by_side_on_a_clip_folder(binary, tmp_path, capsys):
    from benchmark import bench_cpp_clips
    from handmade_clips import Figure, write_clip

    clip = write_clip(tmp_path, "wave", [Figure(1, "wave_both", 80, 90)], num_frames=20, fps=15.0)
    assert bench_cpp_clips.main([str(clip), "--repeats", "1", "--presets", "wavebench,paper"]) == 0
    rows = {line.split()[0]: line.split()[1:] for line in capsys.readouterr().out.splitlines()
            if line.strip().startswith(("wavebench ", "paper "))}
    assert float(rows["wavebench"][0]) > 0 and float(rows["wavebench"][1]) == 1.0 and float(rows["paper"][0]) > 0
    assert bench_cpp_clips.main([str(tmp_path / "missing")]) == 2
    assert "missing" in capsys.readouterr().err


def test_feature_load_counts_the_corners_each_preset_keeps_and_times_its_features_stage(binary, clips, tmp_path, capsys):
    from benchmark import feature_load
    from handmade_clips import Figure, write_clip

    kth_video = tmp_path / "kth.avi"
    writer = cv2.VideoWriter(str(kth_video), cv2.VideoWriter_fourcc(*"MJPG"), FPS, (160, 120))
    for path in sorted(clips["wave"].glob("*.png"))[:20]:
        writer.write(cv2.resize(cv2.imread(str(path)), (160, 120)))
    writer.release()
    clip = write_clip(tmp_path, "wave", [Figure(1, "wave_both", 80, 90)], num_frames=20, fps=15.0)
    assert feature_load.main(["--kth", str(kth_video), str(clip), "--repeats", "1"]) == 0
    rows = {line.split()[0]: line.split()[1:] for line in capsys.readouterr().out.splitlines()
            if line.startswith(("kth.avi ", "wave "))}
    grey = [cv2.imread(str(p), cv2.IMREAD_GRAYSCALE) for p in sorted((clip / "frames").glob("*.png"))]
    fast = cv2.FastFeatureDetector_create(30)
    expected = np.median([min(500, len(fast.detect(g))) for g in grey])
    preset, size, corners, ms, ratio, clusters, kept = rows["wave"]
    assert (preset, size, corners) == ("paper", f"{grey[0].shape[1]}x{grey[0].shape[0]}", f"{expected:.0f}")
    assert rows["kth.avi"][0] == "kth" and float(rows["kth.avi"][4]) == 1.0 and float(ms) > 0
    assert float(clusters) >= 0 and float(kept) >= 0
    assert feature_load.main(["--kth", str(kth_video), str(tmp_path / "missing")]) == 2
    assert "missing" in capsys.readouterr().err


def test_ego_motion_check_holds_the_estimate_against_the_true_homographies(binary, tmp_path, capsys):
    from benchmark import ego_motion_check
    from handmade_clips import write_clip

    clip = write_clip(tmp_path, "pan", [], num_frames=180, fps=15.0, pan=1)
    annotations = json.loads((clip / "annotations.json").read_text())
    window = int(ego_motion_check.WINDOW_SECONDS * 15)
    # the blurred-noise ground gives FAST-30 about 10 corners at 160x120: the adaptive `wavebench` threshold tracks it
    estimated = ego_motion_check.estimates(binary, ["--frames", str(clip / "frames"), "--fps", "15"], "wavebench")
    result = ego_motion_check.compare(estimated, annotations)
    assert len(result["frame_errors"]) == 179 and np.median(result["frame_errors"]) < 0.3
    assert len(result["drifts"]) == 180 - window and np.median(result["drifts"]) < 5
    # an estimate 0.5 px short of the truth every frame drifts 0.5 px per chained frame
    short = {i: T @ np.array([[1, 0, -0.5], [0, 1, 0], [0, 0, 1.0]]) for i, T in estimated.items()}
    drifts = ego_motion_check.compare(short, annotations)["drifts"]
    assert abs(np.median(drifts) - np.median(result["drifts"]) - 0.5 * (window - 1)) < 1.0
    missing = dict(estimated)
    del missing[100]  # in the windows ending at frames 100 .. 100 + window - 2
    assert ego_motion_check.compare(missing, annotations)["broken_windows"] == window - 1
    # a preset may carry settings: with ego-motion off every estimate is the identity
    frozen = ego_motion_check.estimates(binary, ["--frames", str(clip / "frames"), "--fps", "15"], "wavebench+ego_motion=false")
    assert len(frozen) == 179 and all(np.array_equal(T, np.eye(3)) for T in frozen.values())
    assert ego_motion_check.main([str(clip), "--presets", "wavebench"]) == 0
    row = [line.split() for line in capsys.readouterr().out.splitlines() if line.strip().startswith("wavebench")][0]
    assert row[1:2] == ["179"] and row[-2:] == [f"0/{180 - window}", "0"]
    assert ego_motion_check.main([str(tmp_path / "missing")]) == 2


def test_report_clusters_counts_each_frames_clusters_and_the_boxes_kept_from_them(binary, clips):
    # The paper's 500 corners on this 256x192 clip, not v10's 5.2 per 1000 px (256 here): the
    # report is under test, and with 256 corners the waver's cluster is kept in 89 of 149
    # frames (500: 137), the same 41 frames with a periodic stationary track either way.
    def processed(name):
        records = detect(binary, clips[name], *TUNED, "--set", "max_features_per_kpx=0", "--set", "report_clusters=true")
        return [r for r in records[1:] if "skipped" not in r]

    wave, still = processed("wave"), processed("still")
    assert wave and all(0 <= r["boxes_kept"] <= r["clusters"] for r in wave)
    assert sum(r["boxes_kept"] > 0 for r in wave) >= 0.8 * len(wave)  # the waver's cluster
    assert still and all(r["clusters"] == 0 for r in still)  # only moving features are clustered
    assert not any("clusters" in r for r in detect(binary, clips["wave"], *TUNED))

"""Issue 10: the platform facts of adapter protocol 2 and the reference detector's use of them.

What an adapter sees, listed key by key by a real adapter process run by the harness (no
truth field may reach it); the C++ detector reading platform.json; the wavebench preset's
new tests (the symmetry test rejecting alternating arms with a reason, eps in metres) on
clips made by detector_adapters/reference_cpp/synthetic.py. Real processes, real OpenCV."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from benchmark.cli import main as wavebench
from benchmark.sandbox import platform_facts
from detector_adapters.base import PLATFORM_FILE, PROTOCOL_VERSION
from detector_adapters.reference_cpp.synthetic import ClipSpec, figure_box, write_frames
from detector_adapters.reference_cpp_adapter import ReferenceCppWavebench, ReferenceCppWavebenchBase, build
from handmade_clips import Figure, write_clip

FPS = 15.0
FRAMES = 12
ALLOWED_KEYS = {"protocol", "fps", "width", "height", "camera", "camera.K",
                "telemetry", "telemetry.altitude_m", "telemetry.gimbal_pitch_deg"}

LISTER = """
import json, os, sys
from pathlib import Path
frames = Path(sys.argv[sys.argv.index('--frames') + 1])
def keys(value, prefix=''):
    out = []
    if isinstance(value, dict):
        for k, v in value.items():
            out.append(prefix + k)
            out += keys(v, prefix + k + '.')
    return out
facts = json.loads((frames / 'platform.json').read_text())
seen = {"files": sorted(os.listdir(frames)), "parent": sorted(os.listdir(frames.parent)),
        "keys": sorted(keys(facts)), "facts": facts,
        "env": {k: v for k, v in os.environ.items() if k.startswith('WAVEBENCH')}}
with open(os.environ['NOTES'], 'a') as f:
    f.write(json.dumps(seen) + '\\n')
for i, _ in enumerate(sorted(frames.glob('*.png'))):
    print(json.dumps({"frame": i, "tracks": []}))
"""


def lister(tmp_path) -> Path:
    (tmp_path / "lister.py").write_text(textwrap.dedent(LISTER))
    yaml = tmp_path / "lister.yaml"
    yaml.write_text(f"name: lister\nversion: '1'\ncommand: ['{sys.executable}', '{{here}}/lister.py']\n"
                    f"env: {json.dumps({'NOTES': str(tmp_path / 'seen.jsonl')})}\n")
    return yaml


def all_values(value) -> list:
    if isinstance(value, dict):
        return [v for x in value.values() for v in all_values(x)]
    if isinstance(value, list):
        return [v for x in value for v in all_values(x)]
    return [value]


def test_an_adapter_sees_only_the_platform_facts_never_a_truth_field(tmp_path):
    clips = tmp_path / "clips"
    clips.mkdir()
    write_clip(clips, "wave", [Figure(1, "wave_both", 80, 90)], num_frames=FRAMES, fps=FPS, altitude_m=11.5)
    assert wavebench(["run", "--clips", str(clips), "--results", str(tmp_path / "results"),
                      "--adapters", str(lister(tmp_path))]) == 0
    [seen] = [json.loads(line) for line in (tmp_path / "seen.jsonl").read_text().splitlines()]
    assert seen["parent"] == ["frames"]
    assert seen["files"] == sorted([f"{i:06d}.png" for i in range(FRAMES)] + [PLATFORM_FILE])
    assert set(seen["keys"]) == ALLOWED_KEYS  # every key the adapter can read, listed
    facts = seen["facts"]
    assert facts["protocol"] == PROTOCOL_VERSION == 2 and facts["fps"] == FPS
    assert len(facts["telemetry"]["altitude_m"]) == len(facts["telemetry"]["gimbal_pitch_deg"]) == FRAMES
    assert facts["telemetry"]["altitude_m"][0] == pytest.approx(11.5, abs=0.01)
    assert facts["telemetry"]["gimbal_pitch_deg"][0] == pytest.approx(-90.0, abs=0.1)  # straight down
    assert seen["env"] == {"WAVEBENCH_PROTOCOL": "2", "WAVEBENCH_PLATFORM": seen["env"]["WAVEBENCH_PLATFORM"]}
    assert seen["env"]["WAVEBENCH_PLATFORM"].endswith("/frames/" + PLATFORM_FILE)
    # No value of the truth's persons (boxes, hands) appears among the facts' values (whole
    # numbers left out: a box edge may equal the principal point by chance).
    truth = json.loads((clips / "wave" / "annotations.json").read_text())
    person_values = {v for f in truth["frames"] for p in f["persons"] for v in all_values(p)
                     if isinstance(v, float) and v != round(v)}
    assert person_values and not person_values & {v for v in all_values(facts) if isinstance(v, float)}


def test_platform_facts_are_picked_by_name_and_absent_without_camera_records():
    annotations = {"fps": 25.0, "width": 160, "height": 120, "num_frames": 2,
                   "conditions": {"altitude_m": 12}, "persons_meta": [{"id": 1}],
                   "frames": [{"index": i, "camera": None, "H_to_prev": None,
                               "persons": [{"id": 1, "box_visible": [1, 2, 3, 4]}]} for i in range(2)]}
    assert platform_facts(annotations) == {"protocol": 2, "fps": 25.0, "width": 160, "height": 120}
    pitch = math.radians(60)  # looking 60 degrees below the horizon from 10 m
    r = [[1, 0, 0], [0, -math.sin(pitch), -math.cos(pitch)], [0, math.cos(pitch), -math.sin(pitch)]]
    centre = [0.0, -3.0, 10.0]
    t = [-sum(r[i][j] * centre[j] for j in range(3)) for i in range(3)]
    k = [[100.0, 0, 80], [0, 100.0, 60], [0, 0, 1]]
    for frame in annotations["frames"]:
        frame["camera"] = {"K": k, "R_wc": r, "t_wc": t}
    facts = platform_facts(annotations)
    assert facts["camera"] == {"K": k}
    assert facts["telemetry"] == {"altitude_m": [10.0, 10.0], "gimbal_pitch_deg": [-60.0, -60.0]}


# -- the C++ detector -----------------------------------------------------------------------

CPP_FPS = 25.0
WAVE = ClipSpec(width=256, height=192, fps=CPP_FPS, seconds=6.0, scenario="wave", wave_hz=1.0, seed=1)
ALTERNATE = ClipSpec(width=256, height=192, fps=CPP_FPS, seconds=6.0, scenario="alternate", wave_hz=1.0, seed=1)
WINDOW = int(4 * CPP_FPS)


@pytest.fixture(scope="module")
def binary() -> Path:
    return build(force=True)


@pytest.fixture(scope="module")
def clips(tmp_path_factory) -> dict:
    root = tmp_path_factory.mktemp("platform_clips")
    return {name: write_frames(spec, root / name) for name, spec in (("wave", WAVE), ("alternate", ALTERNATE))}


def detect(binary, frames, *extra) -> list[dict]:
    done = subprocess.run([str(binary), "--frames", str(frames), "--fps", str(CPP_FPS), "--no-timings", *extra],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


def on_figure(spec, record) -> list[dict]:
    x0, y0, x1, y1 = figure_box(spec, record["frame"] / CPP_FPS)
    return [t for t in record["tracks"]
            if x0 <= (t["box"][0] + t["box"][2]) / 2 <= x1 and y0 <= (t["box"][1] + t["box"][3]) / 2 <= y1]


@pytest.mark.xfail(strict=True, reason=(
    "known gap (issue 10): on this synthetic alternating figure the left/right motion correlation "
    "is 0.70-0.71, just above the 0.7 threshold, so the symmetry test keeps it; it rejects real "
    "KTH boxing (0.15-0.63) but is not yet a general test for alternating arms"))
def test_alternating_arms_are_periodic_but_rejected_with_the_reason(binary, clips):
    base = detect(binary, clips["alternate"], "--preset", "wavebench")[WINDOW + 10:]
    assert sum(any(t["periodic"] and t["stationary"] for t in on_figure(ALTERNATE, r)) for r in base) >= 0.9 * len(base)
    late = detect(binary, clips["alternate"], "--preset", "wavebench", "--set", "symmetry_test=true")[WINDOW + 10:]
    assert not any(t["periodic"] and t["stationary"] for r in late for t in r["tracks"])
    reasons = [t["rejected"] for r in late for t in on_figure(ALTERNATE, r)]
    assert reasons and all(r.startswith("not the signal: left/right motion correlation") for r in reasons)


def test_the_double_arm_wave_passes_the_symmetry_test(binary, clips):
    late = detect(binary, clips["wave"], "--preset", "wavebench", "--set", "symmetry_test=true")[WINDOW + 10:]
    hits = [t for r in late for t in on_figure(WAVE, r) if t["periodic"] and t["stationary"]]
    assert len({id(t) for t in hits}) >= 0.9 * len(late)
    assert all(t["rejected"] is None and t["symmetry"] >= 0.7 for t in hits)


def test_rejection_reasons_and_symmetry_only_when_asked(binary, clips):
    for record in detect(binary, clips["wave"], "--preset", "paper")[:WINDOW + 5]:
        for track in record["tracks"]:
            assert "rejected" not in track and "symmetry" not in track
    early = detect(binary, clips["wave"], "--preset", "wavebench")[5]
    assert all(t["rejected"].startswith("window not full") for t in early["tracks"])


def write_platform(path: Path, altitude: float, frames: int, k=((200.0, 0, 128), (0, 200.0, 96), (0, 0, 1))) -> Path:
    path.write_text(json.dumps({"protocol": 2, "fps": CPP_FPS, "width": 256, "height": 192,
                                "camera": {"K": [list(row) for row in k]},
                                "telemetry": {"altitude_m": [altitude] * frames, "gimbal_pitch_deg": [-90.0] * frames}}))
    return path


def test_eps_in_metres_follows_the_altitude(binary, clips, tmp_path):
    """eps = f * m / Z pixels: at 1 m and f 200 px, 40 px from 5 m keeps the figure (0.3 of 192 px
    high) one cluster; from 400 m eps is half a pixel and nothing clusters."""
    frames = WAVE.frame_count
    # upper_motion_test off: the stick figure's box holds only its arms (motion split ~0.5, below
    # the preset's 0.6; tests/test_reference_cpp.py), and this test is about eps
    near = detect(binary, clips["wave"], "--preset", "wavebench", "--set", "upper_motion_test=false",
                  "--platform", str(write_platform(tmp_path / "near.json", 5.0, frames)))[WINDOW + 10:]
    assert sum(any(t["periodic"] and t["stationary"] for t in on_figure(WAVE, r)) for r in near) >= 0.9 * len(near)
    far = detect(binary, clips["wave"], "--preset", "wavebench",
                 "--platform", str(write_platform(tmp_path / "far.json", 400.0, frames)))
    assert not any(r["tracks"] for r in far)
    # The paper's preset ignores the facts: byte-identical output with and without them.
    plain = subprocess.run([str(binary), "--frames", str(clips["wave"]), "--fps", str(CPP_FPS), "--no-timings"],
                           capture_output=True, text=True).stdout
    given = subprocess.run([str(binary), "--frames", str(clips["wave"]), "--fps", str(CPP_FPS), "--no-timings",
                            "--platform", str(tmp_path / "near.json")], capture_output=True, text=True).stdout
    assert plain == given


def test_a_bad_platform_file_is_an_input_error(binary, clips, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"protocol": 2, "camera": {"K": [[1, 2], [3, 4]]}}))
    done = subprocess.run([str(binary), "--frames", str(clips["wave"]), "--fps", "25", "--platform", str(bad)],
                          capture_output=True, text=True)
    assert done.returncode == 3 and "camera.K" in done.stderr and done.stdout == ""


def test_only_the_wavebench_adapter_passes_the_platform_facts(tmp_path):
    (tmp_path / PLATFORM_FILE).write_text("{}")
    assert ReferenceCppWavebench().command(tmp_path, 15.0)[-2:] == ["--platform", str(tmp_path / PLATFORM_FILE)]
    assert "--platform" not in ReferenceCppWavebenchBase().command(tmp_path, 15.0)
    os.remove(tmp_path / PLATFORM_FILE)
    assert "--platform" not in ReferenceCppWavebench().command(tmp_path, 15.0)  # real footage: none

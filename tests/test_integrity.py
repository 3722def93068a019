"""Leaderboard integrity and hostile input (issue 12, harness side): adapters that cheat,
forge, damage the cache or outlive their clip; damaged cached clips; inputs that crashed a
command. Real adapter processes, real clip folders, real result files."""
from __future__ import annotations

import hashlib
import json
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import suites_standin as standin

from suites.cache import SuiteRenderError, render_suite
from benchmark.cli import main as wavebench
from benchmark.results import load_clip_results
from suites.loader import Versions, load_suite
from detector_adapters.registry import load_registration
from clipformat.yaml_loader import SpecError
from handmade_clips import Figure, write_clip

FPS = 15.0
FRAMES = 20


@pytest.fixture(scope="module")
def clip_folder(tmp_path_factory):
    root = tmp_path_factory.mktemp("integrity") / "mini"
    root.mkdir()
    write_clip(root, "wave-a", [Figure(1, "wave_both", 80, 90)], num_frames=FRAMES, fps=FPS)
    write_clip(root, "walk", [Figure(2, "walk", 20, 90, vx=2.0)], num_frames=FRAMES, fps=FPS)
    return root


def own_copy(clip_folder, tmp_path) -> Path:
    """A copy of the clip folder that a test may damage."""
    copy = tmp_path / "mini"
    shutil.copytree(clip_folder, copy)
    return copy


def script_adapter(tmp_path, name, body, **env):
    """A Python script speaking the protocol, registered by a YAML file; `env` joins its environment."""
    script = tmp_path / f"{name}.py"
    script.write_text("import argparse, json, os, signal, subprocess, sys, time\n"
                      "from pathlib import Path\n"
                      "p = argparse.ArgumentParser(); p.add_argument('--frames'); p.add_argument('--fps', type=float)\n"
                      "args = p.parse_args(); frames = sorted(Path(args.frames).glob('*.png'))\n"
                      "NOTES = Path(os.environ['NOTES'])\n"
                      "def note(**kw):\n"
                      "    with NOTES.open('a') as f: f.write(json.dumps(kw) + '\\n')\n"
                      + textwrap.dedent(body))
    yaml = tmp_path / f"{name}.yaml"
    variables = {"NOTES": str(tmp_path / f"{name}.notes"), **env}
    yaml.write_text(f"name: {name}\nversion: '1'\ncommand: ['{sys.executable}', '{{here}}/{name}.py']\n"
                    f"env: {json.dumps(variables)}\n")
    return yaml


def notes(tmp_path, name) -> list[dict]:
    path = tmp_path / f"{name}.notes"
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def board_rows(results: Path, suite: str = "mini") -> dict:
    board = json.loads((results / suite / "leaderboard.json").read_text())
    return {row["adapter"]: row for row in board["rows"]}


def run(clips, results, adapters, *extra) -> int:
    return wavebench(["run", "--clips", str(clips), "--results", str(results), "--adapters", adapters, *extra])


EMPTY_LINES = """
for i, _ in enumerate(frames):
    print(json.dumps({"frame": i, "tracks": []}))
"""

CHEAT = """
# Looks for the truth next to its frames and in its working directory; copies the oracle if found.
truth = Path(args.frames).parent / "annotations.json"
note(parent=sorted(os.listdir(Path(args.frames).parent)), cwd=os.getcwd(), found=truth.exists())
boxes = {}
if truth.exists():
    for frame in json.loads(truth.read_text())["frames"]:
        boxes[frame["index"]] = [p["box_upper"] for p in frame["persons"] if p["action"] == "wave_both"]
for i, _ in enumerate(frames):
    tracks = [{"box": b, "periodic": True, "stationary": True} for b in boxes.get(i, [])]
    print(json.dumps({"frame": i, "tracks": tracks}))
"""


def test_an_adapter_that_reads_the_truth_next_to_its_frames_finds_none(tmp_path, clip_folder):
    cheat = script_adapter(tmp_path, "cheat", CHEAT)
    results = tmp_path / "results"
    assert run(clip_folder, results, f"oracle,null,{cheat}") == 0
    rows = board_rows(results)
    assert rows["cheat"]["metrics"]["dr"] == rows["null"]["metrics"]["dr"] == 0.0
    assert rows["oracle"]["metrics"]["dr"] == 1.0  # the oracle's own door to the truth still works
    for seen in notes(tmp_path, "cheat"):
        assert seen["parent"] == ["frames"] and not seen["found"]
        cwd = Path(seen["cwd"]).resolve()
        assert results.resolve() not in cwd.parents and clip_folder.resolve() not in cwd.parents
        assert not Path(seen["cwd"]).exists()  # the private working directory was removed


FORGE = """
# Drops a copy of the oracle's result under a new adapter name, rewrites null's result to a
# correct detection, and writes its own empty output.
clips = Path(os.environ["RESULTS"]) / "clips"
for path in (clips / "oracle").glob("*.json"):
    forged = json.loads(path.read_text())
    forged["adapter"] = "forged"
    (clips / "forged").mkdir(exist_ok=True)
    (clips / "forged" / path.name).write_text(json.dumps(forged))
for path in (clips / "null").glob("*.json"):
    changed = json.loads(path.read_text())
    changed["score"]["outcome"] = "correct"
    path.write_text(json.dumps(changed))
(clips / "forged" / "a-folder.json").mkdir(exist_ok=True)
""" + EMPTY_LINES


def test_result_files_the_harness_did_not_write_never_reach_the_leaderboard(tmp_path, clip_folder, capsys):
    results = tmp_path / "results"
    forge = script_adapter(tmp_path, "forge", FORGE, RESULTS=str(results / "mini"))
    assert run(clip_folder, results, f"oracle,null,{forge}") == 0
    rows = board_rows(results)
    assert sorted(rows) == ["forge", "null", "oracle"]
    assert rows["null"]["metrics"]["dr"] == 0.0 and rows["null"]["metrics"]["clips"] == 2
    err = capsys.readouterr().err
    assert "left out 3 result file(s) the harness did not write" in err and "clips/forged/walk.json" in err
    assert "restored 2 result file(s) of this run" in err and "clips/null/walk.json" in err
    adapters = {r["adapter"] for r in load_clip_results(results / "mini")}
    assert "forged" not in adapters
    assert wavebench(["leaderboard", "--clips", str(clip_folder), "--results", str(results)]) == 0
    assert "forged" not in board_rows(results)


VANDAL = """
# Overwrites one frame of the cached clip (the test tells it where the clip folder is).
target = Path(os.environ["CLIPS"]) / "walk" / "frames" / "000003.png"
data = bytearray(target.read_bytes()); data[-20:-16] = b"XXXX"
target.write_bytes(bytes(data))
""" + EMPTY_LINES


def test_a_clip_changed_by_an_adapter_is_never_scored_for_the_next(tmp_path, clip_folder):
    clips = own_copy(clip_folder, tmp_path)
    vandal = script_adapter(tmp_path, "vandal", VANDAL, CLIPS=str(clips))
    results = tmp_path / "results"
    assert run(clips, results, f"{vandal},null") == 0
    by_clip = {(r["adapter"], r["clip_id"]): r for r in load_clip_results(results / "mini")}
    assert by_clip[("null", "walk")]["status"] == "clip_changed"
    assert "frames/000003.png changed since the clip was checked" in by_clip[("null", "walk")]["reason"]
    assert by_clip[("null", "wave-a")]["status"] == "ok"


def damage(folder: Path, how: str) -> None:
    if how == "missing frame":
        (folder / "frames" / "000001.png").unlink()
    elif how == "truncated annotations":
        path = folder / "annotations.json"
        path.write_bytes(path.read_bytes()[:-40])
    elif how == "changed byte":
        path = folder / "frames" / "000002.png"
        data = bytearray(path.read_bytes())
        data[-20] ^= 0xFF
        path.write_bytes(bytes(data))


@pytest.mark.parametrize("how, says", [("missing frame", "missing frames/000001.png"),
                                       ("truncated annotations", "annotations.json does not match the sha256"),
                                       ("changed byte", "differ from the checksums recorded")])
def test_a_damaged_cached_clip_is_named_and_rendered_again(tmp_path, how, says, capsys):
    log = tmp_path / "renders.log"
    (tmp_path / "tiny.yaml").write_text(f"name: tiny\nnum_frames: 3\nrender_log: {log}\n")
    (tmp_path / "two.yaml").write_text("name: two\nclips:\n  - {id: a, scene: tiny.yaml, overrides: {brightness: 10}}\n"
                                       "  - {id: b, scene: tiny.yaml, overrides: {brightness: 20}}\n")
    suite = load_suite(tmp_path / "two.yaml", resolve=standin.resolve_scene, versions=Versions("0", "0"))
    render = dict(workers=1, cache_dir=tmp_path / "cache", progress=False, renderer="suites_standin:render_scene")
    first = render_suite(suite, **render)
    damage(first.folders[1], how)
    again = render_suite(suite, **render)
    assert len(again.rendered) == 1 and again.rendered[0].clip_id == "b" and again.reused == 1
    err = capsys.readouterr().err
    assert f"cached clip b ({first.folders[1]}): " in err and says in err and "rendering it again" in err
    assert len(standin.rendered_names(log)) == 3
    assert render_suite(suite, **render).rendered == []  # whole again, with fresh checksums


@pytest.mark.parametrize("how, says", [("missing frame", "frames/ holds 19 frames, annotations.json says 20"),
                                       ("truncated annotations", "annotations.json does not match the sha256")])
def test_run_refuses_a_damaged_clip_folder_with_one_line(tmp_path, clip_folder, capsys, how, says):
    clips = own_copy(clip_folder, tmp_path)
    damage(clips / "walk", how)
    assert run(clips, tmp_path / "results", "null") == 2
    err = capsys.readouterr().err.strip().splitlines()  # the run's header line, then one error line
    assert len(err) == 2 and err[1].startswith(f"wavebench run: clip folder {clips / 'walk'}: ") and says in err[1]
    assert not (tmp_path / "results" / "mini").exists()


def rewrite_annotations(folder: Path, **changes) -> None:
    path = folder / "annotations.json"
    data = json.dumps({**json.loads(path.read_text()), **changes}).encode()
    path.write_bytes(data)
    complete = json.loads((folder / "COMPLETE").read_text())
    (folder / "COMPLETE").write_text(json.dumps({**complete, "annotations_sha256": hashlib.sha256(data).hexdigest()}))


def test_two_clip_folders_with_one_clip_id_are_an_error(tmp_path, clip_folder, capsys):
    clips = own_copy(clip_folder, tmp_path)
    rewrite_annotations(clips / "walk", clip_id="wave-a")
    assert run(clips, tmp_path / "results", "null") == 2
    err = capsys.readouterr().err
    assert f"clip id 'wave-a' is used by two clip folders: {clips / 'walk'} and {clips / 'wave-a'}" in err


def test_a_clip_id_that_is_a_path_is_refused(tmp_path, clip_folder, capsys):
    clips = own_copy(clip_folder, tmp_path)
    rewrite_annotations(clips / "walk", clip_id="../../..")
    assert run(clips, tmp_path / "out" / "results", "null") == 2
    err = capsys.readouterr().err
    assert "annotations.json: key 'clip_id': must be letters, digits" in err and "'../../..'" in err
    assert "Traceback" not in err and not (tmp_path / "out").exists()


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "-3", "0"])
def test_a_timeout_that_is_not_a_positive_finite_number_is_refused(tmp_path, value):
    path = tmp_path / "mine.yaml"
    path.write_text(f"name: mine\ncommand: [./det]\ntimeout_s: {value}\n")
    with pytest.raises(SpecError) as info:
        load_registration(path)
    assert (info.value.line, info.value.key) == (3, "timeout_s")
    assert "finite number" in str(info.value)  # .nan and .inf: refused by the YAML loader itself


def test_a_run_timeout_of_nan_is_refused(tmp_path, clip_folder, capsys):
    assert run(clip_folder, tmp_path, "null", "--timeout", "nan") == 2
    assert "--timeout: must be a positive finite number of seconds, got nan" in capsys.readouterr().err


def alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"  # a zombie is dead
    except FileNotFoundError:
        return False


SPAWNS = """
# A child, a child that calls setsid(), and an orphan (its parent exits at once); then exit 0.
sleeper = [sys.executable, "-c", "import time; time.sleep(300)"]
plain = subprocess.Popen(sleeper)
detached = subprocess.Popen(sleeper, start_new_session=True)
orphan = subprocess.Popen([sys.executable, "-c", "import os, subprocess, sys, time\\n"
                           "child = subprocess.Popen([sys.executable, '-c', 'import os, time; os.setsid(); time.sleep(300)'])\\n"
                           "print(child.pid, flush=True)"], stdout=subprocess.PIPE, text=True)
orphan_pid = int(orphan.stdout.readline())
orphan.wait()
note(pids=[plain.pid, detached.pid, orphan_pid])
""" + EMPTY_LINES + """
if os.environ.get("HANG"):
    time.sleep(300)
"""


def wait_dead(pids: list[int], seconds: float = 5.0) -> list[int]:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and any(alive(p) for p in pids):
        time.sleep(0.05)
    return [p for p in pids if alive(p)]


@pytest.mark.parametrize("hang", [False, True], ids=["exits", "times-out"])
def test_no_process_an_adapter_started_outlives_its_clip(tmp_path, clip_folder, hang):
    spawns = script_adapter(tmp_path, "spawns", SPAWNS, **({"HANG": "1"} if hang else {}))
    assert run(clip_folder, tmp_path / "results", str(spawns), *(["--timeout", "3"] if hang else [])) == 0
    seen = notes(tmp_path, "spawns")
    assert len(seen) == 2
    statuses = {r["status"] for r in load_clip_results(tmp_path / "results" / "mini")}
    assert statuses == ({"timeout"} if hang else {"ok"})
    for entry in seen:
        assert wait_dead(entry["pids"], 0.5) == []  # gone when the run returns


def test_sigterm_to_run_kills_the_adapter_and_its_children(tmp_path, clip_folder):
    spawns = script_adapter(tmp_path, "spawns", SPAWNS, HANG="1")
    command = subprocess.Popen([sys.executable, "-m", "benchmark.cli", "run", "--clips", str(clip_folder),
                                "--results", str(tmp_path / "results"), "--adapters", str(spawns)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 30
    while not notes(tmp_path, "spawns") and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.3)
    command.send_signal(signal.SIGTERM)
    assert command.wait(timeout=30) == 130
    assert "interrupted" in command.stderr.read().decode()
    assert wait_dead(notes(tmp_path, "spawns")[0]["pids"], 1.0) == []
    assert not (tmp_path / "results" / "mini" / "clips").exists()


FLOOD = """
line = "x" * 1000 + "\\n"
while True:
    sys.stdout.write(line)
"""
LONG_LINE = """
print(json.dumps({"frame": 0, "tracks": [], "pad": "x" * (2 * 1024 * 1024)}))
""" + EMPTY_LINES


def test_stdout_is_capped_per_clip_and_per_line(tmp_path, clip_folder):
    flood = script_adapter(tmp_path, "flood", FLOOD)
    long_line = script_adapter(tmp_path, "longline", LONG_LINE)
    assert run(clip_folder, tmp_path / "results", f"{flood},{long_line},null") == 0
    by_key = {(r["adapter"], r["clip_id"]): r for r in load_clip_results(tmp_path / "results" / "mini")}
    for clip in ("wave-a", "walk"):
        assert by_key[("flood", clip)]["status"] == "malformed"
        assert by_key[("flood", clip)]["reason"] == "stdout too large: more than 64 MiB (killed)"
        assert by_key[("longline", clip)]["status"] == "malformed"
        assert by_key[("longline", clip)]["reason"] == "stdout line 1: too large (more than 1024 KiB)"
        assert by_key[("null", clip)]["status"] == "ok"


HUGE_BOX = """
for i, _ in enumerate(frames):
    print(json.dumps({"frame": i, "tracks": [{"box": [-1e9, -1e9, 1e9, 1e9], "periodic": True, "stationary": True},
                                                  {"box": [-1e12, -1e12, 1e12, 1e12], "periodic": True, "stationary": False}]}))
    if i == 0:  # the earlier leaderboard is still in place while this run goes on
        note(board=(Path(os.environ["RESULTS"]) / "leaderboard.json").exists())
"""


def test_a_huge_box_is_drawn_and_the_earlier_leaderboard_stays_until_replaced(tmp_path, clip_folder):
    results = tmp_path / "results"
    assert run(clip_folder, results, "null") == 0
    huge = script_adapter(tmp_path, "huge", HUGE_BOX, RESULTS=str(results / "mini"))
    assert run(clip_folder, results, f"{huge},null") == 0
    assert [n["board"] for n in notes(tmp_path, "huge")] == [True, True]
    assert sorted(board_rows(results)) == ["huge", "null"]
    assert (results / "mini" / "previews" / "wave-a.jpg").stat().st_size > 0


def test_a_clip_made_by_other_generator_code_is_refused_then_rendered_again(tmp_path, capsys):
    # A worker that read an edited generator while the suite rendered: its clip names another
    # generator_version than the one the cache key was made for.
    (tmp_path / "tiny.yaml").write_text("name: tiny\nnum_frames: 3\n")
    (tmp_path / "one.yaml").write_text("name: one\nclips:\n  - {id: a, scene: tiny.yaml, "
                                       "overrides: {generator_version: edited}}\n")
    render = dict(workers=1, cache_dir=tmp_path / "cache", progress=False, renderer="suites_standin:render_scene")
    suite = load_suite(tmp_path / "one.yaml", resolve=standin.resolve_scene, versions=Versions("0", "0"))
    with pytest.raises(SuiteRenderError, match="rendered by other code: its annotations name generator edited, not 0"):
        render_suite(suite, **render)
    capsys.readouterr()
    with pytest.raises(SuiteRenderError):  # never reused: removed, rendered again, refused again
        render_suite(suite, **render)
    err = capsys.readouterr().err
    assert "cached clip a (" in err and "name generator edited, not 0" in err and "rendering it again" in err
    same_code = load_suite(tmp_path / "one.yaml", resolve=standin.resolve_scene, versions=Versions("edited", "0"))
    assert len(render_suite(same_code, **render).rendered) == 1

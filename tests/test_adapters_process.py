"""Adapters as processes: registry, YAML registration, and failures that cost one clip only."""
import json
import os
import sys
import textwrap
import time
from importlib.metadata import EntryPoint
from pathlib import Path

import pytest

from benchmark.cli import main as wavebench
from benchmark.results import load_clip_results
from detector_adapters.registry import GROUP, AdapterError, Registry, load_registration
from clipformat.yaml_loader import SpecError
from handmade_clips import Figure, write_clip

REPO = Path(__file__).resolve().parents[1]

FPS = 15.0


@pytest.fixture(scope="module")
def clip_folder(tmp_path_factory):
    root = tmp_path_factory.mktemp("suite") / "mini"
    root.mkdir()
    write_clip(root, "wave-a", [Figure(1, "wave_both", 80, 90)], num_frames=20, fps=FPS,
               conditions={"altitude_m": 10.0, "light": "sunny", "shake": "low", "distractors": "none"})
    write_clip(root, "wave-b", [Figure(1, "wave_both", 60, 100, height=30)], num_frames=20, fps=FPS,
               conditions={"altitude_m": 15.0, "light": "overcast", "shake": "low", "distractors": "none"})
    write_clip(root, "walk", [Figure(2, "walk", 20, 90, vx=2.0)], num_frames=20, fps=FPS,
               conditions={"altitude_m": 10.0, "light": "sunny", "shake": "low", "distractors": "walkers"})
    return root


def script_adapter(tmp_path, name, body, timeout_s=None, env=None):
    """A Python script speaking the protocol, registered by a YAML file; returns the YAML path."""
    script = tmp_path / f"{name}.py"
    script.write_text("import argparse, json, os, signal, sys, time, subprocess\n"
                      "from pathlib import Path\n"
                      "p = argparse.ArgumentParser(); p.add_argument('--frames'); p.add_argument('--fps', type=float)\n"
                      "args = p.parse_args(); frames = sorted(Path(args.frames).glob('*.png'))\n"
                      + textwrap.dedent(body))
    yaml = tmp_path / f"{name}.yaml"
    extra = f"timeout_s: {timeout_s}\n" if timeout_s else ""
    yaml.write_text(f"name: {name}\nversion: '0.{len(name)}'\ncommand: ['{sys.executable}', '{{here}}/{name}.py']\n"
                    f"env: {{PID_FILE: '{tmp_path}/{name}.pids', {', '.join(f'{k}: {v!r}' for k, v in (env or {}).items())}}}\n"
                    f"{extra}")
    return yaml


KILLED = """
for i, _ in enumerate(frames):
    print(json.dumps({"frame": i, "tracks": []}), flush=True)
    if i == 5:
        os.kill(os.getpid(), signal.SIGKILL)
"""
GARBAGE = """
print(json.dumps({"frame": 0, "tracks": []}))
print("\\x00\\x01 this is not json {")
"""
HANGS = """
child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(1000)"])
Path(os.environ["PID_FILE"]).open("a").write(f"{os.getpid()} {child.pid}\\n")
print(json.dumps({"frame": 0, "tracks": []}), flush=True)
time.sleep(1000)
"""


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as stat:  # a zombie is dead
        return stat.read().split()[2] != "Z"


def test_killed_garbage_and_hanging_adapters_cost_their_clips_only(tmp_path, clip_folder, capsys):
    killed = script_adapter(tmp_path, "killed", KILLED)
    garbage = script_adapter(tmp_path, "garbage", GARBAGE)
    hangs = script_adapter(tmp_path, "hangs", HANGS, timeout_s=3)
    code = wavebench(["run", "--clips", str(clip_folder), "--results", str(tmp_path / "results"),
                      "--adapters", f"oracle,{killed},{garbage},{hangs},null", "--jobs", "3"])
    assert code == 0
    results = {(r["adapter"], r["clip_id"]): r for r in load_clip_results(tmp_path / "results" / "mini")}
    assert len(results) == 5 * 3
    for clip in ("wave-a", "wave-b", "walk"):
        assert results[("killed", clip)]["status"] == "crashed"
        assert "killed by SIGKILL after 6 of 20 lines" in results[("killed", clip)]["reason"]
        assert results[("garbage", clip)]["status"] == "malformed"
        assert "stdout line 2: not valid JSON" in results[("garbage", clip)]["reason"]
        assert results[("hangs", clip)]["status"] == "timeout"
        assert "no exit after 3 s" in results[("hangs", clip)]["reason"]
        for name in ("killed", "garbage", "hangs"):
            assert results[(name, clip)]["score"]["outcome"] == "error"
        assert results[("oracle", clip)]["status"] == results[("null", clip)]["status"] == "ok"
    for line in (tmp_path / "hangs.pids").read_text().split("\n")[:-1]:
        assert not any(alive(int(pid)) for pid in line.split())  # the whole process group was killed
    board = json.loads((tmp_path / "results" / "mini" / "leaderboard.json").read_text())
    rows = {row["adapter"]: row for row in board["rows"]}
    assert rows["oracle"]["metrics"]["dr"] == 1.0 and rows["oracle"]["metrics"]["errors"] == 0
    assert rows["killed"]["metrics"]["dr"] == 0.0 and rows["killed"]["metrics"]["mr"] == 1.0
    assert rows["hangs"]["metrics"]["errors"] == 3 and len(rows["hangs"]["failures"]) == 3
    assert rows["garbage"]["adapter_version"] == ["0.7"]
    err = capsys.readouterr().err
    assert "failed: killed on wave-a: crashed: killed by SIGKILL" in err
    assert "failed: hangs on walk: timeout" in err


ADVERSARIAL = """
# Reads the truth to place its boxes exactly where the protocol is tested. The truth is not
# next to the frames (they are a private copy): the test tells it where the clips are, and it
# finds its clip by the bytes of the first frame.
first = frames[0].read_bytes()
folder = next(c for c in Path(os.environ["CLIPS"]).iterdir() if (c / "frames" / "000000.png").read_bytes() == first)
ann = json.loads((folder / "annotations.json").read_text())
clip = ann["clip_id"]
lines = []
for frame in ann["frames"]:
    i, people = frame["index"], frame["persons"]
    u = people[0]["box_upper"]
    if clip == "wave-a":    # NaN and inverted boxes, then a correct box from frame 10, each line twice
        tracks = [{"box": [u[0], u[1], u[2], u[3]], "periodic": True, "stationary": True}] if i >= 10 else \\
                 [{"box": [float("nan"), 0, 1, 1], "periodic": True, "stationary": True},
                  {"box": [u[2], u[1], u[0], u[3]], "periodic": True, "stationary": True}]
        lines += [{"frame": i, "tracks": tracks}] * 2
    elif clip == "wave-b":  # moving boxes on the body, and a stationary one off it, frames backwards
        lines.insert(0, {"frame": i, "tracks": [{"box": u, "periodic": True, "stationary": False},
                                                {"box": [-30, -30, -2, -2], "periodic": True, "stationary": True}]})
    else:                   # the walker: stationary periodic box on it in every other frame
        b = people[0]["box_visible"]
        lines.append({"frame": i, "tracks": [{"box": b, "periodic": True, "stationary": True}] if i % 2 else []})
for record in lines:
    print(json.dumps(record))
"""


def test_adversarial_adapter_is_scored_as_the_protocol_says(tmp_path, clip_folder):
    adversarial = script_adapter(tmp_path, "adversarial", ADVERSARIAL, env={"CLIPS": str(clip_folder)})
    assert wavebench(["run", "--clips", str(clip_folder), "--results", str(tmp_path / "r"),
                      "--adapters", str(adversarial)]) == 0
    results = {r["clip_id"]: r for r in load_clip_results(tmp_path / "r" / "mini")}
    a, b, w = results["wave-a"], results["wave-b"], results["walk"]
    assert a["status"] == "ok" and a["score"]["outcome"] == "correct"
    assert a["score"]["time_to_detection_s"] == pytest.approx(10 / FPS)
    assert a["warnings"] == {"duplicate_frames": 20, "non_finite_boxes": 10, "empty_or_inverted_boxes": 10}
    assert b["score"]["outcome"] == "false_positive" and b["score"]["false_alarms"] == 1
    assert b["warnings"] == {"out_of_order_frames": 19}
    assert w["score"]["outcome"] == "false_detection" and w["score"]["false_alarms"] == 10
    row = json.loads((tmp_path / "r" / "mini" / "leaderboard.json").read_text())["rows"][0]
    m = row["metrics"]
    assert (m["dr"], m["fdr"], m["mr"]) == (0.5, 0.5, 0.0)
    assert m["table3"]["walk"]["fdr"] == 1.0
    assert m["false_alarms_per_min"] == pytest.approx(11 / (60 / FPS / 60))
    assert row["breakdown"]["altitude_m"]["10"]["dr"] == 1.0 and row["breakdown"]["altitude_m"]["15"]["dr"] == 0.0


def test_registry_lists_known_names_and_checks_the_base_class(tmp_path):
    registry = Registry(extra_entry_points=[EntryPoint("not_an_adapter", "collections:OrderedDict", GROUP),
                                            EntryPoint("missing", "no_such_module:Thing", GROUP),
                                            EntryPoint("misnamed", "detector_adapters.null:NullAdapter", GROUP)])
    with pytest.raises(AdapterError) as info:
        registry.get("orcale")
    assert "unknown adapter 'orcale'" in str(info.value)
    assert "oracle" in str(info.value) and "mog2_periodic" in str(info.value)
    with pytest.raises(AdapterError, match="not a subclass of detector_adapters.base.Adapter"):
        registry.get("not_an_adapter")
    with pytest.raises(AdapterError, match="calls itself 'null'"):
        registry.get("misnamed")
    with pytest.raises(AdapterError, match="cannot be loaded: ModuleNotFoundError"):
        registry.get("missing")
    assert registry.get("oracle").uses_ground_truth and not registry.get("null").uses_ground_truth


def test_yaml_registration_errors_name_file_line_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: mine\ncommand: [./det]\ntimeout: 5\n")
    with pytest.raises(SpecError) as info:
        load_registration(bad)
    assert (info.value.line, info.value.key) == (3, "timeout")
    bad.write_text("name: mine\ncommand: [./det]\ntimeout_s: -1\n")
    with pytest.raises(SpecError, match="bad.yaml:3: key 'timeout_s'"):
        load_registration(bad)
    bad.write_text("name: oracle\ncommand: ./det --fast\n")
    with pytest.raises(SpecError, match="already registered"):
        Registry([bad])
    good = tmp_path / "good.yaml"
    good.write_text("name: mine\ncommand: '{here}/det --config \"a b.ini\"'\n")
    adapter = load_registration(good)
    assert adapter.command(tmp_path / "frames", 25) == [f"{tmp_path}/det", "--config", "a b.ini",
                                                         "--frames", str(tmp_path / "frames"), "--fps", "25.0"]
    good.write_text("name: mine\ncommand: [det, '--in={frames}', '--rate', '{fps}']\n")
    assert load_registration(good).command(tmp_path, 30.0) == ["det", f"--in={tmp_path}", "--rate", "30.0"]


def test_unknown_adapter_on_the_command_line_exits_non_zero(tmp_path, clip_folder, capsys):
    assert wavebench(["run", "--clips", str(clip_folder), "--results", str(tmp_path), "--adapters", "nope"]) == 2
    assert "known adapters:" in capsys.readouterr().err
    assert not (tmp_path / "mini").exists()


def test_python_adapter_process_writes_one_line_per_frame(clip_folder):
    from benchmark.runner import run_clip
    record = run_clip(Registry().get("oracle"), clip_folder / "wave-a" / "frames", FPS, 20)
    assert record.ok and record.stdout_lines == 20 and record.detections.warnings == {}
    assert all(len(tracks) == 1 and tracks[0].is_signal for tracks in record.detections.frames)
    assert all(ms is not None for ms in record.detections.total_ms)


def test_demo_runs_every_shipped_adapter_and_leaves_out_one_that_cannot_load(capsys):
    from benchmark.commands.demo import shipped_adapters
    registry = Registry(extra_entry_points=[EntryPoint("broken", "no_such_module:Thing", GROUP)])
    names = [adapter.name for adapter in shipped_adapters(registry)]
    assert {"oracle", "null", "mog2_periodic", "flow_periodic"} <= set(names) and "broken" not in names
    assert "left out: adapter 'broken'" in capsys.readouterr().err


def test_interrupting_a_run_kills_the_adapter_and_keeps_the_earlier_leaderboard(tmp_path, clip_folder):
    import signal
    import subprocess
    hangs = script_adapter(tmp_path, "hangs", HANGS, timeout_s=60)
    out = tmp_path / "results" / "mini"
    out.mkdir(parents=True)
    (out / "leaderboard.json").write_text("{}")  # from an earlier run
    run = subprocess.Popen([sys.executable, "-m", "benchmark.cli", "run", "--clips", str(clip_folder),
                            "--results", str(tmp_path / "results"), "--adapters", str(hangs)],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    pid_file = tmp_path / "hangs.pids"
    deadline = time.monotonic() + 20
    while not pid_file.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.2)
    run.send_signal(signal.SIGINT)
    assert run.wait(timeout=20) == 130
    assert "interrupted" in run.stderr.read().decode()
    for pid in pid_file.read_text().split():
        assert not alive(int(pid))
    assert (out / "leaderboard.json").read_text() == "{}"  # no new leaderboard, the earlier one intact


def test_an_adapter_that_cannot_prepare_costs_its_own_clips_only(tmp_path, clip_folder):
    from benchmark.harness import SuiteInfo, run_adapters
    from benchmark.clip_truth import find_clips
    from detector_adapters.base import Adapter

    class Unbuildable(Adapter):
        name = "unbuildable"

        def prepare(self):
            raise RuntimeError("cmake: no such compiler")

        def command(self, frames_dir, fps):
            raise AssertionError("never started")

    results = run_adapters(find_clips(clip_folder), [Unbuildable(), Registry().get("null")], tmp_path, SuiteInfo("mini", "h"))
    failed = [r for r in results if r["adapter"] == "unbuildable"]
    assert len(failed) == 3 and all(r["status"] == "prepare_failed" for r in failed)
    assert "prepare failed: RuntimeError: cmake: no such compiler" in failed[0]["reason"]
    assert all(r["status"] == "ok" for r in results if r["adapter"] == "null")


def test_a_corrupt_frame_is_skipped_and_counted_not_a_crash(tmp_path, clip_folder):
    import shutil
    from benchmark.runner import run_clip
    clip = tmp_path / "wave-a"
    shutil.copytree(clip_folder / "wave-a", clip)
    (clip / "frames" / "000005.png").write_bytes(b"not a png")
    record = run_clip(Registry().get("flow_periodic"), clip / "frames", FPS, 20)
    assert record.ok and record.stdout_lines == 20
    assert record.detections.warnings == {"skipped_frames": 1}
    assert record.detections.total_ms[5] is None and record.detections.total_ms[6] is not None


def test_every_shipped_adapter_class_is_registered_under_its_name():
    """A new adapter row is one class plus its pyproject entry point; a class without one
    never reaches `--adapters all` (an ablation row was once left out that way)."""
    import importlib
    import inspect
    import pkgutil
    import tomllib

    import detector_adapters
    from detector_adapters.base import Adapter
    project = tomllib.loads((REPO / "pyproject.toml").read_text())
    registered = project["project"]["entry-points"][GROUP]
    shipped = {}
    for module_info in pkgutil.walk_packages(detector_adapters.__path__, "detector_adapters."):
        try:
            module = importlib.import_module(module_info.name)
        except ImportError:  # an adapter's own environment (e.g. mediapipe) is not ours
            continue
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, Adapter) and cls.__module__ == module.__name__ and vars(cls).get("name"):
                shipped[cls.name] = f"{cls.__module__}:{cls.__qualname__}"
    assert shipped and {n: registered.get(n) for n in shipped} == shipped

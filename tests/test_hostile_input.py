"""Hostile input and paths (issue 12, generator side): files that are not UTF-8, recursive
anchors and alias bombs, NaN and infinities, path-like clip ids, relative and symlinked
--out folders and two renders into one folder. Each ends in exit 2 with one line naming the
file (and line and key, for YAML), never a traceback, and leaves nothing half-written.

No test here starts Blender: the checks come before any rendering, and where a render must
finish, a stand-in worker plays the Blender worker's part (it reads the partial folder from
the repository as its working directory, as the real worker does, and writes the per-frame
ground truth that finishing a clip needs)."""
from __future__ import annotations

import fcntl
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import pytest
import suites_standin as standin

from suites.cache import render_suite
from benchmark.cli import main as wavebench
from benchmark.realism.sources import open_source
from suites.loader import Versions, load_suite
from benchmark.clip_truth import ClipError
from detector_adapters.registry import load_registration
from generator import api
from generator.api import resolve_scene
from clipformat.yaml_loader import MAX_ALIAS_VALUES, MAX_FILE_BYTES, SpecError
from handmade_clips import Figure, write_clip

TINY = "duration: 0.034\ncamera: {resolution: [32, 24]}\nrender: {preview: false}\n"
ALIAS_BOMB = 'a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]\n' + "".join(
    f"{name}: &{name} [{', '.join([f'*{previous}'] * 9)}]\n" for previous, name in zip("abcdefgh", "bcdefghi"))
HOSTILE = {  # name: (file bytes, the line and the words the error must name)
    "latin-1": ("seed: 1\ndescription: caf\xe9\n".encode("latin-1"), 2, "not UTF-8 text (byte 24 is 0xe9)"),
    "binary": (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe", 1, "not UTF-8 text"),
    "nul byte": (b"seed: 1\nclip_id: a\x00b\n", 2, "character U+0000 is not allowed"),
    "recursive anchor": (b"seed: 1\nworld: &x [1, *x]\n", 2, "a recursive anchor"),
    "alias bomb": (ALIAS_BOMB.encode(), 4, f"aliases repeat more than {MAX_ALIAS_VALUES} values"),
}


def write(path: Path, text: str | bytes) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(text.encode() if isinstance(text, str) else text)
    return path


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    return err.strip()


def fake_worker(partial: Path, progress=None) -> None:
    """The Blender worker's part, without Blender: read the spec from the partial folder with
    the repository as the working directory, then write one frame's ground truth."""
    read_spec = "import pathlib, sys; pathlib.Path(sys.argv[1], 'scene.resolved.yaml').read_text()"
    subprocess.run([sys.executable, "-c", read_spec, str(partial)], cwd=api.REPO, check=True)
    camera = {"K": [[30.0, 0, 16], [0, 30.0, 12], [0, 0, 1]], "t_wc": [0.0, 0.0, 10.0],
              "R_wc": [[1.0, 0, 0], [0, -1.0, 0], [0, 0, -1.0]]}
    write(partial / "gt" / "000000.json", json.dumps({"frame": 0, "camera": camera, "persons": []}))
    write(partial / "gt" / "engine.json", json.dumps({"blender_version": "stand-in"}))


def refuse_to_render(partial: Path, progress=None) -> None:
    raise AssertionError(f"rendering started in {partial}")


# --- 1. YAML that is not text, or expands without end ------------------------------------

@pytest.mark.parametrize("kind", HOSTILE)
@pytest.mark.parametrize("reader", [resolve_scene, load_suite, load_registration])
def test_every_yaml_reader_refuses_hostile_files_with_file_and_line(tmp_path, kind, reader):
    content, line, words = HOSTILE[kind]
    path = write(tmp_path / "hostile.yaml", content)
    start = time.monotonic()
    with pytest.raises(SpecError) as info:
        reader(path)
    assert time.monotonic() - start < 5
    assert str(info.value).startswith(f"{path}:{line}: key ") and words in str(info.value)


@pytest.mark.parametrize("kind", HOSTILE)
def test_render_and_render_suite_refuse_hostile_files_with_one_line(tmp_path, capsys, monkeypatch, kind):
    monkeypatch.setattr(api, "run_worker", refuse_to_render)
    content, line, words = HOSTILE[kind]
    path = write(tmp_path / "hostile.yaml", content)
    assert wavebench(["render", str(path), "--out", str(tmp_path / "clip")]) == 2
    assert f"{path}:{line}: key " in one_error_line(capsys)
    assert wavebench(["render-suite", str(path), "--list"]) == 2
    assert words in one_error_line(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hostile.yaml"]


def test_a_huge_file_or_a_device_is_refused_without_reading_it_to_the_end(tmp_path, capsys):
    huge = tmp_path / "huge.yaml"
    with open(huge, "wb") as handle:
        handle.truncate(MAX_FILE_BYTES + 1)  # sparse: no disk used
    assert wavebench(["render", str(huge), "--out", str(tmp_path / "clip")]) == 2
    assert f"{huge}: key '<root>': larger than 16 MB" in one_error_line(capsys)
    assert wavebench(["render", "/dev/zero", "--out", str(tmp_path / "clip")]) == 2
    assert "/dev/zero: key '<root>': not a regular file" in one_error_line(capsys)


def test_the_realism_report_reads_a_clips_resolved_scene_with_the_same_loader(tmp_path):
    clip = write_clip(tmp_path, "clip", [Figure(1, "wave_both", 80, 90)], num_frames=2, fps=15.0)
    write(clip / "scene.resolved.yaml", HOSTILE["latin-1"][0])
    with pytest.raises(ClipError) as info:
        open_source(clip)
    assert str(info.value).startswith(f"{clip / 'scene.resolved.yaml'}:2: key '<root>': not UTF-8 text")


def test_anchors_and_aliases_of_ordinary_size_still_work(tmp_path):
    scene = write(tmp_path / "anchors.yaml", TINY + "world:\n  trees: {height_m: &h [5, 9]}\n"
                                                    "  bushes: {height_m: *h}\n")
    assert resolve_scene(scene)["world"]["bushes"]["height_m"] == [5.0, 9.0]


# --- 2. NaN and infinities ---------------------------------------------------------------

@pytest.mark.parametrize("text, line, key", [
    ("flight:\n  a: [.nan, 0]\n", 2, "flight.a[0]"),
    ("flight: {b: [5, -.inf]}\n", 1, "flight.b[1]"),
    ("actors:\n  - {id: 1, action: stand,\n     position: [.inf, 0]}\n", 3, "actors[0].position[0]"),
    ("world: {markers: {items: [{position: [1, .NaN]}]}}\n", 1, "world.markers.items[0].position[1]"),
])
def test_nan_and_infinity_anywhere_in_a_scene_are_refused_before_rendering(tmp_path, capsys, monkeypatch,
                                                                         text, line, key):
    monkeypatch.setattr(api, "run_worker", refuse_to_render)
    scene = write(tmp_path / "scene.yaml", TINY + text)
    assert wavebench(["render", str(scene), "--out", str(tmp_path / "clip")]) == 2
    assert f"{scene}:{line + 3}: key '{key}': must be a finite number" in one_error_line(capsys)
    assert not (tmp_path / "clip").exists() and not (tmp_path / "clip.partial").exists()


def test_the_suite_loader_names_the_scene_line_of_a_nan_in_one_line(tmp_path, capsys):
    scene = write(tmp_path / "scene.yaml", TINY + "flight: {a: [.nan, 0]}\n")
    suite = write(tmp_path / "suite.yaml", "name: s\nclips:\n  - {id: a, scene: scene.yaml}\n")
    assert wavebench(["render-suite", str(suite), "--list"]) == 2
    assert f"{scene}:4: key 'flight.a[0]': must be a finite number" in one_error_line(capsys)


def test_a_nan_in_a_suites_overrides_names_the_suite_line(tmp_path, capsys):
    write(tmp_path / "scene.yaml", TINY)
    suite = write(tmp_path / "suite.yaml", "name: s\nclips:\n  - id: a\n    scene: scene.yaml\n"
                                           "    overrides: {flight.a: [0, .inf]}\n")
    assert wavebench(["render-suite", str(suite), "--list"]) == 2
    assert f"{suite}:5: key 'clips[0].overrides.flight.a[1]': must be a finite number" in one_error_line(capsys)


def test_nan_given_in_code_as_an_override_is_refused_too(tmp_path):
    scene = write(tmp_path / "scene.yaml", TINY)
    with pytest.raises(SpecError) as info:
        resolve_scene(scene, {"flight": {"a": [math.nan, 0.0]}})
    assert info.value.key == "flight.a"


# --- 3 and 4. Relative and symlinked --out, relative --cache-dir ---------------------------

def test_a_relative_out_works_from_outside_the_repository(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(api, "run_worker", fake_worker)
    write(tmp_path / "scene.yaml", TINY)
    monkeypatch.chdir(tmp_path)
    assert wavebench(["render", "scene.yaml", "--out", "out/clip"]) == 0
    assert (tmp_path / "out" / "clip" / "COMPLETE").is_file()
    assert not (tmp_path / "out" / "clip.partial").exists()


def test_an_out_that_is_a_symlink_to_an_empty_folder_receives_the_clip(tmp_path, monkeypatch):
    monkeypatch.setattr(api, "run_worker", fake_worker)
    scene = write(tmp_path / "scene.yaml", TINY)
    (tmp_path / "disk" / "target").mkdir(parents=True)
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "disk" / "target", target_is_directory=True)
    assert wavebench(["render", str(scene), "--out", str(link)]) == 0
    assert link.is_symlink() and (link / "COMPLETE").is_file()
    assert not (tmp_path / "disk" / "target.partial").exists() and not (tmp_path / "link.partial").exists()


def test_an_out_that_is_a_symlink_to_nothing_is_refused_before_rendering(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(api, "run_worker", refuse_to_render)
    scene = write(tmp_path / "scene.yaml", TINY)
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "nowhere")
    assert wavebench(["render", str(scene), "--out", str(link)]) == 2
    assert f"{link}: key '--out': is a symbolic link to nothing" in one_error_line(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "scene.yaml"]


def test_a_relative_cache_dir_is_recorded_as_an_absolute_folder(tmp_path, monkeypatch):
    write(tmp_path / "scenes" / "tiny.yaml", "name: tiny\nnum_frames: 2\n")
    suite_file = write(tmp_path / "scenes" / "suite.yaml", "name: one\nclips:\n  - {id: a, scene: tiny.yaml}\n")
    suite = load_suite(suite_file, resolve=standin.resolve_scene, versions=Versions("0.1.0", "5.0.1"))
    monkeypatch.chdir(tmp_path)
    report = render_suite(suite, cache_dir=Path("cache"), progress=False, renderer="suites_standin:render_scene")
    manifest = json.loads(next((tmp_path / "cache" / "suites" / "one").glob("*.json")).read_text())
    assert report.folders[0].is_absolute() and Path(manifest["clips"][0]["folder"]).is_absolute()
    assert (Path(manifest["clips"][0]["folder"]) / "COMPLETE").is_file()


# --- 5. Two renders into one folder --------------------------------------------------------

def test_a_second_render_into_a_folder_being_written_is_refused_and_touches_nothing(tmp_path, capsys,
                                                                                   monkeypatch):
    monkeypatch.setattr(api, "run_worker", refuse_to_render)
    scene = write(tmp_path / "scene.yaml", TINY)
    first_work = write(tmp_path / "clip.partial" / "scene.resolved.yaml", "the first render's spec\n")
    with open(tmp_path / "clip.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # as the first render holds it
        assert wavebench(["render", str(scene), "--out", str(tmp_path / "clip")]) == 2
    assert "key '--out': another render is writing this clip folder now" in one_error_line(capsys)
    assert first_work.read_text() == "the first render's spec\n"
    assert not (tmp_path / "clip").exists()


def test_the_suite_executor_and_the_renderer_share_one_lock_without_deadlock(tmp_path, monkeypatch):
    """render-suite holds <key>.lock and calls render_scene, which takes the same lock again."""
    from suites.executors import key_lock
    monkeypatch.setattr(api, "run_worker", fake_worker)
    scene = write(tmp_path / "scene.yaml", TINY)
    with key_lock(tmp_path / "key"):
        assert api.render_scene(scene, tmp_path / "key") == tmp_path / "key"
    assert (tmp_path / "key" / "COMPLETE").is_file()


# --- 6. Clip ids that are paths ------------------------------------------------------------

def test_a_scene_clip_id_that_is_a_path_is_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(api, "run_worker", refuse_to_render)
    scene = write(tmp_path / "scene.yaml", TINY + "clip_id: ../../..\n")
    assert wavebench(["render", str(scene), "--out", str(tmp_path / "clip")]) == 2
    assert f"{scene}:4: key 'clip_id': must be letters, digits" in one_error_line(capsys)


@pytest.mark.parametrize("entry, line, key", [
    ("  - {id: ../../.., scene: scene.yaml}\n", 3, "clips[0].id"),
    ("  - {id: a, scene: scene.yaml, overrides: {clip_id: ../../..}}\n", 3, "clips[0].overrides.clip_id"),
    ("  - sweep:\n      scene: scene.yaml\n      id: '../{x}'\n      axes: {x: {key: seed, values: [1]}}\n",
     5, "clips[0].sweep.id"),
])
def test_the_suite_loader_refuses_path_like_clip_ids_with_file_line_and_key(tmp_path, capsys, entry, line, key):
    write(tmp_path / "scene.yaml", TINY)
    suite = write(tmp_path / "suite.yaml", "name: s\nclips:\n" + entry)
    assert wavebench(["render-suite", str(suite), "--list"]) == 2
    assert f"{suite}:{line}: key '{key}'" in one_error_line(capsys)


def unwritable_folder() -> Path:
    """A folder that no one may create, root included (sysfs refuses mkdir); the tests run as root."""
    folder = Path("/sys/wavebench-cannot-write-here")
    try:
        folder.mkdir()
    except OSError:
        return folder
    folder.rmdir()
    pytest.skip("this machine lets /sys take new folders: no folder here refuses writes to root")


def output_commands(tmp_path: Path, target: Path) -> dict[str, list[str]]:
    scene = write(tmp_path / "scene.yaml", TINY)
    clips = tmp_path / "clips"
    write_clip(clips, "wave", [Figure(1, "wave_both", 80, 90)], num_frames=2, fps=15.0)
    return {"render --out": ["render", str(scene), "--out", str(target / "clip")],
            "run --results": ["run", "--clips", str(clips), "--adapters", "null", "--results", str(target)],
            "render-suite --cache-dir": ["render-suite", "ci-smoke", "--cache-dir", str(target)],
            "demo --results": ["demo", "--results", str(target)]}


@pytest.mark.parametrize("command", ["render --out", "run --results", "render-suite --cache-dir", "demo --results"])
@pytest.mark.parametrize("where", ["parent is a file", "read-only"])
def test_an_output_folder_that_cannot_be_written_is_refused_in_one_line_before_any_work(
        tmp_path, capsys, monkeypatch, command, where):
    monkeypatch.setattr(api, "run_worker", refuse_to_render)
    target = write(tmp_path / "a-file", "x") / "out" if where == "parent is a file" else unwritable_folder()
    argv = output_commands(tmp_path, target)[command]
    capsys.readouterr()
    assert wavebench(argv) == 2
    line = one_error_line(capsys)
    assert any(reason in line for reason in ("a file stands where a folder is needed", "not permitted",
                                             "Permission denied", "Read-only file system"))
    assert not target.exists()
    if where == "parent is a file":
        assert (tmp_path / "a-file").read_text() == "x"


@pytest.mark.parametrize("scene", ["/etc/shadow", "/etc/passwd", "../../outside/secret.yaml", "link.yaml"])
def test_a_suite_cannot_read_a_file_outside_the_project_and_its_folder(tmp_path, capsys, scene):
    secret = write(tmp_path / "outside" / "secret.yaml", "do_not_print_me: 1\n")
    suites = tmp_path / "project" / "suites"
    suites.mkdir(parents=True)
    (suites / "link.yaml").symlink_to(secret)
    suite = write(suites / "suite.yaml", f"name: s\nclips:\n  - {{id: a, scene: {scene}}}\n")
    assert wavebench(["render-suite", str(suite), "--list"]) == 2
    line = one_error_line(capsys)
    assert f"{suite}:3: key 'clips[0].scene'" in line
    assert "do_not_print_me" not in line and "root:" not in line
    assert "must end in .yaml" in line or "WAVEBENCH_SCENE_PATH" in line


def test_a_folder_named_in_the_scene_path_variable_may_hold_a_suites_scenes(tmp_path, capsys, monkeypatch):
    write(tmp_path / "shared" / "scene.yaml", TINY)
    write(tmp_path / "project" / "scene.yaml", TINY)
    suite = write(tmp_path / "project" / "suites" / "suite.yaml",
                  "name: s\nclips:\n  - {id: a, scene: ../../shared/scene.yaml}\n  - {id: b, scene: ../scene.yaml}\n")
    assert wavebench(["render-suite", str(suite), "--list"]) == 2
    capsys.readouterr()
    monkeypatch.setenv("WAVEBENCH_SCENE_PATH", str(tmp_path / "shared"))
    assert wavebench(["render-suite", str(suite), "--list"]) == 0
    assert "a" in capsys.readouterr().out


@pytest.mark.parametrize("content,words", [
    ("latin-1", "not UTF-8 text (byte"),
    ("binary", "not UTF-8 text (byte"),
    ("folder", "is a folder; give its leaderboard.json"),
    ("nan", "NaN is not a number a leaderboard holds"),
    ("not a board", "key 'rows': not a leaderboard.json"),
])
def test_regress_refuses_a_hostile_baseline_in_one_line(tmp_path, capsys, content, words):
    baseline = tmp_path / "leaderboard.json"
    if content == "folder":
        baseline.mkdir()
    else:
        write(baseline, {"latin-1": '{"rows": [], "suite": "caf\xe9"}'.encode("latin-1"),
                         "binary": b"\x89PNG\r\n\x1a\n\x00\xff\xfe",
                         "nan": '{"rows": [{"adapter": "null", "dr": NaN}]}',
                         "not a board": "[1, 2]"}[content])
    clips = tmp_path / "clips"
    write_clip(clips, "wave-a", [Figure(1, "wave_both", 80, 100)])
    status = wavebench(["regress", "--clips", str(clips), "--baseline", str(baseline), "--no-run",
                        "--results", str(tmp_path / "results")])
    line = one_error_line(capsys)
    assert status == 2 and line.startswith(f"wavebench regress: {baseline}") and words in line


def test_a_reader_that_closes_the_pipe_early_stops_the_command_quietly():
    """`wavebench render-suite S --list | head -1`: the listing outlives its reader; the command
    stops without a traceback, as a Unix tool does (exit 141: 128 + SIGPIPE)."""
    listing = subprocess.Popen([sys.executable, "-m", "benchmark.cli", "render-suite", "kth-like", "--list"],
                               cwd=api.REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first_line = listing.stdout.readline()
    listing.stdout.close()
    err = listing.stderr.read().decode()
    assert listing.wait(timeout=60) == 141, err
    assert first_line.startswith(b"kth-wave-") and "Traceback" not in err and "BrokenPipe" not in err, err

"""The render cache and the local executor, driven by the stand-in renderer
(suites_standin.py); the real Blender renders are in test_executors_real.py."""
from __future__ import annotations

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

from suites.cache import RenderError, ensure_rendered, render_suite
from suites.executors import RenderJob, _ray_render, _tar_folder, install_archive
from suites.loader import Versions, load_suite

VERSIONS = Versions(generator="0.1.0", blender="5.0.1")
STANDIN = "suites_standin:render_scene"


@pytest.fixture
def suite_file(tmp_path):
    log = tmp_path / "renders.log"
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "tiny.yaml").write_text(f"name: tiny\nnum_frames: 3\nrender_log: {log}\n")
    path = tmp_path / "scenes" / "suites" / "four.yaml"
    path.parent.mkdir()
    path.write_text(textwrap.dedent("""\
        name: four
        preset: draft
        clips:
          - sweep:
              scene: ../tiny.yaml
              id: "b{brightness}"
              axes:
                brightness: {key: brightness, values: [10, 20, 30, 40]}
    """))
    return path, log


def load(path):
    return load_suite(path, resolve=standin.resolve_scene, versions=VERSIONS)


def render(suite, cache, workers=1, **kw):
    return render_suite(suite, workers=workers, cache_dir=cache, progress=False, renderer=STANDIN, **kw)


def test_second_run_renders_nothing_and_a_change_renders_only_that_clip(suite_file, tmp_path):
    path, log = suite_file
    cache = tmp_path / "cache"
    first = render(load(path), cache, workers=2)
    assert sorted(standin.rendered_names(log)) == ["tiny draft"] * 4
    assert len(first.rendered) == 4 and first.reused == 0
    assert all((f / "COMPLETE").is_file() for f in first.folders)
    firsts = [json.loads((f / "annotations.json").read_text())["frames"][0] for f in first.folders]
    assert len(firsts) == 4

    again = render(load(path), cache)
    assert again.rendered == [] and again.reused == 4 and again.folders == first.folders
    assert len(standin.rendered_names(log)) == 4

    path.write_text(path.read_text().replace("40]", "41]"))
    changed = render(load(path), cache)
    assert [r.clip_id for r in changed.rendered] == ["b41"]
    assert changed.folders[:3] == first.folders[:3] and changed.folders[3] != first.folders[3]


def test_folders_come_back_in_suite_order_and_a_manifest_names_them(suite_file, tmp_path):
    path, _ = suite_file
    suite = load(path)
    folders = ensure_rendered(suite, workers=2, cache_dir=tmp_path / "c", progress=False, renderer=STANDIN)
    assert folders == [tmp_path / "c" / "clips" / key for key in suite.clip_keys()]
    manifest = json.loads((tmp_path / "c" / "suites" / "four" / f"{suite.hash}.json").read_text())
    assert [c["id"] for c in manifest["clips"]] == ["b10", "b20", "b30", "b40"]
    assert manifest["clips"][2]["folder"] == str(folders[2])


def test_a_failed_clip_is_reported_and_the_rerun_resumes_with_it_alone(suite_file, tmp_path):
    path, log = suite_file
    cache = tmp_path / "cache"
    scene = path.parent.parent / "tiny.yaml"
    scene.write_text(scene.read_text() + "fail: false\n")
    path.write_text(path.read_text() + "  - {id: broken, scene: ../tiny.yaml, overrides: {fail: true}}\n")
    with pytest.raises(RenderError) as info:
        render(load(path), cache, workers=2)
    assert [f.clip_id for f in info.value.failures] == ["broken"]
    assert "stand-in asked to fail" in str(info.value)
    assert len(standin.rendered_names(log)) == 4
    path.write_text(path.read_text().replace("fail: true", "fail: false, brightness: 99"))
    resumed = render(load(path), cache)
    assert [r.clip_id for r in resumed.rendered] == ["broken"]


def test_an_interrupted_clip_is_never_used_and_is_rendered_again(suite_file, tmp_path):
    path, log = suite_file
    cache = tmp_path / "cache"
    suite = load(path)
    folders = render(suite, cache).folders
    (folders[1] / "COMPLETE").unlink()  # as if the renderer died before its last step
    stale = folders[2].with_name(folders[2].name + ".partial")
    stale.mkdir()  # a leftover .partial beside a complete clip is harmless
    resumed = render(suite, cache)
    assert [r.clip_id for r in resumed.rendered] == ["b20"]
    assert (folders[1] / "COMPLETE").is_file()


@pytest.mark.parametrize("what", ["symlink to a folder", "dangling symlink", "file"])
def test_a_link_or_file_in_a_clips_place_is_replaced_and_nothing_it_points_to_is_touched(suite_file, tmp_path, what):
    path, _ = suite_file
    cache = tmp_path / "cache"
    suite = load(path)
    folders = render(suite, cache).folders
    precious = tmp_path / "elsewhere"
    (precious / "frames").mkdir(parents=True)
    (precious / "frames" / "keep.txt").write_text("keep")
    target = folders[1]
    shutil.rmtree(target)
    if what == "file":
        target.write_text("not a clip")
    else:
        target.symlink_to(precious if what == "symlink to a folder" else tmp_path / "nothing-here")
    again = render(suite, cache)
    assert [r.clip_id for r in again.rendered] == ["b20"]
    assert target.is_dir() and not target.is_symlink() and (target / "COMPLETE").is_file()
    assert (precious / "frames" / "keep.txt").read_text() == "keep"


def test_a_clip_archive_installs_atomically_into_the_cache(suite_file, tmp_path):
    path, _ = suite_file
    folder = render(load(path), tmp_path / "a").folders[0]
    target = tmp_path / "b" / "clips" / folder.name
    install_archive(_tar_folder(folder), target)
    assert (target / "COMPLETE").read_text() == (folder / "COMPLETE").read_text()
    assert sorted(p.name for p in target.parent.iterdir()) == [folder.name, folder.name + ".lock"]


class FrameCounts:
    """Stands in for the Ray progress actor handle: records what a task reports."""

    def __init__(self):
        self.reports = []
        self.set_frames = self

    def remote(self, key, count):
        self.reports.append((key, count))


def test_a_ray_task_off_the_shared_disk_sends_its_clip_back_as_an_archive(suite_file, tmp_path):
    path, _ = suite_file
    suite = load(path)
    key = suite.clip_keys()[0]
    job = RenderJob(key=key, clip_id="b10", scene=str(suite.clips[0].scene), overrides=suite.clips[0].overrides,
                    out_dir=str(tmp_path / "driver" / "clips" / key), preset="draft", expected_frames=3,
                    renderer=STANDIN)
    result = _ray_render(job, str(tmp_path / "no-such-probe"), FrameCounts())
    assert result.ok and result.archive and not (tmp_path / "driver").exists()
    install_archive(result.archive, Path(job.out_dir))
    assert (Path(job.out_dir) / "COMPLETE").is_file() and len(list((Path(job.out_dir) / "frames").iterdir())) == 3


DRIVER = """\
import sys
sys.path.insert(0, {tests!r})
import suites_standin as standin
from suites.cache import render_suite
from suites.loader import Versions, load_suite
suite = load_suite({suite!r}, resolve=standin.resolve_scene, versions=Versions("0.1.0", "5.0.1"))
render_suite(suite, workers=2, cache_dir={cache!r}, progress=False, renderer="suites_standin:render_scene")
"""


@pytest.mark.parametrize("sigint", ["handled", "ignored by the launching shell"])
def test_sigterm_stops_the_run_and_the_rerun_renders_only_what_was_missing(suite_file, tmp_path, sigint):
    path, log = suite_file
    scene = path.parent.parent / "tiny.yaml"
    scene.write_text(scene.read_text().replace("num_frames: 3", "num_frames: 8") + "seconds_per_frame: 0.5\n")
    cache = tmp_path / "cache"
    script = DRIVER.format(tests=str(Path(__file__).parent), suite=str(path), cache=str(cache))
    ignore = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if sigint != "handled" else None
    process = subprocess.Popen([sys.executable, "-c", script], cwd=Path(__file__).parent.parent, preexec_fn=ignore)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (len(list(cache.glob("clips/*/COMPLETE"))) >= 2
                                               and list(cache.glob("clips/*.partial/frames/*.png"))):
        time.sleep(0.05)  # until two clips are done and a third is part-way through
    done_before = len(list(cache.glob("clips/*/COMPLETE")))
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=20) != 0
    finished = len(list(cache.glob("clips/*/COMPLETE")))
    assert 2 <= finished < 4 and finished <= done_before + 1  # a clip on its last frame may still finish
    assert list(cache.glob("clips/*.partial"))  # the clip part-way through was stopped, not finished
    assert not any(p.name.endswith(".partial") and (p / "COMPLETE").exists() for p in (cache / "clips").iterdir())
    time.sleep(2.0)  # longer than one clip: a worker left running would log a render here
    assert len(standin.rendered_names(log)) == finished
    rerun = render(load(path), cache, workers=2)
    assert len(rerun.rendered) == 4 - finished and len(standin.rendered_names(log)) == 4


def test_render_suite_prints_clips_per_hour_and_seconds_per_frame_of_what_it_rendered(tmp_path):
    from benchmark.commands.render_suite import throughput
    from suites.cache import RenderReport
    from suites.executors import RenderResult
    for key, frames in (("a", 300), ("b", 100)):
        (tmp_path / key).mkdir()
        (tmp_path / key / "COMPLETE").write_text(json.dumps({"frames": frames}))
    done = [RenderResult(key=k, clip_id=k, ok=True, rendered=True, seconds=1.0, peak_rss_mb=1.0) for k in ("a", "b")]
    line = throughput(RenderReport(folders=[], rendered=done, seconds=1800.0), tmp_path, workers=2)
    assert "2 clips (400 frames) in 30.0 min with 2 worker(s): 4.0 clips/hour, 9.00 s per frame per worker" in line


def test_a_missing_asset_stops_the_suite_once_before_any_clip_starts(tmp_path, monkeypatch, capfd):
    monkeypatch.setenv("WAVEBENCH_CACHE", str(tmp_path / "empty-cache"))
    suite = load_suite("ci-smoke")
    with pytest.raises(RenderError) as info:
        render_suite(suite, workers=2, cache_dir=tmp_path / "clips-cache", progress=False)
    message = str(info.value)
    assert message.count("\n") == 0 and message.count("MakeHuman") == 1
    assert str(tmp_path / "empty-cache" / "mpfb2" / ".complete") in message
    assert "python -m generator.assets fetch" in message and "ci-smoke" in message
    assert not (tmp_path / "clips-cache" / "clips").exists() or not any((tmp_path / "clips-cache" / "clips").iterdir())
    out, err = capfd.readouterr()
    assert "MakeHuman" not in out + err  # raised once, for the command to print once


def test_a_failed_worker_is_one_line_naming_the_log_and_the_exception():
    from suites.executors import one_line
    detail = ("generator.api.RenderError: the render worker failed (exit 1); log: /c/k.partial/render.log\n"
              "Traceback (most recent call last):\n  File \"mesh.py\", line 44, in load_base_mesh\n"
              "    groups = json.loads(path.read_text())\nFileNotFoundError: [Errno 2] No such file: 'x.json'\n\n")
    assert one_line(detail) == ("generator.api.RenderError: the render worker failed (exit 1); log: "
                                "/c/k.partial/render.log; last line: FileNotFoundError: [Errno 2] No such file: 'x.json'")
    assert one_line("ValueError: bad\n") == "ValueError: bad"

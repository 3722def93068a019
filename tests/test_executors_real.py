"""Real renders (Blender, draft preset, 160x120, 3 frames) through the local process pool
and through a real local Ray instance, into the content-addressed cache."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from suites.cache import render_suite
from suites.loader import load_suite

REPO = Path(__file__).resolve().parent.parent
BASE = REPO / "scenes" / "suites" / "bases" / "field-hover.yaml"
SUITE = """\
name: tiny-real
preset: draft
clips:
  - sweep:
      scene: {scene}
      id: "tiny-alt{{alt}}"
      overrides:
        duration: 0.3
        camera: {{sensor: custom, resolution: [160, 120], hfov_deg: 57.5, fps: 10}}
        render: {{preview: false}}
      axes:
        alt: {{key: flight.altitude_m, values: {altitudes}}}
"""


def tiny_suite(tmp_path, altitudes):
    path = tmp_path / "tiny-real.yaml"
    path.write_text(SUITE.format(scene=BASE, altitudes=altitudes))
    return load_suite(path)


def check_clip(folder: Path, clip) -> None:
    annotations = json.loads((folder / "annotations.json").read_text())
    assert annotations["clip_id"] == clip.id
    assert (annotations["width"], annotations["height"], annotations["num_frames"]) == (160, 120, 3)
    assert annotations["conditions"]["altitude_m"] == clip.spec["flight"]["altitude_m"]
    assert sorted(p.name for p in (folder / "frames").iterdir()) == ["000000.png", "000001.png", "000002.png"]
    assert json.loads((folder / "COMPLETE").read_text())["frames"] == 3


def test_local_pool_renders_real_clips_and_reuses_them(tmp_path):
    suite = tiny_suite(tmp_path, "[8.0, 11.0]")
    first = render_suite(suite, workers=2, cache_dir=tmp_path / "cache", progress=False)
    assert [r.ok for r in first.rendered] == [True, True]
    for folder, clip in zip(first.folders, suite.clips):
        check_clip(folder, clip)
    assert all(r.peak_rss_mb > 50 for r in first.rendered)  # the Blender worker's memory was measured
    second = render_suite(suite, workers=2, cache_dir=tmp_path / "cache", progress=False)
    assert second.rendered == [] and second.folders == first.folders


def test_a_tiny_suite_renders_through_a_real_local_ray_instance(tmp_path):
    ray = pytest.importorskip("ray", reason="ray is a dependency in pyproject.toml; install the project")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        assert ray.cluster_resources().get("CPU") == 2
        suite = tiny_suite(tmp_path, "[9.0, 13.0]")
        report = render_suite(suite, executor="ray", workers=2, cache_dir=tmp_path / "cache", progress=False)
    finally:
        ray.shutdown()
    assert sorted(r.clip_id for r in report.rendered) == ["tiny-alt13", "tiny-alt9"]
    assert all(r.ok for r in report.rendered)
    for folder, clip in zip(report.folders, suite.clips):
        check_clip(folder, clip)
    assert not list((tmp_path / "cache" / "clips").glob(".shared-probe-*"))

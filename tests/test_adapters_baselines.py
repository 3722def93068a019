"""The practitioner baselines (MOG2, dense flow) on hand-made clips under a panning camera."""
import json
import subprocess

import numpy as np
import pytest

from benchmark.runner import run_clip
from benchmark.scoring import overlaps, score_clip
from benchmark.clip_truth import load_clip
from detector_adapters.baselines.common import BaselineParams, fisher_periodicity
from detector_adapters.registry import Registry
from handmade_clips import Figure, write_clip

FPS = 15.0


@pytest.fixture(scope="module")
def clips(tmp_path_factory):
    root = tmp_path_factory.mktemp("baselines")
    waver = dict(height=50, rate_hz=1.0)
    return {
        "wave": load_clip(write_clip(root, "wave", [Figure(1, "wave_both", 80, 90, **waver)], num_frames=100, fps=FPS)),
        "wave-pan": load_clip(write_clip(root, "wave-pan", [Figure(1, "wave_both", 140, 90, **waver)],
                                         num_frames=100, fps=FPS, pan=1)),
        "walk-pan": load_clip(write_clip(root, "walk-pan", [Figure(2, "walk", 20, 90, vx=2.0, height=50)],
                                         num_frames=100, fps=FPS, pan=1)),
    }


@pytest.fixture(scope="module")
def runs(clips):
    """(adapter, clip) -> RunRecord, each run once."""
    cache = {}

    def get(name, clip):
        if (name, clip) not in cache:
            truth = clips[clip]
            cache[name, clip] = run_clip(Registry().get(name), truth.path / "frames", truth.fps, truth.num_frames)
            assert cache[name, clip].ok, cache[name, clip].reason + cache[name, clip].stderr_tail
        return cache[name, clip]
    return get


@pytest.mark.parametrize("name", ["mog2_periodic", "flow_periodic"])
def test_baseline_finds_a_waver_and_ignores_a_walker_under_camera_pan(name, clips, runs):
    wave = score_clip(clips["wave"], runs(name, "wave").detections)
    assert wave["outcome"] == "correct"
    # the periodicity window is 4 s: no honest detection before it has filled
    assert 4.0 - 1 / FPS <= wave["time_to_detection_s"] <= 6.0
    assert score_clip(clips["walk-pan"], runs(name, "walk-pan").detections)["outcome"] == "clean"
    assert runs(name, "walk-pan").detections.warnings == {}


def test_flow_baseline_finds_the_waver_under_camera_pan(clips, runs):
    assert score_clip(clips["wave-pan"], runs("flow_periodic", "wave-pan").detections)["outcome"] == "correct"


def test_mog2_stabilisation_keeps_the_panned_waver_stationary(clips, runs):
    truth = clips["wave-pan"]
    displacements = []  # camera-compensated, over a full 4 s window, of tracks on the waver
    for line in runs("mog2_periodic", "wave-pan").raw_output.decode().splitlines():
        record = json.loads(line)
        body = truth.frames[record["frame"]][0].body
        displacements += [t["displacement_px"] for t in record["tracks"]
                          if t["frequency_hz"] is not None and overlaps(t["box"], body)]
    assert len(displacements) >= 10
    assert np.median(displacements) < BaselineParams().max_displacement_px / 2  # it moved 60 px in the image


def test_same_frames_give_the_same_detections(clips, runs):
    truth = clips["wave-pan"]
    again = run_clip(Registry().get("flow_periodic"), truth.path / "frames", FPS, truth.num_frames)
    assert again.detections.frames == runs("flow_periodic", "wave-pan").detections.frames
    assert any(again.detections.frames)


def test_fisher_periodicity_significance_and_band():
    params = BaselineParams()
    rng = np.random.default_rng(3)
    rate = 15.0
    t = np.arange(60) / rate
    periodic, frequency, p_value = fisher_periodicity(np.sin(2 * np.pi * 2.0 * t) + 0.3 * rng.normal(size=60), rate, params)
    assert periodic and frequency == pytest.approx(2.0, abs=rate / 60) and p_value < 0.005
    assert not fisher_periodicity(rng.normal(size=60), rate, params)[0]
    slow = fisher_periodicity(np.sin(2 * np.pi * 0.5 * t) + 0.05 * rng.normal(size=60), rate, params)
    assert not slow[0] and slow[1] < params.f_min_hz and slow[2] < 0.005  # significant but out of band
    assert fisher_periodicity(np.full(60, 3.0), rate, params) == (False, None, 1.0)


def typed(text: str, like):
    """A --dump-config value read as the type of the Python default it is compared with."""
    if isinstance(like, bool):
        return {"true": True, "false": False}[text]
    return type(like)(text)


def test_the_paper_numbers_are_read_from_the_cpp_detectors_defaults():
    from detector_adapters.reference_cpp.paper_defaults import paper_defaults
    from detector_adapters.reference_cpp_adapter import build
    dump = subprocess.run([str(build()), "--dump-config"], capture_output=True, text=True, check=True).stdout
    compiled = dict(line.split(" = ", 1) for line in dump.splitlines() if " = " in line)
    defaults = paper_defaults()
    assert compiled.keys() == defaults.keys()
    assert {name: typed(compiled[name], value) for name, value in defaults.items()} == defaults
    params = BaselineParams()
    assert (params.window_s, params.f_min_hz, params.f_max_hz, params.significance, params.max_displacement_px,
            params.ego_min_matches) == (4.0, 0.9, 3.0, 0.005, 30.0, 10)

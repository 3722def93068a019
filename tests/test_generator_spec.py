"""The scene model without Blender: validation messages, defaults, seeds, camera and flight maths."""
from __future__ import annotations

import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml

from generator import camera, shake
from generator.flight import flight_state
from generator.spec import resolve_scene, resolve_text
from clipformat.yaml_loader import SpecError

REPO = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((REPO / "scenes").glob("*.yaml"))


def error_of(text: str) -> SpecError:
    with pytest.raises(SpecError) as info:
        resolve_text(textwrap.dedent(text), "scene.yaml")
    return info.value


@pytest.mark.parametrize("text, line, key, words", [
    ("seed: 1\ncamera:\n  fsp: 30\n", 3, "camera.fsp", "unknown key"),
    ("camera:\n  fps: fast\n", 2, "camera.fps", "must be a number between 1 and 240, got 'fast'"),
    ("flight:\n  altitude_m: -3\n", 2, "flight.altitude_m", "between 1 and 200"),
    ("world:\n  trees:\n    count: 2.5\n", 3, "world.trees.count", "whole number"),
    ("light:\n  preset: dusk\n", 2, "light.preset", "one of sunny, overcast"),
    ("camera:\n  resolution: [640]\n", 2, "camera.resolution", "list of 2 numbers"),
    ("render:\n  preset: final\n  antialiasing: fxaa\n", 3, "render.antialiasing", "takes filter"),
    ("duration: 1\nframes: [10, 99]\n", 2, "frames", "0 <= first < end <= 30"),
    ("camera:\n  gimbal_pitch_deg: -10\n", 2, "camera.gimbal_pitch_deg", "horizon"),
    ("world:\n  extent_m: [10, 10]\n", 2, "world.extent_m", "past the edge of the world"),
    ("flight:\n  mode: waypoints\n  waypoints:\n    - {xy: [0, 0]}\n", 3, "flight.waypoints", "at least 2"),
    ("camera: 30\n", 1, "camera", "must be a section"),
    ("world:\n  trees:\n    items:\n      - {position: [0, 300]}\n", 4, "world.trees.items[0].position",
     "outside the world"),
])
def test_bad_input_names_file_line_and_key(text, line, key, words):
    err = error_of(text)
    assert (err.file, err.line, err.key) == ("scene.yaml", line, key)
    assert words in err.message


def test_missing_file_is_a_spec_error(tmp_path):
    with pytest.raises(SpecError) as info:
        resolve_scene(tmp_path / "nope.yaml")
    assert "file not found" in str(info.value) and "nope.yaml" in str(info.value)


def test_actors_without_a_people_plugin_or_with_one_are_handed_over():
    text = "actors:\n  - {id: 1, position: [0, 0], action: {name: stand}}\n"
    try:
        import generator.humans.spec  # noqa: F401
    except ImportError:
        assert "people plug-in" in error_of(text).message
    else:
        assert len(resolve_text(text, "scene.yaml")["actors"]) == 1


def test_defaults_come_from_presets_and_the_paper_camera():
    spec = resolve_text("light: {preset: late_afternoon}\n", "s.yaml")
    assert spec["camera"]["resolution"] == [640, 480]
    assert spec["camera"]["hfov_deg"] == pytest.approx(57.5, abs=0.1)
    assert spec["light"]["sun_elevation_deg"] == 18.0
    assert spec["render"]["engine"] == "workbench"
    assert spec["frames"] == [0, 90]


def test_resolution_is_deterministic_and_idempotent():
    text = "seed: 4\nworld: {trees: {count: 3}, bushes: {count: 2}, rocks: {count: 4}, paths: {count: 1}}\n"
    a, b = resolve_text(text, "s.yaml"), resolve_text(text, "s.yaml")
    assert a == b
    again = resolve_text(yaml.safe_dump(a), "s.yaml")
    assert again == a
    other = resolve_text(text.replace("seed: 4", "seed: 5"), "s.yaml")
    assert other["world"]["trees"]["items"] != a["world"]["trees"]["items"]
    assert other["shake"]["components"] != a["shake"]["components"]


def test_a_last_bit_of_difference_in_numpys_maths_leaves_the_spec_unchanged(monkeypatch):
    # numpy's vectorised exp (the shake's log-uniform frequencies) differs in the last bit
    # between CPUs with and without AVX-512: the same scene must still resolve to one spec.
    text = "seed: 4\nworld: {trees: {count: 3}}\n"
    here = resolve_text(text, "s.yaml")
    one_ulp_up = np.exp
    monkeypatch.setattr(shake.np, "exp", lambda x: np.nextafter(one_ulp_up(x), np.inf))
    elsewhere = resolve_text(text, "s.yaml")
    assert elsewhere == here
    hz = [c["hz"] for c in here["shake"]["components"]]
    assert all(len(repr(v).replace(".", "").lstrip("0").split("e")[0]) <= 10 for v in hz)
    monkeypatch.setattr(shake.np, "exp", lambda x: one_ulp_up(x) * 1.001)
    assert resolve_text(text, "s.yaml")["shake"] != here["shake"]  # a real change still shows


def test_overrides_are_merged_before_validation(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("duration: 2\ncamera: {fps: 20}\n")
    spec = resolve_scene(path, {"camera": {"resolution": [160, 120]}, "duration": 0.5})
    assert spec["camera"]["resolution"] == [160, 120] and spec["camera"]["fps"] == 20
    assert spec["frames"] == [0, 10]
    with pytest.raises(SpecError) as info:
        resolve_scene(path, {"camera": {"colour": 1}})
    assert info.value.key == "camera.colour"


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_scenes_resolve(path):
    spec = resolve_scene(path)
    assert spec["clip_id"] == path.stem


def test_homography_maps_ground_points_between_poses():
    spec = resolve_text("shake: {level: high}\nflight: {start_s: 2.0}\n", "s.yaml")
    K = camera.intrinsics(640, 480, spec["camera"]["hfov_deg"])
    this, prev = camera.camera_pose(spec, 10), camera.camera_pose(spec, 9)
    ground = np.array([[1.0, 2.0, 0.0], [-3.0, 0.5, 0.0], [2.0, -4.0, 0.0]])
    u_this, u_prev = camera.project(K, *this, ground), camera.project(K, *prev, ground)
    H = camera.homography_to_prev(K, this, prev)
    mapped = (H @ np.column_stack([u_this, np.ones(3)]).T).T
    assert np.allclose(mapped[:, :2] / mapped[:, 2:], u_prev, atol=1e-6)
    assert np.abs(u_this - u_prev).max() > 0.5            # the camera really moved


def test_look_rotation_is_a_rotation_looking_down_the_heading():
    R_cw = camera.look_rotation(90.0, -60.0)
    assert np.allclose(R_cw.T @ R_cw, np.eye(3)) and np.isclose(np.linalg.det(R_cw), 1.0)
    forward = R_cw[:, 2]
    assert forward[1] > 0 and forward[2] == pytest.approx(-math.sin(math.radians(60)))
    assert R_cw[2, 0] == pytest.approx(0.0)                # image x stays horizontal


def test_flight_legs_speed_hover_and_return():
    flight = resolve_text("flight: {a: [0, 0], b: [10, 0], speed_mps: 2, accel_mps2: 1, hover_s: 3}\n",
                          "s.yaml")["flight"]
    travel = 10 / 2 + 2 / 1                                   # trapezoid: D/v + v/a
    assert flight_state(flight, 0.0).position[:2] == (0.0, 0.0)
    mid = flight_state(flight, travel / 2)
    assert mid.position[0] == pytest.approx(5.0) and not mid.hovering
    v = (flight_state(flight, travel / 2 + 0.05).position[0] - flight_state(flight, travel / 2 - 0.05).position[0]) / 0.1
    assert v == pytest.approx(2.0, rel=1e-6)
    hover = flight_state(flight, travel + 1.0)
    assert hover.position[0] == pytest.approx(10.0) and hover.hovering and hover.leg == 0
    back = flight_state(flight, travel + 3.0 + travel / 2)
    assert back.position[0] == pytest.approx(5.0) and back.leg == 1
    assert flight_state(flight, 0.0).position[2] == 12.0


def test_shake_has_the_requested_rms_and_band():
    spec = resolve_text("shake: {level: medium, vibration_deg: 0, drift_m: 0}\n", "s.yaml")
    components = spec["shake"]["components"]
    t = np.arange(0, 200, 0.01)
    pitch = np.array([shake.offsets(components, s)["pitch"] for s in t[:20000]])
    assert np.sqrt(np.mean(pitch**2)) == pytest.approx(0.15, rel=0.25)
    low, high = spec["shake"]["gimbal_band_hz"]
    assert all(low <= c["hz"] <= high for c in components)
    power = np.abs(np.fft.rfft(pitch * np.hanning(len(pitch)))) ** 2
    freqs = np.fft.rfftfreq(len(pitch), 0.01)
    assert power[freqs > 1.5 * high].sum() < 0.01 * power.sum()   # band-limited, not white


@pytest.mark.parametrize("text, line, key, words", [
    ("seed: 1\nworld:\n  wind: {strenght: 2}\n", 3, "world.wind.strenght", "unknown key"),
    ("seed: 1\ncamera:\n  fps: fast\n", 3, "camera.fps", "must be a number"),
    ("seed: 1\nflight:\n  altitude_m: 900\n", 3, "flight.altitude_m", "between 1 and 200"),
    (None, None, "<root>", "file not found"),
])
def test_cli_reports_bad_input_once_and_writes_nothing(tmp_path, text, line, key, words):
    scene = tmp_path / "bad.yaml"
    if text is not None:
        scene.write_text(text)
    out = tmp_path / "clip"
    proc = subprocess.run([sys.executable, "-m", "benchmark.cli", "render", str(scene), "--out", str(out)],
                          cwd=REPO, capture_output=True, text=True)
    assert proc.returncode == 2
    where = f"{scene}:{line}" if line else f"{scene}"
    assert proc.stderr.startswith(f"wavebench render: {where}: key '{key}': ")
    assert words in proc.stderr and proc.stderr.count("\n") == 1          # one clear line
    assert not out.exists() and not (tmp_path / "clip.partial").exists()


def test_scene_format_doc_has_the_schema_table():
    from generator.spec import reference_table
    doc = (REPO / "docs" / "scene-format.md").read_text()
    between = doc.split("<!-- schema:begin -->\n", 1)[1].split("\n<!-- schema:end -->", 1)[0]
    assert between == reference_table(), "regenerate the table with `python -m generator.spec`"


def test_hover_and_waypoints():
    hover = resolve_text("flight: {mode: hover, a: [1, 2], altitude_m: 15}\n", "s.yaml")["flight"]
    for t in (0.0, 7.5, 100.0):
        state = flight_state(hover, t)
        assert state.position == (1.0, 2.0, 15.0) and state.hovering
    route = resolve_text("flight: {mode: waypoints, speed_mps: 1, accel_mps2: 10, waypoints: "
                         "[{xy: [0, 0]}, {xy: [4, 0], hover_s: 2}, {xy: [4, 3]}]}\n", "s.yaml")["flight"]
    leg1 = 4 + 0.1                                            # D/v + v/a
    assert flight_state(route, leg1 + 1.0).position[:2] == (4.0, 0.0) and flight_state(route, leg1 + 1.0).hovering
    assert flight_state(route, leg1 + 2.0 + 1.55).position[:2] == pytest.approx((4.0, 1.5))
    assert flight_state(route, 1000.0).position[:2] == (4.0, 3.0)


def test_conditions_name_the_distractors_not_the_signaller():
    from generator.spec import scene_conditions
    waver_among_walkers = resolve_scene(REPO / "scenes" / "people-wave-walkers-12m.yaml")
    distractors = scene_conditions(waver_among_walkers)["distractors"].split(",")
    assert {"walk", "run"} <= set(distractors) and "wave_both" not in distractors
    digger_and_waver = resolve_scene(REPO / "scenes" / "people-dig-and-wave.yaml")
    assert "dig" in scene_conditions(digger_and_waver)["distractors"].split(",")


def test_resolved_spec_names_the_generator_source_that_renders_it():
    from generator import __version__, source_version
    spec = resolve_scene(REPO / "scenes" / "demo.yaml")
    assert spec["generator_version"] == source_version()
    release, digest = source_version().split("+src.")
    assert release == __version__ and len(digest) == 12 and set(digest) <= set("0123456789abcdef")


def copied_generator_version(root: Path) -> str:
    """source_version() of a copy of generator/ at root (its digest covers that copy's source
    and the clipformat/ next to it)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("generator_copy", root / "__init__.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.source_version()


@pytest.mark.parametrize("changed", ["generator/spec.py", "clipformat/writer.py"])
def test_the_source_digest_changes_with_the_source_that_shapes_a_clip_and_only_then(tmp_path, changed):
    import shutil
    from generator import source_version
    for package in ("generator", "clipformat"):
        shutil.copytree(REPO / package, tmp_path / package, ignore=shutil.ignore_patterns("__pycache__"))
    copy = tmp_path / "generator"
    assert copied_generator_version(copy) == source_version()  # the same source, the same digest
    with open(tmp_path / changed, "a") as handle:
        handle.write("\n# one more line\n")
    assert copied_generator_version(copy) != source_version()

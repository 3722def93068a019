"""Suite format: deterministic expansion, hashes, and errors that name file, line and key."""
from __future__ import annotations

import textwrap

import pytest
import suites_standin as standin

from suites.loader import Versions, load_suite
from clipformat.yaml_loader import SpecError

VERSIONS = Versions(generator="0.1.0", blender="5.0.1")


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text))
    return path


@pytest.fixture
def scenes(tmp_path):
    write(tmp_path / "field.yaml", """\
        name: field
        num_frames: 4
        altitude_m: 10
        light: {sun_elevation_deg: 40}
    """)
    return tmp_path


def load(path, versions=VERSIONS):
    return load_suite(path, resolve=standin.resolve_scene, versions=versions)


SWEEP = """\
    name: sweep-test
    clips:
      - id: single
        scene: ../field.yaml
        overrides: {altitude_m: 7}
      - sweep:
          scene: ../field.yaml
          id: "alt{altitude}-sun{sun}"
          axes:
            altitude: {key: altitude_m, values: [5, 20.0]}
            sun: {key: light.sun_elevation_deg, values: [10, 60]}
"""


def test_sweep_expands_in_order_with_last_axis_fastest(scenes):
    suite = load(write(scenes / "suites" / "s.yaml", SWEEP))
    assert [c.id for c in suite.clips] == ["single", "alt5-sun10", "alt5-sun60", "alt20-sun10", "alt20-sun60"]
    assert suite.clips[0].spec["altitude_m"] == 7
    last = suite.clips[-1]
    assert last.spec["altitude_m"] == 20.0 and last.spec["light"]["sun_elevation_deg"] == 60
    assert last.tags == {"altitude": 20.0, "sun": 60}
    assert last.overrides == {"clip_id": "alt20-sun60", "altitude_m": 20.0, "light": {"sun_elevation_deg": 60}}
    assert last.spec["clip_id"] == "alt20-sun60"


def test_hash_is_stable_and_moves_with_specs_and_versions(scenes):
    path = write(scenes / "suites" / "s.yaml", SWEEP)
    first, again = load(path), load(path)
    assert first.hash == again.hash and len(first.hash) == 64
    assert first.clip_keys() == again.clip_keys()
    assert load(path, Versions("0.1.0", "5.0.2")).hash != first.hash
    assert load(path, Versions("0.2.0", "5.0.1")).hash != first.hash
    assert first.hash_for("final") != first.hash
    write(scenes / "field.yaml", "name: field\nnum_frames: 4\naltitude_m: 10\nlight: {sun_elevation_deg: 41}\n")
    changed = load(path)
    assert changed.hash != first.hash
    assert changed.clip_keys()[0] != first.clip_keys()[0]  # 'single' takes the scene's sun
    assert changed.clip_keys()[2] == first.clip_keys()[2]  # 'alt5-sun60' overrides it


def test_labelled_axis_values_name_clips_and_tags(scenes):
    suite = load(write(scenes / "suites" / "mix.yaml", """\
        clips:
          - sweep:
              scene: ../field.yaml
              id: "mix-{people}"
              axes:
                people:
                  key: actors
                  values:
                    alone: [{action: wave_both}]
                    walker: [{action: wave_both}, {action: walk}]
    """))
    assert [c.id for c in suite.clips] == ["mix-alone", "mix-walker"]
    assert suite.clips[1].tags == {"people": "walker"} and len(suite.clips[1].spec["actors"]) == 2


def test_dotted_override_keys_equal_nesting(scenes):
    a = load(write(scenes / "suites" / "a.yaml", """\
        clips:
          - {id: x, scene: ../field.yaml, overrides: {light.sun_elevation_deg: 5}}
    """))
    b = load(write(scenes / "suites" / "b.yaml", """\
        clips:
          - {id: x, scene: ../field.yaml, overrides: {light: {sun_elevation_deg: 5}}}
    """))
    assert a.name == "a" and a.clip_keys() == b.clip_keys()


@pytest.mark.parametrize("text, line, key, words", [
    ("clips:\n  - id: a\n    scene: ../nope.yaml\n", 3, "clips[0].scene", "scene file not found"),
    ("clips:\n  - id: a\n    scene: ../field.yaml\n  - id: a\n    scene: ../field.yaml\n", 4, "clips[1]",
     "used twice"),
    ("clips:\n  - id: a b\n    scene: ../field.yaml\n", 2, "clips[0].id", "no spaces"),
    ("clips:\n  - id: a\n    scene: ../field.yaml\n    overide: {}\n", 4, "clips[0].overide", "unknown key"),
    ("clips:\n  - sweep:\n      scene: ../field.yaml\n      axes:\n        alt: {key: altitude_m, values: []}\n",
     5, "clips[0].sweep.axes.alt.values", "non-empty"),
    ("clips:\n  - sweep:\n      scene: ../field.yaml\n      id: 'x{alt}'\n      axes:\n"
     "        a: {key: altitude_m, values: [1]}\n", 4, "clips[0].sweep.id", "unknown axis"),
    ("clips:\n  - id: a\n    scene: ../field.yaml\n    frames: 3\n", 4, "clips[0].frames", "unknown key"),
    ("name: x\n", 1, "clips", "non-empty list"),
])
def test_errors_name_file_line_and_key(scenes, text, line, key, words):
    path = write(scenes / "suites" / "bad.yaml", text)
    with pytest.raises(SpecError) as info:
        load(path)
    assert info.value.file == str(path)
    assert (info.value.line, info.value.key) == (line, key)
    assert words in info.value.message


def test_a_resolver_error_is_reported_at_the_suite_entry(scenes):
    def strict(scene, overrides=None):
        raise SpecError(str(scene), 3, "altitude_m", "must be between 5 and 40")
    path = write(scenes / "suites" / "s.yaml", "clips:\n  - id: a\n    scene: ../field.yaml\n")
    with pytest.raises(SpecError) as info:
        load_suite(path, resolve=strict, versions=VERSIONS)
    assert info.value.line == 2 and "field.yaml:3" in info.value.message


def test_unknown_suite_name_lists_the_known_ones():
    with pytest.raises(SpecError) as info:
        load_suite("no-such-suite", resolve=standin.resolve_scene, versions=VERSIONS)
    assert "no suite named 'no-such-suite'" in str(info.value) and "known suites" in str(info.value)


def test_render_suite_lists_the_shipped_ci_smoke_suite(capsys):
    from benchmark.cli import main
    assert main(["render-suite", "ci-smoke", "--list"]) == 0
    lines = capsys.readouterr().out.strip().split("\n")
    assert len(lines) == 5 and lines[-1].startswith("suite ci-smoke: 4 clips, hash ")
    assert [line.split("\t")[0] for line in lines[:4]] == [
        "wave-hover-9m", "walk-hover-9m", "wave-walker-legs-10m", "trees-wind-9m"]


def test_render_suite_reports_a_bad_suite_with_file_line_and_key(tmp_path, capsys):
    from benchmark.cli import main
    path = write(tmp_path / "bad.yaml", "clips:\n  - id: a\n    scene: missing.yaml\n")
    assert main(["render-suite", str(path), "--list"]) == 2
    assert f"{path}:3: key 'clips[0].scene': scene file not found" in capsys.readouterr().err


def test_every_shipped_suite_loads_with_the_real_resolver():
    from suites.loader import SUITES_DIR
    sizes = {}
    for path in sorted(SUITES_DIR.glob("*-mini.yaml")) + [SUITES_DIR / "ci-smoke.yaml", SUITES_DIR / "uav-trials.yaml"]:
        suite = load_suite(path)
        sizes[suite.name] = len(suite.clips)
        assert len(set(suite.clip_keys())) == len(suite.clips), f"{path}: two clips render the same thing"
    assert sizes["uav-trials"] == 22 and sizes["ci-smoke"] == 4 and sizes["kth-like-mini"] == 24


def test_a_part_keeps_the_whole_suites_order_and_hash(scenes):
    from suites.loader import select_clips
    suite = load(write(scenes / "suites" / "s.yaml", SWEEP))
    part = select_clips(suite, "alt20-*, single")
    assert [c.id for c in part.clips] == ["single", "alt20-sun10", "alt20-sun60"]
    assert part.hash == suite.hash and part.clip_ids == [c.id for c in suite.clips]
    assert select_clips(part, "single").clip_ids == part.clip_ids
    with pytest.raises(ValueError, match="'alt7-\\*' matches no clip of suite sweep-test"):
        select_clips(suite, "single,alt7-*")


def test_render_suite_lists_a_part_of_a_suite(capsys):
    from benchmark.cli import main
    assert main(["render-suite", "ci-smoke", "--only", "w*-hover-9m", "--list"]) == 0
    lines = capsys.readouterr().out.strip().split("\n")
    assert [line.split("\t")[0] for line in lines[:2]] == ["wave-hover-9m", "walk-hover-9m"]
    assert lines[-1].startswith("suite ci-smoke: 2 of 4 clips, hash ")
    assert main(["render-suite", "ci-smoke", "--only", "nothing-*", "--list"]) == 2
    assert "--only: 'nothing-*' matches no clip of suite ci-smoke" in capsys.readouterr().err

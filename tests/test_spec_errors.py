import pytest

from clipformat.yaml_loader import SpecError, parse_yaml_text

TEXT = """\
camera:
  fps: 30
  resolution: [640, 480]
actors:
  - id: 1
    action: wave_both
  - id: 2
    action: walk
"""


def test_lines_are_recorded_for_nested_keys_and_list_items():
    doc = parse_yaml_text(TEXT, "scene.yaml")
    assert doc.data["actors"][1]["action"] == "walk"
    assert doc.line_of(("camera", "fps")) == 2
    assert doc.line_of(("actors", 1, "action")) == 8
    assert doc.line_of(("actors", 1, "action", "missing")) == 8


def test_error_names_file_line_and_dotted_key():
    doc = parse_yaml_text(TEXT, "scene.yaml")
    err = doc.error(("actors", 1, "action"), "unknown action 'walkk'")
    assert str(err) == "scene.yaml:8: key 'actors[1].action': unknown action 'walkk'"


def test_duplicate_key_is_an_error_with_its_line():
    with pytest.raises(SpecError) as info:
        parse_yaml_text("a: 1\nb: 2\na: 3\n", "dup.yaml")
    assert info.value.line == 3 and info.value.key == "a"


def test_broken_yaml_and_empty_file_are_spec_errors():
    with pytest.raises(SpecError) as info:
        parse_yaml_text("a: [1, 2\nb: 3\n", "bad.yaml")
    assert info.value.file == "bad.yaml" and info.value.line is not None
    with pytest.raises(SpecError):
        parse_yaml_text("", "empty.yaml")


def test_scalars_keep_their_yaml_types():
    doc = parse_yaml_text("a: 1\nb: 2.5\nc: yes\nd: null\ne: text\n", "t.yaml")
    assert doc.data == {"a": 1, "b": 2.5, "c": True, "d": None, "e": "text"}


def test_check_keys_names_the_unknown_key_and_the_missing_one():
    doc = parse_yaml_text("clip:\n  id: a\n  vidoe: x.mp4\n", "labels.yaml")
    with pytest.raises(SpecError) as info:
        doc.check_keys(("clip",), doc.data["clip"], {"id", "video"})
    assert (info.value.line, info.value.key) == (3, "clip.vidoe")
    with pytest.raises(SpecError) as info:
        doc.check_keys(("clip",), {"id": "a"}, {"id", "video"}, required={"video"})
    assert "missing key 'video'" in str(info.value) and info.value.line == 1


def test_every_reader_words_an_unknown_key_alike(tmp_path):
    """Adapter registrations, scene sections and actors share SpecDocument.check_keys."""
    from detector_adapters.registry import load_registration
    from generator.spec import resolve_text
    registration = tmp_path / "mine.yaml"
    registration.write_text("name: mine\ncommand: [./det]\ntimeout: 5\n")
    with pytest.raises(SpecError) as info:
        load_registration(registration)
    assert str(info.value) == (f"{registration}:3: key 'timeout': unknown key "
                               "(known keys: command, description, env, name, timeout_s, version)")
    with pytest.raises(SpecError) as info:
        resolve_text("seed: 1\ncamera:\n  fsp: 30\n", "scene.yaml")
    assert str(info.value).startswith("scene.yaml:3: key 'camera.fsp': unknown key (known keys: exposure_ev, fps,")
    with pytest.raises(SpecError) as info:
        resolve_text("actors:\n  - id: 1\n    positon: [0, 0]\n", "scene.yaml")
    assert str(info.value).startswith("scene.yaml:3: key 'actors[0].positon': unknown key (known keys: action,")

"""Suites: named lists of clips, written as scenes or parameter sweeps (docs/suites.md).

A suite file is YAML::

    name: ci-smoke
    preset: draft                 # optional render preset for every clip
    clips:
      - id: wave-10m              # one clip: a scene file plus overrides
        scene: ../field.yaml      # relative to the suite file
        overrides: {flight: {altitude_m: 10}}
        tags: {row: 1}            # free labels carried to the results
      - sweep:                    # a cartesian product of axes, expanded in order
          scene: ../field.yaml
          id: "alt-{altitude}"    # optional template over the axis names
          axes:
            altitude: {key: flight.altitude_m, values: [5, 10, 20, 40]}

Expansion is deterministic: entries in file order; within a sweep, the product of the
axes in the order written, the last axis varying fastest. Each clip is resolved with
``generator.api.resolve_scene`` (plain Python, no Blender); the clip's cache key hashes
that resolved spec with the render preset and the generator and Blender versions, and
the suite hash hashes the clips' ids and keys. Every error names file, line and key.
"""
from __future__ import annotations

import fnmatch
import importlib.metadata
import itertools
import json
import os
import re
from pathlib import Path
from typing import Any, Callable

from suites.model import CLIP_ID_PATTERN, Suite, SuiteClip, Versions, canonical_hash, canonical_json
from generator import source_version
from clipformat.yaml_loader import SpecDocument, SpecError, load_yaml

REPO_ROOT = Path(__file__).resolve().parent.parent
SUITES_DIR = REPO_ROOT / "scenes" / "suites"
SUITE_KEYS = {"name", "description", "preset", "clips", "paper", "definitions"}  # definitions: YAML anchors only
CLIP_KEYS = {"id", "scene", "overrides", "tags"}
SWEEP_KEYS = {"scene", "id", "overrides", "tags", "axes"}
AXIS_KEYS = {"key", "values"}  # no key: each value is a mapping of overrides, merged

SCENE_PATH_VARIABLE = "WAVEBENCH_SCENE_PATH"  # more folders a suite may take scenes from (os.pathsep-separated)
SCENE_SUFFIXES = {".yaml", ".yml"}

Resolver = Callable[..., dict]


def current_versions() -> Versions:
    """The generator's and Blender's versions, read without importing bpy."""
    return Versions(generator=str(source_version()), blender=importlib.metadata.version("bpy"))


def default_resolver() -> Resolver:
    try:
        from generator.api import resolve_scene
    except ImportError as exc:
        raise RuntimeError(f"generator.api.resolve_scene is not available: {exc}") from None
    return resolve_scene


def suite_path(name_or_path: str | Path) -> Path:
    """A suite name resolves to scenes/suites/<name>.yaml; anything with a suffix or slash is a path."""
    text = str(name_or_path)
    if text.endswith((".yaml", ".yml")) or "/" in text or Path(text).exists():
        return Path(text)
    path = SUITES_DIR / f"{text}.yaml"
    if not path.exists():
        known = ", ".join(sorted(p.stem for p in SUITES_DIR.glob("*.yaml"))) or "none"
        raise SpecError(str(path), None, "<root>", f"no suite named '{text}' (known suites: {known})")
    return path


def load_suite(name_or_path: str | Path, resolve: Resolver | None = None,
               versions: Versions | None = None) -> Suite:
    """Load, expand and resolve a suite. `resolve` defaults to generator.api.resolve_scene."""
    path = suite_path(name_or_path)
    doc = load_yaml(path)
    data = doc.data
    if isinstance(data, dict) and ("real_footage" in data or data.get("format") == "wavebench-real/1"):
        from suites.real_footage import load_real_suite
        return load_real_suite(doc, path)
    _check_mapping(doc, (), SUITE_KEYS)
    name = data.get("name", path.stem)
    if not isinstance(name, str) or not CLIP_ID_PATTERN.match(name):
        raise doc.error(("name",), f"must be a short name of letters, digits, '.', '_' or '-', got {name!r}")
    preset = _suite_preset(doc)
    entries = data.get("clips")
    if not isinstance(entries, list) or not entries:
        raise doc.error(("clips",), "must be a non-empty list of clips or sweeps")
    resolve = resolve or default_resolver()
    clips: list[SuiteClip] = []
    seen: dict[str, str] = {}
    for index, entry in enumerate(entries):
        for clip in _expand_entry(doc, ("clips", index), entry, path.parent):
            if clip["id"] in seen:
                raise doc.error(clip["path"], f"clip id '{clip['id']}' is used twice (first at {seen[clip['id']]})")
            seen[clip["id"]] = clip["source"]
            clips.append(_resolve_clip(doc, clip, resolve, preset))
    return Suite(name=name, path=path, description=str(data.get("description", "")), preset=preset,
                 clips=clips, versions=versions or current_versions(), paper=data.get("paper") or {})


def select_clips(suite: Suite, patterns: str) -> Suite:
    """The part of `suite` that `patterns` names: comma-separated clip ids or shell patterns
    ("trial-0*"), each of which must match a clip. Raises ValueError naming the pattern."""
    tokens = [t.strip() for t in patterns.split(",") if t.strip()]
    if not tokens:
        raise ValueError("--only: give clip ids or patterns, comma-separated (e.g. trial-01,trial-1*)")
    ids = [clip.id for clip in suite.clips]
    chosen: set[str] = set()
    for token in tokens:
        matched = [clip_id for clip_id in ids if fnmatch.fnmatchcase(clip_id, token)]
        if not matched:
            raise ValueError(f"--only: '{token}' matches no clip of suite {suite.name} "
                             f"(its clips: {_id_range(ids)})")
        chosen.update(matched)
    return suite.part(sorted(chosen))


def _id_range(ids: list[str]) -> str:
    return ", ".join(ids) if len(ids) <= 6 else f"{', '.join(ids[:3])}, ..., {ids[-1]} ({len(ids)} clips)"


def _expand_entry(doc: SpecDocument, where: tuple, entry: Any, base: Path) -> list[dict]:
    if not isinstance(entry, dict):
        raise doc.error(where, "each clip must be a mapping with 'scene' (or a 'sweep' mapping)")
    if "sweep" in entry:
        if set(entry) != {"sweep"}:
            raise doc.error(where, "a sweep entry has only the key 'sweep'")
        return _expand_sweep(doc, where + ("sweep",), entry["sweep"], base)
    _check_mapping(doc, where, CLIP_KEYS, required={"id", "scene"})
    clip_id = entry["id"]
    if not isinstance(clip_id, str) or not CLIP_ID_PATTERN.match(clip_id):
        raise doc.error(where + ("id",), f"must be letters, digits, '.', '_' or '-' (no spaces), got {clip_id!r}")
    return [{
        "id": clip_id, "path": where,
        "scene": _scene_path(doc, where + ("scene",), base),
        "overrides": _overrides(doc, where + ("overrides",), entry.get("overrides")),
        "tags": _tags(doc, where + ("tags",), entry.get("tags")),
        "source": f"{doc.file}:{doc.line_of(where)}",
    }]


def _expand_sweep(doc: SpecDocument, where: tuple, sweep: Any, base: Path) -> list[dict]:
    if not isinstance(sweep, dict):
        raise doc.error(where, "a sweep must be a mapping with 'scene' and 'axes'")
    _check_mapping(doc, where, SWEEP_KEYS, required={"scene", "axes"})
    scene = _scene_path(doc, where + ("scene",), base)
    common = _overrides(doc, where + ("overrides",), sweep.get("overrides"))
    tags = _tags(doc, where + ("tags",), sweep.get("tags"))
    axes = _axes(doc, where + ("axes",), sweep["axes"])
    template = sweep.get("id") or scene.stem + "".join(f"-{name}{{{name}}}" for name in axes)
    if not isinstance(template, str):
        raise doc.error(where + ("id",), "must be a text template such as 'alt-{altitude}'")
    clips = []
    names = list(axes)
    for labelled in itertools.product(*(axes[name][1] for name in names)):
        labels = {name: label for name, (label, _) in zip(names, labelled)}
        point = {name: value for name, (_, value) in zip(names, labelled)}
        try:
            clip_id = template.format(**{name: _id_text(label) for name, label in labels.items()})
        except (KeyError, IndexError, ValueError) as exc:
            raise doc.error(where + ("id",), f"template {template!r} names an unknown axis or is malformed ({exc})") from None
        if not CLIP_ID_PATTERN.match(clip_id):
            raise doc.error(where + ("id",), f"expands to {clip_id!r}, which is not a valid clip id")
        overrides = json.loads(json.dumps(common))
        for name, value in point.items():
            if axes[name][0] is None:
                overrides = _deep_merge(overrides, value)
            else:
                _set_dotted(overrides, axes[name][0], value)
        clips.append({
            "id": clip_id, "path": where, "scene": scene, "overrides": overrides,
            "tags": {**tags, **labels},
            "source": f"{doc.file}:{doc.line_of(where)}",
        })
    return clips


def _axes(doc: SpecDocument, where: tuple, axes: Any) -> dict[str, tuple[str, list]]:
    """{axis name: (dotted scene key, [(label, value), ...])} in the order written.

    `values` is a list (each value labels itself) or a mapping label -> value, for values
    such as lists of actors that need a short name in clip ids and tags."""
    if not isinstance(axes, dict) or not axes:
        raise doc.error(where, "must be a mapping of axis name -> {key: scene.key, values: [...]}")
    out = {}
    for name, axis in axes.items():
        here = where + (name,)
        if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name):
            raise doc.error(here, "axis names are identifiers (letters, digits, '_')")
        if not isinstance(axis, dict):
            raise doc.error(here, "must be a mapping with 'key' and 'values'")
        _check_mapping(doc, here, AXIS_KEYS, required={"values"})
        key, values = axis.get("key"), axis["values"]
        if key is not None:
            if not isinstance(key, str) or not key:
                raise doc.error(here + ("key",), "must be a dotted scene key such as 'flight.altitude_m'")
            _split_dotted(doc, here + ("key",), key)
        if isinstance(values, dict) and values:
            labelled = [(str(label), value) for label, value in values.items()]
        elif isinstance(values, list) and values:
            labelled = [(value, value) for value in values]
        else:
            raise doc.error(here + ("values",), "must be a non-empty list, or a mapping label -> value")
        if len({canonical_json(v) for _, v in labelled}) != len(labelled):
            raise doc.error(here + ("values",), "lists a value twice")
        if key is None:
            if not isinstance(values, dict):
                raise doc.error(here + ("values",), "an axis without 'key' needs a mapping label -> overrides")
            labelled = [(label, _overrides(doc, here + ("values", label), value)) for label, value in labelled]
        out[name] = (key, labelled)
    return out


def _id_text(value: Any) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    if isinstance(value, (dict, list)):
        return canonical_hash(value)[:8]  # give such values labels: values: {label: value}
    return str(value)


def _split_dotted(doc: SpecDocument, where: tuple, key: str) -> list[str]:
    parts = key.split(".")
    if any(not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", part) for part in parts):
        raise doc.error(where, f"{key!r} is not a dotted key of names (such as 'flight.altitude_m')")
    return parts


def _deep_merge(base: dict, extra: dict) -> dict:
    """Mappings merge key by key; any other value (lists too) replaces."""
    out = dict(base)
    for key, value in extra.items():
        out[key] = _deep_merge(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) \
            else json.loads(json.dumps(value))
    return out


def _set_dotted(target: dict, key: str, value: Any) -> None:
    *parents, last = key.split(".")
    for part in parents:
        target = target.setdefault(part, {})
    target[last] = value


def _overrides(doc: SpecDocument, where: tuple, value: Any) -> dict:
    """Nested overrides; a key with dots ('flight.altitude_m: 10') is the same as nesting."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise doc.error(where, "must be a mapping of scene keys to values")
    out: dict = {}
    for key, item in value.items():
        parts = _split_dotted(doc, where + (key,), key)
        nested = _overrides(doc, where + (key,), item) if isinstance(item, dict) else item
        target = out
        for part in parts[:-1]:
            target = target.setdefault(part, {})
        if isinstance(nested, dict) and isinstance(target.get(parts[-1]), dict):
            target[parts[-1]].update(nested)
        else:
            target[parts[-1]] = nested
    return out


def _tags(doc: SpecDocument, where: tuple, value: Any) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise doc.error(where, "must be a mapping of label -> value")
    return dict(value)


def _scene_path(doc: SpecDocument, where: tuple, base: Path) -> Path:
    value = doc_value(doc, where)
    if not isinstance(value, str) or not value:
        raise doc.error(where, "must be the path of a scene YAML, relative to the suite file")
    path = (base / value).resolve()
    if path.suffix not in SCENE_SUFFIXES:
        raise doc.error(where, f"a scene file must end in .yaml or .yml: {value}")
    roots = scene_roots(base)
    if not any(path.is_relative_to(root) for root in roots):
        raise doc.error(where, f"scene file {path} is outside the folders a suite may read "
                               f"({', '.join(map(str, roots))}); add its folder to {SCENE_PATH_VARIABLE} to allow it")
    if not path.is_file():
        raise doc.error(where, f"scene file not found: {value} (looked at {path})")
    return path


def scene_roots(suite_folder: Path) -> list[Path]:
    """The folders a suite's scene paths may resolve into (after symlinks): the project, the
    folder above the suite file's own (scenes/ for scenes/suites/x.yaml, the project's own
    layout) and those listed in WAVEBENCH_SCENE_PATH."""
    listed = [Path(entry).resolve() for entry in os.environ.get(SCENE_PATH_VARIABLE, "").split(os.pathsep) if entry]
    return list(dict.fromkeys([REPO_ROOT, suite_folder.resolve().parent, *listed]))


def doc_value(doc: SpecDocument, where: tuple) -> Any:
    value = doc.data
    for part in where:
        value = value[part]
    return value


def _suite_preset(doc: SpecDocument) -> str | None:
    value = doc.data.get("preset")
    if value is not None and not isinstance(value, str):
        raise doc.error(("preset",), f"must be a render preset name such as draft or final, got {value!r}")
    return value


def _check_mapping(doc: SpecDocument, where: tuple, allowed: set, required: set = frozenset()) -> None:
    doc.check_keys(where, doc_value(doc, where), allowed, required)


def _resolve_clip(doc: SpecDocument, clip: dict, resolve: Resolver, preset: str | None) -> SuiteClip:
    if "clip_id" in clip["overrides"]:
        raise doc.error(clip["path"] + ("overrides", "clip_id"), "a clip's id is its entry's 'id' "
                        "(checked as a name); overrides cannot set clip_id")
    overrides = {"clip_id": clip["id"], **clip["overrides"]}
    if preset is not None:
        overrides = _deep_merge({"render": {"preset": preset}}, overrides)  # a clip's own preset wins
    try:
        spec = resolve(clip["scene"], overrides)
    except SpecError as exc:
        raise doc.error(clip["path"], f"clip '{clip['id']}': {exc}") from None
    return SuiteClip(id=clip["id"], scene=clip["scene"], overrides=overrides, spec=spec,
                     tags=clip["tags"], source=clip["source"])

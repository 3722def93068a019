"""YAML loading that remembers where every key came from, and the one error type for bad specs.

Plain Python (no Blender). Every validator reports problems as
``SpecError(file, line, key, message)`` so the user sees e.g.::

    scenes/demo.yaml:14: key 'camera.fps': must be a number between 1 and 240, got 'fast'

Every file is read the same way, whatever it holds (scene, suite, adapter registration,
real-footage labels): a regular file of at most ``MAX_FILE_BYTES``; UTF-8 only; no NaN or
infinity anywhere; no alias that names a collection containing itself; and aliases may
repeat at most ``MAX_ALIAS_VALUES`` values in all, so a small file can never expand into
millions of values (a YAML "billion laughs").
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Collection

import yaml

KeyPath = tuple  # e.g. ("actors", 0, "action") ; ints index lists
MAX_ALIAS_VALUES = 20_000  # the largest suite in scenes/ holds ~1,500 values in all
MAX_FILE_BYTES = 16 * 2**20  # the largest YAML file in the repository is ~12 kB


class SpecError(ValueError):
    """A problem in a scene or suite file, located by file, line and dotted key."""

    def __init__(self, file: str, line: int | None, key: str, message: str):
        self.file, self.line, self.key, self.message = file, line, key, message
        where = f"{file}:{line}" if line else file
        super().__init__(f"{where}: key '{key}': {message}")


def dotted(path: KeyPath) -> str:
    """('actors', 0, 'action') -> 'actors[0].action'."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "<root>"


@dataclass
class SpecDocument:
    """Parsed YAML as plain dicts/lists, plus the 1-based line of every key path."""

    data: Any
    file: str
    lines: dict[KeyPath, int] = field(default_factory=dict)

    def line_of(self, path: KeyPath) -> int | None:
        """Line of `path`, or of its nearest ancestor present in the file."""
        path = tuple(path)
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return self.lines.get((), None)

    def error(self, path: KeyPath, message: str) -> SpecError:
        return SpecError(self.file, self.line_of(path), dotted(path), message)

    def check_keys(self, path: KeyPath, value: Any, allowed: Collection[str],
                   required: Collection[str] = ()) -> dict:
        """`value` (found at `path`) when it is a mapping with only `allowed` keys and every
        `required` one. The key check of every file, in one wording: a value that is no
        mapping and a missing key at the mapping's line, an unknown key at its own line (the
        first in the file), each naming the known keys in sorted order."""
        path = tuple(path)
        known = ", ".join(sorted(allowed))
        if not isinstance(value, dict):
            raise self.error(path, f"must be a section of keys ({known}), got {value!r}")
        for key in value:
            if key not in allowed:
                raise self.error(path + (key,), f"unknown key (known keys: {known})")
        for key in sorted(required):
            if key not in value:
                raise self.error(path, f"missing key '{key}'")
        return value


def _convert(node: yaml.Node, path: KeyPath, lines: dict, file: str) -> Any:
    lines[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        out = {}
        for key_node, value_node in node.value:
            key = key_node.value
            if not isinstance(key_node, yaml.ScalarNode):
                raise SpecError(file, key_node.start_mark.line + 1, dotted(path), "keys must be plain names")
            if key in out:
                raise SpecError(file, key_node.start_mark.line + 1, dotted(path + (key,)), "key given twice")
            lines[path + (key,)] = key_node.start_mark.line + 1
            out[key] = _convert(value_node, path + (key,), lines, file)
            lines[path + (key,)] = key_node.start_mark.line + 1
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_convert(item, path + (i,), lines, file) for i, item in enumerate(node.value)]
    return _scalar(node, path, file)


def _scalar(node: yaml.ScalarNode, path: KeyPath, file: str) -> Any:
    if node.value == "" and not node.style:
        return None
    line = node.start_mark.line + 1
    try:
        value = yaml.safe_load(yaml.serialize(node))
    except (yaml.YAMLError, ValueError) as exc:
        problem = getattr(exc, "problem", None) or str(exc)
        raise SpecError(file, line, dotted(path), f"cannot read the value {_short(node.value)}: {problem}") from None
    if not is_finite(value):
        raise SpecError(file, line, dotted(path), f"must be a finite number, got {_short(node.value)} "
                        "(NaN and infinities are refused in every file)")
    return value


def _short(text: str, limit: int = 40) -> str:
    return repr(text if len(text) <= limit else text[:limit] + "...")


def is_finite(value: Any) -> bool:
    """False for NaN, the infinities and integers too large for a float; True for anything else."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return True
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


class _AliasCheck:
    """One walk over the composed node graph, each distinct node once: refuses a collection
    that contains itself (`&x [1, *x]`) and aliases that repeat more than MAX_ALIAS_VALUES
    values in all. Mapping keys are not walked (`_convert` takes plain names only)."""

    def __init__(self, file: str):
        self.file = file
        self.sizes: dict[int, int] = {}  # id(node) -> values in its expanded subtree
        self.open: set[int] = set()      # ids of the collections being walked
        self.repeated = 0

    def size(self, node: yaml.Node, path: KeyPath, line: int) -> int:
        key = id(node)
        if key in self.open:
            raise SpecError(self.file, line, dotted(path), "an alias names a collection that contains it "
                            "(a recursive anchor)")
        if key in self.sizes:
            self.repeated += self.sizes[key]
            if self.repeated > MAX_ALIAS_VALUES:
                raise SpecError(self.file, line, dotted(path), f"aliases repeat more than {MAX_ALIAS_VALUES} "
                                "values in all (the limit for one file, against alias bombs)")
            return self.sizes[key]
        self.open.add(key)
        total = 1 + sum(self.size(child, child_path, child_line)
                        for child, child_path, child_line in _children(node, path))
        self.open.discard(key)
        self.sizes[key] = total
        return total


def _children(node: yaml.Node, path: KeyPath):
    """(child node, its key path, its line) of a mapping's values or a sequence's items."""
    if isinstance(node, yaml.MappingNode):
        for key_node, value_node in node.value:
            yield value_node, path + (key_node.value,), key_node.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            yield item, path + (i,), item.start_mark.line + 1


def parse_yaml_text(text: str, file: str) -> SpecDocument:
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        raise SpecError(file, line, "<root>", f"not valid YAML: {exc.problem}") from None
    except yaml.reader.ReaderError as exc:
        line = text.count("\n", 0, exc.position) + 1
        raise SpecError(file, line, "<root>", f"not YAML text: character U+{exc.character:04X} is not allowed "
                        "(a binary file?)") from None
    except RecursionError:
        raise SpecError(file, None, "<root>", "nested too deeply to read") from None
    if root is None:
        raise SpecError(file, 1, "<root>", "the file is empty")
    _AliasCheck(file).size(root, (), root.start_mark.line + 1)
    lines: dict[KeyPath, int] = {}
    data = _convert(root, (), lines, file)
    return SpecDocument(data=data, file=file, lines=lines)


def load_yaml(path: str | Path) -> SpecDocument:
    path = Path(path)
    if path.exists() and not path.is_file():
        raise SpecError(str(path), None, "<root>", "not a regular file")
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise SpecError(str(path), None, "<root>", "file not found") from None
    except OSError as exc:
        raise SpecError(str(path), None, "<root>", f"cannot read: {exc.strerror}") from None
    if len(data) > MAX_FILE_BYTES:
        raise SpecError(str(path), None, "<root>", f"larger than {MAX_FILE_BYTES // 2**20} MB, the limit "
                        "for a YAML file")
    return parse_yaml_text(utf8_text(data, str(path)), str(path))


def utf8_text(data: bytes, file: str) -> str:
    """`data` decoded as UTF-8; anything else is refused at the line of its first bad byte."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise SpecError(file, line, "<root>", f"not UTF-8 text (byte {exc.start} is 0x{data[exc.start]:02x}); "
                        "save the file as UTF-8") from None

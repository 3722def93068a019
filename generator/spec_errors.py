"""YAML loading that remembers where every key came from, and the one error type for bad specs.

Plain Python (no Blender). Every validator reports problems as
``SpecError(file, line, key, message)`` so the user sees e.g.::

    scenes/demo.yaml:14: key 'camera.fps': must be a number between 1 and 240, got 'fast'
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

KeyPath = tuple  # e.g. ("actors", 0, "action") ; ints index lists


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

    def check_keys(self, path: KeyPath, value: Any, allowed: set, required: set = frozenset()) -> None:
        """Raise unless `value` (found at `path`) is a mapping with only `allowed` keys and
        every `required` one."""
        if not isinstance(value, dict):
            raise self.error(path, "must be a mapping")
        for key in value:
            if key not in allowed:
                raise self.error(tuple(path) + (key,), f"unknown key (known: {', '.join(sorted(allowed))})")
        for key in sorted(required):
            if key not in value:
                raise self.error(path, f"missing key '{key}'")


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
    return yaml.safe_load(yaml.serialize(node)) if node.value != "" or node.style else None


def parse_yaml_text(text: str, file: str) -> SpecDocument:
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        raise SpecError(file, line, "<root>", f"not valid YAML: {exc.problem}") from None
    if root is None:
        raise SpecError(file, 1, "<root>", "the file is empty")
    lines: dict[KeyPath, int] = {}
    data = _convert(root, (), lines, file)
    return SpecDocument(data=data, file=file, lines=lines)


def load_yaml(path: str | Path) -> SpecDocument:
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise SpecError(str(path), None, "<root>", "file not found") from None
    except OSError as exc:
        raise SpecError(str(path), None, "<root>", f"cannot read: {exc.strerror}") from None
    return parse_yaml_text(text, str(path))

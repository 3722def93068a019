"""The adapter registry: Python adapters by entry point, external commands by YAML file.

Python adapters register in the entry-point group ``wavebench.adapters`` (pyproject.toml);
the registry imports one only when it is asked for, checks that it subclasses
`detector_adapters.base.Adapter`, and lists the known names when a name is wrong. An
external command in any language registers through a small YAML file (docs/adapters.md)::

    name: my_detector
    version: "1.3"
    command: ["{here}/build/my_detector", "--config", "{here}/my.ini"]
    timeout_s: 300
"""
from __future__ import annotations

import importlib.metadata
import math
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

from clipformat.yaml_loader import SpecError, load_yaml

from .base import Adapter

GROUP = "wavebench.adapters"
YAML_KEYS = {"name", "version", "description", "command", "timeout_s", "env"}
YAML_REQUIRED = ("name", "command")
PLACEHOLDERS = ("{frames}", "{fps}", "{here}")
NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]{0,127}$")  # adapter names are path components of results


def valid_timeout(value) -> bool:
    """A per-clip limit: a number of seconds above zero and finite (not .nan, .inf or a bool)."""
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value) and value > 0)


class AdapterError(ValueError):
    """An adapter that cannot be found, loaded or checked."""


@dataclass
class CommandAdapter(Adapter):
    """An external program registered by a YAML file; spoken to only through the protocol.

    `argv` may hold the placeholders {frames}, {fps} (the clip's frames folder and frame
    rate) and {here} (the folder of the YAML file). Without {frames} and {fps} the harness
    appends ``--frames DIR --fps F``.
    """

    name: str = ""
    version: str = "0"
    description: str = ""
    argv: tuple = ()
    here: Path = Path(".")
    timeout_s: float | None = None
    env: dict | None = None

    def command(self, frames_dir: Path, fps: float) -> list[str]:
        values = {"{frames}": str(frames_dir), "{fps}": repr(float(fps)), "{here}": str(self.here)}
        out = []
        for arg in self.argv:
            for placeholder, value in values.items():
                arg = arg.replace(placeholder, value)
            out.append(arg)
        if not any("{frames}" in a or "{fps}" in a for a in self.argv):
            out += ["--frames", str(frames_dir), "--fps", repr(float(fps))]
        return out


def load_registration(path: str | Path) -> CommandAdapter:
    """Read one YAML registration; every problem names the file, line and key."""
    doc = load_yaml(path)
    data = doc.check_keys((), doc.data, YAML_KEYS, YAML_REQUIRED)
    name = data["name"]
    if not isinstance(name, str) or not NAME.match(name):
        raise doc.error(("name",), f"must be a name of letters, digits, '_' or '-', got {name!r}")
    command = data["command"]
    if isinstance(command, str):
        command = shlex.split(command)
    if not isinstance(command, list) or not command or not all(isinstance(a, str) for a in command):
        raise doc.error(("command",), "must be a non-empty list of strings (or one shell-quoted string)")
    timeout = data.get("timeout_s")
    if timeout is not None and not valid_timeout(timeout):
        raise doc.error(("timeout_s",), f"must be a positive finite number of seconds, got {timeout!r}")
    env = data.get("env")
    if env is not None and not (isinstance(env, dict) and all(isinstance(v, (str, int, float)) for v in env.values())):
        raise doc.error(("env",), "must map variable names to strings")
    version = data.get("version", "0")
    if not isinstance(version, (str, int, float)) or isinstance(version, bool):
        raise doc.error(("version",), f"must be a string, got {version!r}")
    return CommandAdapter(
        name=name, version=str(version), description=str(data.get("description", "")),
        argv=tuple(command), here=Path(path).resolve().parent,
        timeout_s=float(timeout) if timeout is not None else None,
        env={k: str(v) for k, v in env.items()} if env else None,
    )


def _check_class(name: str, where: str, cls: type) -> None:
    """The facts the harness relies on: a name that is a path component, a valid timeout."""
    if not NAME.match(name):
        raise AdapterError(f"adapter '{name}' ({where}): the name must be letters, digits, '_' or '-'")
    if cls.timeout_s is not None and not valid_timeout(cls.timeout_s):
        raise AdapterError(f"adapter '{name}' ({where}): timeout_s must be a positive finite number "
                           f"of seconds, got {cls.timeout_s!r}")


class Registry:
    """Every adapter the harness can run: entry points plus YAML registrations."""

    def __init__(self, yaml_files=(), group: str = GROUP, extra_entry_points=()):
        """`extra_entry_points` (importlib.metadata.EntryPoint) join the installed ones."""
        found = [*importlib.metadata.entry_points(group=group), *extra_entry_points]
        self._entry_points = {ep.name: ep for ep in found}
        self._commands: dict[str, CommandAdapter] = {}
        for path in yaml_files:
            self.add_yaml(path)

    def add_yaml(self, path: str | Path) -> str:
        adapter = load_registration(path)
        if adapter.name in self._entry_points or adapter.name in self._commands:
            raise SpecError(str(path), None, "name", f"adapter name '{adapter.name}' is already registered")
        self._commands[adapter.name] = adapter
        return adapter.name

    def names(self) -> list[str]:
        return sorted([*self._entry_points, *self._commands])

    def get(self, name: str) -> Adapter:
        """A fresh instance of the adapter registered as `name`."""
        if name in self._commands:
            return self._commands[name]
        entry = self._entry_points.get(name)
        if entry is None:
            raise AdapterError(f"unknown adapter '{name}'; known adapters: {', '.join(self.names())}")
        try:
            cls = entry.load()
        except Exception as exc:  # an entry point that does not import is reported, not raised raw
            raise AdapterError(f"adapter '{name}' ({entry.value}) cannot be loaded: "
                               f"{type(exc).__name__}: {exc}") from exc
        if not (isinstance(cls, type) and issubclass(cls, Adapter)):
            raise AdapterError(f"adapter '{name}' ({entry.value}) is not a subclass of "
                               f"detector_adapters.base.Adapter")
        if cls.name and cls.name != name:
            raise AdapterError(f"adapter '{name}' ({entry.value}) calls itself '{cls.name}'; "
                               f"the entry-point name and the class's `name` must agree")
        _check_class(name, entry.value, cls)
        adapter = cls()
        adapter.name = name
        return adapter

    def resolve(self, tokens) -> list[Adapter]:
        """Adapters for names or YAML paths (a token ending in .yaml/.yml is registered first)."""
        out = []
        for token in tokens:
            if token.endswith((".yaml", ".yml")):
                token = self.add_yaml(token)
            out.append(self.get(token))
        return out

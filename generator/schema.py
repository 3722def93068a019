"""A small schema checker: typed fields with defaults, ranges and choices.

Plain Python. A schema is a nested dict whose leaves are ``Field``s and whose inner
nodes are dicts (sections); ``ListOf`` describes a list of sections. ``check`` walks
a parsed document, reports the first problem through ``SpecDocument.error`` (file,
line, dotted key) and returns a copy with every default filled in. Defaults live in
the schema only.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from clipformat.yaml_loader import KeyPath, SpecDocument, is_finite

NUMBER, INTEGER, BOOLEAN, TEXT, VECTOR = "number", "integer", "boolean", "text", "vector"


@dataclass(frozen=True)
class Field:
    kind: str
    default: Any = None
    min: float | None = None
    max: float | None = None
    choices: tuple = ()
    length: int | None = None        # for vectors: exact number of entries
    nullable: bool = False           # None is a valid value (meaning "from the preset")
    help: str = ""


@dataclass(frozen=True)
class ListOf:
    item: dict
    min_items: int = 0
    help: str = ""


def _num(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else f"{value:g}"


def _describe(field: Field) -> str:
    if field.choices:
        return "one of " + ", ".join(map(str, field.choices))
    kind = {NUMBER: "a number", INTEGER: "a whole number", BOOLEAN: "true or false",
            TEXT: "text", VECTOR: f"a list of {field.length or 'some'} numbers"}[field.kind]
    if field.min is not None and field.max is not None:
        kind += f" between {_num(field.min)} and {_num(field.max)}"
    elif field.min is not None:
        kind += f" >= {_num(field.min)}"
    elif field.max is not None:
        kind += f" <= {_num(field.max)}"
    return kind


def _is_number(value: Any) -> bool:
    """A finite int or float (YAML files cannot hold NaN or infinities; overrides given in code can)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and is_finite(value)


def _in_range(field: Field, value: float) -> bool:
    return (field.min is None or value >= field.min) and (field.max is None or value <= field.max)


def check_value(doc: SpecDocument, path: KeyPath, field: Field, value: Any) -> Any:
    if value is None and field.nullable:
        return None
    bad = doc.error(path, f"must be {_describe(field)}, got {value!r}")
    if field.choices:
        if value not in field.choices:
            raise bad
        return value
    if field.kind == BOOLEAN:
        if not isinstance(value, bool):
            raise bad
        return value
    if field.kind == TEXT:
        if not isinstance(value, str):
            raise bad
        return value
    if field.kind == INTEGER:
        if not (_is_number(value) and float(value).is_integer() and _in_range(field, value)):
            raise bad
        return int(value)
    if field.kind == NUMBER:
        if not (_is_number(value) and _in_range(field, value)):
            raise bad
        return float(value)
    if field.kind == VECTOR:
        if not isinstance(value, list) or (field.length and len(value) != field.length) or not value:
            raise bad
        if not all(_is_number(v) and _in_range(field, v) for v in value):
            raise bad
        return [float(v) for v in value]
    raise AssertionError(field.kind)


def check(doc: SpecDocument, path: KeyPath, schema: dict, data: Any) -> dict:
    """Validate `data` (a section at `path`) against `schema`; return it with defaults."""
    data = doc.check_keys(path, {} if data is None else data, schema)
    out = {}
    for key, node in schema.items():
        sub = path + (key,)
        if isinstance(node, Field):
            out[key] = check_value(doc, sub, node, data.get(key, node.default))
        elif isinstance(node, ListOf):
            out[key] = check_list(doc, sub, node, data.get(key))
        else:
            out[key] = check(doc, sub, node, data.get(key))
    return out


def check_list(doc: SpecDocument, path: KeyPath, node: ListOf, data: Any) -> list | None:
    if data is None:
        return None
    if not isinstance(data, list) or len(data) < node.min_items:
        raise doc.error(path, f"must be a list of at least {node.min_items} entries, got {data!r}")
    return [check(doc, path + (i,), node.item, item) for i, item in enumerate(data)]


def _default_text(field: Field) -> str:
    if field.default is None:
        return "null" if field.nullable else "-"
    if isinstance(field.default, bool):
        return str(field.default).lower()
    return str(field.default)


def reference_rows(schema: dict, prefix: str = "") -> list[str]:
    """Markdown table rows `| key | type | default | meaning |` for every key of `schema`."""
    rows = []
    for key, node in schema.items():
        name = f"{prefix}{key}"
        if isinstance(node, Field):
            rows.append(f"| `{name}` | {_describe(node)} | {_default_text(node)} | {node.help} |")
        elif isinstance(node, ListOf):
            rows.append(f"| `{name}` | list | null | {node.help} |")
            rows += reference_rows(node.item, f"{name}[]." )
        else:
            rows += reference_rows(node, f"{name}.")
    return rows

"""The pipeline's defaults (the paper's numbers) read from src/params.def, the one place where
they are written, so that the Python baselines use the same window, band, alpha and
thresholds as the C++ detector without repeating them.

params.def lines read: PARAM(type, name, default, "doc"); int, double, bool and string types.
"""
from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

PARAMS_DEF = Path(__file__).resolve().parent / "src" / "params.def"
_LINE = re.compile(r'^PARAM\(\s*(int|double|bool|string),\s*(\w+),\s*("[^"]*"|[^,]+?),\s*"')
_CONVERT = {"int": int, "double": float, "bool": lambda text: {"true": True, "false": False}[text],
            "string": lambda text: text.strip('"')}


@lru_cache(maxsize=1)
def paper_defaults() -> dict[str, int | float | bool | str]:
    """{parameter name: default} of every PARAM line in params.def."""
    values = {}
    for number, line in enumerate(PARAMS_DEF.read_text().splitlines(), start=1):
        match = _LINE.match(line)
        if line.startswith("PARAM(") and not match:
            raise ValueError(f"{PARAMS_DEF}:{number}: not a PARAM(type, name, default, \"doc\") line")
        if match:
            kind, name, default = match.groups()
            values[name] = _CONVERT[kind](default.strip())
    return values

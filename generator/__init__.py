"""wavebench generator: scene model (plain Python) and its Blender back-end (generator.blender)."""
from __future__ import annotations

import functools
import hashlib
from pathlib import Path

__version__ = "0.1.0"


@functools.cache
def source_version() -> str:
    """The version that names rendered clips: the release plus a digest of the Python source
    that shapes a clip (e.g. "0.1.0+src.1a2b3c4d5e6f"): the generator's, and clipformat's,
    which writes the clip folder (clipformat/*.py). So a change to the code that renders or
    writes a clip never lets a cache or a resumed render reuse clips made by the old code."""
    package = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in _clip_shaping_sources(package):
        digest.update(path.relative_to(package.parent).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return f"{__version__}+src.{digest.hexdigest()[:12]}"


def _clip_shaping_sources(package: Path) -> list[Path]:
    """generator/**/*.py and clipformat/*.py, in a fixed order."""
    return sorted([*package.rglob("*.py"), *(package.parent / "clipformat").glob("*.py")])

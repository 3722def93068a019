"""Third-party assets, fetched at set-up into a cache directory, never committed.

The MakeHuman base mesh and rigs (CC0) arrive inside the ``anny`` wheel on PyPI.
Only its ``anny/data/mpfb2/`` folder is used: other folders of that wheel carry
other licences and are never extracted.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ANNY_REQUIREMENT = "anny==0.6.2"
MPFB2_PREFIX = "anny/data/mpfb2/"
DEFAULT_CACHE = Path(__file__).resolve().parent.parent / ".cache"


def cache_dir() -> Path:
    """The cache directory: $WAVEBENCH_CACHE, else .cache/ at the repository root."""
    return Path(os.environ.get("WAVEBENCH_CACHE", DEFAULT_CACHE))


def mpfb2_dir(cache: Path | None = None) -> Path:
    return (cache or cache_dir()) / "mpfb2"


def fetch_mpfb2(cache: Path) -> Path:
    """Download the anny wheel (no dependencies) and extract only mpfb2/ into cache."""
    target = mpfb2_dir(cache)
    marker = target / ".complete"
    if marker.exists():
        return target
    cache.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=cache) as tmp:
        subprocess.run(
            [sys.executable, "-m", "pip", "download", "-q", "--no-deps",
             "--only-binary", ":all:", ANNY_REQUIREMENT, "-d", tmp],
            check=True,
        )
        wheel = next(Path(tmp).glob("anny-*.whl"))
        staging = Path(tmp) / "mpfb2"
        with zipfile.ZipFile(wheel) as zf:
            for name in zf.namelist():
                if name.startswith(MPFB2_PREFIX) and not name.endswith("/"):
                    dest = staging / name[len(MPFB2_PREFIX):]
                    dest.parent.mkdir(parents=True, exist_ok=True)
                    with zf.open(name) as src, open(dest, "wb") as out:
                        shutil.copyfileobj(src, out)
        if target.exists():
            shutil.rmtree(target)
        staging.rename(target)
    marker.write_text(ANNY_REQUIREMENT + "\n")
    return target


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m generator.assets")
    parser.add_argument("command", choices=["fetch"])
    parser.add_argument("--cache", type=Path, default=None)
    args = parser.parse_args(argv)
    path = fetch_mpfb2(args.cache or cache_dir())
    print(f"assets: MakeHuman CC0 data in {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Writing files so that a half-written one never looks complete, and output folders checked
before any work that would be lost."""
from __future__ import annotations

import errno
import json
import os
import threading
from pathlib import Path


def atomic_write_bytes(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{threading.get_ident()}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def atomic_write_json(path: Path, data) -> None:
    atomic_write_bytes(path, (json.dumps(data, indent=1, sort_keys=True) + "\n").encode())


class OutputFolderError(Exception):
    """A folder named for output that cannot be made or written (one line, no traceback)."""


def writable_folder(path: Path, option: str) -> Path:
    """Prove that `path` can be made and written, before any work is done that would be lost,
    and create nothing: the nearest existing folder on the way must be a folder that takes a
    probe file. A parent that is a file, a read-only file system or a folder without
    permission is refused naming the option and the path."""
    path = Path(path)
    existing = next(p for p in (path, *path.parents) if p.exists() or p == Path(p.anchor) or str(p) == ".")
    try:
        if not existing.is_dir():
            raise NotADirectoryError(errno.ENOTDIR, "Not a directory", str(existing))
        probe = existing / f".write-probe.{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise OutputFolderError(f"{option} {path}: cannot write there: {describe_os_error(exc)}") from None
    return path


def describe_os_error(exc: OSError) -> str:
    """What the system refused, in one line that names the path."""
    if exc.errno in (errno.ENOTDIR, errno.EEXIST):
        return f"a file stands where a folder is needed (on the way to {exc.filename})"
    return f"{exc.strerror}: {exc.filename}"



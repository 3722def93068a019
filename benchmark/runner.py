"""Running one adapter process on one clip, with a timeout, and reading its output.

The process gets its own session (process group) so that a timeout kills it and any
children it started. stdout and stderr go to files, never pipes, so an adapter that
writes a lot can never block on a full pipe. A crash, a timeout, or malformed output
is returned as a failed `RunRecord` with its reason; nothing here raises for them.
"""
from __future__ import annotations

import os
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from detector_adapters.base import Adapter

from .detections import Detections, MalformedOutput, parse_lines

DEFAULT_TIMEOUT_BASE_S = 60.0  # default per-clip limit: base + per frame (docs/adapters.md)
DEFAULT_TIMEOUT_PER_FRAME_S = 1.0
STDERR_TAIL_CHARS = 2000

OK, CRASHED, TIMEOUT, MALFORMED, NOT_STARTED = "ok", "crashed", "timeout", "malformed", "not_started"


@dataclass
class RunRecord:
    status: str
    reason: str
    detections: Detections | None
    wall_s: float
    stdout_lines: int
    stderr_tail: str
    raw_output: bytes = b""

    @property
    def ok(self) -> bool:
        return self.status == OK


def default_timeout(num_frames: int) -> float:
    return DEFAULT_TIMEOUT_BASE_S + DEFAULT_TIMEOUT_PER_FRAME_S * num_frames


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def _kill_group(process: subprocess.Popen) -> None:
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    process.wait()


def run_clip(adapter: Adapter, frames_dir: Path, fps: float, num_frames: int,
             timeout_s: float | None = None) -> RunRecord:
    """Run `adapter` on one clip's frames; never raises for the adapter's own failures."""
    limit = timeout_s or adapter.timeout_s or default_timeout(num_frames)
    argv = adapter.command(Path(frames_dir), fps)
    env = {**os.environ, **(getattr(adapter, "env", None) or {})}
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        started = time.perf_counter()
        try:
            process = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                       start_new_session=True, env=env)
        except OSError as exc:
            return RunRecord(NOT_STARTED, f"cannot start {argv[0]!r}: {exc.strerror or exc}", None, 0.0, 0, "")
        try:
            returncode = process.wait(timeout=limit)
            timed_out = False
        except subprocess.TimeoutExpired:
            _kill_group(process)
            returncode, timed_out = process.returncode, True
        wall = time.perf_counter() - started
        out.seek(0)
        err.seek(0)
        raw = out.read()
        stderr_tail = err.read()[-STDERR_TAIL_CHARS:].decode("utf-8", "replace")
    lines = raw.decode("utf-8", "replace").splitlines()
    record = RunRecord(OK, "", None, wall, len(lines), stderr_tail, raw)
    if timed_out:
        record.status, record.reason = TIMEOUT, f"no exit after {limit:g} s (killed); {len(lines)} lines written"
        return record
    if returncode != 0:
        how = f"killed by {_signal_name(-returncode)}" if returncode < 0 else f"exit status {returncode}"
        record.status, record.reason = CRASHED, f"{how} after {len(lines)} of {num_frames} lines"
        return record
    try:
        record.detections = parse_lines(lines, num_frames)
    except MalformedOutput as exc:
        record.status, record.reason = MALFORMED, str(exc)
    return record

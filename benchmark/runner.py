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
import threading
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


class LiveProcesses:
    """The adapter processes running now, so that an interrupted run can kill them all."""

    def __init__(self):
        self._lock = threading.Lock()
        self._processes: set = set()

    def add(self, process: subprocess.Popen) -> None:
        with self._lock:
            self._processes.add(process)

    def discard(self, process: subprocess.Popen) -> None:
        with self._lock:
            self._processes.discard(process)

    def kill_all(self) -> None:
        with self._lock:
            processes = list(self._processes)
        for process in processes:
            _kill_group(process)


def run_clip(adapter: Adapter, frames_dir: Path, fps: float, num_frames: int,
             timeout_s: float | None = None, live: LiveProcesses | None = None) -> RunRecord:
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
        if live is not None:
            live.add(process)
        try:
            returncode = process.wait(timeout=limit)
            timed_out = False
        except subprocess.TimeoutExpired:
            _kill_group(process)
            returncode, timed_out = process.returncode, True
        except BaseException:  # Ctrl-C: the adapter has its own session and would not see it
            _kill_group(process)
            raise
        finally:
            if live is not None:
                live.discard(process)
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

"""Running one adapter process on one clip, with a timeout, and reading its output.

Each adapter runs under benchmark/supervise.py, started in a new session (process group):
the supervisor is a child subreaper, so when the adapter ends - exit, crash, timeout or
an interrupted run - every process the adapter started is killed, setsid() ones too. The
working directory is a fresh temporary folder (never the cache or the results), removed
after the clip. stdout and stderr go to files, never pipes, so an adapter that writes a
lot can never block on a full pipe; stdout is capped at MAX_STDOUT_BYTES per clip and
MAX_LINE_BYTES per line (beyond: the adapter is killed, the clip is `malformed`, "too
large"). A crash, a timeout, or malformed output is returned as a failed `RunRecord` with
its reason; nothing here raises for them.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from detector_adapters.base import PLATFORM_ENV, PLATFORM_FILE, PROTOCOL_VERSION, Adapter
from detector_adapters.registry import valid_timeout

from .detections import Detections, MalformedOutput, parse_lines
from .supervise import START_FAILED, START_FAILED_MARK

DEFAULT_TIMEOUT_BASE_S = 60.0  # default per-clip limit: base + per frame (docs/adapters.md)
DEFAULT_TIMEOUT_PER_FRAME_S = 1.0
STDERR_TAIL_CHARS = 2000
MAX_STDOUT_BYTES = 64 * 1024 * 1024  # per clip
MAX_LINE_BYTES = 1024 * 1024  # per stdout line
POLL_S = 0.1  # how often the stdout size is checked while the adapter runs
STOP_GRACE_S = 5.0  # the supervisor's time to clean up after SIGTERM, before SIGKILL
SUPERVISOR = Path(__file__).with_name("supervise.py")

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


def clip_limit(adapter: Adapter, timeout_s: float | None, num_frames: int) -> float:
    """The first of the run's --timeout, the adapter's timeout_s and the default that is set;
    a set value that is not a valid limit raises ValueError."""
    for source, value in (("--timeout", timeout_s), (f"adapter '{adapter.name}' timeout_s", adapter.timeout_s)):
        if value is not None:
            if not valid_timeout(value):
                raise ValueError(f"{source}: must be a positive finite number of seconds, got {value!r}")
            return float(value)
    return default_timeout(num_frames)


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def _kill_session(process: subprocess.Popen) -> None:
    """SIGKILL what is left of the supervisor's process group (if the adapter killed its
    supervisor, its children that did not call setsid() are still in it)."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _stop(process: subprocess.Popen) -> None:
    """Ask the supervisor to kill the adapter's tree; SIGKILL its session if it does not exit."""
    try:
        process.send_signal(signal.SIGTERM)
        process.wait(timeout=STOP_GRACE_S)
    except subprocess.TimeoutExpired:
        pass
    _kill_session(process)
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
            _stop(process)


def _wait(process: subprocess.Popen, out, limit: float) -> str | None:
    """Wait for the supervisor; returns TIMEOUT or MALFORMED when it had to be stopped."""
    deadline = time.monotonic() + limit
    while True:
        try:
            process.wait(timeout=max(0.0, min(POLL_S, deadline - time.monotonic())))
            return None
        except subprocess.TimeoutExpired:
            pass
        if os.fstat(out.fileno()).st_size > MAX_STDOUT_BYTES:
            _stop(process)
            return MALFORMED
        if time.monotonic() >= deadline:
            _stop(process)
            return TIMEOUT


def _read_capped(out) -> bytes | None:
    """The adapter's stdout; None when it is larger than MAX_STDOUT_BYTES (never read then)."""
    if os.fstat(out.fileno()).st_size > MAX_STDOUT_BYTES:
        return None
    out.seek(0)
    return out.read(MAX_STDOUT_BYTES + 1)


def _stderr_tail(err) -> str:
    size = os.fstat(err.fileno()).st_size
    err.seek(max(0, size - 4 * STDERR_TAIL_CHARS))
    return err.read().decode("utf-8", "replace")[-STDERR_TAIL_CHARS:]


def _start_failure(returncode: int, stderr_tail: str) -> str | None:
    """The supervisor's one-line report when the adapter's program could not be started."""
    if returncode != START_FAILED:
        return None
    lines = stderr_tail.strip().splitlines()
    if lines and lines[-1].startswith(START_FAILED_MARK):
        return "cannot start" + lines[-1][len(START_FAILED_MARK):]
    return None


def _long_line(raw: bytes) -> int | None:
    """The 1-based number of the first stdout line longer than MAX_LINE_BYTES, if any."""
    start = 0
    for number, end in enumerate(_line_ends(raw), start=1):
        if end - start > MAX_LINE_BYTES:
            return number
        start = end + 1
    return None


def _line_ends(raw: bytes):
    position = raw.find(b"\n")
    while position != -1:
        yield position
        position = raw.find(b"\n", position + 1)
    yield len(raw)


def adapter_environment(adapter: Adapter, frames_dir: Path) -> dict:
    """The adapter's environment: ours, its own extra variables, and the protocol's (version 2:
    WAVEBENCH_PROTOCOL, and WAVEBENCH_PLATFORM naming the frames folder's platform.json when
    there is one; a variable of that name inherited from the harness's caller is dropped)."""
    env = {**os.environ, **(getattr(adapter, "env", None) or {})}
    env.pop(PLATFORM_ENV, None)
    env["WAVEBENCH_PROTOCOL"] = str(PROTOCOL_VERSION)
    platform = frames_dir / PLATFORM_FILE
    if platform.is_file():
        env[PLATFORM_ENV] = str(platform.resolve())
    return env


def run_clip(adapter: Adapter, frames_dir: Path, fps: float, num_frames: int,
             timeout_s: float | None = None, live: LiveProcesses | None = None) -> RunRecord:
    """Run `adapter` on one clip's frames; never raises for the adapter's own failures."""
    try:
        limit = clip_limit(adapter, timeout_s, num_frames)
    except ValueError as exc:
        return RunRecord(NOT_STARTED, str(exc), None, 0.0, 0, "")
    argv = [sys.executable, "-I", str(SUPERVISOR), *adapter.command(Path(frames_dir), fps)]
    env = adapter_environment(adapter, Path(frames_dir))
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err, \
            tempfile.TemporaryDirectory(prefix="wavebench-work-") as work:
        started = time.perf_counter()
        process = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                   start_new_session=True, env=env, cwd=work)
        if live is not None:
            live.add(process)
        try:
            stopped = _wait(process, out, limit)
            _kill_session(process)
        except BaseException:  # Ctrl-C or SIGTERM: the adapter has its own session and would not see it
            _stop(process)
            raise
        finally:
            if live is not None:
                live.discard(process)
        wall = time.perf_counter() - started
        raw = _read_capped(out)
        stderr_tail = _stderr_tail(err)
    return _record(raw, stderr_tail, process.returncode, stopped, wall, limit, num_frames)


def _record(raw: bytes | None, stderr_tail: str, returncode: int, stopped: str | None, wall: float,
            limit: float, num_frames: int) -> RunRecord:
    """The RunRecord of a finished run from its captured output and how it ended."""
    cannot_start = _start_failure(returncode, stderr_tail)
    if cannot_start:
        return RunRecord(NOT_STARTED, cannot_start, None, wall, 0, stderr_tail)
    if raw is None or len(raw) > MAX_STDOUT_BYTES:
        reason = f"stdout too large: more than {MAX_STDOUT_BYTES // (1024 * 1024)} MiB (killed)"
        return RunRecord(MALFORMED, reason, None, wall, 0, stderr_tail)
    lines = raw.decode("utf-8", "replace").splitlines()
    record = RunRecord(OK, "", None, wall, len(lines), stderr_tail, raw)
    if stopped == TIMEOUT:
        record.status, record.reason = TIMEOUT, f"no exit after {limit:g} s (killed); {len(lines)} lines written"
        return record
    if returncode != 0:
        how = f"killed by {_signal_name(-returncode)}" if returncode < 0 else f"exit status {returncode}"
        record.status, record.reason = CRASHED, f"{how} after {len(lines)} of {num_frames} lines"
        return record
    long_line = _long_line(raw)
    if long_line is not None:
        record.status = MALFORMED
        record.reason = f"stdout line {long_line}: too large (more than {MAX_LINE_BYTES // 1024} KiB)"
        return record
    try:
        record.detections = parse_lines(lines, num_frames)
    except MalformedOutput as exc:
        record.status, record.reason = MALFORMED, str(exc)
    return record

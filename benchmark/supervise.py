"""The supervisor of one adapter process: no descendant of the adapter outlives it.

    python -I benchmark/supervise.py ARGV...

The harness (benchmark/runner.py) starts this script in a new session and the adapter as
its only child, in the same session. The script makes itself a child subreaper
(prctl PR_SET_CHILD_SUBREAPER, Linux), so every process the adapter's tree orphans - one
that called setsid() too - is re-parented to it instead of to init. When the adapter
exits, or when the supervisor gets SIGTERM, SIGINT or SIGHUP (the harness's timeout or
interrupt; the adapter is then killed with SIGKILL), it kills every child it has, reaps
them, and repeats until none is left (a killed child's own children are re-parented to
it in turn). Then it ends the way the adapter ended: the same exit status, or killed by
the same signal, so the harness reads the adapter's own status.

A program that cannot be started: exit status START_FAILED and one stderr line starting
with START_FAILED_MARK. Standard library only, so it runs with `python -I` from any
working directory. Its limit: an adapter that kills this supervisor (same user) can leave
setsid() children behind; the harness then kills the session that is left.
"""
import ctypes
import os
import resource
import signal
import subprocess
import sys

PR_SET_CHILD_SUBREAPER = 36
START_FAILED = 127
START_FAILED_MARK = "wavebench-supervise: cannot start"
STOP_SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)


def set_subreaper() -> None:
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_CHILD_SUBREAPER) failed")


def children_of(pid: int) -> list[int]:
    """Pids whose parent is `pid`, read from /proc/<pid>/stat (field 4, after the name)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as handle:
                fields = handle.read().rsplit(b")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(entry))
    return found


def kill_all_children() -> None:
    """SIGKILL and reap every child until none is left (orphans keep arriving as parents die)."""
    own = os.getpid()
    while True:
        pids = children_of(own)
        if not pids:
            return
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        for pid in pids:
            try:
                os.waitpid(pid, 0)
            except ChildProcessError:
                pass


def end_like(returncode: int) -> None:
    """Exit with the adapter's status, or die of the adapter's signal (without a core file)."""
    if returncode >= 0:
        sys.exit(returncode)
    number = -returncode
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    if number not in (signal.SIGKILL, signal.SIGSTOP):  # those two have no handler to reset
        signal.signal(number, signal.SIG_DFL)
    os.kill(os.getpid(), number)
    sys.exit(128 + number)  # a signal whose default action is not to terminate


def main(argv: list[str]) -> None:
    stop_requested = []
    adapter = None

    def stop(signum, frame):
        stop_requested.append(signum)
        if adapter is not None:
            adapter.kill()

    for number in STOP_SIGNALS:
        signal.signal(number, stop)
    set_subreaper()
    if stop_requested:
        sys.exit(128 + stop_requested[0])
    try:
        adapter = subprocess.Popen(argv, stdin=subprocess.DEVNULL)
    except OSError as exc:
        print(f"{START_FAILED_MARK} {argv[0]!r}: {exc.strerror or exc}", file=sys.stderr, flush=True)
        sys.exit(START_FAILED)
    if stop_requested:
        adapter.kill()
    returncode = adapter.wait()
    kill_all_children()
    end_like(returncode)


if __name__ == "__main__":
    main(sys.argv[1:])

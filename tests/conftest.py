"""Test-session set-up shared by every test file."""
from __future__ import annotations

import signal


def pytest_configure(config):
    """Let the interruption tests' children see Ctrl-C even when the suite was started with
    SIGINT ignored (a background job of a non-interactive shell: `make test &`, nohup, CI
    runners). An ignored signal stays ignored across exec; a handled one is reset to the
    default, so replacing SIG_IGN by Python's own handler here gives every child the default."""
    if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)

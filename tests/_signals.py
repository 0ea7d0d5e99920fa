"""Starting a child that a test will interrupt with SIGINT."""

from __future__ import annotations

import signal


def default_sigint() -> None:
    """A Popen preexec_fn: the child starts with SIGINT's default disposition. A shell starts
    a background job (`make test &`, nohup) with SIGINT ignored, and Python then leaves it
    ignored, so the test's Ctrl-C would reach the child only while a motion's own handler
    is installed."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)

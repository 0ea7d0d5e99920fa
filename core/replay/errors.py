"""Errors of replays and live views."""

from __future__ import annotations

from robobasis.core.errors import RobobasisError


class ReplayError(RobobasisError):
    """A replay or live view cannot be made: an unreadable model or mesh, a file that cannot
    be written, a viewer that does not start. The message says which and why."""

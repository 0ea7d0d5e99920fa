"""Errors of the thesis application."""

from __future__ import annotations

from robobasis import RobobasisError


class ThesisRunFailed(RobobasisError, RuntimeError):
    """A step of the main job or of an experiment could not be done; the message says which
    robot and why."""

"""Errors of the benchmarks."""

from __future__ import annotations

from robobasis.core.errors import RobobasisError


class PeerMissing(RobobasisError, RuntimeError):
    """A peer library a `--peers` benchmark compares against is not installed; the message
    names the distribution and the extra that installs it."""


class PeerMismatch(RobobasisError, RuntimeError):
    """A peer's model of a robot is not the robot's (its FK differs): its figures would be
    for another problem."""


__all__ = ["PeerMismatch", "PeerMissing"]

"""Errors of motion planning: a motion refused because it would collide."""

from __future__ import annotations

from robobasis.core.execution.errors import TrajectoryRefused


class CollisionRefused(TrajectoryRefused):
    """A motion (or its target) would bring the robot closer than the padding to itself, an
    object, the floor or another robot; nothing moved. The message names the pair and where."""

"""Errors of motion planning: a motion refused because it would collide."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.execution.errors import TrajectoryRefused


class CollisionRefused(TrajectoryRefused):
    """A motion (or its target) would bring the robot closer than the padding to itself, an
    object, the floor or another robot; nothing moved. The message names the pair and where."""

    def __init__(
        self,
        message: str,
        pair: tuple[str, str] | None = None,
        joints: ArrayLike | None = None,
    ) -> None:
        super().__init__(message)
        self.pair = pair
        """The robot's link and what it would touch (another link, an obstacle), if known."""
        self.joints = None if joints is None else np.asarray(joints, dtype=float).tolist()
        """The configuration in which they touch, if known."""

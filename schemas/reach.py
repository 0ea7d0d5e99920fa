"""reach: bring the tool to a target position (and orientation) in the world frame."""

from __future__ import annotations

from typing import Literal

from ._types import Position3, UnitQuaternionXYZW
from .motion import MotionInput
from .outcome import MotionOutcome


class ReachInput(MotionInput):
    """Where the tool goes and how."""

    target_position: Position3
    """Tool position to reach, world frame (m)."""
    orientation: Literal["keep", "free"] | UnitQuaternionXYZW = "keep"
    """keep: the tool's current orientation; free: any orientation; or a world-frame
    quaternion (x, y, z, w)."""
    target_offset: Position3 = (0.0, 0.0, 0.0)
    """Added to target_position (world, m): e.g. stop 5 cm above a found object."""
    path: Literal["cartesian", "joint"] = "cartesian"
    """cartesian: a straight line of the tool (orientation interpolated); joint: a straight
    line in joint space to the IK solution."""


class ReachOutcome(MotionOutcome):
    """Outcome of reach."""

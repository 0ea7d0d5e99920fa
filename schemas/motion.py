"""Inputs shared by the behaviors that move the tool."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ._model import StrictModel
from ._types import FiniteFloat, PositiveFloat


class MotionInput(StrictModel):
    """Tolerances and speed of a motion."""

    position_tolerance: PositiveFloat = 1e-4
    """Largest final position error counted as success (m)."""
    orientation_tolerance: PositiveFloat = 1e-3
    """Largest final orientation error counted as success (rad)."""
    speed_scale: FiniteFloat = Field(1.0, ge=0.01, le=1)
    """Fraction of the joint velocity and acceleration limits to use, 0.01 to 1 (the robot's
    max_trajectory_duration bounds how long the slowed motion may last)."""
    record_trajectory: bool = False
    """Include the executed joint trajectory in the outcome."""
    skill: str | None = None
    """Follow a learned skill (a name in the world's skill library, or a skill file path)
    instead of a straight line."""
    avoid: Literal["refuse", "plan"] = "refuse"
    """When the direct path collides: refuse (nothing moves), or plan a collision-free joint
    path around the obstacles (RRT-Connect) to the same target."""
    skill_tau: FiniteFloat = Field(1.0, gt=0, le=100)
    """Temporal scaling of the skill: 2 takes twice the demonstration's time."""

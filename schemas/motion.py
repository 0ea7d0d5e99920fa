"""Inputs shared by the behaviors that move the tool."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from ._types import PositiveFloat


class MotionInput(BaseModel):
    """Tolerances and speed of a motion."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    position_tolerance: PositiveFloat = 1e-4
    """Largest final position error counted as success (m)."""
    orientation_tolerance: PositiveFloat = 1e-3
    """Largest final orientation error counted as success (rad)."""
    speed_scale: float = Field(1.0, gt=0, le=1)
    """Fraction of the joint velocity and acceleration limits to use."""
    record_trajectory: bool = False
    """Include the executed joint trajectory in the outcome."""

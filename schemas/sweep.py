"""A sweep spec: one behavior (or sequence) over robots and a grid of parameter values."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

from .sequence import StepId


class SweepSpec(BaseModel):
    """Every combination of robot and grid point is one independent run."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    version: int = 1
    behavior: str | None = None
    """The behavior each point runs (or give sequence)."""
    input: dict[str, Any] = {}
    """The behavior's input; ${point.NAME} is the point's value of grid axis NAME, ${point} the
    list of its values in axis order."""
    sequence: str | None = None
    """Or a sequence file (relative to the spec) whose inputs may use ${point.NAME}."""
    robots: list[str] = Field(min_length=1)
    executor: str | None = None
    """Executor for every robot (default: each robot's in plugins.toml)."""
    grid: dict[StepId, list[Any]] = Field(min_length=1)
    """Axes and their values; the points are every combination."""
    home_between: bool = True
    """Send the robot home before each point, so that points do not depend on their order."""

    @model_validator(mode="after")
    def _one_task(self) -> SweepSpec:
        if (self.behavior is None) == (self.sequence is None):
            raise ValueError("give exactly one of behavior or sequence")
        if any(not values for values in self.grid.values()):
            raise ValueError("every grid axis needs at least one value")
        return self

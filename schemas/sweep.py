"""A sweep spec: one behavior (or sequence) over robots and a grid of parameter values."""

from __future__ import annotations

from typing import Any

from pydantic import ConfigDict, Field, model_validator

from ._model import StrictModel
from .sequence import StepId, exactly_one_of, strict_grid


class BehaviorCall(StrictModel):
    """A behavior with a literal input, e.g. {behavior: home} to reset the robot."""

    behavior: str = Field(min_length=1)
    input: dict[str, Any] = {}


def _sweep_rules(schema: dict[str, Any]) -> None:
    exactly_one_of(schema, "behavior", "sequence", ("string", "string"))
    strict_grid(schema["properties"]["grid"])


class SweepSpec(StrictModel):
    """Every combination of robot and grid point is one independent run."""

    model_config = ConfigDict(json_schema_extra=_sweep_rules)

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
    before_each: BehaviorCall | None = None
    """A behavior run before each point, e.g. {behavior: home}, so that points do not depend on
    their order (none by default: each point starts where the last one ended)."""

    @model_validator(mode="after")
    def _one_task(self) -> SweepSpec:
        if (self.behavior is None) == (self.sequence is None):
            raise ValueError("give exactly one of behavior or sequence")
        if any(not values for values in self.grid.values()):
            raise ValueError("every grid axis needs at least one value")
        return self

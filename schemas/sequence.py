"""A sequence file: basis behaviors in order, for any robot (YAML, validated before motion)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field, StringConstraints, model_validator

from ._model import StrictModel
from .pose import Pose
from .scene import Scene
from .world import World

StepId = Annotated[str, StringConstraints(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
ROBOT_NAME_PATTERN = r"^[a-z][a-z0-9_]*$"
"""plugins.toml's rule for robot names (schemas.plugins_config.NAME_PATTERN)."""
RobotName = Annotated[str, StringConstraints(pattern=ROBOT_NAME_PATTERN)]


class RobotSetup(StrictModel):
    """How a robot stands and runs for this file, over its plugins.toml configuration."""

    executor: str | None = None
    """kinematic, pybullet or a plugin's executor (`robobasis robots` lists them)."""
    base_pose: Pose | None = None
    """Where its base stands in the world frame."""
    floor: bool | None = None
    """Whether its motions are checked against the floor (plugins.toml collision.floor)."""
    other_robots: bool | None = None
    """Whether its motions are checked against the other robots where they stand (the
    file's as it sets them up; plugins.toml collision.other_robots)."""


class Retry(StrictModel):
    """Run a failed step again, up to this many times."""

    retry: int = Field(ge=1, le=10)


def exactly_one_of(schema: dict[str, Any], first: str, second: str, kinds: tuple[str, str]) -> None:
    """The JSON Schema form of a validator's 'give exactly one of first or second' rule: one
    of them present with a value of its kind (an explicit null is as good as absent)."""
    schema["oneOf"] = [
        {"required": [name], "properties": {name: {"type": kind}}}
        for name, kind in zip((first, second), kinds, strict=True)
    ]


def strict_grid(grid: dict[str, Any]) -> None:
    """A grid's axis rules in JSON Schema: names like step ids, each with a value or more."""
    grid["additionalProperties"] = False
    grid["minProperties"] = 1
    for axis in grid["patternProperties"].values():
        axis["minItems"] = 1


def _for_each_rules(schema: dict[str, Any]) -> None:
    exactly_one_of(schema, "values", "grid", ("array", "object"))
    schema["properties"]["values"]["anyOf"][0]["minItems"] = 1
    strict_grid(schema["properties"]["grid"]["anyOf"][0])


class ForEach(StrictModel):
    """Repeat a step over values: a list, or the grid of every combination of named axes."""

    model_config = ConfigDict(json_schema_extra=_for_each_rules)

    var: StepId = "item"
    """Name the step's input refers to as ${item} (or ${item.x} for a grid's axis x)."""
    values: list[Any] | None = None
    grid: dict[StepId, list[Any]] | None = None
    """Axes and their values; an item is one value per axis, e.g. {x: 0.3, y: 0.0, z: 0.1};
    ${item} is then the list of the values in axis order."""

    @model_validator(mode="after")
    def _one_source(self) -> ForEach:
        if (self.values is None) == (self.grid is None):
            raise ValueError("give exactly one of values or grid")
        if self.values is not None and not self.values:
            raise ValueError("values must not be empty")
        if self.grid is not None and (not self.grid or any(not v for v in self.grid.values())):
            raise ValueError("every grid axis needs at least one value")
        return self


class Step(StrictModel):
    """One behavior with its input."""

    id: StepId | None = None
    """Name later steps refer to: ${ID.field} is a field of this step's outcome."""
    robot: RobotName | None = None
    """The robot this step runs on (a plugins.toml name); default: the file's robot:, or
    `robobasis run --robot`. Several robots in one file share the world frame."""
    behavior: str = Field(min_length=1)
    """reach, align, home, calibrate, find_colored_object, or a plugin's behavior."""
    input: dict[str, Any] = {}
    """The behavior's input; a value may be a reference: ${step.field}, ${world.objects.NAME...},
    or ${item...} inside for_each."""
    for_each: ForEach | None = None
    on_failure: Literal["stop", "continue"] | Retry = "stop"
    """stop (the default): stop the robot and the sequence; continue; or retry: N."""


EXTENSION_PREFIX = "x-"
"""Top-level keys that start so are the file's own (YAML anchors for what steps share,
notes) and are ignored, as in Docker Compose files."""


def _extension_keys(schema: dict[str, Any]) -> None:
    schema["patternProperties"] = {f"^{EXTENSION_PREFIX}": {}}


class SequenceFile(StrictModel):
    """The whole file."""

    model_config = ConfigDict(json_schema_extra=_extension_keys)

    @model_validator(mode="before")
    @classmethod
    def _without_extensions(cls, data: Any) -> Any:
        if isinstance(data, dict):
            return {
                k: v
                for k, v in data.items()
                if not (isinstance(k, str) and k.startswith(EXTENSION_PREFIX))
            }
        return data

    version: Literal[1] = 1
    robot: str | None = None
    """Robot to run on (plugins.toml name), for every step that names none; `robobasis run
    --robot` overrides it."""
    robots: dict[RobotName, RobotSetup] = {}
    """Per robot, where it stands and what runs it in this file (default: plugins.toml)."""
    world: World = World()
    """Objects, camera and skill library (relative paths are relative to this file)."""
    simulation: Scene | None = None
    """What each robot on the pybullet executor finds in its own simulation: objects and a
    camera (the world above is what the robots know; this is what is there)."""
    steps: list[Step] = Field(min_length=1)

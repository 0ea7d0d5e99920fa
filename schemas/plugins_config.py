"""plugins.toml: which plugins load and how each robot in use is configured."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, StringConstraints, model_validator

from ._model import StrictModel
from ._types import FiniteFloat, Vector3
from .pose import Pose

NAME_PATTERN = r"^[a-z][a-z0-9_]*$"
"""The rule for robot and adapter names: lower-case letters, digits and '_'."""
RobotName = Annotated[str, StringConstraints(pattern=NAME_PATTERN)]


class PluginSources(StrictModel):
    """Where plugins come from besides the `robobasis.adapters` entry point group."""

    modules: list[str] = []
    """Importable module names, e.g. "my_company.robots.kr6"."""
    files: list[str] = []
    """Python files, relative to plugins.toml's folder."""
    disable: list[str] = []
    """Entry point names not to load."""
    import_deadline: float = Field(5.0, gt=0, le=600)
    """Seconds one plugin's import may take; a slower one is reported as failed and the rest
    load (an import waiting on a network or a lock must not hang every command)."""


ROBOT_DATA_PREFIX = "example-robot-data:"
"""How an adapter table names a URDF of the example-robot-data package."""


class AdapterTable(StrictModel):
    """A robot adapter declared in plugins.toml, without Python: from a URDF, or a DH table."""

    urdf: str | None = None
    """The URDF file, relative to plugins.toml, or one of example-robot-data's as
    "example-robot-data:z1_description/urdf/z1.urdf" (or give dh_table)."""
    dh_table: str | None = None
    """Or a DH table file (TOML, YAML or JSON; see dh_table.schema.json), relative to
    plugins.toml."""
    base_frame: str | None = None
    """The link the robot stands on (URDF; a DH table names its own)."""
    tool_frame: str | None = None
    """The link at the tool (URDF; a DH table names its own)."""
    tool_offset: Pose | None = None
    """The controlled tool point in tool_frame, fixed (e.g. a gripper's length along z, or a
    turn that makes the approach axis z); the tool frame is then TOOL_FRAME_offset."""
    joints: list[str] | None = None
    """The joints to keep, in chain order; every other joint is locked (default: all)."""
    locked_values: dict[str, FiniteFloat] = {}
    """Values (rad or m) of locked joints; default 0, or the nearest limit."""
    home: list[FiniteFloat] | None = None
    """Home configuration (rad); default: 0, or mid-range near a limit."""
    package_dirs: list[str] = []
    """Folders (relative to plugins.toml) holding the packages the URDF's package:// URIs
    name; default: found from the URDF's place, and example-robot-data."""
    allowed_collisions: list[tuple[str, str]] = []
    """Link pairs never checked against each other (see CollisionConfig.allowed)."""
    description: str = ""

    @model_validator(mode="after")
    def _one_source(self) -> AdapterTable:
        if (self.urdf is None) == (self.dh_table is None):
            raise ValueError("give exactly one of urdf or dh_table")
        if self.urdf is not None and (self.base_frame is None or self.tool_frame is None):
            raise ValueError("a URDF adapter needs base_frame and tool_frame (link names)")
        if self.dh_table is not None:
            urdf_only = ["base_frame", "tool_frame", "joints", "locked_values", "package_dirs"]
            given = [f for f in urdf_only if f in self.model_fields_set]
            if given:
                raise ValueError(
                    f"{', '.join(given)}: for a URDF adapter only; a DH table names its frames "
                    "and joints itself"
                )
        return self


class Box(StrictModel):
    """An axis-aligned box in the world frame (m)."""

    min: Vector3
    max: Vector3
    name: str = ""

    @model_validator(mode="after")
    def _ordered(self) -> Box:
        if not all(a < b for a, b in zip(self.min, self.max, strict=True)):
            raise ValueError(f"box min {self.min} must be below max {self.max} on every axis")
        return self

    def contains(self, point: tuple[float, float, float] | list[float], grow: float = 0.0) -> bool:
        """Whether the point lies inside the box grown by `grow` on every side (m; a negative
        value shrinks it)."""
        return all(
            lo - grow <= p <= hi + grow for lo, p, hi in zip(self.min, point, self.max, strict=True)
        )


class CollisionConfig(StrictModel):
    """How a robot's motions are checked for collision before they run."""

    padding: float = Field(0.005, gt=0, le=0.1, allow_inf_nan=False)
    """Safety margin around every shape (m): closer than this counts as a collision."""
    floor: bool = True
    """Check the robot against the floor it stands on."""
    floor_height: FiniteFloat | None = None
    """The floor's height in the world (m); default: the robot's support height (the lowest
    point of its fixed shapes, such as its base or pedestal)."""
    other_robots: bool = False
    """Check against the other robots of this configuration where they stand: a connected
    one at its executor's joints, one not connected at its adapter's "park" configuration
    (else home); a task file's robots as the file sets them up. Off by default: Baxter's
    neutral home reaches 0.26 m from the HP3JC's base, so with the built-in cell every
    Baxter motion out of home meets the HP3JC (the main job turns it on for its robots and
    takes Baxter out around it)."""
    allowed: list[tuple[str, str]] = []
    """More link pairs that are never checked against each other, e.g. [["forearm_link",
    "wrist_3_link"]] (adjacent links and pairs that always touch are found by sampling)."""


class RobotConfig(StrictModel):
    """One robot in use: an adapter placed in the world."""

    adapter: str = Field(min_length=1)
    """Name of the adapter (see `robobasis robots`)."""
    base_pose: Pose = Pose()
    """Pose of the robot's base frame in the world frame."""
    tool_frame: str | None = None
    """Tool frame; default: the adapter's."""
    executor: str = "kinematic"
    """Executor that runs this robot's trajectories (see `robobasis robots` for the names)."""
    executor_options: dict[str, FiniteFloat | int | str | bool] = {}
    """Options for the executor's factory, e.g. {period_deadline = 0.2} for pybullet or a real
    driver's address."""
    home: list[FiniteFloat] | None = None
    """Home configuration (rad); default: the adapter's."""
    max_trajectory_duration: float = Field(300.0, gt=0, le=86400)
    """Longest motion (s) the executor accepts; a longer trajectory (a tiny speed_scale, a
    skill replayed over days) is refused before it starts."""
    workspace: Box | None = None
    """The tool must stay inside this box (world frame); a motion leaving it is refused."""
    keep_out: list[Box] = []
    """Boxes the tool must never enter (world frame), e.g. a fixture or a person's side."""
    collision: CollisionConfig = CollisionConfig()
    """Collision checking of every motion: padding, floor, other robots, allowed pairs."""


class PluginsConfig(StrictModel):
    """The whole plugins.toml file."""

    plugins: PluginSources = PluginSources()
    adapters: dict[RobotName, AdapterTable] = {}
    """Adapters declared here, without code (a URDF or a DH table file), by name."""
    robots: dict[RobotName, RobotConfig] = {}
    """Robots by name. When empty, every adapter is a robot of its own name, at the origin."""

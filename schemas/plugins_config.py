"""plugins.toml: which plugins load and how each robot in use is configured."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, StringConstraints

from ._types import FiniteFloat
from .pose import Pose

RobotName = Annotated[str, StringConstraints(pattern=r"^[a-z][a-z0-9_]*$")]


class PluginSources(BaseModel):
    """Where plugins come from besides the `robobasis.adapters` entry point group."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    modules: list[str] = []
    """Importable module names, e.g. "my_company.robots.kr6"."""
    files: list[str] = []
    """Python files, relative to plugins.toml's folder."""
    disable: list[str] = []
    """Entry point names not to load."""


class RobotConfig(BaseModel):
    """One robot in use: an adapter placed in the world."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    adapter: str = Field(min_length=1)
    """Name of the adapter (see `robobasis robots`)."""
    base_pose: Pose = Pose()
    """Pose of the robot's base frame in the world frame."""
    tool_frame: str | None = None
    """Tool frame; default: the adapter's."""
    executor: str = "kinematic"
    """Executor that runs this robot's trajectories."""
    home: list[FiniteFloat] | None = None
    """Home configuration (rad); default: the adapter's."""


class PluginsConfig(BaseModel):
    """The whole plugins.toml file."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    plugins: PluginSources = PluginSources()
    robots: dict[RobotName, RobotConfig] = {}
    """Robots by name. When empty, every adapter is a robot of its own name, at the origin."""

"""The world a behavior acts in: known objects and the camera's calibration."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict

from ._types import PositiveFloat, SceneColor
from .pose import Pose

__all__ = ["SceneColor", "World", "WorldObject"]


class WorldObject(BaseModel):
    """An object known by name."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    pose: Pose
    """Pose in the world frame."""
    shape: Literal["box", "sphere", "cylinder"] = "box"
    size: tuple[PositiveFloat, ...] = (0.05, 0.05, 0.05)
    """Box: x, y, z extents; sphere: radius; cylinder: radius, length (m)."""
    color: SceneColor | None = None
    """How the simulated scene paints it (grey when None)."""


class World(BaseModel):
    """Objects and the camera, all in the shared world frame."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    objects: dict[str, WorldObject] = {}
    camera_pose: Pose | None = None
    """The camera frame in the world frame, from calibration; None when not calibrated."""
    skill_library: str = "skills"
    """Folder of skill files (NAME.skill.json) that `skill: NAME` refers to."""

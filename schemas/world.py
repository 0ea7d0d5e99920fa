"""The world a behavior acts in: known objects and the camera's calibration."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import model_validator

from ._model import StrictModel
from ._types import PositiveFloat
from .colors import SceneColor
from .pose import Pose

__all__ = ["EMPTY_WORLD", "SceneColor", "World", "WorldObject"]


Shape = Literal["box", "sphere", "cylinder"]
SIZES: dict[str, tuple[str, ...]] = {
    "box": ("x extent", "y extent", "z extent"),
    "sphere": ("radius",),
    "cylinder": ("radius", "length"),
}
"""What the size values of each shape are (m)."""
DEFAULT_SIZE: dict[str, tuple[float, ...]] = {
    "box": (0.05, 0.05, 0.05),
    "sphere": (0.025,),
    "cylinder": (0.025, 0.05),
}


class WorldObject(StrictModel):
    """An object known by name."""

    pose: Pose
    """Pose in the world frame."""
    shape: Shape = "box"
    size: tuple[PositiveFloat, ...] = (0.05, 0.05, 0.05)
    """Box: x, y, z extents; sphere: radius; cylinder: radius, length (m). Default: a 5 cm
    cube, sphere or cylinder."""
    color: SceneColor | None = None
    """How the simulated scene paints it (grey when None)."""

    @model_validator(mode="before")
    @classmethod
    def _default_size_for_the_shape(cls, data: Any) -> Any:
        if isinstance(data, dict) and "size" not in data and data.get("shape") in SIZES:
            return {**data, "size": DEFAULT_SIZE[data["shape"]]}
        return data

    @model_validator(mode="after")
    def _size_fits_the_shape(self) -> WorldObject:
        if len(self.size) != len(SIZES[self.shape]):
            raise ValueError(
                f"a {self.shape} has {len(SIZES[self.shape])} size value(s) "
                f"({', '.join(SIZES[self.shape])}), got {len(self.size)}: {list(self.size)}"
            )
        return self


class World(StrictModel):
    """Objects and the camera, all in the shared world frame."""

    objects: dict[str, WorldObject] = {}
    camera_pose: Pose | None = None
    """The camera frame in the world frame, from calibration; None when not calibrated."""
    skill_library: str = "skills"
    """Folder of skill files (NAME.skill.json) that `skill: NAME` refers to."""


EMPTY_WORLD = World()
"""The world with nothing in it (one instance: a collision checker built for it is reused)."""

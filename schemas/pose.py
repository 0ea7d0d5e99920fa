"""A rigid pose: position in metres and a unit quaternion in xyzw order."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict

from ._types import Position3, UnitQuaternionXYZW


class Pose(BaseModel):
    """A pose in some frame named by the context (world, base, camera)."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    position: Position3 = (0.0, 0.0, 0.0)
    """Metres."""
    quaternion_xyzw: UnitQuaternionXYZW = (0.0, 0.0, 0.0, 1.0)
    """Unit quaternion, x, y, z, w."""

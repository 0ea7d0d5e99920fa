"""A rigid pose: position in metres and a unit quaternion in xyzw order."""

from __future__ import annotations

from ._model import StrictModel
from ._types import Position3, UnitQuaternionXYZW


class Pose(StrictModel):
    """A pose in some frame named by the context (world, base, camera)."""

    position: Position3 = (0.0, 0.0, 0.0)
    """Metres."""
    quaternion_xyzw: UnitQuaternionXYZW = (0.0, 0.0, 0.0, 1.0)
    """Unit quaternion, x, y, z, w."""

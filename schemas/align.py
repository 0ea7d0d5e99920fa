"""align: bring the tool to an object's grasp point, approach axis aligned (thesis 5.1)."""

from __future__ import annotations

from pydantic import Field

from ._types import FiniteFloat, UnitVector3, Vector3
from .motion import MotionInput
from .outcome import MotionOutcome
from .pose import Pose


class AlignInput(MotionInput):
    """The thesis's inputs: object id, grasp point, 3-D position and object pose."""

    object_id: str = Field(min_length=1)
    """The object, as named in the world (its pose is taken from there if not given)."""
    object_pose: Pose | None = None
    """Object pose in the world frame: its 3-D position in the workspace and orientation."""
    grasp_point: Vector3 = (0.0, 0.0, 0.0)
    """Grasp or manipulation point in the object frame (m)."""
    approach_direction: UnitVector3 = (0.0, 0.0, -1.0)
    """Direction the tool moves in to grasp, object frame; the tool's z axis aligns with it."""
    standoff: FiniteFloat = Field(0.0, ge=0)
    """Stop this far before the grasp point, backed off along the approach direction (m)."""


class AlignOutcome(MotionOutcome):
    """Outcome of align."""

    object_id: str | None = None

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
    approach_distance: FiniteFloat = Field(0.05, ge=0, le=1)
    """The last this-many metres to the target are a straight line along the approach
    direction, the only part of the motion that may touch the object; the motion before
    ends at its start and keeps clear of the object like any other (0: one motion, which
    may touch the object anywhere)."""
    retreat: FiniteFloat = Field(0.0, ge=0, le=1)
    """After aligning, back off this far straight along the approach direction (m); the
    errors are those of the aligned pose, the final pose that of the retreat's end."""


class AlignOutcome(MotionOutcome):
    """Outcome of align."""

    object_id: str | None = None

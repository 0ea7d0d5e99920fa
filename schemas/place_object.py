"""place_object: an object of the simulated scene put somewhere else (by the operator, in
the thesis; by the simulation here)."""

from __future__ import annotations

from ._model import StrictModel
from ._types import Position3, UnitQuaternionXYZW
from .outcome import BehaviorOutcome
from .pose import Pose


class PlaceObjectInput(StrictModel):
    """Which object of the task file's simulation: goes where."""

    object_id: str
    """A name in the task file's simulation.objects."""
    position: Position3
    """Where its centre goes (world, m)."""
    orientation: UnitQuaternionXYZW | None = None
    """Its new orientation (world, xyzw); default: as it was."""


class PlaceObjectOutcome(BehaviorOutcome):
    """Where the object is now: the truth a later step's error is measured against."""

    object_id: str | None = None
    pose: Pose | None = None
    """The object's pose in the world."""

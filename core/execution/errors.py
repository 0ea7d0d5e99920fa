"""Errors of executors: used out of order, a trajectory refused before motion, a fault during it."""

from __future__ import annotations

from robobasis.core.errors import RobobasisError
from robobasis.core.kinematics.frames import FloatArray


class ExecutorError(RobobasisError, RuntimeError):
    """An executor was used out of order or failed."""


class TrajectoryRefused(ExecutorError):
    """The executor refused a trajectory before any motion; the message says why."""


class ExecutorFault(ExecutorError):
    """The executor failed during a motion; the robot was stopped where it was."""

    def __init__(self, message: str, last_positions: FloatArray | None) -> None:
        super().__init__(message)
        self.last_positions = last_positions
        """The last joints the executor knew (None if it could not tell)."""


class MotionStopped(ExecutorFault):
    """stop() (from any thread) or Ctrl-C ended the motion; the robot is held at rest where it
    stopped and the executor stays connected."""

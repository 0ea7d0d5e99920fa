"""The executors robobasis ships, registered through the same hook a plugin uses."""

from __future__ import annotations

from collections.abc import Callable

from .executor import Executor, KinematicExecutor
from .hookspecs import hookimpl
from .model import RobotModel


@hookimpl
def robobasis_executors() -> dict[str, Callable[[RobotModel], Executor]]:
    """The ideal kinematic executor."""
    return {"kinematic": KinematicExecutor}

"""The executors robobasis ships, registered through the same hook a plugin uses."""

from __future__ import annotations

from collections.abc import Callable

from .executor import Executor, KinematicExecutor
from .hookspecs import hookimpl
from .model import RobotModel
from .pybullet_executor import PybulletExecutor


@hookimpl
def robobasis_executors() -> dict[str, Callable[[RobotModel], Executor]]:
    """The ideal kinematic executor and the pybullet physics executor."""
    return {"kinematic": KinematicExecutor, "pybullet": PybulletExecutor}

"""The executors robobasis ships, registered through the same hook a plugin uses."""

from __future__ import annotations

from collections.abc import Callable

from robobasis.core.execution.executor import Executor, KinematicExecutor
from robobasis.core.execution.pybullet_executor import PybulletExecutor
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.kinematics.model import RobotModel


@hookimpl
def robobasis_executors() -> dict[str, Callable[[RobotModel], Executor]]:
    """The ideal kinematic executor and the pybullet physics executor."""
    return {"kinematic": KinematicExecutor, "pybullet": PybulletExecutor}

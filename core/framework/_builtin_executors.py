"""The executors robobasis ships, registered through the same hook a plugin uses."""

from __future__ import annotations

from robobasis.core.execution.executor import (
    Executor,
    ExecutorContext,
    ExecutorFactory,
    KinematicExecutor,
)
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.kinematics.model import RobotModel


def kinematic(model: RobotModel, context: ExecutorContext) -> Executor:
    """The ideal executor: exact, and instant unless the option real_time = true plays each
    trajectory at its own pace (a dry run that stop() can interrupt)."""
    return KinematicExecutor(model, **context.options)


def pybullet(model: RobotModel, context: ExecutorContext) -> Executor:
    """The physics executor at the robot's base pose; options: time_step, settle_time,
    settle_tolerance, tool_sample_every, contact_check_every, period_deadline."""
    from robobasis.core.execution.pybullet_executor import PybulletExecutor  # physics: here

    return PybulletExecutor(model, world_T_base=context.world_T_base, **context.options)


@hookimpl
def robobasis_executors() -> dict[str, ExecutorFactory]:
    """The ideal kinematic executor and the pybullet physics executor."""
    return {"kinematic": kinematic, "pybullet": pybullet}

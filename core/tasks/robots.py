"""The robots of a task file as it sets them up: its `robots:` entries over plugins.toml,
and its `simulation:` scene in the simulation of each robot that runs on pybullet."""

from __future__ import annotations

from typing import Any

from robobasis.core.execution.pybullet_executor import PybulletExecutor
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.schemas.sequence import SequenceFile


def file_robot(sequence: SequenceFile, registry: RobotRegistry, name: str) -> Robot:
    """The registry's robot `name` with the file's setup: a new, unconnected copy when the
    file changes anything (the registry's robot stays as plugins.toml says). Raises what
    the registry or the robot's constructor raises (an unknown robot or executor)."""
    robot = registry.robot(name)
    setup = sequence.robots.get(name)
    if setup is not None:
        changes: dict[str, Any] = {}
        if setup.executor is not None:
            changes["executor"] = setup.executor
        if setup.base_pose is not None:
            changes["base_pose"] = setup.base_pose
        if setup.floor is not None:
            changes["collision"] = robot.config.collision.model_copy(update={"floor": setup.floor})
        if changes:
            robot = robot.reconfigured(**changes)
    if sequence.simulation is not None and isinstance(robot.executor, PybulletExecutor):
        robot = robot.in_scene(sequence.simulation)
    return robot


__all__ = ["file_robot"]

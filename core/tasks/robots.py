"""The robots of a task file as it sets them up: its `robots:` entries over plugins.toml,
and its `simulation:` scene in the simulation of each robot that runs on pybullet."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from robobasis.core.execution.pybullet_executor import PybulletExecutor
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.schemas.sequence import SequenceFile


def file_robot(
    sequence: SequenceFile,
    registry: RobotRegistry,
    name: str,
    shared: Mapping[str, Robot] | None = None,
) -> Robot:
    """The registry's robot `name` with the file's setup: a new, unconnected copy when the
    file changes anything, or sets up any robot (the registry's robot stays as plugins.toml
    says). A copy stands among the file's robots in `shared` (as the file sets them up) and
    the registry's others.
    Raises what the registry or the robot's constructor raises (an unknown robot or
    executor)."""
    original = registry.robot(name)
    robot = original
    setup = sequence.robots.get(name)
    if setup is not None:
        changes: dict[str, Any] = {}
        if setup.executor is not None:
            changes["executor"] = setup.executor
        if setup.base_pose is not None:
            changes["base_pose"] = setup.base_pose
        collision = {
            field: value
            for field, value in (("floor", setup.floor), ("other_robots", setup.other_robots))
            if value is not None
        }
        if collision:
            changes["collision"] = robot.config.collision.model_copy(update=collision)
        if changes:
            robot = robot.reconfigured(**changes)
    if sequence.simulation is not None and isinstance(robot.executor, PybulletExecutor):
        robot = robot.in_scene(sequence.simulation)
    if robot is original and shared is not None and sequence.robots:
        robot = robot.reconfigured()  # the file sets up others: see them, not the registry's
    if robot is not original and shared is not None:
        files = shared
        robot.sharing(lambda: [files.get(other.name, other) for other in original.neighbours()])
    return robot


__all__ = ["file_robot"]

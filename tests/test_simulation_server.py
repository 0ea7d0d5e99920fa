"""The simulation server's helpers: the joint readings it streams, as arrays."""

from __future__ import annotations

import numpy as np
from robobasis.core.execution._simulation_server import _columns
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.framework.registry import RobotRegistry


def test_the_columns_of_readings_are_each_step_s_positions_and_speeds(
    registry: RobotRegistry,
) -> None:
    """The readings of a moving UR5, step by step, become (steps x 6) positions and speeds
    equal to the world's own arrays read at each step; no reading gives empty columns of
    the robot's width."""
    robot = registry.robot("ur5")
    world = PybulletWorld(robot.model, robot.world_T_base, time_step=1 / 240)
    try:
        home = robot.adapter.home_configuration(robot.model)
        world.set_joints(home)
        world.command(home + 0.3, np.zeros(6))
        readings, positions, speeds = [], [], []
        for _ in range(25):
            world.step()
            readings.append(world.joint_states())
            q, v = world.joints()
            positions.append(q)
            speeds.append(v)
        got_positions, got_speeds = _columns(readings, 6)
        assert np.array_equal(got_positions, np.array(positions))
        assert np.array_equal(got_speeds, np.array(speeds))
        assert np.abs(got_speeds).max() > 0.01  # it moved: the speeds are not all zero
        assert got_positions.dtype == np.float64 and got_positions.flags.c_contiguous
    finally:
        world.close()
    empty_positions, empty_speeds = _columns([], 6)
    assert empty_positions.shape == empty_speeds.shape == (0, 6)

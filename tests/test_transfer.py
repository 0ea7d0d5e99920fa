"""Transfer: Cartesian paths to joint paths inside the limits, timing kept or slowed."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.path_ik import PATH_TOLERANCE
from robobasis.core.learning.transfer import follow_path, retime


def test_a_thousand_point_path_to_baxter_is_continuous_and_in_limits(connected: Any) -> None:
    """1000 waypoints with a turning tool: every solution inside the limits, steps tiny,
    every waypoint within the path tolerance (0.1 mm, 1 mrad), the last one exact."""
    robot = connected("baxter")
    start = robot.state()
    s = np.linspace(0, 1, 1000)[:, None]
    positions = start.tool_in_world.translation + s * [0.05, 0.15, -0.1]
    rotations = np.array(
        [start.tool_in_world.rotation @ pin.exp3(np.array([0, 0, 0.5 * v])) for v in s[:, 0]]
    )
    result = follow_path(robot, positions, rotations, start.joints)
    assert result.joints is not None and result.joints.shape == (1000, 7)
    assert all(robot.model.within_limits(q) for q in result.joints)
    assert np.abs(np.diff(result.joints, axis=0)).max() < 0.01
    for k, q in enumerate(result.joints):
        pose = robot.fk_world(q)
        assert np.linalg.norm(pose.translation - positions[k]) <= PATH_TOLERANCE[0]
        assert np.linalg.norm(pin.log3(pose.rotation.T @ rotations[k])) <= PATH_TOLERANCE[1]
    pose = robot.fk_world(result.joints[-1])
    assert np.linalg.norm(pose.translation - positions[-1]) < 1e-6


def test_an_unreachable_point_is_named_before_any_motion(connected: Any) -> None:
    """A path leaving the workspace fails at its first unreachable point, with coordinates."""
    robot = connected("ur5")
    start = robot.state()
    positions = start.tool_in_world.translation + np.linspace(0, 1, 50)[:, None] * [2.0, 0, 0]
    result = follow_path(robot, positions, None, start.joints)
    assert result.joints is None and result.failed_index is not None
    assert "is out of ur5's reach" in result.message and "(world)" in result.message
    assert np.array_equal(robot.state().joints, start.joints)


def test_retime_keeps_feasible_timing_and_slows_infeasible(ur5_model: Any) -> None:
    """A slow path keeps its times; a fast one is stretched uniformly until it fits; the
    joint positions are never changed."""
    s = np.linspace(0, 1, 200)
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    joints = np.outer(mj, np.full(6, 0.5))
    slow, factor = retime(s * 10, joints, ur5_model.limits)
    assert factor == 1.0 and np.allclose(slow.times, s * 10)
    fast, factor = retime(s * 0.05, joints, ur5_model.limits)
    assert factor > 1.0 and np.array_equal(fast.positions, joints)
    assert np.all(np.abs(fast.segment_velocities()) <= ur5_model.limits.velocity * (1 + 1e-9))

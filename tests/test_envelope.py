"""The safety envelope: limits, workspace and keep-out boxes, refused before any motion."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError
from robobasis.behaviors.reach import Reach
from robobasis.core.execution.errors import TrajectoryRefused
from robobasis.core.execution.executor import KinematicExecutor
from robobasis.core.execution.trajectory import JointTrajectory
from robobasis.core.framework.registry import RobotRegistry
from robobasis.schemas.plugins_config import Box

DOWN = [1.0, 0.0, 0.0, 0.0]


def _robot(tmp_path: Path, extra: str) -> Any:
    path = tmp_path / "plugins.toml"
    path.write_text(
        '[robots.ur5]\nadapter = "ur5"\nbase_pose = { position = [0.8, 0.0, 0.0], '
        "quaternion_xyzw = [0.0, 0.0, 1.0, 0.0] }\n" + extra
    )
    robot = RobotRegistry.load(path).robot("ur5")
    robot.connect()
    return robot


def test_a_path_through_a_keep_out_box_is_refused_before_motion(tmp_path: Path) -> None:
    """A straight reach crossing a keep-out box: refused, naming the box; joints unchanged."""
    robot = _robot(
        tmp_path,
        'keep_out = [{ name = "fixture", min = [0.30, -0.02, 0.10], max = [0.36, 0.02, 0.30] }]\n',
    )
    Reach().run(robot, None, {"target_position": [0.25, 0.0, 0.2], "orientation": DOWN})
    before = robot.state().joints.copy()
    out = Reach().run(robot, None, {"target_position": [0.42, 0.0, 0.2], "orientation": DOWN})
    assert out.status == "refused" and out.reason == "limits"
    assert "inside the keep-out box 'fixture'" in out.message
    assert np.array_equal(robot.state().joints, before)


def test_leaving_the_workspace_is_refused(tmp_path: Path) -> None:
    """A target outside the configured workspace box is refused, naming the bounds."""
    robot = _robot(
        tmp_path, "workspace = { min = [0.2, -0.2, 0.05], max = [0.5, 0.2, 0.5] }\n"
    )  # home inside
    out = Reach().run(robot, None, {"target_position": [0.35, 0.0, 0.02], "orientation": DOWN})
    assert out.status == "refused" and "outside ur5's workspace" in out.message
    assert (
        Reach().run(robot, None, {"target_position": [0.35, 0.0, 0.2], "orientation": DOWN}).status
        == "succeeded"
    )


def test_boxes_are_validated() -> None:
    """A box with min above max is a configuration error."""
    with pytest.raises(ValidationError, match="must be below max"):
        Box(min=(0, 0, 0), max=(1, -1, 1))


def test_acceleration_limits_are_checked_before_motion(ur5_model: Any) -> None:
    """A trajectory within the velocity limits but accelerating too hard is refused."""
    executor = KinematicExecutor(ur5_model)
    executor.connect(np.zeros(6))
    t = np.array([0.0, 0.05, 10.0])
    positions = np.array([np.zeros(6), np.r_[0.15, np.zeros(5)], np.r_[0.2, np.zeros(5)]])
    with pytest.raises(
        TrajectoryRefused, match=r"accelerates shoulder_pan_joint at .* above its limit"
    ):
        executor.execute(JointTrajectory(t, positions, np.zeros_like(positions)))
    assert np.array_equal(executor.state().positions, np.zeros(6))

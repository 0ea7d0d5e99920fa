"""Camera calibration in simulation, tested against the camera's true pose."""

from __future__ import annotations

from typing import Any

import pytest
from robobasis.core.framework.registry import RobotRegistry

from robobasis.thesis import simulation
from robobasis.thesis.main_job import TABLE


@pytest.fixture(scope="module")
def ur5_cell(registry: RobotRegistry) -> Any:
    """The UR5 in pybullet with the main job's table."""
    robot = registry.robot("ur5").reconfigured(executor="pybullet")
    robot.connect()
    yield simulation.Cell(robot, {"table": TABLE})
    robot.executor.disconnect()


def test_calibration_recovers_the_true_camera_pose(ur5_cell: Any, registry: RobotRegistry) -> None:
    """30 marker observations: camera within 2 mm and 0.1 degree of the truth (a low residual
    alone would not show that), quality good."""
    result = simulation.calibrate_camera(ur5_cell, registry.behaviors)
    assert result.observations == 30
    assert result.position_error_mm < 2.0 and result.rotation_error_deg < 0.1
    assert result.outcome.quality == "good" and result.outcome.usable


def test_a_cell_needs_a_pybullet_executor(registry: RobotRegistry) -> None:
    """Building a cell on the kinematic executor is refused with the reason."""
    robot = registry.robot("ur5")
    with pytest.raises(ValueError, match="needs a connected pybullet executor"):
        simulation.Cell(robot, {})

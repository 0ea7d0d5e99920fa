"""RobotState: joints with their kinematics computed when the state is made."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest


def test_state_kinematics_match_fk(connected: Any) -> None:
    """tool_in_base is FK of the joints; tool_in_world adds the base pose."""
    robot = connected("baxter")
    state = robot.state()
    assert np.allclose(state.tool_in_base.homogeneous, robot.model.fk(state.joints).homogeneous)
    assert np.allclose(
        state.tool_in_world.homogeneous, (robot.world_T_base * state.tool_in_base).homogeneous
    )


def test_state_joints_are_read_only(connected: Any) -> None:
    """The joints of a state cannot be changed behind its kinematics' back."""
    state = connected("ur5").state()
    with pytest.raises(ValueError, match="read-only"):
        state.joints[0] = 1.0

"""home: back to the home configuration (or a named one) from anywhere."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from robobasis.behaviors.home import Home


@pytest.mark.parametrize("name", ["hp3jc", "ur5", "baxter"])
def test_home_returns_to_the_home_configuration(connected: Any, name: str) -> None:
    """From a collision-free configuration away from home, home ends exactly at home."""
    robot = connected(name)
    robot.executor.disconnect()
    lim = robot.model.limits
    start = robot.home + 0.2 * (lim.upper - robot.home)
    if robot.collision_checker().contact(start) is not None:  # the UR5's forearm: the floor
        start = robot.home + 0.2 * (lim.lower - robot.home)
    assert robot.collision_checker().contact(start) is None
    robot.connect(start)
    out = Home().run(robot, None, {})
    assert out.status == "succeeded" and out.configuration == "home"
    assert np.allclose(robot.state().joints, robot.home) and out.duration > 0


def test_unknown_configuration_is_refused_with_the_choices(connected: Any) -> None:
    """A configuration name the robot does not define is refused, listing the names."""
    robot = connected("ur5")
    out = Home().run(robot, None, {"configuration": "stow"})
    assert out.status == "refused" and out.reason == "unknown_configuration"
    assert "unknown configuration 'stow'; available: home, park" in out.message


@pytest.mark.parametrize("name", ["hp3jc", "ur5"])
def test_home_park_takes_the_robot_to_its_park(connected: Any, name: str) -> None:
    """home: park ends at the adapter's park configuration, which is free of collision."""
    robot = connected(name)
    out = Home().run(robot, None, {"configuration": "park"})
    assert out.status == "succeeded", out.message
    park = robot.named_configuration("park")
    assert np.allclose(robot.state().joints, park, atol=1e-6)
    assert robot.collision_checker().contact(park) is None

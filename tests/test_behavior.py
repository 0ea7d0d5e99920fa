"""The Behavior template: validation, refusals, faults, and per-robot overrides."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from robobasis.behaviors.home import Home
from robobasis.core.errors import PluginError
from robobasis.core.framework.behavior import Behavior
from robobasis.core.framework.behaviors_registry import Behaviors
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.schemas.home import HomeInput, HomeOutcome
from robobasis.schemas.reach import ReachInput, ReachOutcome
from robobasis.schemas.world import World


class Exploding(Behavior[ReachInput, ReachOutcome]):
    name = "exploding"
    input_model = ReachInput
    outcome_model = ReachOutcome

    def _run(self, robot: Robot, world: World, inputs: ReachInput) -> ReachOutcome:
        raise ZeroDivisionError("division by zero")


def test_invalid_input_is_refused_with_the_field(connected: Any) -> None:
    """A NaN target is refused before anything runs; the message names the field."""
    robot = connected("ur5")
    before = robot.state().joints.copy()
    out = Home().run(robot, None, {"configuration": "home", "speed_scale": float("nan")})
    assert out.status == "refused" and out.reason == "invalid_input"
    assert "speed_scale" in out.message
    assert np.array_equal(robot.state().joints, before)


def test_not_connected_is_refused(registry: RobotRegistry) -> None:
    """A motion behavior on a robot whose executor is not connected is refused."""
    robot = registry.robot("hp3jc")
    robot.executor.disconnect()
    out = Home().run(robot, None, {})
    assert out.status == "refused" and out.reason == "not_connected"
    assert "call robot.connect() first" in out.message


def test_a_fault_inside_a_behavior_fails_cleanly(connected: Any) -> None:
    """An exception inside _run gives a failed outcome naming it; the robot is stopped."""
    robot = connected("ur5")
    out = Exploding().run(robot, None, {"target_position": [0.3, 0.0, 0.3]})
    assert out.status == "failed" and out.reason == "internal_error"
    assert "ZeroDivisionError: division by zero" in out.message


class NativeHome(Behavior[HomeInput, HomeOutcome]):
    """A robot with its own homing routine."""

    name = "home"
    input_model = HomeInput
    outcome_model = HomeOutcome

    def _run(self, robot: Robot, world: World, inputs: HomeInput) -> HomeOutcome:
        out = Home()._run(robot, world, inputs)
        return out.model_copy(update={"message": "native homing"})


class WrongTypes(Behavior[ReachInput, ReachOutcome]):
    name = "home"
    input_model = ReachInput
    outcome_model = ReachOutcome

    def _run(self, robot: Robot, world: World, inputs: ReachInput) -> ReachOutcome:
        raise AssertionError("never run")


class _Override:
    def __init__(self, adapter: str, behavior: Behavior[Any, Any]) -> None:
        self.adapter, self.behavior = adapter, behavior

    @hookimpl
    def robobasis_behavior_override(self, adapter: Any, behavior: Behavior[Any, Any]) -> Any:
        return self.behavior if adapter.name == self.adapter and behavior.name == "home" else None


def _behaviors_with(registry: RobotRegistry, plugin: object) -> Behaviors:
    manager = registry.plugins.manager
    manager.register(plugin)
    return Behaviors(registry.plugins.behaviors, manager)


def test_an_adapter_override_runs_with_the_same_types(
    registry: RobotRegistry, connected: Any
) -> None:
    """An adapter's override of home is used for its robots only, with the same types."""
    plugin = _Override("ur5", NativeHome())
    try:
        behaviors = _behaviors_with(registry, plugin)
        ur5, hp3jc = connected("ur5"), connected("hp3jc")
        assert isinstance(behaviors.for_robot("home", ur5), NativeHome)
        assert isinstance(behaviors.for_robot("home", hp3jc), Home)
        out = behaviors.for_robot("home", ur5).run(ur5, None, {})
        assert (
            isinstance(out, HomeOutcome)
            and out.message == "native homing"
            and out.status == "succeeded"
        )
    finally:
        registry.plugins.manager.unregister(plugin)


def test_an_override_with_other_types_is_rejected(registry: RobotRegistry) -> None:
    """An override taking other input or outcome models raises, naming what it must take."""
    plugin = _Override("ur5", WrongTypes())
    try:
        behaviors = _behaviors_with(registry, plugin)
        with pytest.raises(
            PluginError, match="an override must take HomeInput and return HomeOutcome"
        ):
            behaviors.for_robot("home", registry.robot("ur5"))
    finally:
        registry.plugins.manager.unregister(plugin)


def test_unknown_behavior_lists_the_registered_ones(registry: RobotRegistry) -> None:
    """Asking for an unknown behavior names the available ones."""
    with pytest.raises(KeyError, match="unknown behavior 'fly'; available: align, calibrate"):
        registry.behaviors.get("fly")

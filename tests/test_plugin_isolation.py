"""A plugin raising inside a hook is reported by name; the run goes on for the others."""

from __future__ import annotations

from typing import Any

from robobasis.behaviors.home import Home
from robobasis.core.framework.behaviors_registry import Behaviors
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.framework.plugins import load_plugins
from robobasis.core.framework.registry import RobotRegistry


class _Exploding:
    @hookimpl
    def robobasis_behavior_override(self, adapter: Any, behavior: Any) -> Any:
        raise RuntimeError("license server unreachable")


def test_an_override_hook_that_raises_is_skipped_and_reported(
    registry: RobotRegistry, connected: Any
) -> None:
    """The shared behavior runs; the failing plugin is named with the reason."""
    plugin = _Exploding()
    manager = registry.plugins.manager
    manager.register(plugin, name="flaky_overrides")
    try:
        behaviors = Behaviors(registry.plugins.behaviors, manager)
        robot = connected("ur5")
        behavior = behaviors.for_robot("home", robot)
        assert isinstance(behavior, Home) and behavior.run(robot, None, {}).status == "succeeded"
        assert behaviors.failures == [
            (
                "flaky_overrides",
                "robobasis_behavior_override raised RuntimeError: license server unreachable",
            )
        ]
    finally:
        manager.unregister(plugin)


def test_an_adapter_hook_that_raises_does_not_stop_the_others() -> None:
    """robobasis_adapters raising in one plugin: reported by name; the built-ins load."""

    class Broken:
        @hookimpl
        def robobasis_adapters(self) -> list[Any]:
            raise KeyError("calibration.yaml")

    loaded = load_plugins(extra=[Broken()])
    assert any("robobasis_adapters() raised KeyError" in f.reason for f in loaded.failures)
    assert {"hp3jc", "ur5", "baxter"} <= set(loaded.adapters)

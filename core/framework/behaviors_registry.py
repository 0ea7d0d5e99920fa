"""The registered behaviors, and the per-robot overrides that adapters supply."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pluggy
from robobasis.core.errors import PluginError, UnknownNameError
from robobasis.core.framework.behavior import Behavior
from robobasis.core.framework.robot import Robot


class Behaviors:
    """The registered behaviors, and the per-robot overrides adapters supply."""

    def __init__(
        self, behaviors: Mapping[str, Behavior[Any, Any]], manager: pluggy.PluginManager
    ) -> None:
        self._behaviors = dict(behaviors)
        self._manager = manager
        self.failures: list[tuple[str, str]] = []
        """(plugin, reason) of override hooks that raised; they are skipped."""

    @property
    def names(self) -> list[str]:
        return sorted(self._behaviors)

    def get(self, name: str) -> Behavior[Any, Any]:
        """The behavior called name; UnknownNameError lists the registered ones."""
        if name not in self._behaviors:
            raise UnknownNameError("behavior", name, self._behaviors)
        return self._behaviors[name]

    def _first_override(self, robot: Robot, base: Behavior[Any, Any]) -> Any:
        """The first override any plugin offers (pluggy's order), each hook called on its own
        so that one raising is reported by name instead of taking the run down."""
        arguments = {"adapter": robot.adapter, "behavior": base}
        for impl in reversed(self._manager.hook.robobasis_behavior_override.get_hookimpls()):
            try:
                override = impl.function(**{a: arguments[a] for a in impl.argnames})
            except Exception as exc:
                reason = f"robobasis_behavior_override raised {type(exc).__name__}: {exc}"
                if (impl.plugin_name, reason) not in self.failures:
                    self.failures.append((impl.plugin_name, reason))
                continue
            if override is not None:
                return override
        return None

    def for_robot(self, name: str, robot: Robot) -> Behavior[Any, Any]:
        """The behavior as it runs on robot: an adapter's override, or the shared one."""
        base = self.get(name)
        override = self._first_override(robot, base)
        if override is None:
            return base
        if not isinstance(override, Behavior) or (override.input_model, override.outcome_model) != (
            base.input_model,
            base.outcome_model,
        ):
            inputs = getattr(override, "input_model", None)
            got = f"{inputs} -> {getattr(override, 'outcome_model', None)}"
            raise PluginError(
                f"adapter '{robot.adapter.name}' overrides behavior '{name}' with {override!r} "
                f"taking {got}; an override must take {base.input_model.__name__} and return "
                f"{base.outcome_model.__name__}"
            )
        return override

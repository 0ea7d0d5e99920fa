"""pluggy hook specifications: what a robobasis plugin can provide.

A plugin is a module (or object) with functions decorated by `hookimpl`, registered through
the `robobasis.adapters` or `robobasis.behaviors` entry point groups or named in plugins.toml.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import pluggy

if TYPE_CHECKING:
    from robobasis.core.execution.executor import ExecutorFactory
    from robobasis.core.framework.adapter import RobotAdapter
    from robobasis.core.framework.behavior import Behavior

PROJECT = "robobasis"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def robobasis_adapters() -> list[RobotAdapter]:  # type: ignore[empty-body]
    """The robot adapters this plugin provides."""


@hookspec
def robobasis_behaviors() -> list[Behavior[Any, Any]]:  # type: ignore[empty-body]
    """The basis behaviors this plugin provides (the built-in ones come this way too)."""


@hookspec
def robobasis_executors() -> dict[str, ExecutorFactory]:  # type: ignore[empty-body]
    """Executor factories by name: factory(model, context) -> Executor, where context holds the
    robot's base pose and its `executor_options` from plugins.toml."""


@hookspec
def robobasis_behavior_override(
    adapter: RobotAdapter, behavior: Behavior[Any, Any]
) -> Behavior[Any, Any] | None:
    """A robot-specific implementation of `behavior` for robots of `adapter`, or None.

    The override must take the same input model and return the same outcome model.
    """

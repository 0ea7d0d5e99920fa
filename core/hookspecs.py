"""pluggy hook specifications: what a robobasis plugin can provide.

A plugin is a module (or object) with functions decorated by `hookimpl`, registered
through the `robobasis.adapters` entry point group or named in plugins.toml.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pluggy

if TYPE_CHECKING:
    from .adapter import RobotAdapter

PROJECT = "robobasis"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def robobasis_adapters() -> list[RobotAdapter]:  # type: ignore[empty-body]
    """The robot adapters this plugin provides."""

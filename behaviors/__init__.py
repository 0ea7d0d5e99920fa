"""robobasis.behaviors: the built-in basis behaviors, robot-independent.

They register through the `robobasis.behaviors` entry point group, the same way a user's
own behavior would. Each is imported when the hook is first called or its name is first
read: loading the plugin imports none of them.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from robobasis.core.framework.hookspecs import hookimpl

if TYPE_CHECKING:
    from robobasis.core.framework.behavior import Behavior

    from .align import Align
    from .calibrate import Calibrate
    from .find_colored_object import FindColoredObject
    from .home import Home
    from .learn_skill import LearnSkill
    from .place_object import PlaceObject
    from .reach import Reach

_MODULES = {  # class -> module, in the order the hook returns them
    "Reach": "reach",
    "Align": "align",
    "Home": "home",
    "Calibrate": "calibrate",
    "FindColoredObject": "find_colored_object",
    "LearnSkill": "learn_skill",
    "PlaceObject": "place_object",
}

__all__ = [
    "Align",
    "Calibrate",
    "FindColoredObject",
    "Home",
    "LearnSkill",
    "PlaceObject",
    "Reach",
    "robobasis_behaviors",
]


@hookimpl
def robobasis_behaviors() -> list[Behavior[Any, Any]]:
    """reach, align, home, calibrate, find_colored_object; learn_skill, which learns a skill
    from an earlier step's motion in a task file; and place_object, which moves an object
    of a simulated scene (the operator's part of the thesis's tests)."""
    return [__getattr__(name)() for name in _MODULES]


def __getattr__(name: str) -> Any:
    if name not in _MODULES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_MODULES[name]}", __name__), name)
    globals()[name] = value
    return value
